//! The back ends: one [`Writer`] per target, registered in [`WRITERS`], each writing a
//! validated module and reading back what it wrote ([`writer`]: what they share). A new target
//! is a [`Target`] variant (with what the compiler then points at in `target.rs`), its module
//! here, and one entry in [`WRITERS`].

pub mod glsl;
pub mod spirv;
pub mod wgsl;
pub mod writer;

use std::collections::BTreeMap;

use crate::back::glsl::Glsl;
use crate::back::spirv::Spirv;
use crate::back::wgsl::Wgsl;
use crate::back::writer::{Emitted, Writer, Writing};
use crate::code::Code;
use crate::diagnostic::{Cause, Diagnostic};
use crate::failure::Failure;
use crate::limits::MAX_BLOCKS;
use crate::message::{Limit, Message};
use crate::note::Note;
use crate::target::Target;

/// Every target's writer, in the order they run: the text targets' limits (WGSL's first) are
/// found before SPIR-V's read-back.
pub static WRITERS: &[&dyn Writer] = &[&Wgsl, &Spirv, &Glsl];

/// What the writers produced, by target, and the targets that could not take the shader.
#[derive(Default)]
pub struct Outputs {
    pub emitted: BTreeMap<Target, Emitted>,
    /// [`Code::TargetUnsupported`] of the targets that cannot express the shader, and the
    /// warnings of a read-back skipped.
    pub unsupported: Vec<Diagnostic>,
}

/// Every target of `w.targets`, each written and read back; a target that cannot express the
/// shader is kept in `unsupported` with a note naming the targets left.
pub fn write_all(w: &Writing<'_>) -> Result<Outputs, Failure> {
    if w.nesting.blocks > MAX_BLOCKS {
        let d = Diagnostic::error(Message::Limit(Limit::Blocks {
            blocks: w.nesting.blocks,
        }))
        .at(w.expanded.best_place(w.set));
        return Err(Failure::one(d));
    }
    let mut out = Outputs::default();
    // The targets that cannot express the shader, for the notes that say which are left.
    let mut unexpressible: Vec<Target> = Vec::new();
    for writer in WRITERS.iter().filter(|x| w.targets.contains(x.target())) {
        match writer.write(w, &mut out.unsupported)? {
            Some(emitted) => {
                out.emitted.insert(writer.target(), emitted);
            }
            None => unexpressible.push(writer.target()),
        }
    }
    say_targets_left(w, &unexpressible, &mut out.unsupported);
    Ok(out)
}

/// Each target that cannot express the shader is placed in the user's file (at least at
/// `main`; a built-in the target lacks where the shader first names it) and says which of the
/// run's targets are left.
fn say_targets_left(w: &Writing<'_>, unexpressible: &[Target], unsupported: &mut [Diagnostic]) {
    let left: Vec<&str> = w
        .targets
        .iter()
        .filter(|t| !unexpressible.contains(t))
        .map(Target::name)
        .collect();
    for d in unsupported
        .iter_mut()
        .filter(|d| d.code() == Code::TargetUnsupported)
    {
        if d.location.is_none() {
            let named = match &d.cause {
                Some(Cause::UnsupportedBuiltin(name)) => {
                    w.expanded.find_token(w.set, |t| t == name)
                }
                _ => None,
            };
            d.location = Some(named.unwrap_or_else(|| w.expanded.best_place(w.set)));
        }
        d.notes.push(Note::OtherTargets {
            cannot: unexpressible.iter().map(|t| t.name()).collect(),
            can: left.clone(),
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_target_has_one_writer() {
        let mut written: Vec<Target> = WRITERS.iter().map(|w| w.target()).collect();
        written.sort();
        assert_eq!(written, Target::ALL);
    }
}
