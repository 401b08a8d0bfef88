//! [`RenderError`]: every way a render can fail, with a message a user can act on.

use std::path::PathBuf;

use luz_scene::SceneError;

/// What to install when there is no adapter at all.
pub const INSTALL_HINT: &str = "install a Vulkan driver: on Debian/Ubuntu `apt-get install -y \
     mesa-vulkan-drivers` gives lavapipe, a software Vulkan device that needs no GPU; or install \
     your GPU's driver";

/// A failed render.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// wgpu found no adapter on any backend it tried.
    #[error(
        "no graphics adapter found (backends tried: {backends}{env}); {INSTALL_HINT}",
        env = from_env_note(.from_env)
    )]
    NoAdapter {
        /// The backends that were enumerated, as wgpu names them.
        backends: String,
        /// Whether `WGPU_BACKEND` chose them.
        from_env: bool,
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
    #[error("the shader permutation {permutation} does not compile:\n{report}")]
    Shader {
        /// `phong.frag [p2-d1-s1-fog]`.
        permutation: String,
        /// The shader crate's human-readable report.
        report: String,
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
    #[error("the GPU failed at {stage}: {message}")]
    Gpu {
        /// What was being done.
        stage: &'static str,
        /// wgpu's message.
        message: String,
    },

    /// The renderer, buffers and target given to a draw do not belong together.
    #[error("internal error: {0}")]
    Mismatch(String),

    /// The output path has an extension that is neither `.png` nor `.exr`.
    #[error("cannot write {}: the output must end in .png (8-bit, as the spec quantizes) or .exr (the shader's f32 output)", .0.display())]
    UnsupportedOutput(PathBuf),

    /// The image could not be encoded.
    #[error("cannot encode {format}: {message}")]
    Encode {
        /// `PNG` or `EXR`.
        format: &'static str,
        /// The encoder's message.
        message: String,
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

fn from_env_note(from_env: &bool) -> &'static str {
    if *from_env {
        ", chosen by WGPU_BACKEND"
    } else {
        ""
    }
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
            | RenderError::Write { .. } => 2,
            RenderError::Scene(_)
            | RenderError::Shader { .. }
            | RenderError::Layout { .. }
            | RenderError::Gpu { .. }
            | RenderError::Mismatch(_)
            | RenderError::Encode { .. } => 1,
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
