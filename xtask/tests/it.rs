//! The commands' tests, each running the built `xtask` binary as a user runs `cargo xtask`, as
//! one test binary (the tidy test, `tidy.rs`, is its own). Each module is a file of this folder
//! and names its tests: `cargo test -p xtask --test it validate_cli::`.

mod backends_cli;
mod cache_cli;
mod common;
mod hostile_shaders;
mod opengl_cli;
mod probe_cli;
mod render_cli;
mod textures_cli;
mod tier_cli;
mod tradeoff_cli;
mod validate_cli;
