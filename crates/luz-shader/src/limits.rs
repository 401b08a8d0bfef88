//! Every bound luz holds a shader to, in one place. Each keeps hostile or huge input from
//! costing more than a run can give (naga's parser recurses, its preprocessor has no bound, its
//! writers and SPIR-V reader grow faster than the input); what happens at each, and why it is
//! where it is, is docs/robustness.md. Lexical bounds are checked by [`crate::source::scan`]
//! before naga sees the text, the IR's by [`crate::nesting`] before any writer runs.

use std::time::Duration;

// ---- The source, before naga ----

/// The largest expanded source luz hands to naga, in bytes (includes resolved).
pub const MAX_EXPANDED_BYTES: usize = 4 << 20;

/// The most `#include` directives one expansion resolves (a file included twice by each of 30
/// levels of files would be 2^30).
pub const MAX_INCLUDES: usize = 10_000;

/// The deepest nesting of `(`, `[` and `{` luz hands to naga.
pub const MAX_NESTING: usize = 256;

/// The most operands of one expression luz hands to naga: between two `;`, `{` or `}` (naga's
/// parser and writers recurse once per operand).
pub const MAX_OPERANDS: usize = 200_000;

/// The most tokens macro expansion may add to one shader: what its macro uses expand to
/// beyond the tokens written, all uses together (a shader without macros adds none).
pub const MAX_MACRO_TOKENS: u64 = 1 << 20;

/// The most `{` a shader may open: each block of a function is one, and naga holds several
/// hundred bytes a block. The same bound as [`MAX_BLOCKS`], which also counts the `if`s and
/// loops written without braces; refused on the text, it costs a scan.
pub const MAX_BRACES: usize = MAX_BLOCKS as usize;

// ---- naga's IR, before a writer ----

/// The most blocks luz lets one permutation have: naga's writers hold several hundred bytes
/// for each, so past this a shader is refused with `limit` before any writer runs.
pub const MAX_BLOCKS: u64 = 100_000;

/// WGSL's limit on brace-enclosed statements nested in a function, which naga's WGSL front end
/// enforces when it reads the WGSL back ("Maximum nesting depth of brace-enclosed statements
/// in a function: 127", WGSL's implementation limits). naga writes a function's body in
/// braces and at least one more level for each nested block, so a module whose IR nests
/// deeper than this, the body's level counted, cannot come back from WGSL.
pub const WGSL_MAX_BRACE_NESTING: usize = 127;

/// The most indentation luz lets a text writer produce for one permutation (64 MiB): far past
/// any hand-written shader, well short of what exhausts a CI runner.
pub const MAX_EMITTED_INDENTATION: u64 = 64 << 20;

/// The largest [`crate::front::spirv::spirv_read_back_cost`] (functions × module-scope
/// constants and globals) of a module whose SPIR-V naga's SPIR-V front end reads. Beyond, the
/// read-back is skipped with a warning ([`crate::Code::ReadBackSkipped`]), spirv-val still
/// checks the SPIR-V, and a glslang path cannot carry the shader.
pub const MAX_SPIRV_READ_BACK_COST: u64 = 1_000_000;

/// The largest sum of statement depths ([`crate::nesting::Nesting::depth_sum`]) of a module
/// whose SPIR-V naga reads back. naga's SPIR-V front end walks up a block's ancestors for each
/// value used in a nested block (`Frontend::get_expr_handle`, `is_parent`), so its time grows
/// with statements × depth.
pub const MAX_SPIRV_READ_BACK_NESTING: u64 = 100_000_000;

// ---- The permutations ----

/// The largest light count a permutation rule spans (`lights = N`, `--max-lights N`): each kind
/// 0..=N and fog, (N + 1)³ × 2 permutations, 9,826 at 16.
pub const MAX_LIGHTS_AXIS: u32 = 16;

/// The longest value of a define (`-D`, a project's `defines`, an axis value), in bytes.
pub const MAX_DEFINE_BYTES: usize = 4096;

/// The most values one permutation axis may have (an integer range is its values).
pub const MAX_AXIS_VALUES: usize = 4096;

/// The most combinations of its own axes one shader may span, before skips (the light counts
/// multiply them again, up to [`MAX_LIGHTS_AXIS`]).
pub const MAX_AXIS_COMBINATIONS: u64 = 100_000;

// ---- The processes ----

/// The stack of the thread a permutation is compiled on. naga's parser, lowering and writers
/// recurse once per level of an expression; within [`MAX_NESTING`] and [`MAX_OPERANDS`] this
/// is room enough (docs/robustness.md). Only the pages used are committed.
pub const COMPILE_STACK_BYTES: usize = 1 << 30;

/// Permutations checked as one batch: compiled and checked in parallel, then glslangValidator
/// on their GLSL outputs in one process per core (its start-up is most of a run), before the
/// next batch. Only a batch's outcomes are held whole at once.
pub const CHECK_BATCH: usize = 64;

/// How long an external tool may run on one input before luz stops it: generous, so that a
/// tool that hangs cannot hang a run (`LUZ_TOOL_TIMEOUT_SECS` overrides it).
pub const TOOL_TIMEOUT: Duration = Duration::from_secs(60);

/// The stack a tool gets, in KiB: glslangValidator recurses once per operator, and at the
/// default 8 MiB it crashes (SIGSEGV) on a sum of 100,000 terms that it compiles with more.
pub const TOOL_STACK_KIB: u32 = 1 << 20;

// ---- The report ----

/// Lines longer than this many bytes are shown as a window of about this size around the
/// place a diagnostic points at (a 400 KB statement is not echoed whole into a terminal).
pub const SHOWN_LINE_BYTES: usize = 240;
