//! What every target's writer is and shares: the [`Writer`] trait, the [`Writing`] it reads,
//! and a target that cannot express a shader reported as exactly that
//! ([`Code::TargetUnsupported`]), not as an invalid shader.

use naga::valid::ModuleInfo;

use crate::code::Code;
use crate::diagnostic::{Diagnostic, Severity};
use crate::failure::Failure;
use crate::front::FrontEnd;
use crate::limits::MAX_EMITTED_INDENTATION;
use crate::message::{Message, Unexpressible};
use crate::nesting::Nesting;
use crate::permutation::Permutation;
use crate::source::{Expanded, ShaderSet};
use crate::target::{Target, Targets};

/// A validated module on its way to the targets: what every writer reads.
pub struct Writing<'a> {
    pub set: &'a ShaderSet,
    pub stage: naga::ShaderStage,
    pub permutation: &'a Permutation,
    pub expanded: &'a Expanded,
    pub front: &'a dyn FrontEnd,
    pub module: &'a naga::Module,
    pub info: &'a ModuleInfo,
    /// How deeply the module nests: naga's text writers indent each level.
    pub nesting: Nesting,
    /// The run's targets, with the GLSL version and the Vulkan environment they are written
    /// for.
    pub targets: Targets,
}

/// What one target's writer produced: a text, or SPIR-V's words.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Emitted {
    Text(String),
    Words(Vec<u32>),
}

/// One target's writer and read-back.
pub trait Writer: Sync {
    /// The target it writes.
    fn target(&self) -> Target;

    /// The module written for the target and read back. `Ok(None)` when the target cannot
    /// express it, with why in `unsupported` ([`cannot_express`]); a warning that leaves the
    /// output (a read-back skipped) goes there too. Any other failure is the permutation's.
    fn write(
        &self,
        w: &Writing<'_>,
        unsupported: &mut Vec<Diagnostic>,
    ) -> Result<Option<Emitted>, Failure>;
}

/// `module` with its overrides (`layout(constant_id = N) const`, WGSL's `override`) replaced by
/// their default values, for the writers that take no overrides (naga's SPIR-V and GLSL
/// writers refuse them: "overrides should not be present at this stage"); `module` itself when
/// it has none.
pub fn with_overrides_at_defaults<'a>(
    module: &'a naga::Module,
    info: &'a naga::valid::ModuleInfo,
) -> Result<
    (
        std::borrow::Cow<'a, naga::Module>,
        std::borrow::Cow<'a, naga::valid::ModuleInfo>,
    ),
    Failure,
> {
    use std::borrow::Cow;
    if module.overrides.is_empty() {
        return Ok((Cow::Borrowed(module), Cow::Borrowed(info)));
    }
    naga::back::pipeline_constants::process_overrides(module, info, None, &Default::default())
        .map_err(|e| {
            Failure::one(Diagnostic::error(Message::Overrides {
                naga: e.to_string(),
            }))
        })
}

/// A writer's failure that only says its target cannot express the shader: kept in
/// `unsupported` (reported as `target-unsupported`, the other targets still checked), and no
/// output for that target. Any other failure is the permutation's.
pub fn expressible<T>(f: Failure, unsupported: &mut Vec<Diagnostic>) -> Result<Option<T>, Failure> {
    if f.diagnostics
        .iter()
        .all(|d| d.code() == Code::TargetUnsupported)
    {
        unsupported.extend(f.diagnostics);
        Ok(None)
    } else {
        Err(f)
    }
}

/// A target that cannot express a shader: a warning (the shader is valid, not transpiled to
/// that target).
pub fn cannot_express(target: Target, why: Unexpressible) -> Diagnostic {
    let mut d = Diagnostic::error(Message::CannotExpress { target, why });
    d.severity = Severity::Warning;
    d.target = Some(target);
    d
}

/// Why a text target is not written for a module whose indentation alone is past
/// [`crate::nesting::MAX_EMITTED_INDENTATION`], if it is.
pub fn too_much_text(nesting: &Nesting) -> Option<Unexpressible> {
    let bytes = nesting.indentation_bytes();
    (bytes > MAX_EMITTED_INDENTATION).then_some(Unexpressible::Indentation {
        statements: nesting.statements,
        depth: nesting.max_depth,
        bytes,
    })
}
