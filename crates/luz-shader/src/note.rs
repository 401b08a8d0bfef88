//! What is said beside a finding's message, as values: a [`Note`] is put into words where the
//! finding is shown, as its [`crate::message::Message`] is.

use std::fmt;

use crate::target::VulkanEnv;

/// One note of a finding.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Note {
    /// A fixed text of the finding's kind: a hint, or why luz holds the bound it does.
    Help(&'static str),
    /// One of the causes naga gives of its error, in its words.
    NagaCause(String),
    /// What of the module naga's error is at (`expression [5]`).
    NagaAt { what: String },
    /// Where a missing include was looked for.
    LookedFor { places: Vec<String> },
    /// The include chain of an expansion past its bound.
    IncludedAs { chain: Vec<String> },
    /// The include through which a file was read.
    IncludedFrom {
        file: String,
        line: u32,
        column: u32,
    },
    /// Which targets of the run cannot express the shader (`cannot`), and which can (`can`):
    /// none, when empty.
    OtherTargets {
        cannot: Vec<&'static str>,
        can: Vec<&'static str>,
    },
    /// A finding on a module read from glslang's SPIR-V, shown at the line that chose the
    /// path (`what`: `#version`, `#extension`).
    AtPathLine { what: String },
    /// What the Khronos tools say of a shader naga has no stage for.
    Accepted(Accepted),
    /// The Khronos tools' second opinion of a shader naga rejects.
    SecondOpinion(SecondOpinion),
}

/// The Khronos tools' acceptance of a shader naga does not read.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Accepted {
    /// glslang's OpenGL rules.
    OpenGl,
    /// glslang's Vulkan rules for `vulkan`, and spirv-val on its SPIR-V when it ran.
    Vulkan { vulkan: VulkanEnv, spirv_val: bool },
}

/// What glslang (and spirv-val on glslang's SPIR-V) say of a shader naga rejects.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum SecondOpinion {
    GlslangRejects,
    /// glslang accepts; spirv-val on its SPIR-V for `vulkan`: not run, accepts, or rejects in
    /// its words.
    GlslangAccepts {
        vulkan: VulkanEnv,
        spirv_val: Option<Result<(), String>>,
    },
}

impl From<&'static str> for Note {
    fn from(help: &'static str) -> Note {
        Note::Help(help)
    }
}

impl fmt::Display for Note {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Note::Help(text) => f.write_str(text),
            Note::NagaCause(cause) => f.write_str(cause),
            Note::NagaAt { what } => write!(f, "at {what}"),
            Note::LookedFor { places } => write!(f, "looked for it as {}", places.join(", ")),
            Note::IncludedAs { chain } => write!(f, "included as {}", chain.join(" → ")),
            Note::IncludedFrom { file, line, column } => {
                write!(f, "included from {file}:{line}:{column}")
            }
            Note::OtherTargets { can, .. } if can.is_empty() => {
                f.write_str("none of the targets of this run can express it")
            }
            Note::OtherTargets { cannot, can } => write!(
                f,
                "the shader may be valid for the other targets: if you do not target {}, validate with `--targets {}`",
                cannot.join(" or "),
                can.join(",")
            ),
            Note::AtPathLine { what } => write!(
                f,
                "shown at the {what} line: naga read this module from glslang's SPIR-V, which holds no positions in the GLSL"
            ),
            Note::Accepted(Accepted::OpenGl) => f.write_str("glslang's OpenGL rules accept it"),
            Note::Accepted(Accepted::Vulkan {
                vulkan,
                spirv_val: false,
            }) => write!(
                f,
                "glslang -V --target-env {vulkan} accepts it (spirv-val, not run, did not check its SPIR-V)"
            ),
            Note::Accepted(Accepted::Vulkan {
                vulkan,
                spirv_val: true,
            }) => write!(
                f,
                "glslang -V and spirv-val --target-env {vulkan} accept it"
            ),
            Note::SecondOpinion(opinion) => opinion.fmt(f),
        }
    }
}

impl fmt::Display for SecondOpinion {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        const LIMITATION: &str =
            "this may be a limitation of naga rather than an error in the shader";
        match self {
            SecondOpinion::GlslangRejects => f.write_str("glslang rejects it too"),
            SecondOpinion::GlslangAccepts {
                spirv_val: None, ..
            } => write!(
                f,
                "naga rejects; glslang accepts (spirv-val, not on PATH, was not run on its SPIR-V): {LIMITATION}"
            ),
            SecondOpinion::GlslangAccepts {
                vulkan,
                spirv_val: Some(Ok(())),
            } => write!(
                f,
                "naga rejects; glslang accepts and spirv-val --target-env {vulkan} accepts its SPIR-V: {LIMITATION}"
            ),
            SecondOpinion::GlslangAccepts {
                vulkan,
                spirv_val: Some(Err(message)),
            } => write!(
                f,
                "naga rejects; glslang accepts, but spirv-val --target-env {vulkan} rejects glslang's SPIR-V: {message}"
            ),
        }
    }
}
