//! The pipeline of one permutation over the layers: expand ([`crate::source`]), a front end
//! ([`crate::front`]), validate ([`crate::valid`]), reflect, and each target's writer and
//! read-back ([`crate::back`]).

use std::collections::BTreeMap;
use std::panic::{AssertUnwindSafe, catch_unwind};

use naga::valid::ModuleInfo;

use crate::back::write_all;
use crate::back::writer::{Emitted, Writing};
use crate::diagnostic::Diagnostic;
use crate::failure::Failure;
use crate::front::{self, FrontEnd};
use crate::limits::COMPILE_STACK_BYTES;
use crate::message::Message;
use crate::nesting;
use crate::permutation::Permutation;
use crate::reflect::Reflection;
use crate::roomy;
use crate::source::pragma::narrowed_targets;
use crate::source::{Expanded, ShaderSet, Stage, expand};
use crate::target::{Target, Targets};
use crate::valid::validate_module;

/// One permutation, compiled and checked by naga end to end.
#[derive(Debug)]
pub struct Compiled {
    pub permutation: Permutation,
    pub stage: Stage,
    /// The expanded GLSL (includes resolved, defines written after `#version`).
    pub expanded: Expanded,
    /// The front end that read it.
    pub front: &'static dyn FrontEnd,
    /// Whether it was read through [`front::FALLBACK`]'s way (glslang's Vulkan rules).
    pub fallback: bool,
    /// The module naga built from the GLSL: what the render crate hands to wgpu.
    pub module: naga::Module,
    pub info: ModuleInfo,
    /// What each target's writer wrote, for the targets of the run that could express the
    /// shader ([`Compiled::output`]).
    pub emitted: BTreeMap<Target, Emitted>,
    /// What it was written for (the GLSL's version, the SPIR-V's Vulkan).
    pub targets: Targets,
    pub reflection: Reflection,
    /// The targets that cannot express the shader ([`Code::TargetUnsupported`]; the shader is
    /// valid, and the other target's output was still produced and checked), and the warning of
    /// a read-back skipped for the module's size ([`Code::ReadBackSkipped`]).
    pub unsupported: Vec<Diagnostic>,
}

/// What one target's writer produced: a text, or SPIR-V's words.
#[derive(Clone, Copy, Debug)]
pub enum Output<'a> {
    Text(&'a str),
    Words(&'a [u32]),
}

impl Compiled {
    /// What was written for `target`, when it is a target of the run and could express the
    /// shader.
    pub fn output(&self, target: Target) -> Option<Output<'_>> {
        self.emitted.get(&target).map(|e| match e {
            Emitted::Text(text) => Output::Text(text),
            Emitted::Words(words) => Output::Words(words),
        })
    }

    /// The text written for `target`, when it is a text target that was written.
    pub fn text(&self, target: Target) -> Option<&str> {
        match self.output(target)? {
            Output::Text(text) => Some(text),
            Output::Words(_) => None,
        }
    }

    /// The SPIR-V, when SPIR-V is a target of the run.
    pub fn spirv(&self) -> Option<&[u32]> {
        match self.output(Target::Spirv)? {
            Output::Words(words) => Some(words),
            Output::Text(_) => None,
        }
    }
}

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
    compile_with(set, stage, permutation, targets, None)
}

/// [`compile_for_targets`] through front end `front`, whichever would claim the shader (the
/// fallback of a shader naga's GLSL front end refuses, [`front::FALLBACK`]).
pub fn compile_through(
    set: &ShaderSet,
    stage: Stage,
    permutation: &Permutation,
    targets: Targets,
    front: &'static dyn FrontEnd,
) -> Result<Compiled, Failure> {
    compile_with(set, stage, permutation, targets, Some(front))
}

/// [`compile_for_targets`], through `forced` when it is given.
fn compile_with(
    set: &ShaderSet,
    stage: Stage,
    permutation: &Permutation,
    targets: Targets,
    forced: Option<&'static dyn FrontEnd>,
) -> Result<Compiled, Failure> {
    if roomy::here() {
        return compile_here(set, stage, permutation, targets, forced);
    }
    std::thread::scope(|scope| {
        let spawned = std::thread::Builder::new()
            .name("luz-compile".to_string())
            .stack_size(COMPILE_STACK_BYTES)
            .spawn_scoped(scope, || {
                compile_here(set, stage, permutation, targets, forced)
            });
        match spawned {
            Ok(handle) => handle
                .join()
                .unwrap_or_else(|_| Err(Failure::one(Diagnostic::error(Message::ThreadLost)))),
            // No thread to be had (the system's limit): on this one.
            Err(_) => compile_here(set, stage, permutation, targets, forced),
        }
    })
}

/// [`compile`] on the current thread.
fn compile_here(
    set: &ShaderSet,
    stage: Stage,
    permutation: &Permutation,
    targets: Targets,
    forced: Option<&'static dyn FrontEnd>,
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
        compile_unguarded(set, stage, permutation, targets, forced)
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
                Diagnostic::error(Message::NagaPanicked {
                    shader: set.display_path(&permutation.shader),
                    permutation: permutation.name.clone(),
                    what,
                })
                .with_note("this is a bug in naga or in luz, not in the shader: please report it with the expanded source (`--emit DIR`)"),
            ]))
        }
    }
}

/// A stage naga has no IR for (geometry, tessellation, ray tracing …): not transpiled, a
/// warning at `main` until the Khronos tools say whether the shader is valid.
fn no_naga_stage(set: &ShaderSet, expanded: &Expanded, stage: Stage) -> Diagnostic {
    Diagnostic::error(Message::NoNagaStage {
        stage: stage.to_string(),
    })
    .as_warning()
    .at(expanded.best_place(set))
}

/// The pipeline, stage by stage: expand, GLSL in, validate, reflect, WGSL out and read back,
/// SPIR-V out and read back. Each stage's failure carries the expanded source (for `--emit`).
fn compile_unguarded(
    set: &ShaderSet,
    stage: Stage,
    permutation: &Permutation,
    targets: Targets,
    forced: Option<&'static dyn FrontEnd>,
) -> Result<Compiled, Failure> {
    let expanded =
        expand(set, &permutation.shader, &permutation.defines).map_err(|d| Failure::one(*d))?;
    let with_source = |mut f: Failure| {
        // A finding of naga's with no place of its own (a writer's failure) is the shader's:
        // shown at its `main`.
        for d in &mut f.diagnostics {
            if d.location.is_none() {
                d.location = Some(expanded.best_place(set));
            }
        }
        f.expanded = Some(Box::new(expanded.clone()));
        f
    };
    let Some(naga_stage) = stage.naga() else {
        return Err(with_source(Failure::one(no_naga_stage(
            set, &expanded, stage,
        ))));
    };
    let front = forced.unwrap_or_else(|| front::of(&expanded));
    let (read, info, targets) =
        read_and_validate(set, stage, &expanded, front, targets).map_err(with_source)?;
    let module = read.module;
    let fallback = read.fallback || forced.is_some();
    let reflection = Reflection::of(&module)
        .map_err(|why| with_source(Failure::one(Diagnostic::error(Message::Reflection { why }))))?
        .with_split(&read.split);
    let writing = Writing {
        set,
        stage: naga_stage,
        permutation,
        expanded: &expanded,
        front,
        module: &module,
        info: &info,
        nesting: nesting::of(&module),
        targets,
    };
    let outputs = write_all(&writing).map_err(with_source)?;
    Ok(Compiled {
        permutation: permutation.clone(),
        stage,
        expanded,
        front,
        fallback,
        module,
        info,
        emitted: outputs.emitted,
        targets,
        reflection,
        unsupported: outputs.unsupported,
    })
}

/// The source's bounds, the targets its pragma leaves, the front end's module and naga's
/// validation of it for those targets: the module, its info and the targets to write.
fn read_and_validate(
    set: &ShaderSet,
    stage: Stage,
    expanded: &Expanded,
    front: &dyn FrontEnd,
    targets: Targets,
) -> Result<(front::Read, ModuleInfo, Targets), Failure> {
    expanded.check_bounds(set).map_err(|d| Failure::one(*d))?;
    // The file's `#pragma luz targets(...)` narrows the run's targets.
    let (targets, validate_for) =
        narrowed_targets(set, expanded, targets).map_err(|d| Failure::one(*d))?;
    let read = front.parse(set, stage, expanded, targets.vulkan())?;
    let info =
        validate_module(set, expanded, &read.module, validate_for.capabilities()).map_err(|f| {
            // A module read from glslang's SPIR-V has no GLSL positions: its spans would be
            // mapped into the text as if they were (onto a comment, say).
            Failure::many(
                f.diagnostics
                    .into_iter()
                    .map(|d| front::place_on_module(front, set, expanded, d))
                    .collect(),
            )
        })?;
    Ok((read, info, targets))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::back::spirv::read_back_spirv;
    use crate::front::spirv::{merge_null_constants, spirv_for_read_back, spirv_read_back_cost};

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
        assert_eq!(
            d.message,
            Message::NagaPanicked {
                shader: "s/a.frag".to_string(),
                permutation: "default".to_string(),
                what: "index out of bounds".to_string(),
            }
        );
        assert_eq!(d.code(), "internal");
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
        let spirv_only = Targets::NONE.with(Target::Spirv);
        let p = Permutation::default_for("m.frag");
        let cost_of = |n| {
            let c =
                compile_for_targets(&many_functions(n), Stage::Fragment, &p, spirv_only).unwrap();
            let spirv = c.spirv().unwrap().to_vec();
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
        let spirv = c.spirv().unwrap().to_vec();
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
        let spirv = c.spirv().unwrap().to_vec();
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
        let lights = luz_model::LightConfig::none()
            .with(luz_model::LightKind::Point, 2)
            .with(luz_model::LightKind::Directional, 1)
            .with(luz_model::LightKind::Spot, 1)
            .with_fog(true);
        let c = compile(
            &set,
            Stage::Fragment,
            &Permutation::with_lights("phong.frag", crate::permutation::UsedDefines::ALL, lights),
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
