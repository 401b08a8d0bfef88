//! What the source layer finds, as values: an `#include` it cannot follow, a bound of luz's
//! passed, a `#pragma luz` it cannot read.

use std::fmt;

use crate::limits::{
    MAX_BLOCKS, MAX_BRACES, MAX_EXPANDED_BYTES, MAX_INCLUDES, MAX_MACRO_TOKENS, MAX_NESTING,
    MAX_OPERANDS,
};

/// What an `#include` cannot do.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum IncludeProblem {
    Malformed,
    /// `#include <file>` with no include folder given.
    NoIncludeFolders {
        written: String,
    },
    /// A path that leaves its root (`left`: the root as messages name it).
    Leaves {
        written: String,
        left: String,
        include_folders: bool,
    },
    NotFound {
        file: String,
        written: String,
    },
    /// A symbolic link out of the root.
    OutsideRoot {
        file: String,
        real: String,
        root: String,
    },
}

/// A bound of luz's on a shader, passed ([`crate::limits`]).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Limit {
    /// The expansion of `entry` passes its size or its number of includes.
    Expansion {
        entry: String,
    },
    Nesting,
    Operands,
    Braces,
    MacroTokens,
    /// The blocks of the module naga built.
    Blocks {
        blocks: u64,
    },
}

/// A `#pragma luz` line luz cannot read.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum PragmaProblem {
    /// `#pragma luz <words>`, not `targets(...)`.
    Unknown {
        words: String,
    },
    NoTarget,
    /// A target list that does not parse, and why.
    BadTargets {
        why: String,
    },
    Second,
}

impl fmt::Display for IncludeProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            IncludeProblem::Malformed => f.write_str(
                "malformed `#include`: expected `#include \"file\"` (a path in double quotes, relative to the including file, then to the include folders) or `#include <file>` (in the include folders)",
            ),
            IncludeProblem::NoIncludeFolders { written } => write!(
                f,
                "`#include {written}` looks in the include folders only, and none is given: name one with `-I DIR`"
            ),
            IncludeProblem::Leaves {
                written,
                left,
                include_folders,
            } => {
                let or_folders = if *include_folders {
                    " (or an include folder)"
                } else {
                    ""
                };
                write!(
                    f,
                    "`#include {written}` leaves {left}: includes must stay inside it{or_folders}"
                )
            }
            IncludeProblem::NotFound { file, written } => {
                write!(f, "cannot find `{file}` (included as {written})")
            }
            IncludeProblem::OutsideRoot { file, real, root } => write!(
                f,
                "`{file}` is a symbolic link to `{real}`, outside {root}: files must stay inside it"
            ),
        }
    }
}

impl fmt::Display for Limit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Limit::Expansion { entry } => write!(
                f,
                "the expansion of `{entry}` passes luz's limit of {} MiB or {MAX_INCLUDES} includes here: a file included again and again without a guard (`#ifndef`) repeats its text each time",
                MAX_EXPANDED_BYTES >> 20,
            ),
            Limit::Nesting => write!(
                f,
                "brackets nest deeper than luz's limit of {MAX_NESTING} levels here (naga's parser recurses once per level): split the expression"
            ),
            Limit::Operands => write!(
                f,
                "this statement passes luz's limit of {MAX_OPERANDS} operands here (naga recurses once per operand): split it into several"
            ),
            Limit::Braces => write!(
                f,
                "this shader opens more than luz's limit of {MAX_BRACES} braces here (naga holds several hundred bytes for each block): split it"
            ),
            Limit::MacroTokens => write!(
                f,
                "macro expansion adds more than luz's limit of {MAX_MACRO_TOKENS} tokens (beyond those written) by this line: a macro that uses another twice doubles with each level"
            ),
            Limit::Blocks { blocks } => write!(
                f,
                "this shader has {blocks} blocks (each `{{}}`, `if`, loop and `switch`), past luz's limit of {MAX_BLOCKS}: naga's writers hold several hundred bytes for each block"
            ),
        }
    }
}

impl fmt::Display for PragmaProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PragmaProblem::Unknown { words } => write!(
                f,
                "unknown `#pragma luz {words}`: the one luz reads is `#pragma luz targets(spirv, wgsl)` (any of spirv, wgsl, glsl, comma-separated)"
            ),
            PragmaProblem::NoTarget => f.write_str(
                "`#pragma luz targets()` names no target: name at least one of spirv, wgsl, glsl",
            ),
            PragmaProblem::BadTargets { why } => {
                write!(f, "in `#pragma luz targets(...)`: {why}")
            }
            PragmaProblem::Second => {
                f.write_str("a second `#pragma luz targets(...)`: a file names its targets once")
            }
        }
    }
}
