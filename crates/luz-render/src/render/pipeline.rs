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
use super::shaders::{Shaders, Specialization};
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

    /// Creates the pipeline from shaders already compiled.
    pub fn from_shaders(
        gpu: &Gpu,
        shaders: Shaders,
        format: ColorFormat,
    ) -> Result<Renderer, RenderError> {
        let start = Instant::now();
        let (config, tier, compile_time) = (shaders.config, shaders.tier, shaders.compile_time);
        let specialization = shaders.specialization;
        check_samples(gpu, tier, format)?;
        check_features(gpu, tier)?;
        let sizes = block_sizes(&shaders)?;
        let lights_stage = shaders.lights_stage();
        let device = &gpu.device;
        let built = scoped(gpu, "creating the render pipeline", || {
            let module = |label: &str, compiled: Compiled| {
                device.create_shader_module(wgpu::ShaderModuleDescriptor {
                    label: Some(label),
                    source: wgpu::ShaderSource::Naga(Cow::Owned(compiled.module)),
                })
            };
            let (vs, fs) = (shaders.vertex, shaders.fragment);
            let vs = module(&vs.permutation.label(), vs);
            let fs = module(&fs.permutation.label(), fs);
            let frame_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("set 0: camera, lights"),
                entries: &[
                    uniform_entry(0, wgpu::ShaderStages::VERTEX, sizes.camera),
                    uniform_entry(1, lights_stage, sizes.lights),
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
            let pipeline = render_pipeline(device, &layout, (&vs, &fs), format, tier.samples);
            (pipeline, frame_layout, object_layout)
        })?;
        let (pipeline, frame_layout, object_layout) = built;
        Ok(Renderer {
            config,
            tier,
            specialization,
            format,
            pipeline,
            frame_layout,
            object_layout,
            sizes,
            compile_time,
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
    (vs, fs): (&wgpu::ShaderModule, &wgpu::ShaderModule),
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
            compilation_options: Default::default(),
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
