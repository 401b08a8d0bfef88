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
//! - [`Renderer::draw`] ([`frame`]): one frame into a target, read back to tightly packed
//!   pixels;
//! - [`Timings`] ([`timings`]): where the time went.
//!
//! [`render_scene`] and [`render_to_file`] do all of it for one scene, after [`check_scene`]
//! ([`checked`]).
//!
//! The children import each other downward, never this module: [`format`](mod@format),
//! `scope` (waiting on the GPU, catching its errors) and [`checked`] at the bottom, then
//! [`shaders`], [`pipeline`], [`target`], [`buffers`], [`frame`], [`objects`] and [`draw`].

pub mod buffers;
pub mod checked;
pub mod draw;
pub mod format;
pub mod frame;
pub mod objects;
pub mod pipeline;
pub(crate) mod scope;
pub mod shaders;
pub mod target;
pub mod timings;

use std::path::Path;

use luz_scene::Scene;

use crate::error::RenderError;
use crate::gpu::Gpu;
use crate::output::{OutputKind, save};
use crate::pixels::Image;
use luz_model::GpuTier;

pub use buffers::SceneBuffers;
pub use checked::{CheckedScene, check_scene};
pub use draw::SceneDraw;
pub use format::ColorFormat;
pub use frame::{Frame, FrameTime, FrameTimer};
pub use objects::{MeshLights, bounding_sphere, lights_per_mesh};
pub use pipeline::{
    BlockSizes, DEPTH_FORMAT, Modules, OVERRIDE_FOG_ID, Renderer, override_constants,
};
pub use shaders::{
    FRAGMENT_SHADER, FRAGMENT_TIER, OVERRIDE_SHADER, PendingShaders, Shaders, Specialization,
    UBER_MAX, UBER_SHADER, VERTEX_SHADER,
};
pub use target::{Target, padded_bytes_per_row};
pub use timings::Timings;

/// A rendered scene.
#[derive(Debug, Clone, PartialEq)]
pub struct Rendered {
    /// The pixels.
    pub image: Image,
    /// Where the time went (`adapter`, `encode` and `write` are `None`).
    pub timings: Timings,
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
