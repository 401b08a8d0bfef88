//! luz-model: the vocabulary that every crate of luz shares, so that a light kind is described
//! once.
//!
//! - [`kinds`]: **the table of light kinds**. Each kind's shader define (`NUM_PLIGHTS`), scene
//!   key (`point_light`), permutation prefix, GLSL names, view-space parameters and GPU layout.
//!   The scene, the permutation matrix, the uniform upload, the device limits and the
//!   reference all read it;
//! - [`config`]: [`LightConfig`], how many lights of each kind and whether there is fog: what a
//!   shader permutation is compiled for and what a scene needs;
//! - [`gpu`]: the GPU vector and matrix types and the std140/WGSL layout derivation (encase);
//! - [`tier`]: the quality tiers (Gouraud, per-pixel Phong, MSAA, the f64 reference).
//!
//! Depends on no other crate of luz, and on no GPU crate: the scene crate, the shader crate and
//! the reference may all use it.

pub mod config;
pub mod cull;
pub mod gpu;
pub mod kinds;
pub mod tier;

pub use config::LightConfig;
pub use cull::Reach;
pub use tier::{Approximation, CULL_EPSILON, GpuTier, Shading, Tier, UnknownTier};
// Every name of the table, so that a new kind's view-space struct needs no line here.
pub use kinds::*;
