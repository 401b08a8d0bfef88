//! A scene's data on the GPU: its meshes (positions and normals as f32, interleaved), the
//! uniform buffers laid out as [`crate::uniforms`] says, and the bind groups of sets 0 and 1.

use std::time::{Duration, Instant};

use luz_model::ViewLights;
use luz_scene::Scene;
use luz_shader::LightConfig;
use wgpu::util::DeviceExt;

use super::checked::CheckedScene;
use super::format::ColorFormat;
use super::pipeline::Renderer;
use super::scope::scoped;
use super::shaders::{Specialization, UBER_MAX};
use crate::error::RenderError;
use crate::gpu::Gpu;
use crate::pixels::quantize;
use crate::uniforms::{self, CameraUniform, ObjectUniform};
use luz_model::gpu::{uniform_bytes, uniform_size};

/// One mesh on the GPU.
#[derive(Debug)]
pub(super) struct MeshBuffers {
    pub(super) vertices: wgpu::Buffer,
    pub(super) indices: wgpu::Buffer,
    pub(super) index_count: u32,
    /// Kept alive with its bind group.
    _object: wgpu::Buffer,
    pub(super) group: wgpu::BindGroup,
}

/// A scene's buffers and bind groups, for the [`Renderer`] of its light configuration.
#[derive(Debug)]
pub struct SceneBuffers {
    pub(super) config: LightConfig,
    pub(super) clear: wgpu::Color,
    _camera: wgpu::Buffer,
    _lights: wgpu::Buffer,
    pub(super) frame_group: wgpu::BindGroup,
    pub(super) meshes: Vec<MeshBuffers>,
    upload_time: Duration,
}

/// Mesh `i` of `scene`: its vertices (positions and normals as f32, interleaved), indices,
/// object uniforms and bind group.
fn upload_mesh(device: &wgpu::Device, renderer: &Renderer, scene: &Scene, i: usize) -> MeshBuffers {
    let data = scene.meshes[i].shape.mesh();
    let vertices: Vec<f32> = data
        .positions
        .iter()
        .zip(&data.normals)
        .flat_map(|(p, n)| {
            let (p, n) = (p.as_vec3(), n.as_vec3());
            [p.x, p.y, p.z, n.x, n.y, n.z]
        })
        .collect();
    let buffer = |label: &str, contents: &[u8], usage| {
        device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents,
            usage,
        })
    };
    let object = buffer(
        "object",
        &uniform_bytes(&ObjectUniform::of(scene, i)),
        wgpu::BufferUsages::UNIFORM,
    );
    let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("set 1"),
        layout: &renderer.object_layout,
        entries: &[wgpu::BindGroupEntry {
            binding: 0,
            resource: object.as_entire_binding(),
        }],
    });
    MeshBuffers {
        vertices: buffer(
            "vertices",
            bytemuck::cast_slice(&vertices),
            wgpu::BufferUsages::VERTEX,
        ),
        indices: buffer(
            "indices",
            bytemuck::cast_slice(&data.indices),
            wgpu::BufferUsages::INDEX,
        ),
        index_count: data.indices.len() as u32,
        _object: object,
        group,
    }
}

/// The background: the fog colour (black without fog). For an 8-bit target it is cleared to
/// the quantized value exactly (q / 255), so that the background is round(c·255) as the spec
/// says, whatever way the device converts a clear colour.
fn clear_color(scene: &Scene, format: ColorFormat) -> wgpu::Color {
    let c = scene.fog.map_or(glam::DVec3::ZERO, |f| f.color);
    let c = match format {
        ColorFormat::Rgba8Unorm => {
            let q = |x: f64| f64::from(quantize(x as f32)) / 255.0;
            glam::DVec3::new(q(c.x), q(c.y), q(c.z))
        }
        // The f32 the shader would write for this colour.
        ColorFormat::Rgba32Float => c.as_vec3().as_dvec3(),
    };
    wgpu::Color {
        r: c.x,
        g: c.y,
        b: c.z,
        a: 1.0,
    }
}

fn check_size(block: &'static str, actual: usize, expected: u64) -> Result<(), RenderError> {
    if actual as u64 == expected {
        Ok(())
    } else {
        Err(RenderError::Layout {
            block,
            actual,
            expected: expected as u32,
        })
    }
}

/// The bytes of the `Lights` block `renderer` reads for `scene`: the scene's permutation must
/// be the pipeline's (the override-specialized shader's constants), or within the uber-shader's
/// maxima.
fn lights_for(renderer: &Renderer, scene: &CheckedScene<'_>) -> Result<Vec<u8>, RenderError> {
    let mismatch = || RenderError::PermutationMismatch {
        scene: scene.config().name(),
        pipeline: renderer.config.name(),
    };
    match renderer.specialization {
        Specialization::Specialized if scene.config() == renderer.config => {
            Ok(uniforms::scene_lights_bytes(scene))
        }
        Specialization::Specialized => Err(mismatch()),
        Specialization::Uber => uniforms::uber_lights_bytes(
            scene.ambient,
            &scene.lights_in_view_space(),
            scene.fog.as_ref(),
            renderer.config,
        )
        .ok_or_else(mismatch),
        Specialization::Override if scene.config() == renderer.config => {
            uniforms::maxima_lights_bytes(
                scene.ambient,
                &scene.lights_in_view_space(),
                scene.fog.as_ref(),
                UBER_MAX,
            )
            .ok_or_else(mismatch)
        }
        Specialization::Override => Err(mismatch()),
    }
}

impl SceneBuffers {
    /// Uploads `scene`'s meshes (positions and normals as f32) and uniforms for `renderer`.
    pub fn new(
        gpu: &Gpu,
        renderer: &Renderer,
        scene: &CheckedScene<'_>,
    ) -> Result<SceneBuffers, RenderError> {
        let lights_bytes = lights_for(renderer, scene)?;
        let meshes: Vec<usize> = (0..scene.meshes.len()).collect();
        SceneBuffers::upload(gpu, renderer, scene, lights_bytes, &meshes)
    }

    /// Uploads the meshes `meshes` of `scene` with `lights` only (a subset of the scene's, in
    /// view space) in their `Lights` block, for `renderer` compiled for exactly those lights:
    /// a part of a frame under culling per object.
    pub fn for_meshes(
        gpu: &Gpu,
        renderer: &Renderer,
        scene: &CheckedScene<'_>,
        lights: &ViewLights,
        meshes: &[usize],
    ) -> Result<SceneBuffers, RenderError> {
        let config = lights.config(scene.fog.is_some());
        if renderer.specialization != Specialization::Specialized || config != renderer.config {
            return Err(RenderError::PermutationMismatch {
                scene: config.name(),
                pipeline: renderer.config.name(),
            });
        }
        let bytes = uniforms::lights_bytes(scene.ambient, lights, scene.fog.as_ref());
        SceneBuffers::upload(gpu, renderer, scene, bytes, meshes)
    }

    fn upload(
        gpu: &Gpu,
        renderer: &Renderer,
        scene: &CheckedScene<'_>,
        lights_bytes: Vec<u8>,
        mesh_indices: &[usize],
    ) -> Result<SceneBuffers, RenderError> {
        let start = Instant::now();
        let config = renderer.config;
        let scene = scene.scene();
        let camera_bytes = uniform_bytes(&CameraUniform::of(scene));
        for (block, bytes, expected) in [
            ("Camera", &camera_bytes, renderer.sizes.camera),
            ("Lights", &lights_bytes, renderer.sizes.lights),
        ] {
            check_size(block, bytes.len(), expected)?;
        }
        check_size(
            "Object",
            uniform_size::<ObjectUniform>(),
            renderer.sizes.object,
        )?;
        let device = &gpu.device;
        let buffers = scoped(gpu, "uploading the scene", || {
            let uniform = |label: &str, contents: &[u8]| {
                device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some(label),
                    contents,
                    usage: wgpu::BufferUsages::UNIFORM,
                })
            };
            let camera = uniform("camera", &camera_bytes);
            let lights = uniform("lights", &lights_bytes);
            let frame_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("set 0"),
                layout: &renderer.frame_layout,
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: camera.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: lights.as_entire_binding(),
                    },
                ],
            });
            let meshes = mesh_indices
                .iter()
                .map(|&i| upload_mesh(device, renderer, scene, i))
                .collect();
            (camera, lights, frame_group, meshes)
        })?;
        let (camera, lights, frame_group, meshes) = buffers;
        Ok(SceneBuffers {
            config,
            clear: clear_color(scene, renderer.format),
            _camera: camera,
            _lights: lights,
            frame_group,
            meshes,
            upload_time: start.elapsed(),
        })
    }

    /// The time the upload took (meshes built, buffers created).
    pub fn upload_time(&self) -> Duration {
        self.upload_time
    }
}
