//! What the glslang paths and the Khronos tools report, as values: a tool this run cannot
//! have, a shader a glslang path does not carry, whose SPIR-V spirv-val rejected.

use std::fmt;

use crate::limits::MAX_SPIRV_READ_BACK_COST;

/// Why this run cannot have glslang or SPIRV-Tools.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Unavailable {
    /// `LUZ_KHRONOS` names neither form (`asked`, quoted).
    Form { asked: String },
    /// `LUZ_KHRONOS=library`, and the libraries are not linked in.
    NotLinked { why: &'static str },
    /// The binaries asked for, and no glslangValidator on PATH (`package` brings it).
    NoGlslangValidator { package: &'static str },
}

/// The ways from GLSL to a naga module through glslang's SPIR-V.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum GlslangPath {
    /// OpenGL GLSL.
    OpenGl,
    /// Vulkan GLSL with f16 arithmetic.
    F16,
    /// A shader naga's GLSL front end refused and the Khronos tools accept.
    Fallback,
}

/// Why luz cannot rewrite glslang's SPIR-V for naga's SPIR-V front end.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Rewrite {
    /// rspirv cannot load it, in rspirv's words.
    Load { rspirv: String },
    /// The combined image samplers cannot be split into a texture and a sampler.
    Split(Unsplit),
}

/// Why the split of combined image samplers does not take a shader's apart.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Unsplit {
    /// One declared inside a struct.
    InStruct,
    /// A whole array of them loaded.
    WholeArray,
    /// A part of one the split does not know.
    UnknownPart,
    /// One used by an instruction (`Op<op>`) the split does not rewrite.
    OtherUse { op: String },
    /// The sampler's binding would be past `u32`'s range.
    BindingOverflow,
}

/// A block that naga and glslang lay out differently: the first difference, `what` (an
/// offset, a stride, a size) of `path`.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct LayoutDifference {
    pub path: String,
    pub what: &'static str,
    pub naga: u32,
    pub glslang: u32,
}

/// Why a glslang path does not carry a shader to naga.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum PathLimit {
    /// luz's rewrites of glslang's SPIR-V for naga failed, and why.
    Rewrite(Rewrite),
    /// glslang's SPIR-V is past the bound of naga's SPIR-V front end.
    TooLarge { cost: u64 },
    /// naga's SPIR-V front end cannot read glslang's SPIR-V.
    NagaCannotRead { naga: String },
    /// naga's validator rejects the module read from glslang's SPIR-V.
    NagaRejects { naga: String },
    /// glslang's relaxed Vulkan rules refuse an OpenGL shader of `version` its OpenGL rules
    /// accept, in glslang's words (a line's message, or the whole output when `whole`).
    RelaxedVulkan {
        version: String,
        glslang: String,
        whole: bool,
    },
}

/// Whose SPIR-V spirv-val rejected.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum SpirvOf {
    /// glslang's, of a shader of `stage`.
    Glslang {
        stage: String,
    },
    Naga,
}

impl fmt::Display for Unavailable {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Unavailable::Form { asked } => write!(
                f,
                "LUZ_KHRONOS={asked}: say `library` (glslang and SPIRV-Tools linked in) or `binaries` (glslangValidator and spirv-val on PATH)"
            ),
            Unavailable::NotLinked { why } => write!(f, "LUZ_KHRONOS=library: {why}"),
            Unavailable::NoGlslangValidator { package } => write!(
                f,
                "glslangValidator is required for OpenGL GLSL (`#version 330 core` and the like), for Vulkan GLSL with f16 arithmetic and for the stages naga has none of (geometry, tessellation, mesh, ray tracing), and is not on PATH; install it with `apt-get install -y {package}` (Debian package `{package}`)"
            ),
        }
    }
}

impl std::error::Error for Unavailable {}

impl fmt::Display for Rewrite {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Rewrite::Load { rspirv } => write!(
                f,
                "luz cannot rewrite glslang's SPIR-V for naga's SPIR-V front end: rspirv cannot load it: {rspirv}"
            ),
            Rewrite::Split(why) => write!(
                f,
                "luz cannot split the combined image samplers (`sampler2D` and the like) of glslang's SPIR-V into the texture and sampler naga reads: {why}"
            ),
        }
    }
}

impl fmt::Display for Unsplit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Unsplit::InStruct => f.write_str(
                "it declares a combined image sampler inside a struct, which the split does not take apart",
            ),
            Unsplit::WholeArray => {
                f.write_str("it loads a whole array of combined image samplers")
            }
            Unsplit::UnknownPart => f.write_str(
                "it takes a part of a combined image sampler the split does not know",
            ),
            Unsplit::BindingOverflow => f.write_str("a binding number past u32's range"),
            Unsplit::OtherUse { op } => write!(
                f,
                "it uses a combined image sampler in an `Op{op}`, which the split does not take apart"
            ),
        }
    }
}

impl fmt::Display for LayoutDifference {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let LayoutDifference {
            path,
            what,
            naga,
            glslang,
        } = self;
        write!(
            f,
            "`{path}` has {what} {naga} in naga's SPIR-V, {glslang} in glslang's"
        )
    }
}

impl fmt::Display for PathLimit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PathLimit::Rewrite(why) => why.fmt(f),
            PathLimit::TooLarge { cost } => write!(
                f,
                "glslang's SPIR-V of this shader is too large for naga's SPIR-V front end, whose time and memory grow with functions × (module-scope constants + globals): {cost} here, past luz's limit of {MAX_SPIRV_READ_BACK_COST}"
            ),
            PathLimit::NagaCannotRead { naga } => write!(
                f,
                "naga's SPIR-V front end cannot read the SPIR-V glslang produced for this shader: {naga}"
            ),
            PathLimit::NagaRejects { naga } => write!(
                f,
                "naga's validator rejects the module naga read from glslang's SPIR-V: {naga}"
            ),
            PathLimit::RelaxedVulkan {
                version,
                glslang,
                whole,
            } => {
                write!(
                    f,
                    "glslang's relaxed Vulkan rules (-V -R) do not compile this {version} shader to SPIR-V: "
                )?;
                if *whole {
                    write!(f, "glslang rejected the shader:\n{}", glslang.trim())
                } else {
                    f.write_str(glslang)
                }
            }
        }
    }
}
