//! A run's work: the permutations to check ([`plan`]), and each one compiled and checked by the
//! Khronos tools ([`check_one`]), in parallel and streamed ([`check_streaming`]).

use rayon::prelude::*;

use crate::code::Code;
use crate::diagnostic::{Cause, Diagnostic, Severity, SourceDb};
use crate::entry::{Entry, entries};
use crate::external::{self, ExternalTools, SecondOpinion};
use crate::front::{self, opengl};
use crate::limits::CHECK_BATCH;
use crate::message::{Message, NagaPart, Unwritten};
use crate::note::Note;
use crate::permutation::{Permutation, UsedDefines, permutations_of};
use crate::pipeline::{Compiled, compile_for_targets, compile_through};
use crate::project::Project;
use crate::roomy;
use crate::source::pragma::narrowed_targets;
use crate::source::{self, ShaderSet, Stage};
use crate::target::{Target, Targets};
use crate::tool::glslang::parse_errors as parse_glslang_errors;
use luz_model::LightConfig;

/// The default matrix: every count 0..=3 of each light type.
pub const DEFAULT_MAX_LIGHTS: u32 = 3;

/// One permutation to check.
#[derive(Clone, Debug)]
pub struct Planned {
    pub stage: Stage,
    pub permutation: Permutation,
    /// What it is validated for (both targets unless the user chose).
    pub targets: Targets,
}

/// The permutations of every entry point of `set`: the light matrix up to `max_lights` (plus
/// `extra`, the configurations scenes need) for shaders that use the light defines, one
/// `default` permutation for the others.
pub fn plan(set: &ShaderSet, max_lights: u32, extra: &[LightConfig]) -> Vec<Planned> {
    plan_entries(&entries(set), max_lights, extra)
}

/// [`plan`] for entry points already read.
pub fn plan_entries(entries: &[Entry], max_lights: u32, extra: &[LightConfig]) -> Vec<Planned> {
    let project = Project::of_folder(std::path::Path::new("."), max_lights);
    plan_project(entries, &project, extra).expect("the default project spans no axis twice")
}

/// The permutations of every entry point as `project` says: for each shader, the light counts
/// of the rules that give them (plus `extra`, the configurations scenes need), crossed with
/// the combinations of its own axes. Refused: a shader whose axes two rules span, or span too
/// many combinations.
pub fn plan_project(
    entries: &[Entry],
    project: &Project,
    extra: &[LightConfig],
) -> Result<Vec<Planned>, String> {
    let mut out = Vec::new();
    for entry in entries {
        let axes = project.axes_for(&entry.path)?;
        let (used, fixed) = entry.defines();
        let used = if axes.lights.is_some() {
            used
        } else {
            UsedDefines::default()
        };
        let lights = axes.lights.unwrap_or(0);
        for permutation in permutations_of(&entry.path, used, lights, extra) {
            let permutation = permutation.fixed_by_file(fixed.clone());
            for combination in &axes.combinations {
                out.push(Planned {
                    stage: entry.stage,
                    permutation: permutation.clone().with_axes(combination),
                    targets: Targets::default(),
                });
            }
        }
    }
    Ok(out)
}

impl Project {
    /// Every permutation the project's rules span over the entry points of `set` (plus the
    /// light configurations `extra` names, as its scenes'), each with the project's defines,
    /// for its targets. A shader two rules span on one axis is refused.
    pub fn plan(&self, set: &ShaderSet, extra: &[LightConfig]) -> Result<Vec<Planned>, String> {
        self.plan_for(set, extra, self.run_targets())
    }

    /// [`Project::plan`], each permutation validated for `targets` (a run's, over the
    /// project's).
    pub fn plan_for(
        &self,
        set: &ShaderSet,
        extra: &[LightConfig],
        targets: Targets,
    ) -> Result<Vec<Planned>, String> {
        let entries = entries(set);
        let paths: Vec<&str> = entries.iter().map(|e| e.path.as_str()).collect();
        let unmatched = self.unmatched(&paths);
        if !unmatched.is_empty() {
            return Err(unmatched.join("; "));
        }
        let mut planned = plan_project(&entries, self, extra)?;
        for p in &mut planned {
            p.targets = targets;
            p.permutation = p
                .permutation
                .clone()
                .with_defines_from("[shaders] defines", &self.defines)?;
        }
        Ok(planned)
    }
}

/// Which light defines `entry` (with its includes) mentions outside comments and leaves open:
/// those the matrix spans. A shader whose expansion fails uses none: it gets one permutation,
/// which reports the failure.
pub fn used_defines(set: &ShaderSet, entry: &str) -> UsedDefines {
    define_use(set, entry).0
}

/// The light defines `entry` leaves open ([`used_defines`]), and those its files set
/// unconditionally ([`EntryFacts::fixed`](crate::entry::EntryFacts::fixed)).
pub fn define_use(set: &ShaderSet, entry: &str) -> (UsedDefines, Vec<(String, String)>) {
    let stage = set.stage_of(entry).unwrap_or(Stage::Fragment);
    Entry::read(set, entry, stage).defines()
}

/// What a permutation is, for one target or for all.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Verdict {
    /// Written for the target and read back.
    Valid,
    /// Valid (the Khronos tools accept it, or the target alone cannot express it), and naga
    /// did not write it for the target: a warning.
    NotTranspiled,
    /// The shader is wrong: an error.
    Invalid,
}

/// What checking one permutation found.
#[derive(Debug)]
pub struct Outcome {
    pub stage: Stage,
    pub permutation: Permutation,
    /// What it was validated for.
    pub targets: Targets,
    /// The compiled permutation, when naga accepted it (external tools may still have refused it).
    pub compiled: Option<Compiled>,
    /// The expanded source, when expansion succeeded (for `--emit`).
    pub expanded: Option<source::Expanded>,
    pub diagnostics: Vec<Diagnostic>,
    pub sources: SourceDb,
    /// Whether naga accepted it (kept when [`Outcome::slimmed`] drops the compiled code).
    pub accepted: bool,
    /// Whether the Khronos tools gave their opinion on naga's rejection of it (a note on each
    /// of naga's diagnostics).
    pub second_opinion: bool,
    /// Whether naga's GLSL front end refused it and it was compiled through glslang's SPIR-V
    /// ([`front::FALLBACK`]).
    pub through_fallback: bool,
}

impl Outcome {
    /// No error (warnings allowed): valid, transpiled or not.
    pub fn is_valid(&self) -> bool {
        self.verdict() != Verdict::Invalid
    }

    /// Its worst verdict over its targets.
    pub fn verdict(&self) -> Verdict {
        self.targets
            .iter()
            .map(|t| self.verdict_for(t))
            .max()
            .unwrap_or(Verdict::Valid)
    }

    /// What it is for `target`: invalid on any error (one of another target's only, as
    /// `--deny-not-transpiled` makes them, is that target's); not transpiled when naga did not
    /// carry it (a `not-transpiled` warning) or the target cannot express it
    /// (`target-unsupported`); else valid.
    pub fn verdict_for(&self, target: Target) -> Verdict {
        let errors = self
            .diagnostics
            .iter()
            .any(|d| d.severity == Severity::Error && d.target.is_none_or(|t| t == target));
        if errors {
            Verdict::Invalid
        } else if !self.accepted
            || self.diagnostics.iter().any(|d| {
                let for_target = d.target.is_none_or(|t| t == target);
                (matches!(
                    d.code(),
                    Code::NotTranspiled | Code::OpenglPath | Code::F16Path
                ) && for_target)
                    || (d.code() == Code::TargetUnsupported && d.target == Some(target))
            })
        {
            Verdict::NotTranspiled
        } else {
            Verdict::Valid
        }
    }

    /// `--deny-not-transpiled`: every target it was not transpiled to is an error.
    pub fn deny_not_transpiled(&mut self) {
        for d in &mut self.diagnostics {
            if matches!(
                d.code(),
                Code::NotTranspiled | Code::TargetUnsupported | Code::OpenglPath | Code::F16Path
            ) {
                d.severity = Severity::Error;
            }
        }
    }

    /// The targets it was not transpiled to (none when it is invalid).
    pub fn not_transpiled(&self) -> Vec<Target> {
        self.targets
            .iter()
            .filter(|&t| self.verdict_for(t) == Verdict::NotTranspiled)
            .collect()
    }

    /// The outcome without its compiled code and expanded source: what a report needs (the
    /// diagnostics, and whether naga accepted it), a few hundred bytes instead of hundreds of
    /// kilobytes.
    pub fn slimmed(mut self) -> Outcome {
        self.compiled = None;
        self.expanded = None;
        self
    }
}

/// Compiles and checks every planned permutation, in parallel; `progress` is called once per
/// permutation done. Every outcome keeps its compiled code.
pub fn check_all(
    set: &ShaderSet,
    planned: &[Planned],
    tools: &ExternalTools,
    progress: &(dyn Fn() + Sync),
) -> Vec<Outcome> {
    check_streaming(set, planned, tools, &|_| progress(), &|_| true)
}

/// [`check_all`], streamed: `done` is given each outcome as soon as it is checked (to write
/// its files, say), and only the outcomes `keep` chooses keep their compiled code and source;
/// the others are [`Outcome::slimmed`] at once, so that memory stays flat whatever the matrix.
pub fn check_streaming(
    set: &ShaderSet,
    planned: &[Planned],
    tools: &ExternalTools,
    done: &(dyn Fn(&Outcome) + Sync),
    keep: &(dyn Fn(&Outcome) -> bool + Sync),
) -> Vec<Outcome> {
    roomy::install(|| check_batches(set, planned, tools, done, keep))
}

/// [`check_streaming`] on the current pool.
fn check_batches(
    set: &ShaderSet,
    planned: &[Planned],
    tools: &ExternalTools,
    done: &(dyn Fn(&Outcome) + Sync),
    keep: &(dyn Fn(&Outcome) -> bool + Sync),
) -> Vec<Outcome> {
    let mut all = Vec::with_capacity(planned.len());
    // A batch at a time, so that glslangValidator checks a batch's GLSL outputs in a process
    // or two rather than one each, and only a batch is held whole at once.
    for batch in planned.chunks(CHECK_BATCH) {
        let mut outcomes: Vec<Outcome> = batch
            .par_iter()
            .map(|p| check_but_glsl_out(set, p, tools))
            .collect();
        let share = outcomes.len().div_ceil(rayon::current_num_threads().max(1));
        outcomes
            .par_chunks_mut(share.max(1))
            .for_each(|part| check_glsl_out(set, tools, part));
        for outcome in outcomes {
            done(&outcome);
            all.push(if keep(&outcome) {
                outcome
            } else {
                outcome.slimmed()
            });
        }
    }
    all
}

/// Compiles and checks one permutation. When naga rejects a Vulkan GLSL permutation that the
/// Khronos tools accept, it goes on through glslang's SPIR-V ([`front::FALLBACK`]); when that
/// fails too, naga's rejections are `not-transpiled` warnings, each with a note of why the
/// fallback failed.
pub fn check_one(set: &ShaderSet, planned: &Planned, tools: &ExternalTools) -> Outcome {
    let mut outcome = check_but_glsl_out(set, planned, tools);
    check_glsl_out(set, tools, std::slice::from_mut(&mut outcome));
    outcome
}

/// glslangValidator on the GLSL naga wrote for each of `outcomes` (that has some), in as few
/// processes as it allows; its diagnostics join each outcome's as
/// the other tools' do ([`compiled_outcome`]).
fn check_glsl_out(set: &ShaderSet, tools: &ExternalTools, outcomes: &mut [Outcome]) {
    let (with_glsl, inputs): (Vec<usize>, Vec<(Stage, &str)>) = outcomes
        .iter()
        .enumerate()
        .filter_map(|(i, o)| {
            let compiled = o.compiled.as_ref()?;
            Some((i, (compiled.stage, compiled.text(Target::Glsl)?)))
        })
        .unzip();
    let answers = tools.check_glsl_out(&inputs);
    for (i, checked) in with_glsl.into_iter().zip(answers) {
        let outcome = &mut outcomes[i];
        let Some(compiled) = &outcome.compiled else {
            continue;
        };
        let accepted = source_accepted(tools, compiled, &outcome.diagnostics);
        let p = &outcome.permutation;
        for mut d in checked {
            d = d.in_permutation(&p.shader, &p.name, &p.defines);
            placed(set, compiled, &mut d, accepted);
            outcome.diagnostics.push(d);
        }
    }
}

/// Whether glslang accepted the source of `compiled`: on a glslang way in, or as the
/// independent check (whose diagnostics are among `diagnostics`).
fn source_accepted(tools: &ExternalTools, compiled: &Compiled, diagnostics: &[Diagnostic]) -> bool {
    compiled.front.through_glslang()
        || (tools.glslang.is_some()
            && !diagnostics
                .iter()
                .any(|d| d.code() == Code::Glslang && d.severity == Severity::Error))
}

/// A Khronos tool's rejection of what naga wrote is the shader's: shown at `main`; and when
/// glslang accepted the source, the shader is valid but not transpiled to that target.
fn placed(set: &ShaderSet, compiled: &Compiled, d: &mut Diagnostic, source_accepted: bool) {
    if d.location.is_none() {
        d.location = Some(compiled.expanded.best_place(set));
    }
    if source_accepted {
        writer_not_transpiled(d);
    }
}

/// [`check_one`] but for glslangValidator on naga's GLSL output ([`check_glsl_out`]).
fn check_but_glsl_out(set: &ShaderSet, planned: &Planned, tools: &ExternalTools) -> Outcome {
    let mut failure =
        match compile_for_targets(set, planned.stage, &planned.permutation, planned.targets) {
            Ok(compiled) => return compiled_outcome(set, planned, tools, compiled, false),
            Err(failure) if planned.stage.naga().is_none() => {
                return outcome_without_naga(set, planned, tools, failure);
            }
            Err(failure) => failure,
        };
    let opinion = failure.expanded.as_ref().and_then(|expanded| {
        second_opinion(set, planned, expanded, tools, &mut failure.diagnostics)
    });
    let targets = narrowed(set, planned, failure.expanded.as_deref());
    if opinion.as_ref().is_some_and(SecondOpinion::accepts) {
        let p = &planned.permutation;
        match compile_through(set, planned.stage, p, planned.targets, front::FALLBACK) {
            Ok(compiled) => return compiled_outcome(set, planned, tools, compiled, true),
            Err(fallback) => {
                let why: Vec<Message> = fallback
                    .diagnostics
                    .into_iter()
                    .map(|d| d.message)
                    .collect();
                // The first of naga's rejections says what stopped the fallback: the part of
                // naga that could not carry the shader by either way in.
                let headline = failure.diagnostics.first().and_then(|d| {
                    let part = NagaPart::of(d.code())?;
                    Some(valid_not_transpiled(
                        targets,
                        Unwritten::BothWays {
                            fallback: why,
                            part,
                            naga: d.message.clone(),
                        },
                    ))
                });
                for d in &mut failure.diagnostics {
                    not_transpiled(d, targets);
                }
                if let (Some(first), Some(headline)) = (failure.diagnostics.first_mut(), headline) {
                    first.message = headline;
                    first.notes.push(Note::Help(FALLBACK_TRIED));
                }
            }
        }
    }
    Outcome {
        stage: planned.stage,
        permutation: planned.permutation.clone(),
        targets,
        compiled: None,
        expanded: failure.expanded.map(|e| *e),
        diagnostics: failure.diagnostics,
        sources: failure.sources,
        accepted: false,
        second_opinion: opinion.is_some(),
        through_fallback: false,
    }
}

/// The outcome of a permutation naga compiled (`through_fallback`: by way of
/// [`front::FALLBACK`]): what the targets could not express, and the Khronos tools' checks.
fn compiled_outcome(
    set: &ShaderSet,
    planned: &Planned,
    tools: &ExternalTools,
    mut compiled: Compiled,
    through_fallback: bool,
) -> Outcome {
    let through_fallback = through_fallback || compiled.fallback;
    let mut diagnostics = std::mem::take(&mut compiled.unsupported);
    let p = &planned.permutation;
    for d in &mut diagnostics {
        *d = d.clone().in_permutation(&p.shader, &p.name, &p.defines);
    }
    let mut checked = tools.check_but_glsl_out(set, &compiled, planned.targets.vulkan());
    let accepted = source_accepted(tools, &compiled, &checked);
    for d in &mut checked {
        placed(set, &compiled, d, accepted);
    }
    diagnostics.extend(checked);
    Outcome {
        stage: planned.stage,
        permutation: planned.permutation.clone(),
        targets: narrowed(set, planned, Some(&compiled.expanded)),
        expanded: Some(compiled.expanded.clone()),
        compiled: Some(compiled),
        diagnostics,
        sources: SourceDb::default(),
        accepted: true,
        second_opinion: false,
        through_fallback,
    }
}

/// The outcome of a permutation of a stage naga has none of (geometry, tessellation, mesh, ray
/// tracing): the Khronos tools are its only check ([`external::without_naga`]); valid, it is
/// not transpiled.
fn outcome_without_naga(
    set: &ShaderSet,
    planned: &Planned,
    tools: &ExternalTools,
    mut failure: crate::failure::Failure,
) -> Outcome {
    let targets = narrowed(set, planned, failure.expanded.as_deref());
    // A stage naga has none of: the Khronos tools are its only check.
    if let Some(expanded) = &failure.expanded {
        let verdict = external::without_naga(
            set,
            planned.stage,
            expanded,
            planned.targets.vulkan(),
            tools.spirv_val.as_ref(),
        );
        match verdict {
            Err(errors) => failure.diagnostics = errors,
            Ok(accepted) => {
                for d in &mut failure.diagnostics {
                    d.wrap(|said| valid_not_transpiled(targets, Unwritten::Said(said)));
                    d.notes.push(accepted.clone());
                }
            }
        }
    }
    let p = &planned.permutation;
    Outcome {
        stage: planned.stage,
        permutation: p.clone(),
        targets,
        compiled: None,
        expanded: failure.expanded.map(|e| *e),
        diagnostics: failure
            .diagnostics
            .into_iter()
            .map(|d| d.in_permutation(&p.shader, &p.name, &p.defines))
            .collect(),
        sources: failure.sources,
        accepted: false,
        second_opinion: false,
        through_fallback: false,
    }
}

/// The targets of a permutation: the run's, narrowed by its file's `#pragma luz targets`.
fn narrowed(set: &ShaderSet, planned: &Planned, expanded: Option<&source::Expanded>) -> Targets {
    expanded
        .and_then(|e| narrowed_targets(set, e, planned.targets).ok())
        .map_or(planned.targets, |(targets, _)| targets)
}

/// The codes of naga's own rejections, on which glslangValidator's opinion is asked.
const NAGA_REJECTIONS: &[Code] = &[
    Code::Glsl,
    Code::Validate,
    Code::WgslOut,
    Code::SpirvOut,
    Code::WgslReparse,
    Code::WgslRevalidate,
    Code::SpirvReparse,
    Code::SpirvRevalidate,
];

/// glslangValidator on a permutation naga rejected (when it is available), and when glslang
/// accepts it, spirv-val on the SPIR-V glslang compiled it to (when spirv-val is available), so
/// that a user can tell a real error from a limitation of naga: each of naga's diagnostics gets
/// a note saying whether the Khronos tools agree ([`SecondOpinion::note`]). Not asked for what
/// luz refused before naga (a bound, an include), which glslang would not be given. A tool that
/// cannot be run, crashes or hangs adds a `tool` diagnostic instead. Whether the tools gave
/// their opinion.
fn second_opinion(
    set: &ShaderSet,
    planned: &Planned,
    expanded: &source::Expanded,
    tools: &ExternalTools,
    diagnostics: &mut Vec<Diagnostic>,
) -> Option<SecondOpinion> {
    if diagnostics.is_empty()
        || opengl::is_opengl(expanded)
        || !diagnostics
            .iter()
            .all(|d| NAGA_REJECTIONS.contains(&d.code()))
    {
        return None;
    }
    let vulkan = planned.targets.vulkan();
    let opinion = match tools.second_opinion(planned.stage, expanded, vulkan) {
        None => {
            for d in diagnostics {
                d.notes.push(Note::Help(NO_SECOND_OPINION));
            }
            return None;
        }
        Some(Ok(opinion)) => opinion,
        // A tool that crashed or hung: no verdict, and a failure of the tool (exit 2).
        Some(Err(tool)) => {
            let tool = *tool;
            let first = &diagnostics[0];
            let tool = match &first.shader {
                Some(shader) => tool.in_permutation(
                    shader,
                    first.permutation.as_deref().unwrap_or_default(),
                    &first.defines,
                ),
                None => tool,
            };
            diagnostics.push(tool);
            return None;
        }
    };
    let accepts = matches!(opinion, SecondOpinion::GlslangAccepts { .. });
    let note = opinion.note(vulkan);
    let glslang_found = match &opinion {
        SecondOpinion::GlslangRejects { output } => {
            glslang_errors_elsewhere(set, expanded, output, diagnostics)
        }
        SecondOpinion::GlslangAccepts { .. } => Vec::new(),
    };
    // A desktop-GL 4.4–4.6 shader with loose uniforms: valid OpenGL GLSL, but its #version
    // makes it Vulkan GLSL here.
    let vulkan_by_version = !accepts
        && matches!(
            opengl::version_number(&expanded.text),
            Some(440 | 450 | 460)
        )
        && diagnostics
            .iter()
            .any(|d| d.cause == Some(Cause::MissingBinding));
    for d in diagnostics.iter_mut() {
        d.notes.push(note.clone());
        if vulkan_by_version {
            d.notes.push(Note::Help(VULKAN_BY_VERSION));
        }
    }
    let p = &planned.permutation;
    diagnostics.extend(
        glslang_found
            .into_iter()
            .map(|d| d.in_permutation(&p.shader, &p.name, &p.defines)),
    );
    Some(opinion)
}

/// glslang's own errors (its `output`) on lines none of naga's `diagnostics` is on: where naga
/// stops at what it cannot read (a `sampler2D`), glslang finds the mistake. Not the link
/// step's "Missing entry point", a follow-on of a compile error.
fn glslang_errors_elsewhere(
    set: &ShaderSet,
    expanded: &source::Expanded,
    output: &str,
    diagnostics: &[Diagnostic],
) -> Vec<Diagnostic> {
    let naga_lines: Vec<(String, u32)> = diagnostics
        .iter()
        .filter_map(|d| d.location.as_ref().map(|l| (l.file.clone(), l.line)))
        .collect();
    parse_glslang_errors(set, expanded, output)
        .into_iter()
        .filter(|g| g.cause != Some(Cause::MissingEntryPoint))
        .filter(|g| {
            g.location
                .as_ref()
                .is_some_and(|l| !naga_lines.contains(&(l.file.clone(), l.line)))
        })
        .map(|g| g.into_diagnostic(Code::Glslang))
        .collect()
}

/// The message of a valid shader no target of `targets` was written for, and why.
fn valid_not_transpiled(targets: Targets, why: Unwritten) -> Message {
    Message::ValidNotTranspiled {
        to: targets.iter().collect(),
        why: Box::new(why),
    }
}

/// Why naga's rejection is an error when no Khronos tool could say otherwise.
const NO_SECOND_OPINION: &str = "naga's verdict alone: no Khronos tool gave a second opinion (glslang did not run), so a limitation of naga would show as this error too";

/// The note of a shader neither of naga's ways in carried.
const FALLBACK_TRIED: &str = "luz went on through glslang's SPIR-V (glslang -V, then naga's SPIR-V front end) when naga's GLSL way refused it";

/// One of naga's rejections of a shader the Khronos tools accept, as the warning it is: valid,
/// not transpiled to `targets`, with the part of naga that refused it and its words.
fn not_transpiled(d: &mut Diagnostic, targets: Targets) {
    let Some(part) = NagaPart::of(d.code()) else {
        return;
    };
    d.wrap(|naga| valid_not_transpiled(targets, Unwritten::Refused { part, naga }));
    d.severity = Severity::Warning;
}

/// When glslang accepted the shader, a Khronos tool's rejection of what naga wrote for a target
/// (spirv-val of its SPIR-V, glslang of its GLSL ES) is naga's writer's (or the tool's: glslang
/// 12 knows no `GL_NV_image_formats`), so the shader is valid and not transpiled to that
/// target. luz's own CI validates with `--deny-not-transpiled`.
fn writer_not_transpiled(d: &mut Diagnostic) {
    let target = match d.code() {
        Code::SpirvVal => Target::Spirv,
        Code::GlslangGlslOut => Target::Glsl,
        _ => return,
    };
    d.wrap(|tool| valid_not_transpiled(Targets::NONE.with(target), Unwritten::Writer(tool)));
    d.severity = Severity::Warning;
    d.target = Some(target);
}

/// The help note for a `#version 440`–`460` shader that declares loose uniforms.
const VULKAN_BY_VERSION: &str = "luz reads #version 440, 450 and 460 (no profile or `core`) as Vulkan GLSL, where every uniform needs layout(set, binding): for OpenGL semantics (loose uniforms, no layouts) give the file an OpenGL version, e.g. `#version 430 core` or below, which luz takes through glslang (its OpenGL path)";
