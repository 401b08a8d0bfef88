//! luz's commands, as the `luz` binary and `cargo xtask` run them: one module per command
//! (`validate`, `render`, `backends`, `tradeoff`, `probe`), the command line in [`cli`], and
//! the project a command works on in [`project`].
//!
//! Features: `gpu` (default) adds `render`, `backends` and `probe` (wgpu); `flip` (default)
//! adds `tradeoff` and the comparison of `backends` (NVIDIA's FLIP, C++, built with g++).
//! Without them (`--no-default-features`) luz validates and snapshots, with no wgpu.

pub mod cli;
pub mod error;
mod output;
mod progress;
pub mod project;
mod snapshot;
mod validate;

#[cfg(feature = "gpu")]
mod backends;
#[cfg(feature = "gpu")]
mod probe;
#[cfg(feature = "gpu")]
mod render;
#[cfg(feature = "flip")]
mod tradeoff;

pub use cli::Command;
pub use error::{CommandError, error_json};

/// The allocator the `luz` and `cargo xtask` binaries use (`#[global_allocator]`): mimalloc.
/// On two cores, `validate` spent a tenth of its time waiting in the system allocator, whose
/// threads contended for it; the library itself sets no allocator.
pub use mimalloc::MiMalloc as Allocator;
