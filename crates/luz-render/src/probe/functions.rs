//! The function probe: each function of `lighting.glsl` (and `shadeFragment`) evaluated on the
//! adapter at given f32 inputs, in a compute shader or in a fragment shader (one pixel per
//! sample into an `Rgba32Float` target), from `shaders/probe.glsl`. What a sample's floats are
//! is its function's input struct ([`inputs`]).
//!
//! The two stages run the same GLSL: they differ in what the driver does with it (lavapipe
//! flushes denormals in fragment shaders and keeps them in compute shaders).

use std::borrow::Cow;

use encase::ShaderType;
use glam::DVec3;
use luz_model::gpu::storage_bytes;
use luz_scene::{Fog, ViewLights};
use luz_shader::{Compiled, LightConfig, ShaderSet};
use wgpu::util::DeviceExt;

use crate::error::RenderError;
use crate::gpu::Gpu;
use crate::render::scope::{map_for_reading, scoped};
use crate::render::shaders::compile_builtin;
use crate::uniforms::lights_bytes;

pub mod inputs;

pub use inputs::{
    AttenuationInput, ConeInput, DirectionalInput, FogInput, FunctionInput, LightInput, PROBE_ARGS,
    PointInput, ProbeFunction, SpecularInput, SpotInput, SurfaceInput,
};

/// The fragment probe's target width (`PROBE_WIDTH`): sample i is pixel (i % width, i / width).
pub const FRAGMENT_WIDTH: u32 = 256;
/// `local_size_x` of the compute probe.
const WORKGROUP_SIZE: u32 = 64;

/// The entry points, written here: each defines its stage and includes `probe.glsl`.
const ENTRIES: [(&str, &str); 3] = [
    (
        "probe_functions.vert",
        "#version 450\n#define PROBE_VERTEX\n#include \"probe.glsl\"\n",
    ),
    (
        "probe_functions.comp",
        "#version 450\n#define PROBE_COMPUTE\n#include \"probe.glsl\"\n",
    ),
    (
        "probe_functions.frag",
        "#version 450\n#define PROBE_FRAGMENT\n#include \"probe.glsl\"\n",
    ),
];

/// What the probe of `shaders/probe.glsl` includes from the built-in shaders.
const INCLUDED: [&str; 4] = [
    "lighting.glsl",
    "lights_block.glsl",
    "material.glsl",
    "shade.glsl",
];

/// The stage a probe runs in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ProbeStage {
    Compute,
    Fragment,
}

impl ProbeStage {
    pub const ALL: [ProbeStage; 2] = [ProbeStage::Compute, ProbeStage::Fragment];

    pub fn name(self) -> &'static str {
        match self {
            ProbeStage::Compute => "compute",
            ProbeStage::Fragment => "fragment",
        }
    }
}

/// `struct Sample` of `probe.glsl` (std430 in the storage buffer, derived by encase): the
/// input's floats in `x`, the function's number in `op`.
#[derive(Clone, Copy, Debug, PartialEq, ShaderType)]
struct SampleUniform {
    x: [f32; PROBE_ARGS],
    op: u32,
}

impl SampleUniform {
    fn of(input: &FunctionInput) -> SampleUniform {
        SampleUniform {
            x: input.args(),
            op: input.function().op(),
        }
    }
}

/// The lights a run's `shadeFragment` sees (the other functions take theirs from the sample).
#[derive(Clone, Debug, PartialEq)]
pub struct ProbeLights {
    pub ambient: DVec3,
    pub lights: ViewLights,
    pub fog: Option<Fog>,
}

impl ProbeLights {
    /// The light configuration the run is compiled for. Every function but `shadeFragment`
    /// needs its kind's code: a run with such samples needs one light of each kind and fog.
    pub fn config(&self) -> LightConfig {
        self.lights.config(self.fog.is_some())
    }
}

/// The probe's shaders: the built-in files it includes, `probe.glsl` and the entry points.
fn probe_set() -> ShaderSet {
    let builtin = ShaderSet::builtin();
    let mut files: Vec<(String, Vec<u8>)> = INCLUDED
        .iter()
        .map(|f| {
            let bytes = builtin.file(f).expect("a built-in shader").to_vec();
            (f.to_string(), bytes)
        })
        .collect();
    files.push((
        "probe.glsl".into(),
        include_bytes!("../../../../shaders/probe.glsl").to_vec(),
    ));
    files.extend(
        ENTRIES
            .iter()
            .map(|(name, text)| (name.to_string(), text.as_bytes().to_vec())),
    );
    ShaderSet::from_files("shaders", files)
}

/// Evaluates every sample on the adapter in `stage`, with `lights` in the `Lights` block;
/// returns one vec4 per sample.
pub fn run_functions(
    gpu: &Gpu,
    stage: ProbeStage,
    lights: &ProbeLights,
    samples: &[FunctionInput],
) -> Result<Vec<[f32; 4]>, RenderError> {
    if samples.is_empty() {
        return Ok(Vec::new());
    }
    let set = probe_set();
    let config = lights.config();
    let block = lights_bytes(lights.ambient, &lights.lights, lights.fog.as_ref());
    let gpu_samples: Vec<SampleUniform> = samples.iter().map(SampleUniform::of).collect();
    let inputs = storage_bytes(&gpu_samples);
    match stage {
        ProbeStage::Compute => {
            let compiled = compile_builtin(&set, ENTRIES[1].0, config)?;
            compute(gpu, compiled, &block, &inputs, samples.len())
        }
        ProbeStage::Fragment => {
            let vertex = compile_builtin(&set, ENTRIES[0].0, LightConfig::default())?;
            let fragment = compile_builtin(&set, ENTRIES[2].0, config)?;
            fragment_run(gpu, [vertex, fragment], &block, &inputs, samples.len())
        }
    }
}

/// A buffer with `contents`.
fn buffer_with(gpu: &Gpu, label: &str, contents: &[u8], usage: wgpu::BufferUsages) -> wgpu::Buffer {
    gpu.device
        .create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents,
            usage,
        })
}

/// An empty buffer of `size` bytes.
fn buffer_of(gpu: &Gpu, label: &str, size: u64, usage: wgpu::BufferUsages) -> wgpu::Buffer {
    gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size,
        usage,
        mapped_at_creation: false,
    })
}

fn entry(binding: u32, buffer: &wgpu::Buffer) -> wgpu::BindGroupEntry<'_> {
    wgpu::BindGroupEntry {
        binding,
        resource: buffer.as_entire_binding(),
    }
}

fn bind_group(
    gpu: &Gpu,
    layout: &wgpu::BindGroupLayout,
    entries: &[wgpu::BindGroupEntry<'_>],
) -> wgpu::BindGroup {
    gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("function probe"),
        layout,
        entries,
    })
}

fn module(gpu: &Gpu, label: &str, compiled: Compiled) -> wgpu::ShaderModule {
    gpu.device
        .create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(label),
            source: wgpu::ShaderSource::Naga(Cow::Owned(compiled.module)),
        })
}

/// The compute stage: one invocation per sample, results in a storage buffer.
fn compute(
    gpu: &Gpu,
    compiled: Compiled,
    block: &[u8],
    inputs: &[u8],
    n: usize,
) -> Result<Vec<[f32; 4]>, RenderError> {
    use wgpu::BufferUsages as U;
    let size = (n * std::mem::size_of::<[f32; 4]>()) as u64;
    let readback = buffer_of(gpu, "probe readback", size, U::MAP_READ | U::COPY_DST);
    scoped(gpu, "running the compute probe", || {
        let shader = module(gpu, ENTRIES[1].0, compiled);
        let pipeline = gpu
            .device
            .create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some("function probe"),
                layout: None,
                module: &shader,
                entry_point: Some("main"),
                compilation_options: Default::default(),
                cache: None,
            });
        let lights = buffer_with(gpu, "probe lights", block, U::UNIFORM);
        let samples = buffer_with(gpu, "probe samples", inputs, U::STORAGE);
        let results = buffer_of(gpu, "probe results", size, U::STORAGE | U::COPY_SRC);
        let groups = [
            bind_group(
                gpu,
                &pipeline.get_bind_group_layout(0),
                &[entry(1, &lights)],
            ),
            bind_group(
                gpu,
                &pipeline.get_bind_group_layout(1),
                &[entry(0, &samples), entry(1, &results)],
            ),
        ];
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_compute_pass(&Default::default());
            pass.set_pipeline(&pipeline);
            for (i, g) in groups.iter().enumerate() {
                pass.set_bind_group(i as u32, g, &[]);
            }
            pass.dispatch_workgroups((n as u32).div_ceil(WORKGROUP_SIZE), 1, 1);
        }
        encoder.copy_buffer_to_buffer(&results, 0, &readback, 0, size);
        gpu.queue.submit([encoder.finish()]);
    })?;
    read_vec4s(gpu, &readback, n)
}

/// The render pipeline of the fragment probe: a covering triangle, an `Rgba32Float` target.
fn fragment_pipeline(gpu: &Gpu, [vertex, fragment]: [Compiled; 2]) -> wgpu::RenderPipeline {
    let vs = module(gpu, ENTRIES[0].0, vertex);
    let fs = module(gpu, ENTRIES[2].0, fragment);
    gpu.device
        .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("function probe"),
            layout: None,
            vertex: wgpu::VertexState {
                module: &vs,
                entry_point: Some("main"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: Default::default(),
            depth_stencil: None,
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &fs,
                entry_point: Some("main"),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: wgpu::TextureFormat::Rgba32Float,
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        })
}

/// The fragment probe's `Rgba32Float` target.
fn float_target(gpu: &Gpu, size: wgpu::Extent3d) -> wgpu::Texture {
    gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("probe target"),
        size,
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba32Float,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    })
}

/// The fragment stage: one pixel per sample, `FRAGMENT_WIDTH` pixels a row.
fn fragment_run(
    gpu: &Gpu,
    shaders: [Compiled; 2],
    block: &[u8],
    inputs: &[u8],
    n: usize,
) -> Result<Vec<[f32; 4]>, RenderError> {
    use wgpu::BufferUsages as U;
    let rows = (n as u32).div_ceil(FRAGMENT_WIDTH);
    let row_bytes = FRAGMENT_WIDTH * 16; // a multiple of wgpu's 256-byte row alignment
    let size = u64::from(row_bytes) * u64::from(rows);
    let readback = buffer_of(gpu, "probe readback", size, U::MAP_READ | U::COPY_DST);
    scoped(gpu, "running the fragment probe", || {
        let pipeline = fragment_pipeline(gpu, shaders);
        let lights = buffer_with(gpu, "probe lights", block, U::UNIFORM);
        let samples = buffer_with(gpu, "probe samples", inputs, U::STORAGE);
        let groups = [
            bind_group(
                gpu,
                &pipeline.get_bind_group_layout(0),
                &[entry(1, &lights)],
            ),
            bind_group(
                gpu,
                &pipeline.get_bind_group_layout(1),
                &[entry(0, &samples)],
            ),
        ];
        let extent = wgpu::Extent3d {
            width: FRAGMENT_WIDTH,
            height: rows,
            depth_or_array_layers: 1,
        };
        let target = float_target(gpu, extent);
        let view = target.create_view(&Default::default());
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("function probe"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_pipeline(&pipeline);
            for (i, g) in groups.iter().enumerate() {
                pass.set_bind_group(i as u32, g, &[]);
            }
            pass.draw(0..3, 0..1);
        }
        encoder.copy_texture_to_buffer(
            target.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(row_bytes),
                    rows_per_image: Some(rows),
                },
            },
            extent,
        );
        gpu.queue.submit([encoder.finish()]);
    })?;
    read_vec4s(gpu, &readback, n)
}

/// The first `n` vec4s of `buffer`, read back (the fragment target's rows are unpadded).
fn read_vec4s(gpu: &Gpu, buffer: &wgpu::Buffer, n: usize) -> Result<Vec<[f32; 4]>, RenderError> {
    let slice = buffer.slice(..);
    map_for_reading(
        gpu,
        &slice,
        "waiting for the probe",
        "reading the probe back",
    )?;
    let out = {
        let view = slice.get_mapped_range().map_err(|e| RenderError::Gpu {
            stage: "reading the probe back",
            source: e.into(),
        })?;
        bytemuck::cast_slice::<u8, [f32; 4]>(&view)[..n].to_vec()
    };
    buffer.unmap();
    Ok(out)
}
