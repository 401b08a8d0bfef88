//! luz-probe: every function of `shaders/lighting.glsl` (and `shadeFragment`) run on the
//! adapter, in a compute and in a fragment shader, over regions of its inputs sampled as f32
//! bit patterns, and held sample by sample against the same formula in f64 (luz-reference)
//! within the bound the Vulkan specification's precision table allows
//! (`luz_reference::precision`). docs/precision.md explains the regions, the bounds and the
//! figures; `cargo xtask probe` prints them.
//!
//! - `sampling`: inputs drawn over f32 bit patterns, distances in ULP;
//! - `regions` and `lights`: the regions of each function's inputs;
//! - `expected`: a sample's f64 value and bound;
//! - `compare`: a result against them, and the figures of a case;
//! - `run`: the samples drawn and run in both stages;
//! - `report`: the cases as JSON objects or a table.
//!
//! The samples are luz-render's input structs (`luz_render::probe::functions`), which say
//! where the shader reads each input. Never depends on a crate that needs a C++ compiler
//! (luz-compare, FLIP): xtask, which runs it, builds without one.

mod compare;
mod expected;
mod lights;
mod region;
mod regions;
mod report;
mod run;
mod sampling;

pub use compare::{CaseReport, Outcome, Status};
pub use region::Region;
pub use regions::regions;
pub use report::Report;
pub use run::run;
