//! Scenes drawn offscreen with wgpu: the permutation a scene needs, compiled by the shader
//! crate and handed to wgpu as a naga module (one front end: the GLSL is parsed once), the
//! scene's meshes and uniforms uploaded, one frame drawn and read back.
//!
//! The parts are kept apart so that a benchmark can draw many frames with one pipeline:
//! - [`Shaders`] ([`shaders`]): the permutation compiled by the shader crate;
//! - [`Renderer`] ([`pipeline`]): the pipeline of one light configuration, tier
//!   ([`luz_model::Tier`]: where the lighting is evaluated, samples a pixel) and colour format;
//! - [`SceneBuffers`] ([`buffers`]): a scene's vertex, index and uniform buffers and its bind
//!   groups;
//! - [`Target`] ([`target`]): the colour and depth textures of one size and the readback
//!   buffer;
//! - [`Renderer::draw`]: one frame into a target, read back to tightly packed pixels;
//! - [`Timings`] ([`timings`]): where the time went.
//!
//! [`render_scene`] and [`render_to_file`] do all of it for one scene, after [`check_scene`].

pub mod buffers;
pub mod draw;
pub mod objects;
pub mod pipeline;
pub mod shaders;
pub mod target;
pub mod timings;

use std::path::Path;
use std::time::Duration;

use luz_scene::{Scene, SceneError, SceneErrorKind};

use crate::error::RenderError;
use crate::gpu::Gpu;
use crate::output::{OutputKind, save};
use crate::pixels::Image;
use crate::uniforms;
use luz_model::{GpuTier, KINDS, KindInfo, LightConfig};

pub use buffers::SceneBuffers;
pub use draw::SceneDraw;
pub use objects::{MeshLights, bounding_sphere, lights_per_mesh};
pub use pipeline::{BlockSizes, DEPTH_FORMAT, FrameTime, FrameTimer, Renderer};
pub use shaders::{
    FRAGMENT_SHADER, FRAGMENT_TIER, PendingShaders, Shaders, Specialization, UBER_MAX, UBER_SHADER,
    VERTEX_SHADER,
};
pub use target::{Target, padded_bytes_per_row};
pub use timings::Timings;

/// The colour target's format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ColorFormat {
    /// `Rgba8Unorm`: the spec's quantized result (PNG).
    Rgba8Unorm,
    /// `Rgba32Float`: the shader's exact f32 output (EXR).
    Rgba32Float,
}

impl ColorFormat {
    /// The wgpu format.
    pub fn wgpu(self) -> wgpu::TextureFormat {
        match self {
            ColorFormat::Rgba8Unorm => wgpu::TextureFormat::Rgba8Unorm,
            ColorFormat::Rgba32Float => wgpu::TextureFormat::Rgba32Float,
        }
    }

    /// Bytes per pixel.
    pub fn bytes_per_pixel(self) -> u32 {
        match self {
            ColorFormat::Rgba8Unorm => 4,
            ColorFormat::Rgba32Float => 16,
        }
    }
}

/// Maps `slice` for reading and waits until it is mapped. `waiting` and `reading` name the two
/// stages in errors ("waiting for the frame", "reading the frame back").
pub(crate) fn map_for_reading(
    gpu: &Gpu,
    slice: &wgpu::BufferSlice<'_>,
    waiting: &'static str,
    reading: &'static str,
) -> Result<(), RenderError> {
    let (send, receive) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |r| {
        let _ = send.send(r);
    });
    gpu.device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| RenderError::Gpu {
            stage: waiting,
            source: e.into(),
        })?;
    let read_error = |source: crate::error::GpuErrorSource| RenderError::Gpu {
        stage: reading,
        source,
    };
    match receive.recv() {
        Ok(Ok(())) => Ok(()),
        Ok(Err(e)) => Err(read_error(e.into())),
        Err(_) => Err(read_error("the map callback was dropped".into())),
    }
}

/// Runs `work` inside validation and out-of-memory error scopes; their first error becomes a
/// [`RenderError::Gpu`] for `stage`.
pub(crate) fn scoped<T>(
    gpu: &Gpu,
    stage: &'static str,
    work: impl FnOnce() -> T,
) -> Result<T, RenderError> {
    let oom = gpu.device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
    let validation = gpu.device.push_error_scope(wgpu::ErrorFilter::Validation);
    let value = work();
    let errors = [
        pollster::block_on(validation.pop()),
        pollster::block_on(oom.pop()),
    ];
    match errors.into_iter().flatten().next() {
        Some(e) => Err(RenderError::Gpu {
            stage,
            source: e.into(),
        }),
        None => Ok(value),
    }
}

/// One frame drawn and read back.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// The pixels, tightly packed, top row first.
    pub image: Image,
    /// From command encoding to the pixels read back (submit, the GPU's work, the map).
    pub time: Duration,
}

/// A rendered scene.
#[derive(Debug, Clone, PartialEq)]
pub struct Rendered {
    /// The pixels.
    pub image: Image,
    /// Where the time went (`adapter`, `encode` and `write` are `None`).
    pub timings: Timings,
}

/// A scene that [`check_scene`] accepted for a device. The renderer, the buffers and the
/// target take only this, so a scene that has not been checked cannot reach the device, and a
/// render checks its scene once.
///
/// ```compile_fail
/// # fn f(gpu: &luz_render::Gpu, scene: &luz_scene::Scene) {
/// // An unchecked scene does not reach the device:
/// let target = luz_render::Target::new(gpu, scene, luz_render::ColorFormat::Rgba8Unorm);
/// # }
/// ```
///
/// ```no_run
/// # fn f(gpu: &luz_render::Gpu, scene: &luz_scene::Scene) -> Result<(), luz_render::RenderError> {
/// let checked = luz_render::check_scene(gpu, scene)?;
/// let target = luz_render::Target::new(gpu, &checked, luz_render::ColorFormat::Rgba8Unorm)?;
/// # Ok(()) }
/// ```
#[derive(Debug, Clone, Copy)]
pub struct CheckedScene<'a> {
    scene: &'a Scene,
    config: LightConfig,
}

impl<'a> CheckedScene<'a> {
    /// The scene.
    pub fn scene(&self) -> &'a Scene {
        self.scene
    }

    /// The shader permutation it needs.
    pub fn config(&self) -> LightConfig {
        self.config
    }
}

impl std::ops::Deref for CheckedScene<'_> {
    type Target = Scene;
    fn deref(&self) -> &Scene {
        self.scene
    }
}

/// Checks that the device can hold `scene`: [`Scene::check_limits`] with the device's
/// [`Gpu::scene_limits`], and then that all its lights fit in one uniform block together.
/// The error names the field and its line.
pub fn check_scene<'a>(gpu: &Gpu, scene: &'a Scene) -> Result<CheckedScene<'a>, RenderError> {
    scene.check_limits(&gpu.scene_limits())?;
    let config = scene.light_config();
    let size = uniforms::lights_size(config) as u64;
    let max = gpu.device.limits().max_uniform_buffer_binding_size;
    if size > max {
        return Err(lights_too_large(scene, config, size, max).into());
    }
    Ok(CheckedScene { scene, config })
}

/// The error for lights that do not fit in one uniform block together.
fn lights_too_large(scene: &Scene, config: LightConfig, size: u64, max: u64) -> SceneError {
    let list = |f: &dyn Fn(&KindInfo) -> String, sep: &str| {
        KINDS.iter().map(f).collect::<Vec<_>>().join(sep)
    };
    let counts = list(&|k| format!("{} {}", config.count(k.kind), k.plural), ", ");
    let sizes = list(
        &|k| format!("{} bytes per {}", k.gpu_size, k.scene_key),
        ", ",
    );
    SceneError::at(
        SceneErrorKind::Limit,
        &scene.path,
        &scene.source,
        scene.spans.lights.first().cloned().unwrap_or(0..0),
        list(&|k| k.scene_key.to_string(), ", "),
        format!(
            "{} entries",
            list(&|k| config.count(k.kind).to_string(), " + ")
        ),
        format!(
            "{counts} take {size} bytes of uniform data ({sizes}, and {} for ambient and \
             fog), but the device's uniform blocks hold at most {max} bytes",
            uniforms::LIGHTS_FIXED_BYTES,
        ),
    )
}

/// The GPU tier a scene's `[render]` table asks for, with its approximation; the `reference`
/// tier is not drawn by the GPU.
pub fn scene_tier(scene: &Scene) -> Result<GpuTier, RenderError> {
    let tier = scene.render.tier;
    let gpu = tier.gpu().ok_or(RenderError::NotAGpuTier(tier))?;
    Ok(gpu.with(scene.render.approximation))
}

/// Renders `scene` on `gpu` to `format` in the tier of its `[render]` table: [`check_scene`]
/// first, then the shaders, the pipeline, the buffers, a target and one frame.
pub fn render_scene(
    gpu: &Gpu,
    scene: &Scene,
    format: ColorFormat,
) -> Result<Rendered, RenderError> {
    render_scene_tier(gpu, scene, format, scene_tier(scene)?)
}

/// As [`render_scene`] in `tier`, whatever the scene's table says.
pub fn render_scene_tier(
    gpu: &Gpu,
    scene: &Scene,
    format: ColorFormat,
    tier: GpuTier,
) -> Result<Rendered, RenderError> {
    let scene = check_scene(gpu, scene)?;
    render_scene_with(
        gpu,
        &scene,
        format,
        Shaders::compile_tier(scene.config(), tier)?,
    )
}

/// As [`render_scene`] for a checked scene whose shaders are already compiled (by
/// [`Shaders::spawn`]).
pub fn render_scene_with(
    gpu: &Gpu,
    scene: &CheckedScene<'_>,
    format: ColorFormat,
    shaders: Shaders,
) -> Result<Rendered, RenderError> {
    let samples = shaders.tier.samples;
    let draw = SceneDraw::new(gpu, scene, shaders, format)?;
    let target = Target::multisampled(gpu, scene.width, scene.height, format, samples)?;
    let frame = draw.draw(gpu, &target)?;
    Ok(Rendered {
        image: frame.image,
        timings: Timings {
            adapter: None,
            compile: draw.compile_time(),
            compile_overlapped: false,
            pipeline: draw.pipeline_time(),
            upload: draw.upload_time(),
            frame: frame.time,
            encode: None,
            write: None,
        },
    })
}

/// The colour format an output file asks for: `.png` → `Rgba8Unorm`, `.exr` → `Rgba32Float`.
pub fn format_for(path: &Path) -> Result<ColorFormat, RenderError> {
    Ok(match OutputKind::from_path(path)? {
        OutputKind::Png => ColorFormat::Rgba8Unorm,
        OutputKind::Exr => ColorFormat::Rgba32Float,
    })
}

/// Renders `scene` to `path` (`.png`: `Rgba8Unorm`; `.exr`: `Rgba32Float`) in the tier of its
/// `[render]` table, written atomically. The extension and the scene are checked before
/// anything is drawn; nothing is written when anything fails.
pub fn render_to_file(gpu: &Gpu, scene: &Scene, path: &Path) -> Result<Timings, RenderError> {
    format_for(path)?;
    let tier = scene_tier(scene)?;
    let scene = check_scene(gpu, scene)?;
    render_to_file_with(
        gpu,
        &scene,
        path,
        Shaders::compile_tier(scene.config(), tier)?,
    )
}

/// As [`render_to_file`] for a checked scene whose shaders are already compiled (by
/// [`Shaders::spawn`]).
pub fn render_to_file_with(
    gpu: &Gpu,
    scene: &CheckedScene<'_>,
    path: &Path,
    shaders: Shaders,
) -> Result<Timings, RenderError> {
    let rendered = render_scene_with(gpu, scene, format_for(path)?, shaders)?;
    let saved = save(&rendered.image, path)?;
    Ok(Timings {
        adapter: Some(gpu.startup_time()),
        encode: Some(saved.encode),
        write: Some(saved.write),
        ..rendered.timings
    })
}
