//! The back ends: one writer and read-back per target ([`crate::target::Targets`]), and what the
//! writers share: a target that cannot express a shader is reported as exactly that
//! ([`Code::TargetUnsupported`]), not as an invalid shader.

pub mod glsl;
pub mod spirv;
pub mod wgsl;

use crate::code::Code;
use crate::diagnostic::{Diagnostic, Severity};
use crate::failure::Failure;
use crate::limits::MAX_EMITTED_INDENTATION;
use crate::nesting::Nesting;
use crate::target::Target;

/// Back end: the module as WGSL.
/// A writer's failure that only says its target cannot express the shader: kept in
/// `unsupported` (reported as `target-unsupported`, the other targets still checked), and no
/// output for that target. Any other failure is the permutation's.
pub fn expressible<T>(f: Failure, unsupported: &mut Vec<Diagnostic>) -> Result<Option<T>, Failure> {
    if f.diagnostics
        .iter()
        .all(|d| d.code == Code::TargetUnsupported)
    {
        unsupported.extend(f.diagnostics);
        Ok(None)
    } else {
        Err(f)
    }
}

/// A target that cannot express a shader: a warning (the shader is valid, not transpiled to
/// that target).
pub fn cannot_express(target: Target, why: &str) -> Diagnostic {
    let mut d = Diagnostic::error(
        Code::TargetUnsupported,
        format!("{} cannot express this shader: {why}", target.language()),
    );
    d.severity = Severity::Warning;
    d.target = Some(target);
    d
}

/// Why a text target is not written for a module whose indentation alone is past
/// [`crate::nesting::MAX_EMITTED_INDENTATION`], if it is.
pub fn too_much_text(nesting: &Nesting) -> Option<String> {
    let bytes = nesting.indentation_bytes();
    (bytes > MAX_EMITTED_INDENTATION).then(|| {
        format!(
            "naga's writer indents every nested block, and this shader's {} statements, nested up to {} levels, would be written with {} MiB of indentation alone, past luz's limit of {} MiB for an emitted text (a long `else if` or `?:` chain costs about n²/2 levels for n arms)",
            nesting.statements,
            nesting.max_depth,
            bytes >> 20,
            MAX_EMITTED_INDENTATION >> 20
        )
    })
}
