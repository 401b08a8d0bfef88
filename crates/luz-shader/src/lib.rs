//! luz-shader: the GLSL light shaders, checked end to end.
//!
//! The modules, in layers; each depends only on those above it in this list:
//! - foundation: [`code`], [`message`], [`note`] and [`diagnostic`] (what a finding is and
//!   says),
//!   [`target`] (the targets and what each can express), [`limits`] (every bound luz holds a
//!   shader to);
//! - [`source`]: a folder of shaders, `#include` expansion and the line map back to the
//!   files, the lexical scans made before naga, `#pragma luz`; [`failure`], what a stage
//!   returns when it fails; [`permutation`]: which define sets each shader is compiled with;
//!   [`project`]: a project file (`luz.toml`), its layout and permutation rules;
//! - [`tool`]: the Khronos tools as processes (one runner, one glslangValidator driver with
//!   one error parser, spirv-val);
//! - [`front`]: one [`front::FrontEnd`] per way from GLSL to a naga module (naga's GLSL front
//!   end; glslang's SPIR-V for OpenGL GLSL and for f16 arithmetic);
//! - [`entry`]: what each entry point says of itself, read once;
//! - [`valid`]: naga's validator; [`nesting`], [`reflect`], [`spirv_layout`]: what is read off
//!   a module;
//! - [`back`]: one [`back::Writer`] per target (WGSL, SPIR-V, GLSL), each writing and reading
//!   back;
//! - [`pipeline`]: one permutation through the layers; [`external`]: glslangValidator and
//!   spirv-val as independent checks; [`check`]: a run's permutations, checked in parallel;
//! - [`report`]: the run as text, JSON lines or SARIF; [`snapshot`]: the reviewed snapshots;
//!   [`select`]: the permutation a scene selects.
//!
//! ## From your own xtask or build.rs
//!
//! A project file ([`project::Project`]) names the shaders and how each is spanned; the plan
//! is every permutation; [`Report::validate`] checks them and gives the findings as values
//! ([`Diagnostic`]: severity, file, line and column, and a [`Message`] that is a value: its
//! variant says what was found, its [`Code`] follows, and its words are made only when it is
//! shown); [`snapshot::check_project`]
//! compares the snapshots.
//!
//! ```
//! use luz_shader::project::Project;
//! use luz_shader::{Code, ExternalTools, Message, Report, Severity};
//!
//! let dir = std::env::temp_dir().join(format!("luz-doc-{}", std::process::id()));
//! std::fs::create_dir_all(dir.join("shaders")).unwrap();
//! std::fs::write(dir.join("luz.toml"), r#"
//! [shaders]
//! root = "shaders"
//! [[permutations]]
//! shaders = "*.frag"
//! axes = { TINTED = "bool" }
//! "#).unwrap();
//! std::fs::write(dir.join("shaders/flat.frag"), "#version 450
//! layout(location = 0) out vec4 color;
//! void main() {
//! #if TINTED
//!     color = vec4(1.0, 0.5, 0.2, 1.0) * undefined_tint;
//! #else
//!     color = vec4(1.0);
//! #endif
//! }
//! ").unwrap();
//!
//! let project = Project::load(&dir.join("luz.toml")).unwrap();
//! let set = project.shader_set().unwrap();
//! let planned = project.plan(&set, &[]).unwrap();
//! assert_eq!(planned.len(), 2);
//! // Khronos' tools as second opinions: `ExternalTools::find(ExternalMode::Auto)`.
//! let report = Report::validate(&set, &planned, &ExternalTools::default());
//! let errors: Vec<_> = report.diagnostics().filter(|d| d.severity == Severity::Error).collect();
//! assert_eq!(errors.len(), 1);
//! assert_eq!(errors[0].code(), Code::Glsl);
//! assert!(matches!(errors[0].message, Message::NagaGlsl { .. }));
//! let at = errors[0].location.as_ref().unwrap();
//! assert_eq!((at.file.as_str(), at.line), ("shaders/flat.frag", 5));
//! assert_eq!(report.exit_code(), 1);
//! # std::fs::remove_dir_all(&dir).unwrap();
//! ```
//!
//! luz's workspace builds naga with a patch of its own (`vendor/naga`; the GLSL front end was
//! quadratic in the operands of one statement, and the WGSL parser lexed each operand again at
//! every precedence level). `[patch]` applies only in the workspace that
//! declares it: a crate that depends on luz-shader by path or git gets the published naga
//! unless it declares the same patch (docs/config.md, "Using luz as a library").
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
pub mod message;
pub mod nesting;
pub mod note;
pub mod paths;
pub mod permutation;
pub mod pipeline;
pub mod project;
pub mod reflect;
pub mod report;
mod roomy;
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
pub use message::Message;
pub use permutation::{Permutation, UsedDefines, light_defines, parse_define, permutations_of};
pub use pipeline::{Compiled, Output, compile, compile_for_targets};
pub use reflect::Reflection;
pub use report::Report;
pub use report::sarif::SarifPaths;
pub use select::compile_for;
pub use source::{ShaderSet, Stage};
pub use target::{Target, Targets, VulkanEnv};
