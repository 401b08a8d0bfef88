//! luz-scene's integration tests (the repository's scenes, errors with field and line, hostile
//! inputs, meshes) as one test binary. Each module is a file of this folder and names its
//! tests: `cargo test -p luz-scene --test it errors::`.

mod errors;
mod hostile;
mod mesh;
mod scenes;
