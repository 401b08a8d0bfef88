//! luz-tradeoff: what each quality tier costs and what it loses, measured on the adapter.
//!
//! For every scene × tier × size: the frame time (the median over timed frames after a
//! warm-up, GPU timestamps where the adapter has them, else submit-to-done), the pipeline's
//! creation and the readback apart, and the error against the f64 reference two ways
//! (docs/tradeoff.md):
//! - **shading error**: against the reference at the same sample positions (the pixel
//!   centres), over the interior pixels only: what the lighting approximation costs;
//! - **image error**: against the n × n supersampled reference over every pixel: what a viewer
//!   sees (anti-aliasing lowers it). PSNR and FLIP are of the image.
//!
//! Modules: [`plan`] (what to measure), [`measure`] (the GPU tiers and the reference timed),
//! [`errors`] (the error figures), [`pareto`] (the time–error front), [`report`] (the table,
//! `tradeoff.json`, `tradeoff.md`), [`chart`] (plotters: PNG and SVG), [`run`] (the command
//! line, and a run from start to files).
//!
//! A crate of its own, run by `cargo xtask tradeoff`: it needs FLIP (luz-compare, C++), which
//! the rest of the front door must not.

pub mod chart;
pub mod errors;
pub mod html;
pub mod labels;
pub mod measure;
pub mod pareto;
pub mod plan;
pub mod report;
pub mod run;
pub mod scaling;
pub mod sequence;

pub use plan::{Plan, Size};
pub use report::{Report, Row};
