//! glslang, Khronos' reference front end, on an expanded source: linked in, or glslangValidator
//! with its SPIR-V read back from a scratch folder; its `ERROR:` lines parsed once for every
//! path.

use std::process::Command;

use luz_khronos::Rules;

use crate::code::Code;
use crate::diagnostic::{Cause, Diagnostic, Location};
use crate::message::Message;
use crate::source::scan;
use crate::source::{Expanded, ShaderSet, Stage};
use crate::target::VulkanEnv;
use crate::tool::khronos::{Tool, room};
use crate::tool::process::run_uncached;

/// glslangValidator's strict Vulkan rules, for the environment spirv-val checks against.
pub fn strict_vulkan(env: VulkanEnv) -> Rules {
    Rules::vulkan(env.name())
}

/// One glslang compile to SPIR-V: whether it succeeded, its output, and the SPIR-V (empty when
/// it wrote none).
pub struct GlslangSpirv {
    pub ok: bool,
    pub output: String,
    pub spirv: Vec<u8>,
}

/// glslang under `rules` on `input` (of `stage`) with its SPIR-V, through the
/// [tool cache](crate::tool::cache): linked in, a call; else glslangValidator writing its
/// SPIR-V into a scratch file, keyed on all of that but the scratch file's name.
pub fn compile_to_spirv(
    tool: &Tool,
    rules: Rules,
    stage: Stage,
    input: &str,
) -> std::io::Result<GlslangSpirv> {
    let args = rules.args();
    let identity = tool.identity();
    let mut parts: Vec<&[u8]> = vec![b"glslang -o".as_slice(), &identity];
    if let Tool::Binary(_) = tool {
        parts.push(crate::tool::cache::inherited());
    }
    parts.extend(args.iter().map(|a| a.as_bytes()));
    parts.extend([stage.extension().as_bytes(), input.as_bytes()]);
    let answer = crate::tool::cache::through(&parts, || match tool {
        Tool::Linked(_) => linked(stage, rules, input),
        Tool::Binary(path) => {
            let scratch = luz_io::Scratch::new("luz-glslang-", "out.spv")?;
            let mut c = Command::new(path);
            c.args(&args)
                .args(["--stdin", "-S", stage.extension(), "-o"])
                .arg(scratch.file());
            let (ok, output) = run_uncached(c, input.as_bytes())?;
            let data = if ok {
                std::fs::read(scratch.file())?
            } else {
                Vec::new()
            };
            Ok(crate::tool::cache::Answer { ok, output, data })
        }
    })?;
    Ok(GlslangSpirv {
        ok: answer.ok,
        output: answer.output,
        spirv: answer.data,
    })
}

/// The linked-in glslang on `input` under `rules`: its success, log and SPIR-V.
fn linked(stage: Stage, rules: Rules, input: &str) -> std::io::Result<crate::tool::cache::Answer> {
    let answer = luz_khronos::glslang(stage.extension(), rules, input, room())
        .map_err(std::io::Error::other)?;
    Ok(crate::tool::cache::Answer {
        ok: answer.ok,
        output: answer.log,
        data: answer.spirv,
    })
}

/// The expanded text with each `#line` directive made an empty line: glslang then reports the
/// lines of the expanded text (which luz maps back to the files) instead of the numbers and
/// source strings the directive sets. Every other line is as it was.
pub fn without_line_directives(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut in_block = false;
    for line in text.lines() {
        let code = scan::blank_comments(line, &mut in_block);
        if !matches!(scan::directive(&code), Some(("line", _))) {
            out.push_str(line);
        }
        out.push('\n');
    }
    out
}

/// glslang reports a line of the expanded source and no column: map the line back, and point
/// at the token it quotes (`'foo' : undeclared identifier`) when that is on the line.
pub fn glslang_location(
    set: &ShaderSet,
    expanded: &Expanded,
    line: u32,
    message: &str,
) -> Option<Location> {
    let range = expanded.line_range(line)?;
    let line_text = &expanded.text[range.clone()];
    let token = message
        .strip_prefix('\'')
        .and_then(|m| m.split_once('\''))
        .map(|(t, _)| t)
        .filter(|t| !t.is_empty());
    // `'' : numeric literal too big` names no token: the line's first number is the literal.
    let literal = || {
        message.contains("literal").then(|| {
            scan::tokens(line_text)
                .into_iter()
                .find(|(_, t)| t.starts_with(|c: char| c.is_ascii_digit()))
                .map(|(c, t)| (c, t.len()))
        })?
    };
    let found = token.and_then(|t| find_token(line_text, t).map(|c| (c, t.len())));
    let (col, len) = match found.or_else(literal) {
        Some(found) => found,
        None => {
            let indent = line_text.len() - line_text.trim_start().len();
            (indent, line_text.trim().len())
        }
    };
    Some(expanded.locate(set, range.start + col..range.start + col + len))
}

/// The byte offset of `token` in `line`: its first occurrence as a whole identifier (not
/// inside a longer one: `nope` is not found in `nope2`), else its first occurrence at all.
fn find_token(line: &str, token: &str) -> Option<usize> {
    let ident = |c: char| c.is_ascii_alphanumeric() || c == '_';
    let whole = line.match_indices(token).map(|(i, _)| i).find(|&i| {
        let joined_before = token.starts_with(ident) && line[..i].ends_with(ident);
        let joined_after = token.ends_with(ident) && line[i + token.len()..].starts_with(ident);
        !joined_before && !joined_after
    });
    whole.or_else(|| line.find(token))
}

/// One `ERROR:` line of glslangValidator: its words, where it points in the user's files, and
/// its cause when luz acts on it.
#[derive(Clone, Debug)]
pub struct GlslangError {
    /// glslang's message, without `ERROR: 0:12:`.
    pub message: String,
    pub location: Option<Location>,
    pub cause: Option<Cause>,
}

impl GlslangError {
    /// As a diagnostic of `code`: `glslangValidator: <its message>`.
    pub fn into_diagnostic(self, code: Code) -> Diagnostic {
        let mut d = Diagnostic::error(Message::Glslang {
            code,
            glslang: self.message,
        });
        d.location = self.location;
        d.cause = self.cause;
        d
    }
}

/// What luz acts on in an error glslang gives at a line: its OpenGL rules' refusal of what only
/// Vulkan GLSL has (`'push_constant' : only allowed when using GLSL for Vulkan`, `constant_id`
/// "only allowed when generating SPIR-V", `gl_VertexIndex` undeclared, `local_size_x_id`).
fn cause_of_placed_error(message: &str) -> Option<Cause> {
    // What Vulkan GLSL alone names, as glslang quotes it first (`'local_size_x_id' : there is
    // no such layout identifier…`).
    const VULKAN_NAMES: &[&str] = &[
        "push_constant",
        "constant_id",
        "local_size_x_id",
        "local_size_y_id",
        "local_size_z_id",
        "input_attachment_index",
        "set",
        "gl_VertexIndex",
        "gl_InstanceIndex",
        "subpassInput",
        "subpassInputMS",
    ];
    let quoted = message
        .strip_prefix('\'')
        .and_then(|m| m.split_once('\''))
        .map(|(name, _)| name);
    let vulkan_only = message.contains("only allowed when using GLSL for Vulkan")
        || message.contains("only allowed when generating SPIR-V")
        || quoted.is_some_and(|q| VULKAN_NAMES.contains(&q));
    vulkan_only.then_some(Cause::VulkanOnly)
}

/// What luz acts on in an error glslang gives without a line (`what: why`): its words are all
/// it gives, and this is the one place they are read.
fn cause_of_unplaced_error(what: &str, why: &str) -> Option<Cause> {
    if what == "#version" {
        Some(Cause::VersionDirective)
    } else if why.starts_with("Missing entry point") {
        Some(Cause::MissingEntryPoint)
    } else {
        None
    }
}

/// glslang's `ERROR:` lines as diagnostics of `code` (see [`parse_errors`]).
pub fn errors(set: &ShaderSet, expanded: &Expanded, code: Code, text: &str) -> Vec<Diagnostic> {
    parse_errors(set, expanded, text)
        .into_iter()
        .map(|e| e.into_diagnostic(code))
        .collect()
}

/// glslang's `ERROR:` lines, each at its line of the original file (`ERROR: 0:12: 'foo' :
/// undeclared identifier`, `ERROR: stdin:12: …`); an error without a line (`ERROR: #version:
/// …`) at the `#version` line.
pub fn parse_errors(set: &ShaderSet, expanded: &Expanded, text: &str) -> Vec<GlslangError> {
    let mut out = Vec::new();
    let terminated = text.contains("compilation terminated");
    let mut last = None;
    for line in text.lines() {
        let Some(rest) = line.strip_prefix("ERROR: ") else {
            continue;
        };
        let rest = rest.trim_end();
        if rest.contains("compilation terminated") {
            break;
        }
        if rest.ends_with("compilation errors.  No code generated.")
            || rest.ends_with("compilation errors. No code generated.")
        {
            continue;
        }
        let mut parts = rest.splitn(3, ':');
        let (first, second, third) = (parts.next(), parts.next(), parts.next());
        let numbered = second.and_then(|n| n.trim().parse::<u32>().ok());
        match (numbered, third) {
            (Some(line_no), Some(message)) => {
                let message = message.trim();
                // When glslang gives up inside an `#if`, it reports `missing #endif` at the
                // line it stopped on: an artefact of stopping, not of the shader.
                if terminated && message.ends_with("missing #endif") && last == Some(line_no) {
                    continue;
                }
                last = Some(line_no);
                out.push(GlslangError {
                    message: message.to_string(),
                    location: glslang_location(set, expanded, line_no, message),
                    cause: cause_of_placed_error(message),
                });
            }
            _ => {
                let (message, cause) = match (first, second) {
                    (Some(what), Some(why)) => (
                        format!("{}: {}", what.trim(), why.trim()),
                        cause_of_unplaced_error(what.trim(), why.trim()),
                    ),
                    _ => (rest.to_string(), None),
                };
                out.push(GlslangError {
                    message,
                    location: Some(expanded.version_line(set)),
                    cause,
                });
            }
        }
    }
    out
}

/// The errors, or when glslang failed without a line luz can read, its whole output as one.
pub fn or_whole(errors: Vec<Diagnostic>, code: Code, text: &str) -> Vec<Diagnostic> {
    if !errors.is_empty() {
        return errors;
    }
    vec![Diagnostic::error(Message::GlslangRejected {
        code,
        output: text.trim().to_string(),
    })]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::source::expand;

    #[test]
    fn glslang_errors_are_placed_on_the_original_lines() {
        let set = ShaderSet::from_files(
            "s",
            [
                (
                    "a.frag",
                    "#version 330 core\n#include \"b.glsl\"\nvoid main() {}\n",
                ),
                ("b.glsl", "uniform vec3 c;\nfloat x = c;\n"),
            ],
        );
        let e = expand(&set, "a.frag", &[("N".to_string(), "1".to_string())]).unwrap();
        // Line 4 of the expansion (after the define luz wrote) is line 2 of b.glsl.
        let text = "stdin\nERROR: 0:4: '=' :  cannot convert\nERROR: 0:4: '' : missing #endif \nERROR: 0:4: '' : compilation terminated \nERROR: 3 compilation errors.  No code generated.\n";
        let d = errors(&set, &e, Code::OpenglGlsl, text);
        assert_eq!(d.len(), 1, "{d:?}");
        assert_eq!(d[0].code(), Code::OpenglGlsl);
        assert_eq!(d[0].position().as_deref(), Some("s/b.glsl:2:9"));
        // An error without a line: at the `#version` line.
        let d = errors(
            &set,
            &e,
            Code::OpenglPath,
            "ERROR: #version: compilation for SPIR-V does not support the compatibility profile\n",
        );
        assert_eq!(
            d[0].message,
            Message::Glslang {
                code: Code::OpenglPath,
                glslang:
                    "#version: compilation for SPIR-V does not support the compatibility profile"
                        .to_string()
            }
        );
        assert_eq!(d[0].position().as_deref(), Some("s/a.frag:1:1"));
        assert_eq!(d[0].location.as_ref().unwrap().range, 0..17);
    }

    #[test]
    fn a_token_is_found_as_a_whole_identifier_not_inside_a_longer_one() {
        let line = "    float nope2 = 1.0; color = vec4(nope);";
        assert_eq!(find_token(line, "nope"), Some(36));
        assert_eq!(find_token(line, "nope2"), Some(10));
        // A token that is no identifier is found where it first is; one only inside a longer
        // identifier, there as before.
        assert_eq!(find_token(line, "="), Some(16));
        assert_eq!(find_token("nopex", "nope"), Some(0));
    }

    #[test]
    fn line_directives_are_blanked_for_glslang_and_nothing_else() {
        let text = "#version 450\n  #line 100 5\n/* #line 3 */ int a;\nint b;\n";
        assert_eq!(
            without_line_directives(text),
            "#version 450\n\n/* #line 3 */ int a;\nint b;\n"
        );
    }
}
