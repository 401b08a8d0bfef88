//! Shader sources: a folder of GLSL files, `#include` resolution and the line map.
//!
//! naga's GLSL front end has no `#include`, so a shader is expanded here into one translation
//! unit before naga sees it. Every line of the expanded text remembers where it came from, so that
//! a diagnostic against the expanded text points at the original file, line and column
//! ([`expand`]). The lexical scans made before naga ([`scan`]) and what a file says of itself
//! to luz ([`pragma`]) are read from the text here too.

pub mod bindings;
pub mod expand;
pub mod expanded;
pub mod layout;
mod memo;
pub mod pragma;
pub mod scan;
pub mod set;
pub mod stage;

pub use expand::expand;
pub use expanded::{Expanded, LineOrigin};
pub use layout::Layout;
pub use set::{LoadError, SOURCE_EXTENSIONS, ShaderSet, normalized};
pub use stage::Stage;
