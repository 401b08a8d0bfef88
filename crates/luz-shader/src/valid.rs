//! Validation: naga's validator, with every flag, on the module a front end built; its error as
//! one diagnostic at its place in the user's file.

use std::ops::Range;

use naga::valid::{Capabilities, ModuleInfo, ValidationFlags, Validator};

use crate::diagnostic::{Diagnostic, Location, error_chain};
use crate::failure::Failure;
use crate::message::Message;
use crate::note::Note;
use crate::source::{Expanded, ShaderSet};

pub fn validator(capabilities: Capabilities) -> Validator {
    Validator::new(ValidationFlags::all(), capabilities)
}

/// Validation: naga's validator, all flags, on the module the front end built.
pub fn validate_module(
    set: &ShaderSet,
    expanded: &Expanded,
    module: &naga::Module,
    capabilities: Capabilities,
) -> Result<ModuleInfo, Failure> {
    validator(capabilities).validate(module).map_err(|e| {
        let spans = e
            .spans()
            .filter_map(|(s, m)| Some((s.to_range()?, m.clone())))
            .collect();
        let mut d = validation_diagnostic(e.as_inner(), spans, |range| expanded.locate(set, range));
        if d.location.is_none() {
            d = d.at(expanded.best_place(set));
        }
        Failure::many(vec![d])
    })
}

/// A validation error as one diagnostic. naga nests the cause (`Function 'main' is invalid` ←
/// `The type of [5] doesn't match…`): the message names both, the intermediate causes are
/// notes. The primary location is [`primary_span`]'s; the other spans are labels.
fn validation_diagnostic(
    error: &dyn std::error::Error,
    mut spans: Vec<(Range<usize>, String)>,
    locate: impl Fn(Range<usize>) -> Location,
) -> Diagnostic {
    let causes = error_chain(error);
    let mut message = error.to_string();
    if let Some(cause) = causes.last() {
        message = format!("{message}: {cause}");
    }
    let mut d = Diagnostic::error(Message::Validate { naga: message });
    let ranges: Vec<Range<usize>> = spans.iter().map(|(r, _)| r.clone()).collect();
    if let Some(primary) = primary_span(&ranges) {
        let (range, label) = spans.remove(primary);
        d = d.at(locate(range));
        d = d.with_note(Note::NagaAt {
            what: readable_label(&label),
        });
    }
    for (range, label) in spans {
        d = d.with_label(locate(range), readable_label(&label));
    }
    for cause in causes.iter().rev().skip(1) {
        d = d.with_note(Note::NagaCause(cause.clone()));
    }
    d
}

/// Which of a validation error's spans is the primary location. naga's first span is the
/// enclosing function's signature: the primary one is the narrowest span from there on (an
/// expression of its body, not a global declared before it), or the narrowest of all if there
/// is none; among equally narrow spans, the first.
fn primary_span(spans: &[Range<usize>]) -> Option<usize> {
    let inside_first = |i: usize| i > 0 && spans[0].start <= spans[i].start;
    let inner: Vec<usize> = (0..spans.len()).filter(|&i| inside_first(i)).collect();
    let candidates = if inner.is_empty() {
        (0..spans.len()).collect()
    } else {
        inner
    };
    candidates.into_iter().min_by_key(|&i| spans[i].len())
}

/// naga labels spans with IR names (`naga::ir::Expression [5]`): shorten them to `expression [5]`.
fn readable_label(label: &str) -> String {
    let short = label.strip_prefix("naga::ir::").unwrap_or(label);
    let mut chars = short.chars();
    match chars.next() {
        Some(c) => c.to_lowercase().chain(chars).collect(),
        None => String::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_primary_span_is_the_narrowest_from_the_first_on() {
        // The function's signature first, then a global declared before it (narrower, but
        // outside), then two expressions of its body.
        let spans = [100..140, 10..12, 120..130, 125..128];
        assert_eq!(primary_span(&spans), Some(3));
        // Among equally narrow spans, the first.
        assert_eq!(primary_span(&[100..140, 110..113, 120..123]), Some(1));
        // A span starting where the first starts counts as inside it.
        assert_eq!(primary_span(&[100..140, 100..104]), Some(1));
    }

    #[test]
    fn without_a_span_inside_the_first_the_narrowest_of_all_is_primary() {
        assert_eq!(primary_span(&[100..140, 10..12, 20..30]), Some(1));
        assert_eq!(primary_span(std::slice::from_ref(&(5..9))), Some(0));
        assert_eq!(primary_span(&[]), None);
    }

    /// An error with a cause chain, as naga's validator nests them.
    #[derive(Debug)]
    struct Chain(&'static str, Option<Box<Chain>>);

    impl std::fmt::Display for Chain {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            f.write_str(self.0)
        }
    }

    impl std::error::Error for Chain {
        fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
            self.1.as_deref().map(|c| c as _)
        }
    }

    #[test]
    fn a_validation_error_names_its_root_cause_and_places_its_spans() {
        let error = Chain(
            "Function 'main' is invalid",
            Some(Box::new(Chain(
                "Expression [7] is invalid",
                Some(Box::new(Chain("The type of [5] doesn't match", None))),
            ))),
        );
        let spans = vec![
            (100..140, "naga::ir::Function main".to_string()),
            (10..12, "naga::ir::GlobalVariable [0]".to_string()),
            (120..123, "naga::ir::Expression [5]".to_string()),
        ];
        let d = validation_diagnostic(&error, spans, |r| {
            Location::new("a.frag", r.start as u32, 1, r)
        });
        assert_eq!(
            d.message,
            Message::Validate {
                naga: "Function 'main' is invalid: The type of [5] doesn't match".to_string()
            }
        );
        assert_eq!(d.location.as_ref().map(|l| l.range.clone()), Some(120..123));
        let labels: Vec<_> = d
            .labels
            .iter()
            .map(|(l, m)| (l.range.clone(), m.as_str()))
            .collect();
        assert_eq!(
            labels,
            [(100..140, "function main"), (10..12, "globalVariable [0]")]
        );
        assert_eq!(
            d.notes,
            [
                Note::NagaAt {
                    what: "expression [5]".to_string()
                },
                Note::NagaCause("Expression [7] is invalid".to_string())
            ]
        );
    }

    #[test]
    fn a_validation_error_without_spans_has_no_location() {
        let d = validation_diagnostic(&Chain("Bad module", None), Vec::new(), |r| {
            Location::new("a.frag", 1, 1, r)
        });
        assert_eq!(d.message.to_string(), "Bad module");
        assert!(d.location.is_none() && d.labels.is_empty() && d.notes.is_empty());
    }
}
