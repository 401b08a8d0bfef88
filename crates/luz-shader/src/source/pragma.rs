//! `#pragma luz` lines: what a file says of itself to luz. The compilers ignore a `#pragma`
//! they do not know (naga, glslang), so these lines cost the shader nothing elsewhere.
//!
//! The one luz reads is `#pragma luz targets(spirv, wgsl)`: the targets the file is meant for.
//! They narrow the run's targets (`--targets`, all three by default) for this shader, as a
//! light count the file sets itself narrows the matrix: the file's choice. A shader that uses
//! what a target cannot express (f16, which naga cannot write as GLSL ES) says so once in the
//! file, instead of failing every run that checks every target. A target the run asks for and
//! the file leaves out is not written and not checked for that shader; the pragma is the
//! record of that.

use std::ops::Range;

use crate::diagnostic::Diagnostic;
use crate::message::{Message, PragmaProblem};
use crate::source::expanded::Expanded;
use crate::source::scan;
use crate::source::set::ShaderSet;
use crate::target::Targets;

/// What is wrong with a `#pragma luz` line, and the byte range of that line.
pub type PragmaError = (PragmaProblem, Range<usize>);

/// The targets of the file's `#pragma luz targets(...)` and the byte range of that line in
/// the expansion; `Ok(None)` when it has none. Every `#pragma luz` line outside comments is
/// read: one luz cannot read, or a second `targets`, is an error at its line.
pub fn file_targets(text: &str) -> Result<Option<(Targets, Range<usize>)>, PragmaError> {
    // A text that never says `pragma` has none: answered without blanking its comments.
    if !text.contains("pragma") {
        return Ok(None);
    }
    code_targets(&scan::code_text(text))
}

/// [`file_targets`] of a text's code ([`scan::code_text`]: comments blanked, byte for byte):
/// only the lines that say `pragma` are read.
pub fn code_targets(code: &str) -> Result<Option<(Targets, Range<usize>)>, PragmaError> {
    let mut found: Option<(Targets, Range<usize>)> = None;
    let mut past = 0;
    for (at, _) in code.match_indices("pragma") {
        if at < past {
            continue; // a line already read
        }
        let start = code[..at].rfind('\n').map_or(0, |i| i + 1);
        past = code[at..].find('\n').map_or(code.len(), |i| at + i);
        let line = &code[start..past];
        let indent = line.len() - line.trim_start().len();
        let range = start + indent..start + line.trim_end_matches('\r').len();
        let Some(("pragma", rest)) = scan::directive(line) else {
            continue;
        };
        let Some(luz) = rest.trim().strip_prefix("luz") else {
            continue;
        };
        if !luz.is_empty() && !luz.starts_with(char::is_whitespace) {
            continue; // `#pragma luzzy`: not ours
        }
        let targets = one_pragma(luz.trim()).map_err(|m| (m, range.clone()))?;
        if found.is_some() {
            return Err((PragmaProblem::Second, range));
        }
        found = Some((targets, range));
    }
    Ok(found)
}

/// The targets of one `#pragma luz` line's words after `luz`.
fn one_pragma(luz: &str) -> Result<Targets, PragmaProblem> {
    let Some(list) = luz
        .strip_prefix("targets")
        .map(str::trim_start)
        .and_then(|l| l.strip_prefix('('))
        .and_then(|l| l.trim_end().strip_suffix(')'))
    else {
        return Err(PragmaProblem::Unknown {
            words: luz.to_string(),
        });
    };
    if list.trim().is_empty() {
        return Err(PragmaProblem::NoTarget);
    }
    Targets::parse(list).map_err(|why| PragmaProblem::BadTargets { why })
}

/// The targets `requested` narrowed by the file's pragma: those to write and check, and those
/// whose capabilities the module is validated with. When the file names none of the requested
/// targets, the shader is still parsed and validated for the file's own (an error in it is
/// still found) and written for none.
pub fn narrowed_targets(
    set: &ShaderSet,
    expanded: &Expanded,
    requested: Targets,
) -> Result<(Targets, Targets), Box<Diagnostic>> {
    match code_targets(expanded.code()) {
        Ok(None) => Ok((requested, requested)),
        Ok(Some((file, _))) => {
            let both = requested.intersection(file);
            let validate_for = if both.is_empty() { file } else { both };
            Ok((both, validate_for))
        }
        Err((problem, range)) => Err(Box::new(
            Diagnostic::error(Message::Pragma(problem)).at(expanded.locate(set, range)),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::target::Target;

    fn targets(text: &str) -> Result<Option<(bool, bool, bool)>, PragmaProblem> {
        file_targets(text)
            .map(|o| {
                o.map(|(t, _)| {
                    (
                        t.contains(Target::Spirv),
                        t.contains(Target::Wgsl),
                        t.contains(Target::Glsl),
                    )
                })
            })
            .map_err(|(m, _)| m)
    }

    #[test]
    fn the_targets_pragma_is_read_outside_comments() {
        assert_eq!(
            targets("#version 450\n#pragma luz targets(spirv, wgsl)\n"),
            Ok(Some((true, true, false)))
        );
        assert_eq!(
            targets("  #  pragma   luz targets ( glsl )  \n"),
            Ok(Some((false, false, true)))
        );
        for text in [
            "#version 450\n",
            "// #pragma luz targets(spirv)\n",
            "/*\n#pragma luz targets(spirv)\n*/\n",
            "#pragma optimize(off)\n",
            "#pragma luzzy targets(spirv)\n",
        ] {
            assert_eq!(targets(text), Ok(None), "{text}");
        }
    }

    #[test]
    fn a_pragma_luz_cannot_read_is_an_error_at_its_line() {
        let text = "#version 450\n#pragma luz targets(spirv, hlsl)\n";
        let (problem, range) = file_targets(text).unwrap_err();
        let PragmaProblem::BadTargets { why } = &problem else {
            panic!("{problem:?}");
        };
        assert!(why.contains("unknown target `hlsl`"), "{why}");
        assert_eq!(&text[range], "#pragma luz targets(spirv, hlsl)");
        let fast = PragmaProblem::Unknown {
            words: "fast".to_string(),
        };
        assert_eq!(targets("#pragma luz fast\n"), Err(fast.clone()));
        assert!(fast.to_string().contains("unknown `#pragma luz fast`"));
        assert_eq!(
            targets("#pragma luz targets()\n"),
            Err(PragmaProblem::NoTarget)
        );
        // Every line is read: a later one luz cannot read, or a second `targets`, is an error.
        let text = "#pragma luz targets(spirv)\n#pragma luz fast\n";
        let (problem, range) = file_targets(text).unwrap_err();
        assert_eq!(problem, fast);
        assert_eq!(&text[range], "#pragma luz fast");
        let (problem, _) =
            file_targets("#pragma luz targets(spirv)\n#pragma luz targets(wgsl)\n").unwrap_err();
        assert_eq!(problem, PragmaProblem::Second);
        assert!(targets("#pragma luz targets(spirv\n").is_err());
    }
}
