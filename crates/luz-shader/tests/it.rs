//! luz-shader's integration tests (the built-in shaders, the diagnostics in process, the fuzzer,
//! OpenGL GLSL, the rewrites of glslang's SPIR-V, the emitted code's snapshots, the documented codes) as one test binary. Each
//! module is a file of this folder and names its tests: `cargo test -p luz-shader --test it
//! fuzz::`.

mod builtin;
mod codes_documented;
mod diagnostics;
mod fuzz;
mod opengl;
mod rewrites;
mod snapshots;
