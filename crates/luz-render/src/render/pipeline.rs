//! The render pipeline: shader modules from the naga modules (no second parse), the bind
//! group layouts of sets 0 and 1, depth32 less-than, back faces culled (front = CCW), the
//! tier's samples a pixel.

use std::borrow::Cow;
use std::num::NonZeroU64;
use std::time::{Duration, Instant};

use luz_model::GpuTier;
use luz_shader::{Compiled, LightConfig};

use super::checked::CheckedScene;
use super::format::ColorFormat;
use super::scope::scoped;
use super::shaders::{Shaders, Specialization, UBER_MAX};
use crate::error::RenderError;
use crate::gpu::Gpu;

/// The depth buffer's format (depth test less-than, cleared to 1).
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// The block sizes a [`Renderer`] expects, from the reflection of its shaders.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BlockSizes {
    /// `Camera` (set 0, binding 0).
    pub camera: u64,
    /// `Lights` (set 0, binding 1).
    pub lights: u64,
    /// `Object` (set 1, binding 0).
    pub object: u64,
}

/// The render pipeline of one light configuration, tier and colour format, with its bind group
/// layouts: set 0 (camera at binding 0, lights at binding 1) and set 1 (the object).
#[derive(Debug)]
pub struct Renderer {
    pub(super) config: LightConfig,
    pub(super) tier: GpuTier,
    pub(super) specialization: Specialization,
    pub(super) format: ColorFormat,
    pub(super) pipeline: wgpu::RenderPipeline,
    pub(super) frame_layout: wgpu::BindGroupLayout,
    pub(super) object_layout: wgpu::BindGroupLayout,
    pub(super) sizes: BlockSizes,
    compile_time: Duration,
    pipeline_time: Duration,
}

/// The shader modules of one [`Shaders`], made once: a permutation's or the uber-shader's
/// pipeline is created from them at their own configuration; the override-specialized
/// shader's, at any configuration within [`UBER_MAX`] ([`Renderer::from_modules`]).
#[derive(Debug)]
pub struct Modules {
    config: LightConfig,
    tier: GpuTier,
    specialization: Specialization,
    sizes: BlockSizes,
    lights_stage: wgpu::ShaderStages,
    vertex: wgpu::ShaderModule,
    fragment: wgpu::ShaderModule,
    compile_time: Duration,
    module_time: Duration,
}

impl Modules {
    /// Hands the shaders' naga modules to wgpu (no second parse).
    pub fn new(gpu: &Gpu, shaders: Shaders) -> Result<Modules, RenderError> {
        let start = Instant::now();
        check_features(gpu, shaders.tier)?;
        let sizes = block_sizes(&shaders)?;
        let lights_stage = shaders.lights_stage();
        let device = &gpu.device;
        let (vertex, fragment) = scoped(gpu, "creating the shader modules", || {
            let module = |compiled: Compiled| {
                device.create_shader_module(wgpu::ShaderModuleDescriptor {
                    label: Some(&compiled.permutation.label()),
                    source: wgpu::ShaderSource::Naga(Cow::Owned(compiled.module)),
                })
            };
            (module(shaders.vertex), module(shaders.fragment))
        })?;
        Ok(Modules {
            config: shaders.config,
            tier: shaders.tier,
            specialization: shaders.specialization,
            sizes,
            lights_stage,
            vertex,
            fragment,
            compile_time: shaders.compile_time,
            module_time: start.elapsed(),
        })
    }

    /// The time wgpu took to make the modules.
    pub fn module_time(&self) -> Duration {
        self.module_time
    }

    /// The time the shader crate took to compile the shaders.
    pub fn compile_time(&self) -> Duration {
        self.compile_time
    }
}

/// The pipeline constants of the override-specialized shader (`override.frag`) for `config`:
/// the fog switch at constant id 0, each kind's count at 1 + its index in luz-model's table.
pub fn override_constants(config: LightConfig) -> Vec<(String, f64)> {
    let fog = (OVERRIDE_FOG_ID.to_string(), f64::from(u8::from(config.fog)));
    let counts = luz_model::LightKind::ALL
        .iter()
        .enumerate()
        .map(|(i, k)| ((i + 1).to_string(), f64::from(config.count(*k))));
    std::iter::once(fog).chain(counts).collect()
}

/// The constant id of `override.frag`'s fog switch.
pub const OVERRIDE_FOG_ID: u16 = 0;

fn uniform_entry(
    binding: u32,
    visibility: wgpu::ShaderStages,
    size: u64,
) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: false,
            min_binding_size: NonZeroU64::new(size),
        },
        count: None,
    }
}

/// Interleaved vertex: position, then normal (object space, f32).
const VERTEX_STRIDE: u64 = 24;
const VERTEX_ATTRIBUTES: [wgpu::VertexAttribute; 2] =
    wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3];

impl Renderer {
    /// Compiles the shaders a checked scene needs (per-pixel Phong, one sample a pixel) and
    /// creates the pipeline for `format`.
    pub fn new(
        gpu: &Gpu,
        scene: &CheckedScene<'_>,
        format: ColorFormat,
    ) -> Result<Renderer, RenderError> {
        Renderer::from_shaders(gpu, Shaders::compile(scene.config())?, format)
    }

    /// As [`Renderer::new`] for a GPU tier.
    pub fn with_tier(
        gpu: &Gpu,
        scene: &CheckedScene<'_>,
        tier: GpuTier,
        format: ColorFormat,
    ) -> Result<Renderer, RenderError> {
        Renderer::from_shaders(gpu, Shaders::compile_tier(scene.config(), tier)?, format)
    }

    /// Creates the pipeline from shaders already compiled, at their own configuration.
    pub fn from_shaders(
        gpu: &Gpu,
        shaders: Shaders,
        format: ColorFormat,
    ) -> Result<Renderer, RenderError> {
        let config = shaders.config;
        let modules = Modules::new(gpu, shaders)?;
        let mut renderer = Renderer::from_modules(gpu, &modules, config, format)?;
        renderer.pipeline_time += modules.module_time;
        Ok(renderer)
    }

    /// Creates the pipeline of `config` from shader modules already made: the modules'
    /// own configuration for a permutation or the uber-shader, any configuration within
    /// [`UBER_MAX`] for the override-specialized shader, whose constants are fixed here.
    pub fn from_modules(
        gpu: &Gpu,
        modules: &Modules,
        config: LightConfig,
        format: ColorFormat,
    ) -> Result<Renderer, RenderError> {
        let start = Instant::now();
        let (tier, sizes) = (modules.tier, modules.sizes);
        let fits = match modules.specialization {
            Specialization::Override => config.within(UBER_MAX),
            Specialization::Specialized | Specialization::Uber => config == modules.config,
        };
        if !fits {
            return Err(RenderError::PermutationMismatch {
                scene: config.name(),
                pipeline: modules.config.name(),
            });
        }
        check_samples(gpu, tier, format)?;
        let constants = match modules.specialization {
            Specialization::Override => override_constants(config),
            Specialization::Specialized | Specialization::Uber => Vec::new(),
        };
        let keyed: Vec<(&str, f64)> = constants.iter().map(|(k, v)| (k.as_str(), *v)).collect();
        let device = &gpu.device;
        let built = scoped(gpu, "creating the render pipeline", || {
            let frame_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("set 0: camera, lights"),
                entries: &[
                    uniform_entry(0, wgpu::ShaderStages::VERTEX, sizes.camera),
                    uniform_entry(1, modules.lights_stage, sizes.lights),
                ],
            });
            let object_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("set 1: object"),
                entries: &[uniform_entry(
                    0,
                    wgpu::ShaderStages::VERTEX_FRAGMENT,
                    sizes.object,
                )],
            });
            let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("phong"),
                bind_group_layouts: &[Some(&frame_layout), Some(&object_layout)],
                immediate_size: 0,
            });
            let stages = (&modules.vertex, &modules.fragment, keyed.as_slice());
            let pipeline = render_pipeline(device, &layout, stages, format, tier.samples);
            (pipeline, frame_layout, object_layout)
        })?;
        let (pipeline, frame_layout, object_layout) = built;
        Ok(Renderer {
            config,
            tier,
            specialization: modules.specialization,
            format,
            pipeline,
            frame_layout,
            object_layout,
            sizes,
            compile_time: modules.compile_time,
            pipeline_time: start.elapsed(),
        })
    }

    /// The light configuration the pipeline was compiled for.
    pub fn config(&self) -> LightConfig {
        self.config
    }

    /// The tier it draws: where it shades, and the samples a pixel.
    pub fn tier(&self) -> GpuTier {
        self.tier
    }

    /// The scene's own permutation, or the uber-shader.
    pub fn specialization(&self) -> Specialization {
        self.specialization
    }

    /// The colour format it draws to.
    pub fn format(&self) -> ColorFormat {
        self.format
    }

    /// The uniform block sizes of its shaders.
    pub fn block_sizes(&self) -> BlockSizes {
        self.sizes
    }

    /// The time the shader crate took to compile the shaders.
    pub fn compile_time(&self) -> Duration {
        self.compile_time
    }

    /// The time wgpu took to create the shader modules and the pipeline.
    pub fn pipeline_time(&self) -> Duration {
        self.pipeline_time
    }
}

/// The sizes of the three uniform blocks as the shaders reflect them (`Lights` from the stage
/// that shades); the `Object` block must be the same in both stages where both declare it.
fn block_sizes(shaders: &Shaders) -> Result<BlockSizes, RenderError> {
    let sizes = BlockSizes {
        camera: Shaders::block_size(&shaders.vertex, 0, 0)?,
        lights: Shaders::block_size(shaders.lighting(), 0, 1)?,
        object: Shaders::block_size(&shaders.vertex, 1, 0)?,
    };
    if let Some(fragment) = Shaders::declared_size(&shaders.fragment, 1, 0)
        && fragment != sizes.object
    {
        return Err(RenderError::StageLayout {
            block: "Object",
            vertex: sizes.object,
            fragment,
        });
    }
    Ok(sizes)
}

/// Refuses a tier whose samples a pixel `format` cannot be drawn with and resolved from. Only
/// WebGPU's guarantees count (luz requests no adapter-specific format features): `Rgba8Unorm`
/// and `Depth32Float` take 4 samples; `Rgba32Float` takes 1.
fn check_samples(gpu: &Gpu, tier: GpuTier, format: ColorFormat) -> Result<(), RenderError> {
    let features = gpu.device.features();
    let color = format.wgpu().guaranteed_format_features(features).flags;
    let depth = DEPTH_FORMAT.guaranteed_format_features(features).flags;
    let resolves =
        tier.samples == 1 || color.contains(wgpu::TextureFormatFeatureFlags::MULTISAMPLE_RESOLVE);
    if color.sample_count_supported(tier.samples)
        && depth.sample_count_supported(tier.samples)
        && resolves
    {
        Ok(())
    } else {
        Err(RenderError::Samples {
            samples: tier.samples,
            format,
        })
    }
}

/// What the tier's approximation needs of the device: f16 arithmetic for `half`. Refused
/// before the pipeline is built, naming the adapter, rather than left to wgpu's validation.
fn check_features(gpu: &Gpu, tier: GpuTier) -> Result<(), RenderError> {
    match tier.approximation {
        Some(a) if !gpu.can_draw(a) => Err(RenderError::Approximation(format!(
            "the {a} approximation needs f16 arithmetic in shaders (wgpu's {}), which the adapter {} does not have",
            a.required_feature().unwrap_or("SHADER_F16"),
            gpu.adapter(),
        ))),
        _ => Ok(()),
    }
}

/// The lighting pipeline: interleaved position + normal, back faces culled, depth less-than, one
/// colour target of `format`, `samples` a pixel.
fn render_pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    (vs, fs, constants): (&wgpu::ShaderModule, &wgpu::ShaderModule, &[(&str, f64)]),
    format: ColorFormat,
    samples: u32,
) -> wgpu::RenderPipeline {
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("phong"),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module: vs,
            entry_point: Some("main"),
            compilation_options: Default::default(),
            buffers: &[Some(wgpu::VertexBufferLayout {
                array_stride: VERTEX_STRIDE,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &VERTEX_ATTRIBUTES,
            })],
        },
        primitive: wgpu::PrimitiveState {
            topology: wgpu::PrimitiveTopology::TriangleList,
            front_face: wgpu::FrontFace::Ccw,
            cull_mode: Some(wgpu::Face::Back),
            ..Default::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(true),
            depth_compare: Some(wgpu::CompareFunction::Less),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: wgpu::MultisampleState {
            count: samples,
            ..Default::default()
        },
        fragment: Some(wgpu::FragmentState {
            module: fs,
            entry_point: Some("main"),
            compilation_options: wgpu::PipelineCompilationOptions {
                constants,
                ..Default::default()
            },
            targets: &[Some(wgpu::ColorTargetState {
                format: format.wgpu(),
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}
