//! Why a permutation did not compile: what every stage of the pipeline returns on failure.

use crate::diagnostic::{Diagnostic, SourceDb};
use crate::source::Expanded;

/// Why a permutation did not compile: its diagnostics, and any generated text they point into.
#[derive(Debug, Default)]
pub struct Failure {
    pub diagnostics: Vec<Diagnostic>,
    pub sources: SourceDb,
    /// The expanded source, when expansion got that far (for `--emit`).
    pub expanded: Option<Box<Expanded>>,
}

impl Failure {
    pub fn many(diagnostics: Vec<Diagnostic>) -> Failure {
        Failure {
            diagnostics,
            ..Failure::default()
        }
    }

    /// A failure of one diagnostic.
    pub fn one(diagnostic: Diagnostic) -> Failure {
        Failure::many(vec![diagnostic])
    }
}
