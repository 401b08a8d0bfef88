//! Scene files of luz (TOML): parsing, validation with field, value, line and column, the
//! camera and model matrices, the lights in view space, and the meshes of the shapes.
//!
//! The format is described in `docs/scenes.md`; the lighting model and the rules for bad
//! parameters in `docs/lighting-model.md`. Each light kind's part of the format is in
//! [`lights`]; the kinds themselves are luz-model's table.
//!
//! ```
//! let text = r#"
//! ambient = [0.2, 0.2, 0.2]
//! [[mesh]]
//! shape = "cube"
//! translate = [0, 0, -6]
//! [mesh.material]
//! kd = [0.8, 0.4, 0.2]
//! [[point_light]]
//! position = [0, 0, 1]
//! "#;
//! let scene = luz_scene::parse_scene(text, "inline.toml".as_ref()).unwrap();
//! assert_eq!(scene.light_config().count(luz_scene::LightKind::Point), 1);
//! assert_eq!((scene.width, scene.height), (640, 480));
//! ```

pub mod builtin;
mod convert;
pub mod defaults;
mod error;
pub mod f32_limits;
mod field;
pub mod lights;
mod mesh;
pub mod mesh_budget;
mod raw;
mod scene;
mod toml_error;
mod value;

pub use error::{SceneError, SceneErrorKind, SourceContext, line_column, line_text};
// Each kind's world-space and view-space light, so that a new kind needs no line here.
pub use lights::*;
pub use luz_model::kinds::*;
pub use luz_model::{Approximation, LightConfig, Tier};
pub use mesh::{
    DEFAULT_RINGS, DEFAULT_SEGMENTS, DEFAULT_SUBDIVISIONS, MeshData, RINGS_RANGE, SEGMENTS_RANGE,
    SUBDIVISIONS_RANGE, Shape,
};
pub use scene::{Camera, Fog, Material, Mesh, RenderSettings, Scene, SceneLimits, Spans};

use std::path::Path;

/// Parses and validates the scene `text`; `path` is used in error messages.
pub fn parse_scene(text: &str, path: &Path) -> Result<Scene, SceneError> {
    convert::parse(text, path)
}

/// Reads, parses and validates the scene file at `path`. A file that is not UTF-8 is a
/// [`SceneErrorKind::Syntax`] error at its first invalid byte (TOML is UTF-8), as a shader
/// that is not is reported at its first invalid byte.
pub fn load_scene(path: impl AsRef<Path>) -> Result<Scene, SceneError> {
    let path = path.as_ref();
    let bytes = std::fs::read(path).map_err(|e| SceneError::io(path, &e))?;
    match String::from_utf8(bytes) {
        Ok(text) => parse_scene(&text, path),
        Err(e) => Err(not_utf8(path, e.as_bytes(), e.utf8_error())),
    }
}

/// The error for a file that is not UTF-8: at its first invalid byte, with the line shown
/// with that byte replaced.
fn not_utf8(path: &Path, bytes: &[u8], e: std::str::Utf8Error) -> SceneError {
    let at = e.valid_up_to();
    let byte = bytes.get(at).copied().unwrap_or(0);
    // The text before `at` is valid, so offsets up to it are the same in the lossy text.
    let text = String::from_utf8_lossy(bytes);
    SceneError::at(
        SceneErrorKind::Syntax,
        path,
        &text,
        at..at + 1,
        "",
        "",
        format!(
            "the scene file is not valid UTF-8: byte 0x{byte:02X} at offset {at} (TOML files \
             are UTF-8; save the scene as UTF-8 or ASCII)"
        ),
    )
}
