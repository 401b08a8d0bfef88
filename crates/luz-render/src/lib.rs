//! luz-render: scenes executed headless on wgpu with the luz shaders.
//!
//! Must never depend on luz-reference outside its tests: the reference is the independent
//! ground truth the GPU path is held against.
//!
//! - [`gpu`]: the adapter and device, and what scenes they can hold;
//! - [`uniforms`]: the shaders' uniform blocks as `#[repr(C)]` structs, and their bytes;
//! - [`render`]: pipeline, buffers, target, one frame read back;
//! - [`pixels`] and [`output`]: images in memory, PNG and EXR written atomically;
//! - [`probe`]: the lighting functions run by a compute shader at chosen inputs.
//!
//! ```no_run
//! let gpu = luz_render::Gpu::new(None)?;
//! let scene = luz_scene::load_scene("scenes/practica2.toml")?;
//! let timings = luz_render::render_to_file(&gpu, &scene, "out.png".as_ref())?;
//! println!("{}: {timings}", gpu.adapter());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod error;
pub mod gpu;
pub mod output;
pub mod pixels;
pub mod probe;
pub mod render;
pub mod uniforms;

pub use error::RenderError;
pub use gpu::{AdapterSummary, Backend, Gpu, GpuOptions};
pub use luz_model::{Approximation, CULL_EPSILON, GpuTier, Shading, Tier, UnknownTier};
pub use output::{OutputKind, Saved, encode, save};
pub use pixels::{Image, ImageData};
pub use render::{
    CheckedScene, ColorFormat, FRAGMENT_TIER, Frame, FrameTime, FrameTimer, MeshLights, Modules,
    OVERRIDE_FOG_ID, OVERRIDE_SHADER, PendingShaders, Rendered, Renderer, SceneBuffers, SceneDraw,
    Shaders, Specialization, Target, Timings, UBER_MAX, bounding_sphere, check_scene, format_for,
    lights_per_mesh, override_constants, render_scene, render_scene_tier, render_scene_with,
    render_to_file, render_to_file_with, scene_tier,
};
