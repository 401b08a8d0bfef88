//! luz-reference's integration tests (the renderer, the shading function) as one test binary.
//! Each module is a file of this folder and names its tests: `cargo test -p luz-reference
//! --test it shade::`.

mod render;
mod shade;
