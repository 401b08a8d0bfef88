//! What a finding says, as a value: a [`Message`] holds the facts of the finding (the file,
//! the limit passed, the tool's own words) and is put into words only where it is shown
//! ([`std::fmt::Display`]: the text report, JSON lines and SARIF). Its [`Code`] follows from
//! it. Another tool's words (naga's, glslang's, spirv-val's) are data of their variant, as the
//! tool gave them.

use std::fmt;

use crate::code::Code;
use crate::target::{Target, VulkanEnv};

mod back;
mod source;
mod tool;

pub use back::{SkippedReadBack, Unexpressible, WgslLayoutDifference};
pub use source::{IncludeProblem, Limit, PragmaProblem};
pub use tool::{GlslangPath, LayoutDifference, PathLimit, Rewrite, SpirvOf, Unavailable, Unsplit};

/// What a finding says. Each variant is one kind of finding, with what it is about.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Message {
    /// A file whose name is not UTF-8 (`shown` escaped).
    FileNameNotUtf8 {
        shown: String,
    },
    /// A file whose bytes are not UTF-8 at `line`, `column`.
    NotUtf8 {
        file: String,
        byte: u8,
        line: u32,
        column: u32,
    },
    /// A control character other than tab and line ends.
    ControlCharacter {
        file: String,
        character: u32,
        line: u32,
        column: u32,
    },
    EmptyFile {
        file: String,
    },
    Include(IncludeProblem),
    /// The files of an include cycle, the first again last.
    IncludeCycle {
        chain: Vec<String>,
    },
    /// One of luz's bounds on a shader, passed.
    Limit(Limit),
    Pragma(PragmaProblem),
    /// naga's GLSL front end's error, in its words (internal expressions named plainly).
    NagaGlsl {
        naga: String,
    },
    /// A 64-bit literal, which naga's GLSL front end does not read.
    Literal64,
    /// A stage naga's GLSL front end was asked for and has none of (a bug of luz's).
    NoNagaFrontEnd {
        stage: String,
    },
    /// A stage naga has no IR for: not transpiled.
    NoNagaStage {
        stage: String,
    },
    /// An error glslang placed at a line, in its words, as a finding of `code`.
    Glslang {
        code: Code,
        glslang: String,
    },
    /// glslang's whole output, when it failed without a line luz can read.
    GlslangRejected {
        code: Code,
        output: String,
    },
    /// An OpenGL shader without `main`, as glslang's link step says.
    NoMain {
        glslang: String,
    },
    /// A shader a glslang path does not carry to naga.
    PathLimitation {
        path: GlslangPath,
        why: PathLimit,
    },
    /// A Khronos tool this run cannot have, as a finding of `code`.
    ToolUnavailable {
        code: Code,
        why: Unavailable,
    },
    /// A tool that could not be run, crashed or timed out.
    CannotRun {
        tool: String,
        why: String,
    },
    /// naga's validator's error: its message and its innermost cause.
    Validate {
        naga: String,
    },
    /// naga cannot give the specialization constants their default values.
    Overrides {
        naga: String,
    },
    /// A writer of naga's failed for a reason other than the target's.
    WriterFailed {
        target: Target,
        naga: String,
    },
    /// A target that cannot express the shader, and why.
    CannotExpress {
        target: Target,
        why: Unexpressible,
    },
    /// naga cannot parse the WGSL it emitted.
    WgslReparse {
        naga: String,
    },
    /// The WGSL naga emitted does not validate.
    WgslRevalidate {
        naga: String,
    },
    /// naga cannot parse the SPIR-V it emitted.
    SpirvReparse {
        naga: String,
    },
    /// The SPIR-V naga emitted does not validate in naga.
    SpirvRevalidate {
        naga: String,
    },
    /// The SPIR-V read-back, skipped for a bound.
    ReadBackSkipped(SkippedReadBack),
    /// The module's resources could not be reflected (a bug of luz's).
    Reflection {
        why: String,
    },
    /// spirv-val's rejection of a module, in its words.
    SpirvValRejects {
        vulkan: VulkanEnv,
        of: SpirvOf,
        output: String,
    },
    /// naga and glslang lay a block out differently (`block` named, or empty).
    LayoutMismatch {
        block: String,
        diff: LayoutDifference,
    },
    /// glslang's rejection of the GLSL naga wrote, in its words.
    GlslangRejectsGlslOut {
        output: String,
    },
    /// The thread compiling a permutation stopped without an answer.
    ThreadLost,
    /// naga panicked on a permutation.
    NagaPanicked {
        shader: String,
        permutation: String,
        what: String,
    },
    Snapshot(SnapshotProblem),
    /// A shader the Khronos tools (or the glslang path) accept that no target was written for:
    /// valid, not transpiled to `to` (to none named, when empty), and why.
    ValidNotTranspiled {
        to: Vec<Target>,
        why: Box<Unwritten>,
    },
}

/// A snapshot that does not match (`path` as shown).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum SnapshotProblem {
    Differs {
        case: String,
        path: String,
    },
    Missing {
        case: String,
        path: String,
        why: String,
    },
    Unreviewed {
        path: String,
    },
    Unreferenced {
        path: String,
    },
}

/// Why a valid shader was not transpiled.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Unwritten {
    /// What the finding says (a stage naga has none of, a glslang path's limitation).
    Said(Message),
    /// A part of naga refused it, in naga's words.
    Refused { part: NagaPart, naga: Message },
    /// Both of naga's ways in refused it: the glslang way's reasons, and naga's GLSL way's.
    BothWays {
        fallback: Vec<Message>,
        part: NagaPart,
        naga: Message,
    },
    /// A Khronos tool rejects what naga's writer wrote.
    Writer(Message),
}

/// The part of naga that refused a shader.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum NagaPart {
    GlslFrontEnd,
    Validator,
    Writer,
    ReadBack,
}

impl NagaPart {
    /// The part that made a finding of `code`, when naga made it.
    pub fn of(code: Code) -> Option<NagaPart> {
        Some(match code {
            Code::Glsl => NagaPart::GlslFrontEnd,
            Code::Validate => NagaPart::Validator,
            Code::WgslOut | Code::SpirvOut => NagaPart::Writer,
            Code::WgslReparse
            | Code::WgslRevalidate
            | Code::SpirvReparse
            | Code::SpirvRevalidate => NagaPart::ReadBack,
            _ => return None,
        })
    }
}

impl Message {
    /// The check that made the finding.
    pub fn code(&self) -> Code {
        match self {
            Message::FileNameNotUtf8 { .. } | Message::NotUtf8 { .. } => Code::NotUtf8,
            Message::ControlCharacter { .. } => Code::BadCharacter,
            Message::EmptyFile { .. } => Code::EmptyFile,
            Message::Include(_) => Code::Include,
            Message::IncludeCycle { .. } => Code::IncludeCycle,
            Message::Limit(_) => Code::Limit,
            Message::Pragma(_) => Code::Pragma,
            Message::NagaGlsl { .. } | Message::Literal64 => Code::Glsl,
            Message::NoNagaFrontEnd { .. }
            | Message::Reflection { .. }
            | Message::ThreadLost
            | Message::NagaPanicked { .. } => Code::Internal,
            Message::NoNagaStage { .. } => Code::NotTranspiled,
            Message::Glslang { code, .. }
            | Message::GlslangRejected { code, .. }
            | Message::ToolUnavailable { code, .. } => *code,
            Message::NoMain { .. } => Code::OpenglGlsl,
            Message::PathLimitation { path, .. } => match path {
                GlslangPath::OpenGl => Code::OpenglPath,
                GlslangPath::F16 => Code::F16Path,
                GlslangPath::Fallback => Code::NotTranspiled,
            },
            Message::CannotRun { .. } => Code::Tool,
            Message::Validate { .. } | Message::Overrides { .. } => Code::Validate,
            Message::WriterFailed { target, .. } => match target {
                Target::Wgsl => Code::WgslOut,
                Target::Spirv => Code::SpirvOut,
                Target::Glsl => Code::GlslOut,
            },
            Message::CannotExpress { .. } => Code::TargetUnsupported,
            Message::WgslReparse { .. } => Code::WgslReparse,
            Message::WgslRevalidate { .. } => Code::WgslRevalidate,
            Message::SpirvReparse { .. } => Code::SpirvReparse,
            Message::SpirvRevalidate { .. } => Code::SpirvRevalidate,
            Message::ReadBackSkipped(_) => Code::ReadBackSkipped,
            Message::SpirvValRejects { .. } => Code::SpirvVal,
            Message::LayoutMismatch { .. } => Code::LayoutMismatch,
            Message::GlslangRejectsGlslOut { .. } => Code::GlslangGlslOut,
            Message::Snapshot(_) => Code::Snapshot,
            Message::ValidNotTranspiled { why, .. } => match &**why {
                // A finding of a stage naga has none of keeps its own code.
                Unwritten::Said(m) => m.code(),
                _ => Code::NotTranspiled,
            },
        }
    }
}

impl fmt::Display for Message {
    // Long: one arm per kind of finding, each its words, as docs/validate.md lists the codes.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Message::FileNameNotUtf8 { shown } => write!(
                f,
                "the file name `{shown}` is not valid UTF-8: luz names every file in its reports, so it does not read this one; rename it"
            ),
            Message::NotUtf8 {
                file,
                byte,
                line,
                column,
            } => write!(
                f,
                "`{file}` is not valid UTF-8: byte 0x{byte:02x} at line {line}, column {column}; GLSL sources must be UTF-8 (or ASCII)"
            ),
            Message::ControlCharacter {
                file,
                character,
                line,
                column,
            } => write!(
                f,
                "`{file}` contains the control character U+{character:04X} at line {line}, column {column}: GLSL sources may hold no control characters but tab and line ends"
            ),
            Message::EmptyFile { file } => write!(
                f,
                "`{file}` is empty: a shader needs at least `#version 450` and a `main` function"
            ),
            Message::Include(p) => p.fmt(f),
            Message::IncludeCycle { chain } => write!(f, "include cycle: {}", chain.join(" → ")),
            Message::Limit(l) => l.fmt(f),
            Message::Pragma(p) => p.fmt(f),
            Message::NagaGlsl { naga } => f.write_str(naga),
            Message::Literal64 => f.write_str(
                "a 64-bit literal (`1ul`, `1.0lf`): naga's GLSL front end does not read them",
            ),
            Message::NoNagaFrontEnd { stage } => {
                write!(f, "naga's GLSL front end has no {stage} stage")
            }
            Message::NoNagaStage { stage } => write!(
                f,
                "naga has no {stage} stage: its GLSL front end reads vertex, fragment and compute shaders"
            ),
            Message::Glslang { glslang, .. } => write!(f, "glslang: {glslang}"),
            Message::GlslangRejected { output, .. } => {
                write!(f, "glslang rejected the shader:\n{}", output.trim())
            }
            Message::NoMain { glslang } => {
                write!(f, "the shader has no `main` function ({glslang})")
            }
            Message::PathLimitation { why, .. } => why.fmt(f),
            Message::ToolUnavailable { why, .. } => why.fmt(f),
            Message::CannotRun { tool, why } => write!(f, "cannot run {tool}: {why}"),
            Message::Validate { naga } => f.write_str(naga),
            Message::Overrides { naga } => write!(
                f,
                "naga cannot give the shader's specialization constants their default values: {naga}"
            ),
            Message::WriterFailed { target, naga } => {
                let name = match target {
                    Target::Wgsl => "WGSL",
                    Target::Spirv => "SPIR-V",
                    Target::Glsl => "GLSL",
                };
                write!(f, "naga's {name} back end failed: {naga}")
            }
            Message::CannotExpress { target, why } => {
                write!(f, "{} cannot express this shader: {why}", target.language())
            }
            Message::WgslReparse { naga } => {
                write!(f, "naga cannot read back the WGSL it emitted: {naga}")
            }
            Message::WgslRevalidate { naga } => {
                write!(f, "the emitted WGSL does not validate: {naga}")
            }
            Message::SpirvReparse { naga } => {
                write!(f, "naga cannot read back the SPIR-V it emitted: {naga}")
            }
            Message::SpirvRevalidate { naga } => {
                write!(f, "the emitted SPIR-V does not validate in naga: {naga}")
            }
            Message::ReadBackSkipped(why) => write!(
                f,
                "the SPIR-V of this shader was not read back by naga: {why}"
            ),
            Message::Reflection { why } => f.write_str(why),
            Message::SpirvValRejects { vulkan, of, output } => match of {
                SpirvOf::Glslang { stage } => write!(
                    f,
                    "spirv-val --target-env {vulkan} rejects the SPIR-V glslang compiled this {stage} shader to:\n{output}"
                ),
                SpirvOf::Naga => write!(
                    f,
                    "spirv-val --target-env {vulkan} rejects the SPIR-V naga emitted:\n{output}"
                ),
            },
            Message::LayoutMismatch { block, diff } => {
                let shown = if block.is_empty() {
                    "a buffer".to_string()
                } else {
                    format!("`{block}`")
                };
                write!(f, "naga and glslang lay out {shown} differently: {diff}")
            }
            Message::GlslangRejectsGlslOut { output } => write!(
                f,
                "glslang rejects the GLSL naga emitted (line numbers are the emitted text's):\n{}",
                output.trim()
            ),
            Message::ThreadLost => {
                f.write_str("internal error: the compiling thread stopped without an answer")
            }
            Message::NagaPanicked {
                shader,
                permutation,
                what,
            } => write!(
                f,
                "internal error: naga panicked on {shader} ({permutation}): {what}"
            ),
            Message::Snapshot(p) => p.fmt(f),
            Message::ValidNotTranspiled { to, why } => {
                f.write_str("valid, not transpiled")?;
                if !to.is_empty() {
                    let languages: Vec<&str> = to.iter().map(|t| t.language()).collect();
                    write!(f, " to {}", languages.join(", "))?;
                }
                write!(f, ": {why}")
            }
        }
    }
}

impl fmt::Display for SnapshotProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SnapshotProblem::Differs { case, path } => {
                write!(f, "{case} differs from its reviewed snapshot {path}")
            }
            SnapshotProblem::Missing { case, path, why } => {
                write!(f, "no reviewed snapshot for {case} ({path}: {why})")
            }
            SnapshotProblem::Unreviewed { path } => write!(
                f,
                "{path} is an unreviewed snapshot: accept it with `luz snapshot --accept` or `cargo insta review`, or delete it"
            ),
            SnapshotProblem::Unreferenced { path } => write!(
                f,
                "{path} is not referenced by any snapshotted permutation: delete it (`luz snapshot --accept` does)"
            ),
        }
    }
}

impl fmt::Display for Unwritten {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Unwritten::Said(m) => m.fmt(f),
            Unwritten::Refused { part, naga } => write!(f, "{part}: {naga}"),
            Unwritten::BothWays {
                fallback,
                part,
                naga,
            } => {
                let why: Vec<String> = fallback.iter().map(Message::to_string).collect();
                write!(f, "{} (and {part}: {naga})", why.join("; "))
            }
            Unwritten::Writer(m) => {
                write!(f, "naga's writer wrote what a Khronos tool rejects: {m}")
            }
        }
    }
}

impl fmt::Display for NagaPart {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            NagaPart::GlslFrontEnd => "naga's GLSL front end cannot read it",
            NagaPart::Validator => "naga's validator refuses the module it read",
            NagaPart::Writer => "a naga writer cannot write the module",
            NagaPart::ReadBack => "naga cannot read back what it wrote",
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_message_is_its_code_and_its_words_at_the_edge() {
        let limit = Message::Limit(Limit::Blocks { blocks: 7 });
        assert_eq!(limit.code(), Code::Limit);
        assert!(limit.to_string().starts_with("this shader has 7 blocks"));
        // A refusal of naga's, wrapped: its code is the wrapper's, its words the wrapped one's.
        let refused = Message::ValidNotTranspiled {
            to: vec![Target::Wgsl, Target::Spirv],
            why: Box::new(Unwritten::Refused {
                part: NagaPart::Validator,
                naga: Message::Validate {
                    naga: "Bad module".to_string(),
                },
            }),
        };
        assert_eq!(refused.code(), Code::NotTranspiled);
        assert_eq!(
            refused.to_string(),
            "valid, not transpiled to WGSL, SPIR-V: naga's validator refuses the module it read: Bad module"
        );
        // What a stage naga has none of says keeps its code.
        let said = Message::ValidNotTranspiled {
            to: Vec::new(),
            why: Box::new(Unwritten::Said(Message::Limit(Limit::Nesting))),
        };
        assert_eq!(said.code(), Code::Limit);
        assert!(
            said.to_string()
                .starts_with("valid, not transpiled: brackets")
        );
    }
}
