//! luz-shader: the GLSL light shaders, checked end to end.
//!
//! The modules, in layers; each depends only on those above it in this list:
//! - foundation: [`code`] and [`diagnostic`] (what a finding is), [`target`] (the targets and
//!   what each can express), [`limits`] (every bound luz holds a shader to);
//! - [`source`]: a folder of shaders, `#include` expansion and the line map back to the
//!   files, the lexical scans made before naga, `#pragma luz`; [`failure`], what a stage
//!   returns when it fails; [`permutation`]: which define sets each shader is compiled with;
//! - [`tool`]: the Khronos tools as processes (one runner, one glslangValidator driver with
//!   one error parser, spirv-val);
//! - [`front`]: one [`front::FrontEnd`] per way from GLSL to a naga module (naga's GLSL front
//!   end; glslang's SPIR-V for OpenGL GLSL and for f16 arithmetic);
//! - [`entry`]: what each entry point says of itself, read once;
//! - [`valid`]: naga's validator; [`nesting`], [`reflect`], [`spirv_layout`]: what is read off
//!   a module;
//! - [`back`]: one writer and read-back per target (WGSL, SPIR-V, GLSL ES);
//! - [`pipeline`]: one permutation through the layers; [`external`]: glslangValidator and
//!   spirv-val as independent checks; [`check`]: a run's permutations, checked in parallel;
//! - [`report`]: the run as text, JSON lines or SARIF; [`snapshot`]: the reviewed snapshots;
//!   [`select`]: the permutation a scene selects.
//!
//! No module imports from one below it (a tidy test reads the `use crate::` paths). This crate
//! knows nothing of scenes or GPUs: it must never depend on wgpu, the scene crate or the render
//! crate. The light kinds and their defines come from luz-model's table.

pub mod back;
pub mod check;
pub mod code;
pub mod diagnostic;
pub mod entry;
pub mod external;
pub mod failure;
pub mod front;
pub mod limits;
pub mod nesting;
pub mod permutation;
pub mod pipeline;
pub mod project;
pub mod reflect;
pub mod report;
pub mod select;
pub mod snapshot;
pub mod source;
pub mod spirv_layout;
pub mod target;
pub mod tool;
pub mod valid;

pub use check::{
    DEFAULT_MAX_LIGHTS, Outcome, Planned, Verdict, check_all, check_one, check_streaming,
    define_use, plan, plan_entries, plan_project, used_defines,
};
pub use code::Code;
pub use diagnostic::{Diagnostic, Location, Severity, SourceDb};
pub use entry::{Entry, entries, require_glslang};
pub use external::{ExternalMode, ExternalTools, SecondOpinion};
pub use failure::Failure;
pub use luz_model::{LightConfig, LightKind};
pub use permutation::{Permutation, UsedDefines, light_defines, parse_define, permutations_of};
pub use pipeline::{Compiled, Output, compile, compile_for_targets};
pub use reflect::Reflection;
pub use report::Report;
pub use report::sarif::SarifPaths;
pub use select::compile_for;
pub use source::{ShaderSet, Stage};
pub use target::{Target, Targets, VulkanEnv};
