//! luz-render's integration tests (renders on the adapter against the f64 reference, golden
//! images, formats, limits, uniforms, the probe's buffer, textures sampled through their
//! bindings) as one test binary: the crate's dependencies, wgpu among them, are linked once
//! rather than once per file. Each module is a file of this folder and names its tests:
//! `cargo test -p luz-render --test it golden::`.

mod approximations;
mod backends;
mod common;
mod extremes;
mod f32_limits;
mod formats;
mod golden;
mod limits;
mod overrides;
mod probe;
mod reference;
mod sampling;
mod tiers;
mod uber;
mod uniforms;
