//! Why a target's writer did not write or read back a shader, as values.

use std::fmt;

use crate::limits::{
    MAX_EMITTED_INDENTATION, MAX_SPIRV_READ_BACK_COST, MAX_SPIRV_READ_BACK_NESTING,
    WGSL_MAX_BRACE_NESTING,
};

/// Why a target cannot express a shader.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Unexpressible {
    /// naga's writer's words (a built-in or a function the target has none of).
    Naga(String),
    /// WGSL's limit of brace-enclosed levels, passed (`depth`, when measured).
    BraceLimit { depth: Option<usize> },
    /// naga's WGSL front end's recursion limit, passed by what its writer wrote.
    RecursionLimit,
    /// The indentation alone of the emitted text, past luz's bound.
    Indentation {
        statements: u64,
        depth: usize,
        bytes: u64,
    },
    /// A capability of naga's validator the target lacks, in naga's words.
    Capability { naga: String },
    /// A binding array, which naga's GLSL writer has none of.
    BindingArray,
    /// A buffer (`buffer`, as shown) whose layout naga's WGSL writer does not keep: the first
    /// difference, and whether it is a push-constant block.
    Layout {
        buffer: String,
        diff: WgslLayoutDifference,
        push: bool,
    },
}

/// The first place where the WGSL naga writes lays a buffer out otherwise than naga's module
/// of the shader: naga's value, and the WGSL's.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum WgslLayoutDifference {
    Offset {
        member: String,
        naga: u32,
        wgsl: u32,
    },
    Stride {
        path: String,
        naga: u32,
        wgsl: u32,
    },
    Size {
        path: String,
        naga: u32,
        wgsl: u32,
    },
}

/// Why naga did not read back its SPIR-V.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum SkippedReadBack {
    /// functions × (constants + globals).
    Cost { cost: u64 },
    Nesting {
        statements: u64,
        depth: u64,
        depth_sum: u64,
    },
}

impl fmt::Display for Unexpressible {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Unexpressible::Naga(naga) => f.write_str(naga),
            Unexpressible::BraceLimit { depth } => {
                write!(
                    f,
                    "WGSL allows at most {WGSL_MAX_BRACE_NESTING} levels of brace-enclosed statements in a function (a limit of its specification, which naga's WGSL front end enforces as it reads the WGSL back), and naga writes at least one level for each nested block: each `else if` arm, each `?:` (which it writes as an `if`), each loop, `switch` and `{{}}`"
                )?;
                match depth {
                    Some(d) => write!(
                        f,
                        ": this shader's statements nest {d} levels, in a function's braces"
                    ),
                    None => Ok(()),
                }
            }
            Unexpressible::RecursionLimit => f.write_str(
                "naga's WGSL front end cannot read back what its WGSL back end wrote: it stops at 200 levels of recursion, and the emitted WGSL nests one level of parentheses per operator of a long expression (a sum of more than about 200 terms, say)",
            ),
            Unexpressible::Indentation {
                statements,
                depth,
                bytes,
            } => write!(
                f,
                "naga's writer indents every nested block, and this shader's {statements} statements, nested up to {depth} levels, would be written with {} MiB of indentation alone, past luz's limit of {} MiB for an emitted text (a long `else if` or `?:` chain costs about n²/2 levels for n arms)",
                bytes >> 20,
                MAX_EMITTED_INDENTATION >> 20
            ),
            Unexpressible::Capability { naga } => {
                write!(f, "it needs a capability WGSL lacks: {naga}")
            }
            Unexpressible::BindingArray => f.write_str(
                "it declares an array of textures, samplers or buffers (a binding array), which naga's GLSL writer has none of",
            ),
            Unexpressible::Layout { buffer, diff, push } => {
                write!(
                    f,
                    "naga's WGSL writer does not keep the layout of {buffer}: {diff}"
                )?;
                if *push {
                    f.write_str(" (a push-constant block is std430 unless it says otherwise, and naga lays it out by std140: with the Khronos tools, `layout-mismatch` says which layout glslang gives it)")?;
                }
                Ok(())
            }
        }
    }
}

impl fmt::Display for WgslLayoutDifference {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        const IN_WGSL: &str = "in naga's module of the shader, but the WGSL naga writes has";
        match self {
            WgslLayoutDifference::Offset { member, naga, wgsl } => write!(
                f,
                "`{member}` is at offset {naga} {IN_WGSL} it at {wgsl} (WGSL lays out a struct by its members' own sizes and alignments)"
            ),
            WgslLayoutDifference::Stride { path, naga, wgsl } => write!(
                f,
                "`{path}` has a stride of {naga} {IN_WGSL} {wgsl} (WGSL has no stride attribute: an array's stride is its element's size rounded up to its alignment, and naga writes no padded element struct)"
            ),
            WgslLayoutDifference::Size { path, naga, wgsl } => {
                write!(f, "`{path}` is {naga} bytes {IN_WGSL} {wgsl}")
            }
        }
    }
}

impl fmt::Display for SkippedReadBack {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SkippedReadBack::Cost { cost } => write!(
                f,
                "its SPIR-V front end gives every function an expression for each module-scope constant and global, and this shader's functions × (constants + globals) are {cost}, past luz's limit of {MAX_SPIRV_READ_BACK_COST} (time and memory grow with that product: many functions with distinct constants)"
            ),
            SkippedReadBack::Nesting {
                statements,
                depth,
                depth_sum,
            } => write!(
                f,
                "its SPIR-V front end walks up the enclosing blocks for each value a nested block uses, and this shader's {statements} statements nest up to {depth} levels (a sum of depths of {depth_sum}, past luz's limit of {MAX_SPIRV_READ_BACK_NESTING}: a long `else if` or `?:` chain)"
            ),
        }
    }
}
