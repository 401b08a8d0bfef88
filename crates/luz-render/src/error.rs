//! [`RenderError`]: every way a render can fail, with a message a user can act on.

use std::path::PathBuf;

use luz_scene::SceneError;

use crate::render::format::ColorFormat;

/// What wgpu reported: [`wgpu::Error`] (from an error scope), [`wgpu::PollError`],
/// [`wgpu::BufferAsyncError`], [`wgpu::MapRangeError`], ... The types vary with the stage, so
/// the error is boxed; it stays the error's [`std::error::Error::source`].
pub type GpuErrorSource = Box<dyn std::error::Error + Send + Sync + 'static>;

/// What to install when there is no adapter at all.
pub const INSTALL_HINT: &str = "install a Vulkan driver: on Debian/Ubuntu `apt-get install -y \
     mesa-vulkan-drivers` gives lavapipe, a software Vulkan device that needs no GPU; or install \
     your GPU's driver";

/// What to install when `--backend gl` (or `WGPU_BACKEND=gl`) finds no adapter.
pub const GL_INSTALL_HINT: &str = "install an OpenGL ES driver that EGL can open: on Debian/Ubuntu \
     `apt-get install -y libegl1 libegl-mesa0 libgl1-mesa-dri` gives llvmpipe, Mesa's software \
     OpenGL, which needs no GPU; or install your GPU's driver";

/// A failed render.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// wgpu found no adapter on any backend it tried.
    #[error(
        "no graphics adapter found (backends tried: {backends}{chosen}); {hint}",
        chosen = chosen_by_note(.chosen_by)
    )]
    NoAdapter {
        /// The backends that were enumerated, as wgpu names them.
        backends: String,
        /// What chose them: `--backend` or `WGPU_BACKEND` (`None`: luz's default order).
        chosen_by: Option<&'static str>,
        /// What to install: [`GL_INSTALL_HINT`] when only GL was tried, else [`INSTALL_HINT`].
        hint: &'static str,
    },

    /// `WGPU_BACKEND` is set but names no backend wgpu knows.
    #[error(
        "WGPU_BACKEND=`{0}` names no backend wgpu knows: use a comma-separated list of vulkan, gl, metal, dx12, webgpu (or unset it)"
    )]
    UnknownBackend(String),

    /// `--adapter NAME` or `WGPU_ADAPTER_NAME` matched no adapter.
    #[error(
        "no adapter matches {what} `{wanted}` (a case-insensitive part of the name); available: {}",
        list_or_none(.available)
    )]
    AdapterNotFound {
        /// What was asked for.
        wanted: String,
        /// Where the name came from: `--adapter` or `WGPU_ADAPTER_NAME`.
        what: &'static str,
        /// The adapters there are (name, backend, device type).
        available: Vec<String>,
    },

    /// An adapter was found but no device could be opened on it.
    #[error("cannot open a device on the adapter(s): {}", .failures.join("; "))]
    Device {
        /// One entry per adapter tried: its description and wgpu's error.
        failures: Vec<String>,
    },

    /// The scene is invalid for this device (too many lights, an image too large).
    #[error("{0}")]
    Scene(Box<SceneError>),

    /// The shader permutation the scene needs does not compile.
    #[error(
        "the shader permutation {permutation} does not compile:\n{}",
        .report.to_human()
    )]
    Shader {
        /// `phong.frag [p2-d1-s1-fog]`.
        permutation: String,
        /// The shader crate's report: its diagnostics, with the sources they point into, so
        /// that a caller can render it as text ([`luz_shader::Report::to_human`]) or JSON lines
        /// ([`luz_shader::Report::to_json_lines`]). Boxed to keep `Result<_, RenderError>` small.
        report: Box<luz_shader::Report>,
    },

    /// The uniform data does not have the size the compiled shader reflects (a bug in luz).
    #[error(
        "internal error: the {block} uniform data is {actual} bytes but the shader's block is {expected} bytes"
    )]
    Layout {
        /// The block name (`Lights`).
        block: &'static str,
        /// Bytes built on the Rust side.
        actual: usize,
        /// Bytes the reflection of the shader gives.
        expected: u32,
    },

    /// wgpu reported an error (validation, out of memory, a lost device, a failed readback).
    #[error("the GPU failed at {stage}: {source}")]
    Gpu {
        /// What was being done.
        stage: &'static str,
        /// wgpu's error.
        #[source]
        source: GpuErrorSource,
    },

    /// The thread compiling the shaders ([`crate::Shaders::spawn`]) panicked (a bug in luz or
    /// naga).
    #[error("internal error: the thread compiling the shaders panicked")]
    CompileThreadPanicked,

    /// A compiled shader has no uniform block where the renderer binds one (a bug in luz).
    #[error("internal error: {shader} has no uniform block at set {group}, binding {binding}")]
    MissingBlock {
        /// The permutation, as `phong.frag [p2-d1-s1-fog]`.
        shader: String,
        /// The bind group (GLSL `set`).
        group: u32,
        /// The binding.
        binding: u32,
    },

    /// A uniform block has a different size in the vertex and fragment shaders (a bug in luz).
    #[error(
        "internal error: the {block} block is {vertex} bytes in the vertex shader but {fragment} in the fragment shader"
    )]
    StageLayout {
        /// The block name (`Object`).
        block: &'static str,
        /// Its size in the vertex shader.
        vertex: u64,
        /// Its size in the fragment shader.
        fragment: u64,
    },

    /// Scene buffers and a pipeline of different light permutations were put together.
    #[error(
        "internal error: the scene needs the permutation {scene} but the pipeline is {pipeline}"
    )]
    PermutationMismatch {
        /// The permutation of the scene (its buffers).
        scene: String,
        /// The permutation of the pipeline.
        pipeline: String,
    },

    /// A pipeline was asked to draw to a target of another colour format or sample count.
    #[error(
        "internal error: a {pipeline:?} pipeline ({samples} samples a pixel) cannot draw to a {target:?} target ({target_samples} samples)",
        pipeline = pipeline.0,
        samples = pipeline.1,
        target = target.0,
        target_samples = target.1
    )]
    FormatMismatch {
        /// The pipeline's format and samples a pixel.
        pipeline: (ColorFormat, u32),
        /// The target's format and samples a pixel.
        target: (ColorFormat, u32),
    },

    /// A multisampled tier asked of a colour format that cannot be multisampled and resolved.
    #[error(
        "{samples}× multisampling is not available in {format:?} (an .exr output): use a .png output, or a tier with one sample a pixel"
    )]
    Samples {
        /// The samples a pixel asked for.
        samples: u32,
        /// The colour format.
        format: ColorFormat,
    },

    /// An approximation that has no shader for the tier asked.
    #[error("{0}")]
    Approximation(String),

    /// A GPU function was asked to draw the CPU reference's tier.
    #[error("the {0} tier is rendered by the f64 CPU reference, not the GPU")]
    NotAGpuTier(luz_model::Tier),

    /// A target of a size the device cannot hold (the scene's check should have refused it).
    #[error(
        "internal error: a {width}×{height} target (the device allows 1 to {max} pixels a side; check_scene should have refused the scene)"
    )]
    TargetSize {
        /// The width asked for.
        width: u32,
        /// The height asked for.
        height: u32,
        /// The device's largest texture side.
        max: u32,
    },

    /// The output path has an extension that is neither `.png` nor `.exr`.
    #[error("cannot write {}: the output must end in .png (8-bit, as the spec quantizes) or .exr (the shader's f32 output)", .0.display())]
    UnsupportedOutput(PathBuf),

    /// The image could not be encoded.
    #[error("cannot encode {format}: {source}")]
    Encode {
        /// `PNG` or `EXR`.
        format: &'static str,
        /// The encoder's error.
        #[source]
        source: luz_io::image::ImageError,
    },

    /// The output could not be written.
    #[error("cannot write {}: {source}", .path.display())]
    Write {
        /// The output path.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
}

fn chosen_by_note(chosen_by: &Option<&'static str>) -> String {
    chosen_by.map_or(String::new(), |by| format!(", chosen by {by}"))
}

fn list_or_none(items: &[String]) -> String {
    if items.is_empty() {
        "none".to_string()
    } else {
        items.join("; ")
    }
}

impl From<SceneError> for RenderError {
    fn from(e: SceneError) -> Self {
        RenderError::Scene(Box::new(e))
    }
}

impl RenderError {
    /// The exit code of the command line: 1 for a scene or shader that is invalid (or a
    /// render that failed), 2 for missing prerequisites (no adapter, no device), usage and
    /// I/O errors.
    pub fn exit_code(&self) -> u8 {
        match self {
            RenderError::NoAdapter { .. }
            | RenderError::AdapterNotFound { .. }
            | RenderError::UnknownBackend(_)
            | RenderError::Device { .. }
            | RenderError::UnsupportedOutput(_)
            | RenderError::Samples { .. }
            | RenderError::NotAGpuTier(_)
            | RenderError::Approximation(_)
            | RenderError::Write { .. } => 2,
            RenderError::Scene(_)
            | RenderError::Shader { .. }
            | RenderError::Layout { .. }
            | RenderError::Gpu { .. }
            | RenderError::CompileThreadPanicked
            | RenderError::MissingBlock { .. }
            | RenderError::StageLayout { .. }
            | RenderError::PermutationMismatch { .. }
            | RenderError::FormatMismatch { .. }
            | RenderError::TargetSize { .. }
            | RenderError::Encode { .. } => 1,
        }
    }

    /// A [`RenderError::Gpu`] at `stage`, from any of wgpu's errors.
    pub fn gpu(stage: &'static str, source: impl Into<GpuErrorSource>) -> RenderError {
        RenderError::Gpu {
            stage,
            source: source.into(),
        }
    }

    /// The shader crate's report, if this is a [`RenderError::Shader`].
    pub fn shader_report(&self) -> Option<&luz_shader::Report> {
        match self {
            RenderError::Shader { report, .. } => Some(report),
            _ => None,
        }
    }

    /// The scene error, if this is one.
    pub fn as_scene_error(&self) -> Option<&SceneError> {
        match self {
            RenderError::Scene(e) => Some(e),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use std::error::Error as _;

    use luz_shader::{LightConfig, LightKind, ShaderSet};

    use super::*;
    use crate::render::shaders::compile_builtin;

    #[test]
    fn result_with_render_error_stays_small() {
        // Below clippy's `result_large_err` threshold, for this crate and its users.
        assert!(std::mem::size_of::<RenderError>() < 128);
    }

    #[test]
    fn a_shader_failure_keeps_the_report_and_shows_it_as_text() {
        let set = ShaderSet::from_files(
            "shaders",
            [(
                "phong.frag",
                "#version 450\nvoid main() {\n    undefined_call();\n}\n",
            )],
        );
        let config = LightConfig::none().with(LightKind::Point, 1);
        let err = compile_builtin(&set, "phong.frag", config).unwrap_err();
        let report = err.shader_report().expect("a shader error");
        assert!(report.error_count() > 0);
        let json = report.to_json_lines(false);
        assert!(json.contains(r#""kind":"diagnostic""#), "{json}");
        let text = err.to_string();
        assert!(
            text.starts_with(
                "the shader permutation phong.frag [p1-d0-s0-nofog] does not compile:\n"
            ),
            "{text}"
        );
        assert!(text.contains(report.to_human().trim_end()), "{text}");
        assert_eq!(err.exit_code(), 1);
    }

    #[test]
    fn gpu_and_encoder_errors_are_kept_as_sources() {
        let err = RenderError::gpu("reading the frame back", wgpu::BufferAsyncError);
        assert!(
            err.source()
                .and_then(|s| s.downcast_ref::<wgpu::BufferAsyncError>())
                .is_some()
        );
        assert_eq!(
            err.to_string(),
            format!(
                "the GPU failed at reading the frame back: {}",
                wgpu::BufferAsyncError
            )
        );
        let image_error =
            luz_io::image::encode_png(1, 1, luz_io::image::Channels::Rgba, &[]).unwrap_err();
        let err = RenderError::Encode {
            format: "PNG",
            source: image_error,
        };
        assert!(err.to_string().starts_with("cannot encode PNG: "), "{err}");
        assert!(
            err.source()
                .and_then(|s| s.downcast_ref::<luz_io::image::ImageError>())
                .is_some()
        );
        assert_eq!(err.exit_code(), 1);
    }

    #[test]
    fn internal_errors_say_what_they_are() {
        let cases = [
            (
                RenderError::CompileThreadPanicked,
                "internal error: the thread compiling the shaders panicked",
            ),
            (
                RenderError::MissingBlock {
                    shader: "phong.frag [p1-d0-s0-nofog]".into(),
                    group: 0,
                    binding: 1,
                },
                "internal error: phong.frag [p1-d0-s0-nofog] has no uniform block at set 0, binding 1",
            ),
            (
                RenderError::FormatMismatch {
                    pipeline: (ColorFormat::Rgba8Unorm, 4),
                    target: (ColorFormat::Rgba32Float, 1),
                },
                "internal error: a Rgba8Unorm pipeline (4 samples a pixel) cannot draw to a Rgba32Float target (1 samples)",
            ),
            (
                RenderError::PermutationMismatch {
                    scene: "p1-d0-s0-nofog".into(),
                    pipeline: "p0-d0-s0-nofog".into(),
                },
                "internal error: the scene needs the permutation p1-d0-s0-nofog but the pipeline is p0-d0-s0-nofog",
            ),
        ];
        for (err, text) in cases {
            assert_eq!(err.to_string(), text);
            assert_eq!(err.exit_code(), 1);
        }
    }

    #[test]
    fn what_a_tier_cannot_do_is_a_usage_error() {
        let samples = RenderError::Samples {
            samples: 4,
            format: ColorFormat::Rgba32Float,
        };
        assert_eq!(
            samples.to_string(),
            "4× multisampling is not available in Rgba32Float (an .exr output): use a .png output, or a tier with one sample a pixel"
        );
        let cpu = RenderError::NotAGpuTier(luz_model::Tier::Reference);
        assert_eq!(
            cpu.to_string(),
            "the reference tier is rendered by the f64 CPU reference, not the GPU"
        );
        for e in [samples, cpu] {
            assert_eq!(e.exit_code(), 2, "{e}");
        }
    }
}
