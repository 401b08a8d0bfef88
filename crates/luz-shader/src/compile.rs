//! The naga pipeline of one permutation: GLSL in, validate, WGSL and SPIR-V out, and both read
//! back and validated again; GLSL ES out (what wgpu's GL backend runs), checked by
//! glslangValidator (`external`).

use std::ops::Range;
use std::panic::{AssertUnwindSafe, catch_unwind};

use naga::valid::{Capabilities, ModuleInfo, ValidationFlags, Validator};

use crate::code::Code;
use crate::diagnostic::{Diagnostic, Location, SourceDb};
use crate::permutation::Permutation;
use crate::reflect::Reflection;
use crate::source::{Expanded, ShaderSet, Stage, expand};

/// One permutation, compiled and checked by naga end to end.
#[derive(Debug)]
pub struct Compiled {
    pub permutation: Permutation,
    pub stage: Stage,
    /// The expanded GLSL (includes resolved, defines written after `#version`).
    pub expanded: Expanded,
    /// The module naga built from the GLSL: what the render crate hands to wgpu.
    pub module: naga::Module,
    pub info: ModuleInfo,
    /// The WGSL, when WGSL is a target.
    pub wgsl: Option<String>,
    /// The SPIR-V, when SPIR-V is a target.
    pub spirv: Option<Vec<u32>>,
    /// naga's GLSL ES ([`GLSL_VERSION`]), when GLSL is a target.
    pub glsl: Option<String>,
    pub reflection: Reflection,
    /// The targets that cannot express the shader ([`Code::TargetUnsupported`]; the shader is
    /// valid, and the other target's output was still produced and checked), and the warning of
    /// a read-back skipped for the module's size ([`Code::ReadBackSkipped`]).
    pub unsupported: Vec<Diagnostic>,
}

/// What a shader is validated for: SPIR-V (Vulkan) and WGSL, both by default
/// (`--targets spirv,wgsl`). The validator allows what the targets can express
/// ([`Targets::capabilities`]); each target's output is read back and validated with its own
/// capabilities, and a target that cannot express a shader is reported as exactly that
/// ([`Code::TargetUnsupported`]), not as an invalid shader.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Targets {
    pub spirv: bool,
    pub wgsl: bool,
    /// GLSL ES [`GLSL_VERSION`] for wgpu's GL backend.
    pub glsl: bool,
}

impl Default for Targets {
    fn default() -> Targets {
        Targets {
            spirv: true,
            wgsl: true,
            glsl: true,
        }
    }
}

/// The GLSL naga writes for the `glsl` target: GLSL ES 3.20, what wgpu's GL backend writes on
/// this machine's llvmpipe (it takes the version the driver's `GL_SHADING_LANGUAGE_VERSION`
/// reports; through EGL wgpu opens an OpenGL ES context).
pub const GLSL_VERSION: naga::back::glsl::Version = naga::back::glsl::Version::Embedded {
    version: 320,
    is_webgl: false,
};

/// What GLSL ES 3.20 can express beyond naga's defaults: sample shading and cube-map arrays
/// (core in ES 3.20). Not f64, f16, 64- or 16-bit integers, push constants (naga writes them as
/// a uniform), clip distances or dual-source blending.
pub const GLSL_CAPABILITIES: Capabilities =
    Capabilities::MULTISAMPLED_SHADING.union(Capabilities::CUBE_ARRAY_TEXTURES);

/// What SPIR-V for Vulkan can express beyond naga's defaults (each a Vulkan feature or
/// extension that spirv-val and glslangValidator accept): push constants, f64, f16, 64- and
/// 16-bit integers, clip and cull distances, multiview, primitive index, early depth test,
/// dual-source blending.
pub const SPIRV_CAPABILITIES: Capabilities = Capabilities::MULTISAMPLED_SHADING
    .union(Capabilities::CUBE_ARRAY_TEXTURES)
    .union(Capabilities::IMMEDIATES)
    .union(Capabilities::FLOAT64)
    .union(Capabilities::SHADER_FLOAT16)
    .union(Capabilities::SHADER_INT64)
    .union(Capabilities::SHADER_INT16)
    .union(Capabilities::CLIP_DISTANCES)
    .union(Capabilities::CULL_DISTANCE)
    .union(Capabilities::MULTIVIEW)
    .union(Capabilities::PRIMITIVE_INDEX)
    .union(Capabilities::EARLY_DEPTH_TEST)
    .union(Capabilities::DUAL_SOURCE_BLENDING);

/// What WGSL (with the extensions wgpu implements) can express beyond naga's defaults:
/// push constants (`var<immediate>`), f16 (`enable f16`), clip distances, dual-source
/// blending, primitive index. Not f64, nor 64-bit integers.
pub const WGSL_CAPABILITIES: Capabilities = Capabilities::MULTISAMPLED_SHADING
    .union(Capabilities::CUBE_ARRAY_TEXTURES)
    .union(Capabilities::IMMEDIATES)
    .union(Capabilities::SHADER_FLOAT16)
    .union(Capabilities::CLIP_DISTANCES)
    .union(Capabilities::DUAL_SOURCE_BLENDING)
    .union(Capabilities::PRIMITIVE_INDEX);

impl Targets {
    /// `spirv`, `wgsl` or both, comma-separated.
    pub fn parse(list: &str) -> Result<Targets, String> {
        let mut t = Targets {
            spirv: false,
            wgsl: false,
            glsl: false,
        };
        for name in list.split(',').map(str::trim) {
            match name {
                "spirv" => t.spirv = true,
                "wgsl" => t.wgsl = true,
                "glsl" => t.glsl = true,
                other => {
                    return Err(format!(
                        "unknown target `{other}`: the targets are `spirv`, `wgsl` and `glsl` (comma-separated)"
                    ));
                }
            }
        }
        Ok(t)
    }

    /// The names of the targets, in `--targets` spelling.
    pub fn names(self) -> Vec<&'static str> {
        [
            (self.spirv, "spirv"),
            (self.wgsl, "wgsl"),
            (self.glsl, "glsl"),
        ]
        .into_iter()
        .filter_map(|(on, name)| on.then_some(name))
        .collect()
    }

    /// The validator's capabilities: those of any target (each output is then held to its own
    /// target's on read-back).
    pub fn capabilities(self) -> Capabilities {
        let mut c = Capabilities::default();
        if self.spirv {
            c |= SPIRV_CAPABILITIES;
        }
        if self.wgsl {
            c |= WGSL_CAPABILITIES;
        }
        if self.glsl {
            c |= GLSL_CAPABILITIES;
        }
        c
    }
}

/// Why a permutation did not compile: its diagnostics, and any generated text they point into.
#[derive(Debug, Default)]
pub struct Failure {
    pub diagnostics: Vec<Diagnostic>,
    pub sources: SourceDb,
    /// The expanded source, when expansion got that far (for `--emit`).
    pub expanded: Option<Box<Expanded>>,
}

impl Failure {
    fn many(diagnostics: Vec<Diagnostic>) -> Failure {
        Failure {
            diagnostics,
            ..Failure::default()
        }
    }
}

/// The SPIR-V writer's options: fixed (not dependent on the build profile) so that the output,
/// and its snapshots, are the same in debug and release builds.
pub fn spirv_options() -> naga::back::spv::Options<'static> {
    use naga::back::spv::WriterFlags;
    naga::back::spv::Options {
        lang_version: (1, 0),
        flags: WriterFlags::ADJUST_COORDINATE_SPACE
            | WriterFlags::LABEL_VARYINGS
            | WriterFlags::CLAMP_FRAG_DEPTH
            | WriterFlags::DEBUG,
        // Descriptor set and binding are the GLSL `layout(set, binding)` as written.
        fake_missing_bindings: true,
        ..Default::default()
    }
}

/// The SPIR-V front end's options for reading back what naga emitted: as written (no flip of
/// the coordinate space), capabilities not checked (spirv-val checks them).
pub fn spirv_in_options() -> naga::front::spv::Options {
    naga::front::spv::Options {
        adjust_coordinate_space: false,
        // Which capabilities a module may declare is spirv-val's to judge; naga's front end
        // knows fewer than the back end writes (StorageInputOutput16 for f16).
        strict_capabilities: false,
        block_ctx_dump_prefix: None,
    }
}

fn validator(capabilities: Capabilities) -> Validator {
    Validator::new(ValidationFlags::all(), capabilities)
}

/// The stack of the thread a permutation is compiled on. naga's parser, lowering and writers
/// recurse once per level of an expression; within luz's bounds (`scan::MAX_NESTING`,
/// `scan::MAX_OPERANDS`) this is room enough, measured in docs/robustness.md. Only the pages
/// used are committed.
pub const COMPILE_STACK_BYTES: usize = 1 << 30;

/// Compiles one permutation, on a thread with a stack of [`COMPILE_STACK_BYTES`]. A panic
/// inside naga is caught and reported as an internal error that names the shader and
/// permutation.
pub fn compile(
    set: &ShaderSet,
    stage: Stage,
    permutation: &Permutation,
) -> Result<Compiled, Failure> {
    compile_for_targets(set, stage, permutation, Targets::default())
}

/// [`compile`] for chosen targets.
pub fn compile_for_targets(
    set: &ShaderSet,
    stage: Stage,
    permutation: &Permutation,
    targets: Targets,
) -> Result<Compiled, Failure> {
    std::thread::scope(|scope| {
        let spawned = std::thread::Builder::new()
            .name("luz-compile".to_string())
            .stack_size(COMPILE_STACK_BYTES)
            .spawn_scoped(scope, || compile_here(set, stage, permutation, targets));
        match spawned {
            Ok(handle) => handle.join().unwrap_or_else(|_| {
                Err(Failure::many(vec![Diagnostic::error(
                    Code::Internal,
                    "internal error: the compiling thread stopped without an answer",
                )]))
            }),
            // No thread to be had (the system's limit): on this one.
            Err(_) => compile_here(set, stage, permutation, targets),
        }
    })
}

/// [`compile`] on the current thread.
fn compile_here(
    set: &ShaderSet,
    stage: Stage,
    permutation: &Permutation,
    targets: Targets,
) -> Result<Compiled, Failure> {
    let tag = |mut f: Failure| {
        f.diagnostics = f
            .diagnostics
            .into_iter()
            .map(|d| d.in_permutation(&permutation.shader, &permutation.name, &permutation.defines))
            .collect();
        f
    };
    guarded(set, permutation, || {
        compile_unguarded(set, stage, permutation, targets)
    })
    .map_err(tag)
}

/// Runs `work`, turning a panic into an internal-error failure for `permutation`.
pub fn guarded<T>(
    set: &ShaderSet,
    permutation: &Permutation,
    work: impl FnOnce() -> Result<T, Failure>,
) -> Result<T, Failure> {
    match catch_unwind(AssertUnwindSafe(work)) {
        Ok(result) => result,
        Err(payload) => {
            let what = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "(no message)".to_string());
            Err(Failure::many(vec![
                Diagnostic::error(
                    Code::Internal,
                    format!(
                        "internal error: naga panicked on {} ({}): {what}",
                        set.display_path(&permutation.shader),
                        permutation.name
                    ),
                )
                .with_note("this is a bug in naga or in luz, not in the shader: please report it with the expanded source (`--emit DIR`)"),
            ]))
        }
    }
}

/// The pipeline, stage by stage: expand, GLSL in, validate, reflect, WGSL out and read back,
/// SPIR-V out and read back. Each stage's failure carries the expanded source (for `--emit`).
fn compile_unguarded(
    set: &ShaderSet,
    stage: Stage,
    permutation: &Permutation,
    targets: Targets,
) -> Result<Compiled, Failure> {
    let expanded = expand(set, &permutation.shader, &permutation.defines)
        .map_err(|d| Failure::many(vec![*d]))?;
    let with_source = |mut f: Failure| {
        f.expanded = Some(Box::new(expanded.clone()));
        f
    };
    expanded
        .check_bounds(set)
        .map_err(|d| with_source(Failure::many(vec![*d])))?;
    // The file's `#pragma luz targets(...)` narrows the run's targets.
    let (targets, validate_for) = crate::pragma::narrowed_targets(set, &expanded, targets)
        .map_err(|d| with_source(Failure::many(vec![*d])))?;
    let front = crate::glslang_front::FrontEnd::of(&expanded);
    let module = match front {
        Some(crate::glslang_front::FrontEnd::OpenGl) => {
            crate::opengl::front_end(set, stage, &expanded)
        }
        Some(crate::glslang_front::FrontEnd::Half) => {
            crate::glslang_front::half_front_end(set, stage, &expanded)
        }
        None => parse_glsl(set, stage, &expanded),
    }
    .map_err(with_source)?;
    let info = validate_module(set, &expanded, &module, validate_for.capabilities())
        .map_err(|f| match front {
            // A module read from glslang's SPIR-V has no GLSL positions: its spans would be
            // mapped into the text as if they were (onto a comment, say).
            Some(front) => Failure::many(
                f.diagnostics
                    .into_iter()
                    .map(|d| crate::glslang_front::at_path_line(set, &expanded, front, d))
                    .collect(),
            ),
            None => f,
        })
        .map_err(with_source)?;
    let reflection = Reflection::of(&module)
        .map_err(|e| with_source(Failure::many(vec![Diagnostic::error(Code::Internal, e)])))?;

    let mut unsupported = Vec::new();
    // The targets that cannot express the shader, for the notes that say which are left.
    let mut unexpressible: Vec<&str> = Vec::new();
    // How deeply the module nests: naga's text writers indent each level.
    let nesting = crate::nesting::of(&module);
    if nesting.blocks > crate::nesting::MAX_BLOCKS {
        let d = Diagnostic::error(
            Code::Limit,
            format!(
                "this shader has {} blocks (each `{{}}`, `if`, loop and `switch`), past luz's limit of {}: naga's writers hold several hundred bytes for each block",
                nesting.blocks,
                crate::nesting::MAX_BLOCKS
            ),
        )
        .at(expanded.best_place(set));
        return Err(with_source(Failure::many(vec![d])));
    }
    // Where a global is declared in the user's file: its span on naga's GLSL path; the module
    // of a glslang path holds SPIR-V spans, so there it is the line that chose the path.
    let place_global = |h: naga::Handle<naga::GlobalVariable>, d: Diagnostic| match front {
        None => d.at(declaration(set, &expanded, &module, Some(h))),
        Some(front) => crate::glslang_front::at_path_line(set, &expanded, front, d),
    };
    let wgsl = if targets.wgsl {
        let before = unsupported.len();
        let wgsl_name = format!(
            "{} [{}].wgsl (emitted)",
            set.display_path(&permutation.shader),
            permutation.name
        );
        let wgsl = if let Some(why) = too_nested_for_wgsl(&nesting) {
            unsupported.push(cannot_express("WGSL", &why));
            None
        } else if let Some(why) = too_much_text(&nesting) {
            unsupported.push(cannot_express("WGSL", &why));
            None
        } else {
            let checked = write_wgsl(&module, &info).and_then(|wgsl| {
                read_back_wgsl(&wgsl_name, &wgsl, &module, &place_global).map(|()| wgsl)
            });
            match checked {
                Ok(wgsl) => Some(wgsl),
                Err(f)
                    if f.diagnostics
                        .iter()
                        .any(|d| d.message.contains("internal WGSL front end error")) =>
                {
                    unsupported.push(cannot_express(
                        "WGSL",
                        "naga's WGSL front end cannot read back what its WGSL back end wrote: it stops at 200 levels of recursion, and the emitted WGSL nests one level of parentheses per operator of a long expression (a sum of more than about 200 terms, say)",
                    ));
                    None
                }
                Err(f)
                    if f.diagnostics
                        .iter()
                        .any(|d| d.message.contains("brace nesting limit reached")) =>
                {
                    unsupported.push(cannot_express("WGSL", &wgsl_brace_limit(None)));
                    None
                }
                Err(f) => expressible(f, &mut unsupported).map_err(with_source)?,
            }
        };
        if unsupported.len() > before {
            unexpressible.push("wgsl");
        }
        wgsl
    } else {
        None
    };

    let spirv = if targets.spirv {
        let spirv = write_spirv(stage, &module, &info).map_err(with_source)?;
        match spirv_for_read_back(&spirv) {
            Ok(_) if nesting.depth_sum > MAX_SPIRV_READ_BACK_NESTING => {
                unsupported.push(read_back_skipped_for_nesting(&nesting))
            }
            Ok(words) => read_back_spirv(&words).map_err(with_source)?,
            Err(cost) => unsupported.push(read_back_skipped(cost)),
        }
        Some(spirv)
    } else {
        None
    };

    let glsl = if targets.glsl {
        let before = unsupported.len();
        let glsl = if let Some(why) = too_much_text(&nesting) {
            unsupported.push(cannot_express("GLSL", &why));
            None
        } else {
            match write_glsl(stage, &module, &info) {
                Ok(glsl) => Some(glsl),
                Err(f) => expressible(f, &mut unsupported).map_err(with_source)?,
            }
        };
        if unsupported.len() > before {
            unexpressible.push("glsl");
        }
        glsl
    } else {
        None
    };
    // Each target that cannot express the shader says which of the run's targets are left.
    let left: Vec<&str> = [
        ("spirv", targets.spirv),
        ("wgsl", targets.wgsl),
        ("glsl", targets.glsl),
    ]
    .into_iter()
    .filter(|&(t, asked)| asked && !unexpressible.contains(&t))
    .map(|(t, _)| t)
    .collect();
    for d in unsupported
        .iter_mut()
        .filter(|d| d.code == Code::TargetUnsupported)
    {
        // A place in the user's file, at least its `main` (issue 9, item 7): a built-in the
        // target lacks where the shader first names it.
        if d.location.is_none() {
            let builtin = d
                .message
                .split("Unsupported builtin value: ")
                .nth(1)
                .map(|b| format!("gl_{}", b.trim()));
            let named = builtin.and_then(|b| expanded.find_token(set, |t| t == b));
            d.location = Some(named.unwrap_or_else(|| expanded.best_place(set)));
        }
        d.notes.push(if left.is_empty() {
            "none of the targets of this run can express it".to_string()
        } else {
            format!(
                "the shader may be valid for the other targets: if you do not target {}, validate with `--targets {}`",
                unexpressible.join(" or "),
                left.join(",")
            )
        });
    }

    Ok(Compiled {
        permutation: permutation.clone(),
        stage,
        expanded,
        module,
        info,
        wgsl,
        spirv,
        glsl,
        reflection,
        unsupported,
    })
}

/// Front end: naga's GLSL parser on the expanded source; each error at its place in the
/// original file.
fn parse_glsl(set: &ShaderSet, stage: Stage, expanded: &Expanded) -> Result<naga::Module, Failure> {
    let mut frontend = naga::front::glsl::Frontend::default();
    frontend
        .parse(
            &naga::front::glsl::Options::from(stage.naga()),
            &expanded.naga_text(),
        )
        .map_err(|errors| {
            let mut out: Vec<Diagnostic> = errors
                .errors
                .iter()
                .map(|e| {
                    let d =
                        Diagnostic::error(Code::Glsl, readable_glsl_message(&e.kind.to_string()));
                    match e.meta.to_range() {
                        Some(range) => d.at(expanded.locate(set, range)),
                        None => place_without_span(set, expanded, d),
                    }
                })
                .collect();
            // naga's preprocessor refuses a 64-bit literal and its parser then reads the
            // suffix as a name ("Unknown variable: lf"): one error, not two.
            if out
                .iter()
                .any(|d| d.message.starts_with("a 64-bit literal"))
            {
                out.retain(|d| !is_literal_suffix_error(&d.message));
            }
            Failure::many(out)
        })
}

/// The suffixes of 64-bit literals (`1ul`, `1.0lf`), which naga's preprocessor refuses.
const LITERAL_64_SUFFIXES: [&str; 8] = ["l", "L", "lf", "LF", "ul", "UL", "uL", "Ul"];

/// naga's follow-on error after a 64-bit literal: its suffix (`l`, `lf`, `ul`, …, or the `u`
/// of one) read as an unknown name.
fn is_literal_suffix_error(message: &str) -> bool {
    message
        .strip_prefix("Unknown variable: ")
        .map(str::trim)
        .is_some_and(|name| LITERAL_64_SUFFIXES.contains(&name) || name.eq_ignore_ascii_case("u"))
}

/// A front-end error naga gives no span: a 64-bit literal (which naga's preprocessor refuses)
/// is shown at the first such literal, anything else at `main` ([`Expanded::best_place`]).
fn place_without_span(set: &ShaderSet, expanded: &Expanded, mut d: Diagnostic) -> Diagnostic {
    if d.message.contains("64BitLiteral") {
        d.message = "a 64-bit literal (`1ul`, `1.0lf`): naga's GLSL front end does not read them"
            .to_string();
        let is_64_bit = |t: &str| {
            t.starts_with(|c: char| c.is_ascii_digit())
                && LITERAL_64_SUFFIXES.iter().any(|s| t.ends_with(s))
        };
        if let Some(location) = expanded.find_token(set, is_64_bit) {
            return d.at(location);
        }
    }
    d.at(expanded.best_place(set))
}

/// Validation: naga's validator, all flags, on the module the front end built.
fn validate_module(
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
    let mut d = Diagnostic::error(Code::Validate, message);
    let ranges: Vec<Range<usize>> = spans.iter().map(|(r, _)| r.clone()).collect();
    if let Some(primary) = primary_span(&ranges) {
        let (range, label) = spans.remove(primary);
        d = d.at(locate(range));
        d = d.with_note(format!("at {}", readable_label(&label)));
    }
    for (range, label) in spans {
        d = d.with_label(locate(range), readable_label(&label));
    }
    for cause in causes.iter().rev().skip(1) {
        d = d.with_note(cause.clone());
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

/// Back end: the module as WGSL.
/// A writer's failure that only says its target cannot express the shader: kept in
/// `unsupported` (reported as `target-unsupported`, the other targets still checked), and no
/// output for that target. Any other failure is the permutation's.
fn expressible<T>(f: Failure, unsupported: &mut Vec<Diagnostic>) -> Result<Option<T>, Failure> {
    if f.diagnostics
        .iter()
        .all(|d| d.code == Code::TargetUnsupported)
    {
        unsupported.extend(f.diagnostics);
        Ok(None)
    } else {
        Err(f)
    }
}

fn write_wgsl(module: &naga::Module, info: &ModuleInfo) -> Result<String, Failure> {
    use naga::back::wgsl::Error;
    naga::back::wgsl::write_string(module, info, naga::back::wgsl::WriterFlags::empty()).map_err(
        |e| {
            Failure::many(vec![match e {
                Error::Unsupported { .. } | Error::UnsupportedRelationalFunction(_) => {
                    cannot_express("WGSL", &e.to_string())
                }
                _ => Diagnostic::error(Code::WgslOut, format!("naga's WGSL back end failed: {e}")),
            }])
        },
    )
}

/// What naga's SPIR-V front end costs on a module, in expression slots: before it reads a
/// function's body it gives the function one expression for every module-scope constant and
/// global variable (`Frontend::make_expression_storage` in naga 30's `front/spv/mod.rs`), and
/// the validator then checks them all, so the time and memory of a read-back grow with
/// functions × (constants + globals), not with the size of the code. naga's SPIR-V writer adds
/// one `OpConstantNull` per local variable, so 5,000 functions of one distinct constant and one
/// local each cost 50 million slots (21 s and 5 GB, docs/robustness.md), 25 million with the
/// nulls merged ([`merge_null_constants`]); 5,000 functions that share their constant, 25
/// million, and 35,000 with the nulls merged.
///
/// Counted from the SPIR-V's words: `OpFunction`, and module-scope `OpConstant*`,
/// `OpSpecConstant*`, `OpConstantNull`, `OpUndef` and `OpVariable` (what naga's front end
/// registers as constants and globals).
pub fn spirv_read_back_cost(spirv: &[u32]) -> u64 {
    use rspirv::spirv::Op;
    let (mut functions, mut module_scope, mut in_function) = (0u64, 0u64, false);
    let mut i = 5; // the header
    while i < spirv.len() {
        let word = spirv[i];
        let count = (word >> 16) as usize;
        match Op::from_u32(word & 0xffff) {
            Some(Op::Function) => {
                functions += 1;
                in_function = true;
            }
            Some(Op::FunctionEnd) => in_function = false,
            Some(
                Op::Constant
                | Op::ConstantTrue
                | Op::ConstantFalse
                | Op::ConstantComposite
                | Op::ConstantNull
                | Op::Undef
                | Op::SpecConstant
                | Op::SpecConstantTrue
                | Op::SpecConstantFalse
                | Op::SpecConstantComposite
                | Op::Variable,
            ) if !in_function => module_scope += 1,
            _ => {}
        }
        i += count.max(1);
    }
    functions.saturating_mul(module_scope)
}

/// The SPIR-V naga's front end reads back: the emitted words when their
/// [`spirv_read_back_cost`] is within [`MAX_SPIRV_READ_BACK_COST`]; past it, the same module
/// with its duplicate `OpConstantNull`s merged ([`merge_null_constants`]) if that brings it
/// within; else the cost, and the read-back is skipped.
pub fn spirv_for_read_back(spirv: &[u32]) -> Result<std::borrow::Cow<'_, [u32]>, u64> {
    let cost = spirv_read_back_cost(spirv);
    if cost <= MAX_SPIRV_READ_BACK_COST {
        return Ok(std::borrow::Cow::Borrowed(spirv));
    }
    let merged = merge_null_constants(spirv).ok_or(cost)?;
    let merged_cost = spirv_read_back_cost(&merged);
    if merged_cost <= MAX_SPIRV_READ_BACK_COST {
        Ok(std::borrow::Cow::Owned(merged))
    } else {
        Err(merged_cost)
    }
}

/// `spirv` with each `OpConstantNull` of a type that already has one removed and its uses
/// pointed at the first: the same values, so the same module to a reader. naga's SPIR-V writer
/// writes a fresh `OpConstantNull` as the initializer of every local variable (naga 30's
/// `back/spv/writer.rs`, `write_constant_null`), so a module of many functions has as many
/// module-scope constants as locals, which its front end then repeats in every function.
/// `None` when rspirv cannot load the module (the read-back will say why).
pub fn merge_null_constants(spirv: &[u32]) -> Option<Vec<u32>> {
    use rspirv::binary::Assemble;
    use rspirv::dr::Operand;
    use rspirv::spirv::Op;
    use std::collections::HashMap;
    let mut module = rspirv::dr::load_words(spirv).ok()?;
    let mut first: HashMap<u32, u32> = HashMap::new();
    let mut alias: HashMap<u32, u32> = HashMap::new();
    module.types_global_values.retain(|inst| {
        let (Op::ConstantNull, Some(ty), Some(id)) =
            (inst.class.opcode, inst.result_type, inst.result_id)
        else {
            return true;
        };
        match first.get(&ty) {
            Some(&kept) => {
                alias.insert(id, kept);
                false
            }
            None => {
                first.insert(ty, id);
                true
            }
        }
    });
    if alias.is_empty() {
        return Some(spirv.to_vec());
    }
    for inst in module.all_inst_iter_mut() {
        for operand in &mut inst.operands {
            if let Operand::IdRef(id) = operand
                && let Some(&kept) = alias.get(id)
            {
                *id = kept;
            }
        }
    }
    Some(module.assemble())
}

/// The largest [`spirv_read_back_cost`] of a module whose SPIR-V naga reads back: near this
/// cost (995 functions of a distinct constant each, nulls merged; 700, not merged)
/// `validate --targets spirv` peaks at 120–123 MB, 3× glslangValidator's 41 MB on the same
/// files (docs/robustness.md). Beyond, the read-back
/// is skipped with a warning ([`Code::ReadBackSkipped`]); spirv-val still checks the SPIR-V.
pub const MAX_SPIRV_READ_BACK_COST: u64 = 1_000_000;

/// The warning of a SPIR-V read-back skipped for the size of the module.
fn read_back_skipped(cost: u64) -> Diagnostic {
    skipped_read_back(format!(
        "its SPIR-V front end gives every function an expression for each module-scope constant and global, and this shader's functions × (constants + globals) are {cost}, past luz's limit of {MAX_SPIRV_READ_BACK_COST} (time and memory grow with that product: many functions with distinct constants)"
    ))
}

/// The `read-back-skipped` warning, saying `why`.
fn skipped_read_back(why: String) -> Diagnostic {
    let mut d = Diagnostic::error(
        Code::ReadBackSkipped,
        format!("the SPIR-V of this shader was not read back by naga: {why}"),
    )
    .with_note("spirv-val still checks the SPIR-V (when it runs: --external auto or require)");
    d.severity = crate::diagnostic::Severity::Warning;
    d
}

/// The largest sum of statement depths ([`crate::nesting::Nesting::depth_sum`]) of a module
/// whose SPIR-V naga reads back. naga's SPIR-V front end walks up a block's ancestors for each
/// value used in a nested block (`Frontend::get_expr_handle`, `is_parent`), so its time grows
/// with statements × depth: a chain of 20,000 `?:` (1.2 × 10^9) spent 77% of its 3.5 s there.
/// At this bound the read-back takes about 0.2 s (docs/robustness.md).
pub const MAX_SPIRV_READ_BACK_NESTING: u64 = 100_000_000;

/// The warning of a SPIR-V read-back skipped for the nesting of the module.
fn read_back_skipped_for_nesting(nesting: &crate::nesting::Nesting) -> Diagnostic {
    skipped_read_back(format!(
        "its SPIR-V front end walks up the enclosing blocks for each value a nested block uses, and this shader's {} statements nest up to {} levels (a sum of depths of {}, past luz's limit of {MAX_SPIRV_READ_BACK_NESTING}: a long `else if` or `?:` chain)",
        nesting.statements, nesting.max_depth, nesting.depth_sum
    ))
}

/// A target that cannot express a shader (not an invalid shader).
fn cannot_express(target: &str, why: &str) -> Diagnostic {
    Diagnostic::error(
        Code::TargetUnsupported,
        format!("{target} cannot express this shader: {why}"),
    )
}

/// WGSL's brace limit, passed by a shader that nests `depth` levels (when measured).
fn wgsl_brace_limit(depth: Option<usize>) -> String {
    let nests = depth.map_or(String::new(), |d| {
        format!(": this shader's statements nest {d} levels, in a function's braces")
    });
    format!(
        "WGSL allows at most {} levels of brace-enclosed statements in a function (a limit of its specification, which naga's WGSL front end enforces as it reads the WGSL back), and naga writes at least one level for each nested block: each `else if` arm, each `?:` (which it writes as an `if`), each loop, `switch` and `{{}}`{nests}",
        crate::nesting::WGSL_MAX_BRACE_NESTING
    )
}

/// Why WGSL cannot take a module nested past its brace limit, if it is.
fn too_nested_for_wgsl(nesting: &crate::nesting::Nesting) -> Option<String> {
    (nesting.max_depth + 1 > crate::nesting::WGSL_MAX_BRACE_NESTING)
        .then(|| wgsl_brace_limit(Some(nesting.max_depth + 1)))
}

/// Why a text target is not written for a module whose indentation alone is past
/// [`crate::nesting::MAX_EMITTED_INDENTATION`], if it is.
fn too_much_text(nesting: &crate::nesting::Nesting) -> Option<String> {
    let bytes = nesting.indentation_bytes();
    (bytes > crate::nesting::MAX_EMITTED_INDENTATION).then(|| {
        format!(
            "naga's writer indents every nested block, and this shader's {} statements, nested up to {} levels, would be written with {} MiB of indentation alone, past luz's limit of {} MiB for an emitted text (a long `else if` or `?:` chain costs about n²/2 levels for n arms)",
            nesting.statements,
            nesting.max_depth,
            bytes >> 20,
            crate::nesting::MAX_EMITTED_INDENTATION >> 20
        )
    })
}

/// Where global `h` of a module naga's GLSL front end read from `expanded` is declared (its
/// span), or `main` when it has none (or there is no global).
pub(crate) fn declaration(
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

/// Read-back: the emitted WGSL through naga's WGSL front end and the validator again. Its
/// diagnostics point into the emitted text, which the failure carries as `name`. A buffer whose
/// layout the WGSL does not keep ([`lost_layouts`]) is [`Code::TargetUnsupported`], placed by
/// `place` at the buffer's declaration in `original`, the module that was written.
fn read_back_wgsl(
    name: &str,
    wgsl: &str,
    original: &naga::Module,
    place: &dyn Fn(naga::Handle<naga::GlobalVariable>, Diagnostic) -> Diagnostic,
) -> Result<(), Failure> {
    let with_text = |d: Diagnostic| {
        let mut f = Failure::many(vec![d]);
        f.sources.insert(name, wgsl);
        f
    };
    let reparsed = naga::front::wgsl::parse_str(wgsl).map_err(|e| {
        let mut d = Diagnostic::error(
            Code::WgslReparse,
            format!("naga cannot read back the WGSL it emitted: {}", e.message()),
        );
        for (span, label) in e.labels() {
            if let Some(range) = span.to_range() {
                d = d.with_label(locate_in(name, wgsl, range), label.to_string());
            }
        }
        with_text(d)
    })?;
    // Every buffer whose layout the WGSL changed, before the validator stops at the first one
    // WGSL's rules refuse (and one they allow is a silent change of the layout).
    let lost = lost_layouts(original, &reparsed);
    if !lost.is_empty() {
        return Err(Failure::many(
            lost.into_iter()
                .map(|(h, why)| place(h, cannot_express("WGSL", &why)))
                .collect(),
        ));
    }
    validator(WGSL_CAPABILITIES)
        .validate(&reparsed)
        .map(drop)
        .map_err(|e| {
            // Valid with every capability: it is what WGSL lacks, not a broken round trip.
            if validator(Capabilities::all()).validate(&reparsed).is_ok() {
                let cause = error_chain(e.as_inner())
                    .pop()
                    .unwrap_or_else(|| e.as_inner().to_string());
                return Failure::many(vec![cannot_express(
                    "WGSL",
                    &format!("it needs a capability WGSL lacks: {cause}"),
                )]);
            }
            // The cause, not only naga's outermost "Global variable [2] 'u' is invalid".
            let mut message = e.as_inner().to_string();
            if let Some(cause) = error_chain(e.as_inner()).pop() {
                message = format!("{message}: {cause}");
            }
            let mut d = Diagnostic::error(
                Code::WgslRevalidate,
                format!("the emitted WGSL does not validate: {message}"),
            )
            .with_note(
                "the module validated before it was written as WGSL, with the same layouts: a bug in naga's WGSL round trip, or a rule of WGSL its writer does not meet",
            );
            if let Some(range) = first_span(e.spans().map(|(s, _)| s.to_range())) {
                d = d.at(locate_in(name, wgsl, range));
            }
            with_text(d)
        })
}

/// The buffers (uniform, storage, push-constant globals) of `original` whose layout `written`,
/// the module read back from its WGSL, does not keep, each with the first difference. naga's
/// WGSL writer writes an array as `array<T, N>` (WGSL has no stride attribute) and a struct by
/// its members, so a stride or offset the GLSL gave otherwise (std140's 16 for a `float` array)
/// comes back as WGSL's own: in a uniform block WGSL's rules then refuse it, in a storage
/// buffer they allow it, and the WGSL reads other bytes than the shader does.
pub fn lost_layouts(
    original: &naga::Module,
    written: &naga::Module,
) -> Vec<(naga::Handle<naga::GlobalVariable>, String)> {
    use naga::AddressSpace as Space;
    let (mut lo, mut lw) = (
        naga::proc::Layouter::default(),
        naga::proc::Layouter::default(),
    );
    if lo.update(original.to_ctx()).is_err() || lw.update(written.to_ctx()).is_err() {
        return Vec::new();
    }
    let is_buffer =
        |s: Space| matches!(s, Space::Uniform | Space::Storage { .. } | Space::Immediate);
    let same_space = |a: Space, b: Space| std::mem::discriminant(&a) == std::mem::discriminant(&b);
    let mut out = Vec::new();
    for (h, g) in original.global_variables.iter() {
        if !is_buffer(g.space) {
            continue;
        }
        let Some((_, w)) = written
            .global_variables
            .iter()
            .find(|(_, w)| same_space(w.space, g.space) && w.binding == g.binding)
        else {
            continue;
        };
        // naga names a global after its instance, else its block; glslang's SPIR-V may name
        // neither (OpenGL's loose uniforms: an empty name).
        let named = |n: &Option<String>| n.clone().filter(|n| !n.is_empty());
        let (instance, block) = (named(&g.name), named(&original.types[g.ty].name));
        let shown = match (&instance, &block) {
            (Some(n), _) => format!("`{n}`"),
            (None, Some(block)) => format!("the block `{block}`"),
            (None, None) => "the buffer".to_string(),
        };
        let root = instance.or(block).unwrap_or_else(|| "buffer".to_string());
        let sides = Sides {
            original,
            written,
            lo: &lo,
            lw: &lw,
        };
        if let Some(diff) = sides.first_difference(g.ty, w.ty, &root) {
            // naga lays a push-constant block out by std140, where Vulkan GLSL's default is
            // std430: then it is naga's module that differs from the shader, not the WGSL.
            let push = if matches!(g.space, Space::Immediate) {
                " (a push-constant block is std430 unless it says otherwise, and naga lays it out by std140: with the Khronos tools, `layout-mismatch` says which layout glslangValidator gives it)"
            } else {
                ""
            };
            out.push((
                h,
                format!("naga's WGSL writer does not keep the layout of {shown}: {diff}{push}"),
            ));
        }
    }
    out
}

/// The two modules of [`lost_layouts`] and their layouts.
struct Sides<'a> {
    original: &'a naga::Module,
    written: &'a naga::Module,
    lo: &'a naga::proc::Layouter,
    lw: &'a naga::proc::Layouter,
}

impl Sides<'_> {
    /// The first place where type `a` of the original and `b` of the written module are laid
    /// out differently, named by `path` (`weights.w`). Iterative over arrays, recursive over
    /// struct members (a block's nesting is bounded by the source's bracket bound).
    fn first_difference(
        &self,
        a: naga::Handle<naga::Type>,
        b: naga::Handle<naga::Type>,
        path: &str,
    ) -> Option<String> {
        use naga::TypeInner as T;
        const IN_WGSL: &str = "in naga's module of the shader, but the WGSL naga writes has";
        match (&self.original.types[a].inner, &self.written.types[b].inner) {
            (T::Struct { members: ma, .. }, T::Struct { members: mb, .. })
                if ma.len() == mb.len() =>
            {
                for (x, y) in ma.iter().zip(mb) {
                    let member = format!("{path}.{}", x.name.as_deref().unwrap_or("?"));
                    if x.offset != y.offset {
                        return Some(format!(
                            "`{member}` is at offset {} {IN_WGSL} it at {} (WGSL lays out a struct by its members' own sizes and alignments)",
                            x.offset, y.offset
                        ));
                    }
                    if let Some(d) = self.first_difference(x.ty, y.ty, &member) {
                        return Some(d);
                    }
                }
            }
            (
                T::Array {
                    base: ba,
                    stride: sa,
                    ..
                },
                T::Array {
                    base: bb,
                    stride: sb,
                    ..
                },
            ) => {
                if sa != sb {
                    return Some(format!(
                        "`{path}` has a stride of {sa} {IN_WGSL} {sb} (WGSL has no stride attribute: an array's stride is its element's size rounded up to its alignment, and naga writes no padded element struct)"
                    ));
                }
                if let Some(d) = self.first_difference(*ba, *bb, &format!("{path}[]")) {
                    return Some(d);
                }
            }
            _ => {}
        }
        let (x, y) = (self.lo[a].size, self.lw[b].size);
        (x != y).then(|| format!("`{path}` is {x} bytes {IN_WGSL} {y}"))
    }
}

/// The first span that has a range (where a re-validation error is shown).
fn first_span(spans: impl IntoIterator<Item = Option<Range<usize>>>) -> Option<Range<usize>> {
    spans.into_iter().flatten().next()
}

/// Back end: the module as SPIR-V, with [`spirv_options`], for the stage's `main`.
fn write_spirv(
    stage: Stage,
    module: &naga::Module,
    info: &ModuleInfo,
) -> Result<Vec<u32>, Failure> {
    let pipeline = naga::back::spv::PipelineOptions {
        shader_stage: stage.naga(),
        entry_point: "main".to_string(),
    };
    naga::back::spv::write_vec(module, info, &spirv_options(), Some(&pipeline)).map_err(|e| {
        Failure::many(vec![Diagnostic::error(
            Code::SpirvOut,
            format!("naga's SPIR-V back end failed: {e}"),
        )])
    })
}

/// Back end: the module as GLSL ES [`GLSL_VERSION`] for the stage's `main`, with the writer
/// flags wgpu's GL backend sets (clip space adjusted to GL's, the point size written). naga's
/// GLSL front end reads only Vulkan GLSL, so there is no read-back: glslangValidator checks
/// the text (`external`).
fn write_glsl(stage: Stage, module: &naga::Module, info: &ModuleInfo) -> Result<String, Failure> {
    use naga::back::glsl::{Error, Options, PipelineOptions, Writer, WriterFlags};
    let options = Options {
        version: GLSL_VERSION,
        writer_flags: WriterFlags::ADJUST_COORDINATE_SPACE | WriterFlags::FORCE_POINT_SIZE,
        ..Options::default()
    };
    let pipeline = PipelineOptions {
        shader_stage: stage.naga(),
        entry_point: "main".to_string(),
        multiview: None,
    };
    let mut out = String::new();
    let policies = naga::proc::BoundsCheckPolicies::default();
    Writer::new(&mut out, module, info, &options, &pipeline, policies)
        .and_then(|mut w| w.write().map(drop))
        .map_err(|e| {
            Failure::many(vec![match e {
                Error::MissingFeatures(_)
                | Error::UnsupportedScalar(_)
                | Error::MultipleImmediateData
                | Error::ImageMultipleSamplers
                | Error::FirstSamplingNotSupported
                | Error::UnsupportedExternal(_) => cannot_express("GLSL", &e.to_string()),
                _ => Diagnostic::error(Code::GlslOut, format!("naga's GLSL back end failed: {e}")),
            }])
        })?;
    Ok(out)
}

/// Read-back: the emitted SPIR-V through naga's SPIR-V front end and the validator again.
fn read_back_spirv(spirv: &[u32]) -> Result<(), Failure> {
    let bytes: Vec<u8> = spirv.iter().flat_map(|w| w.to_le_bytes()).collect();
    let reparsed = naga::front::spv::parse_u8_slice(&bytes, &spirv_in_options()).map_err(|e| {
        Failure::many(vec![Diagnostic::error(
            Code::SpirvReparse,
            format!("naga cannot read back the SPIR-V it emitted: {e}"),
        )])
    })?;
    validator(SPIRV_CAPABILITIES)
        .validate(&reparsed)
        .map(drop)
        .map_err(|e| {
            Failure::many(vec![Diagnostic::error(
                Code::SpirvRevalidate,
                format!(
                    "the emitted SPIR-V does not validate in naga: {}",
                    e.as_inner()
                ),
            )])
        })
}

/// A location in a generated text (1-based line and column from a byte range).
pub fn locate_in(name: &str, text: &str, range: Range<usize>) -> Location {
    let start = range.start.min(text.len());
    let before = &text[..start];
    let line = before.matches('\n').count() as u32 + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = text[line_start..start].chars().count() as u32 + 1;
    Location::new(name, line, column, start..range.end.max(start))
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

/// naga labels spans with IR names (`naga::ir::Expression [5]`): shorten them to `expression [5]`.
fn readable_label(label: &str) -> String {
    let short = label.strip_prefix("naga::ir::").unwrap_or(label);
    let mut chars = short.chars();
    match chars.next() {
        Some(c) => c.to_lowercase().chain(chars).collect(),
        None => String::new(),
    }
}

fn error_chain(e: &dyn std::error::Error) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = e.source();
    while let Some(c) = cur {
        out.push(c.to_string());
        cur = c.source();
    }
    out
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

    #[test]
    fn the_first_span_with_a_range_is_taken() {
        assert_eq!(first_span([None, Some(3..4), Some(1..2)]), Some(3..4));
        assert_eq!(first_span([None, None]), None);
    }

    #[test]
    fn locations_in_generated_text_count_lines_and_characters() {
        let text = "fn a() {}\n// é é\nlet x = 1;\n";
        let at = |s: &str| text.find(s).unwrap();
        let l = locate_in("out.wgsl", text, at("x")..at("x") + 1);
        assert_eq!((l.file.as_str(), l.line, l.column), ("out.wgsl", 3, 5));
        // Columns are characters, not bytes.
        let second = text.rfind('é').unwrap();
        let l = locate_in("out.wgsl", text, second..second + 2);
        assert_eq!((l.line, l.column, l.range), (2, 6, second..second + 2));
        // Past the end: clamped to the end of the text.
        let l = locate_in("out.wgsl", text, 1000..1001);
        assert_eq!((l.line, l.column, l.range), (4, 1, text.len()..1001));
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
        assert_eq!(d.code, Code::Validate);
        assert_eq!(
            d.message,
            "Function 'main' is invalid: The type of [5] doesn't match"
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
        assert_eq!(d.notes, ["at expression [5]", "Expression [7] is invalid"]);
    }

    #[test]
    fn a_validation_error_without_spans_has_no_location() {
        let d = validation_diagnostic(&Chain("Bad module", None), Vec::new(), |r| {
            Location::new("a.frag", 1, 1, r)
        });
        assert_eq!(d.message, "Bad module");
        assert!(d.location.is_none() && d.labels.is_empty() && d.notes.is_empty());
    }

    #[test]
    fn a_panic_becomes_an_internal_error_naming_the_shader_and_permutation() {
        let set = ShaderSet::from_files("s", [("a.frag", "#version 450\n")]);
        let permutation = Permutation::default_for("a.frag");
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(|_| {}));
        let result: Result<(), Failure> =
            guarded(&set, &permutation, || panic!("index out of bounds"));
        std::panic::set_hook(previous);
        let failure = result.unwrap_err();
        assert_eq!(failure.diagnostics.len(), 1);
        let d = &failure.diagnostics[0];
        assert_eq!(d.code, "internal");
        assert!(d.message.contains("s/a.frag (default)"), "{}", d.message);
        assert!(d.message.contains("index out of bounds"), "{}", d.message);
    }

    /// `n` functions of one local each (naga spills the parameter), all using the constant
    /// 2.0, called from `main`.
    fn many_functions(n: usize) -> ShaderSet {
        let mut text = String::from("#version 450\nlayout(location = 0) out vec4 c;\n");
        for i in 0..n {
            text.push_str(&format!("float f{i}(float x) {{ return x * 2.0; }}\n"));
        }
        text.push_str("void main() {\n    float x = 1.0;\n");
        for i in 0..n {
            text.push_str(&format!("    x += f{i}(x);\n"));
        }
        text.push_str("    c = vec4(x);\n}\n");
        ShaderSet::from_files("s", [("m.frag", text)])
    }

    #[test]
    fn the_read_back_cost_is_functions_times_module_scope_constants_and_globals() {
        let spirv_only = Targets {
            spirv: true,
            wgsl: false,
            glsl: false,
        };
        let p = Permutation::default_for("m.frag");
        let cost_of = |n| {
            let c =
                compile_for_targets(&many_functions(n), Stage::Fragment, &p, spirv_only).unwrap();
            let spirv = c.spirv.unwrap();
            let merged = merge_null_constants(&spirv).unwrap();
            (spirv_read_back_cost(&spirv), spirv_read_back_cost(&merged))
        };
        let (cost_10, merged_10) = cost_of(10);
        let (cost_40, merged_40) = cost_of(40);
        // Each function brings its local's OpConstantNull: 4 times the functions, 10 times
        // the cost (12 functions, with main and its wrapper, × 16; 42 × 46) ...
        assert_eq!((cost_10, cost_40), (12 * 16, 42 * 46));
        // ... which merging the nulls makes linear (the constants and globals are shared).
        assert_eq!((merged_10, merged_40), (12 * 7, 42 * 7));
    }

    #[test]
    fn merged_nulls_are_read_back_and_validate() {
        let set = many_functions(30);
        let c = compile(&set, Stage::Fragment, &Permutation::default_for("m.frag")).unwrap();
        let spirv = c.spirv.unwrap();
        let merged = merge_null_constants(&spirv).unwrap();
        assert!(merged.len() < spirv.len());
        read_back_spirv(&merged).unwrap();
        // Nothing to merge: the module as it was.
        assert_eq!(merge_null_constants(&merged).unwrap(), merged);
    }

    #[test]
    fn past_the_cost_limit_even_with_nulls_merged_the_read_back_is_skipped() {
        let set = many_functions(30);
        let c = compile(&set, Stage::Fragment, &Permutation::default_for("m.frag")).unwrap();
        let spirv = c.spirv.unwrap();
        assert!(matches!(
            spirv_for_read_back(&spirv),
            Ok(std::borrow::Cow::Borrowed(_))
        ));
        // A module whose every function sees a million distinct constants (not a real
        // module: the cost counts opcodes only).
        let mut huge = spirv[..5].to_vec();
        let constant = (4 << 16) | rspirv::spirv::Op::Constant as u32;
        for k in 0..1_000_001u32 {
            huge.extend([constant, 1, 100 + k, k]);
        }
        huge.extend([(5 << 16) | rspirv::spirv::Op::Function as u32, 1, 2, 0, 3]);
        huge.push((1 << 16) | rspirv::spirv::Op::FunctionEnd as u32);
        huge.extend([(5 << 16) | rspirv::spirv::Op::Function as u32, 1, 4, 0, 3]);
        huge.push((1 << 16) | rspirv::spirv::Op::FunctionEnd as u32);
        assert_eq!(spirv_read_back_cost(&huge), 2 * 1_000_001);
        assert!(spirv_for_read_back(&huge).is_err());
    }

    #[test]
    fn the_builtin_fragment_shader_reflects_its_blocks() {
        let set = ShaderSet::builtin();
        let lights = crate::LightConfig::none()
            .with(crate::LightKind::Point, 2)
            .with(crate::LightKind::Directional, 1)
            .with(crate::LightKind::Spot, 1)
            .with_fog(true);
        let c = compile(
            &set,
            Stage::Fragment,
            &Permutation::with_lights("phong.frag", crate::UsedDefines::ALL, lights),
        )
        .unwrap();
        let block = c
            .reflection
            .binding(0, 1)
            .expect("Lights at set 0 binding 1");
        assert_eq!(block.type_name, "Lights");
        // ambient + pad, 2 point lights of 48 bytes, 1 directional of 32, 1 spot of 64, fog 16.
        assert_eq!(block.size, 16 + 2 * 48 + 32 + 64 + 16);
        assert_eq!(
            block.field("plights[1].attenuation").unwrap().offset,
            16 + 48 + 32
        );
        assert_eq!(
            block.field("fog.density").unwrap().offset,
            16 + 96 + 32 + 64 + 12
        );
        let object = c
            .reflection
            .binding(1, 0)
            .expect("Object at set 1 binding 0");
        assert_eq!(object.field("material.shininess").unwrap().offset, 128 + 12);
    }
}
