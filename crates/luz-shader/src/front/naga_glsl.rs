//! naga's GLSL front end: Vulkan GLSL (440, 450, 460) read by naga itself, its errors at their
//! places in the original files.

use naga::front::glsl::ErrorKind;
use pp_rs::token::PreprocessorError;

use crate::diagnostic::{Cause, Diagnostic, Location};
use crate::failure::Failure;
use crate::message::Message;
use crate::source::{Expanded, ShaderSet, Stage};

/// Front end: naga's GLSL parser on the expanded source; each error at its place in the
/// original file.
pub fn parse_glsl(
    set: &ShaderSet,
    stage: Stage,
    expanded: &Expanded,
) -> Result<naga::Module, Failure> {
    let Some(naga_stage) = stage.naga() else {
        let d = Diagnostic::error(Message::NoNagaFrontEnd {
            stage: stage.to_string(),
        });
        return Err(Failure::one(d.at(expanded.best_place(set))));
    };
    let mut frontend = naga::front::glsl::Frontend::default();
    frontend
        .parse(
            &naga::front::glsl::Options::from(naga_stage),
            &expanded.naga_text(),
        )
        .map_err(|errors| {
            // naga's preprocessor refuses a 64-bit literal and its parser then reads the
            // suffix as a name ("Unknown variable: lf"): one error, not two.
            let literal_64 = errors.errors.iter().any(|e| is_literal_64(&e.kind));
            let out = errors
                .errors
                .iter()
                .filter(|e| !(literal_64 && is_literal_suffix_error(&e.kind)))
                .map(|e| {
                    let mut d = if is_literal_64(&e.kind) {
                        Diagnostic::error(Message::Literal64)
                    } else {
                        Diagnostic::error(Message::NagaGlsl {
                            naga: readable_glsl_message(&e.kind.to_string()),
                        })
                    };
                    d.cause = cause_of(&e.kind);
                    match e.meta.to_range() {
                        Some(range) => d.at(expanded.locate(set, range)),
                        None if is_literal_64(&e.kind) => d.at(first_literal_64(set, expanded)),
                        None => d.at(expanded.best_place(set)),
                    }
                })
                .collect();
            Failure::many(out)
        })
}

/// naga's refusal of a resource without `layout(binding = N)`: a semantic error whose text is
/// all it carries.
const MISSING_BINDING: &str = "uniform/buffer blocks require layout(binding=X)";

/// What luz acts on in one of naga's GLSL errors, read where the error is.
fn cause_of(kind: &ErrorKind) -> Option<Cause> {
    match kind {
        ErrorKind::SemanticError(message) if message == MISSING_BINDING => {
            Some(Cause::MissingBinding)
        }
        _ => None,
    }
}

/// The suffixes of 64-bit literals (`1ul`, `1.0lf`), which naga's preprocessor refuses.
const LITERAL_64_SUFFIXES: [&str; 8] = ["l", "L", "lf", "LF", "ul", "UL", "uL", "Ul"];

/// naga's refusal of a 64-bit literal.
fn is_literal_64(kind: &ErrorKind) -> bool {
    matches!(
        kind,
        ErrorKind::PreprocessorError(PreprocessorError::NotSupported64BitLiteral)
    )
}

/// naga's follow-on error after a 64-bit literal: its suffix (`l`, `lf`, `ul`, …, or the `u`
/// of one) read as an unknown name.
fn is_literal_suffix_error(kind: &ErrorKind) -> bool {
    matches!(kind, ErrorKind::UnknownVariable(name)
        if LITERAL_64_SUFFIXES.contains(&name.trim()) || name.trim().eq_ignore_ascii_case("u"))
}

/// Where a 64-bit literal naga gives no span for is shown: at the first such literal, else at
/// `main` ([`Expanded::best_place`]).
fn first_literal_64(set: &ShaderSet, expanded: &Expanded) -> Location {
    let is_64_bit = |t: &str| {
        t.starts_with(|c: char| c.is_ascii_digit())
            && LITERAL_64_SUFFIXES.iter().any(|s| t.ends_with(s))
    };
    expanded
        .find_token(set, is_64_bit)
        .unwrap_or_else(|| expanded.best_place(set))
}

/// Where global `h` of a module naga's GLSL front end read from `expanded` is declared (its
/// span), or `main` when it has none (or there is no global).
pub fn declaration(
    set: &ShaderSet,
    expanded: &Expanded,
    module: &naga::Module,
    h: Option<naga::Handle<naga::GlobalVariable>>,
) -> Location {
    match h.and_then(|h| module.global_variables.get_span(h).to_range()) {
        Some(range) => expanded.locate(set, range),
        None => expanded.best_place(set),
    }
}

/// Some of naga's GLSL messages print an internal expression with `{:?}`
/// (`HirExpr { kind: Literal(F32(1.0)), meta: Span { .. } } cannot be in the left hand side`):
/// the expression is what the caret points at, so it is named as "this expression".
fn readable_glsl_message(message: &str) -> String {
    let Some(start) = message.find("HirExpr {") else {
        return message.to_string();
    };
    let mut depth = 0usize;
    let mut end = message.len();
    for (i, c) in message[start..].char_indices() {
        match c {
            '{' => depth += 1,
            '}' => {
                depth -= 1;
                if depth == 0 {
                    end = start + i + 1;
                    break;
                }
            }
            _ => {}
        }
    }
    let rest = readable_glsl_message(&message[end..]);
    format!("{}this expression{rest}", &message[..start])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn internal_expressions_in_glsl_messages_are_named_plainly() {
        let raw = "HirExpr { kind: Literal(F32(1.0)), meta: Span { start: 95, end: 98 } } cannot be in the left hand side";
        assert_eq!(
            readable_glsl_message(raw),
            "this expression cannot be in the left hand side"
        );
        assert_eq!(
            readable_glsl_message("Unknown field: df"),
            "Unknown field: df"
        );
    }
}
