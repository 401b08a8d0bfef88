//! `luz validate`: every permutation of every shader through naga (and Khronos' tools),
//! the snapshots checked, diagnostics as text, JSON lines or SARIF.

mod files;
mod run_cache;
mod tool_cache;

use std::path::{Path, PathBuf};
use std::sync::Mutex;

use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
use luz_shader::limits::MAX_LIGHTS_AXIS;
use luz_shader::project::Project;
use luz_shader::report::json::permutation_json;
use luz_shader::report::sarif;
use luz_shader::snapshot;
use luz_shader::target::GlslVersion;
use luz_shader::{
    ExternalMode, ExternalTools, Outcome, Output, Planned, Report, SarifPaths, ShaderSet, Target,
    Targets, VulkanEnv, check_streaming, plan_project,
};

use crate::error::{CommandError, error_json, write_stdout};
use crate::output::Format;
use crate::progress;
use crate::project::{self, Source};

/// `--external`'s values: each one's name, its [`ExternalMode`] and its help.
const EXTERNAL_MODES: [(&str, ExternalMode, &str); 3] = [
    (
        "auto",
        ExternalMode::Auto,
        "Run glslang and spirv-val when they are there (linked in, or on PATH)",
    ),
    (
        "require",
        ExternalMode::Require,
        "Run them; their absence is an error (CI uses this)",
    ),
    (
        "off",
        ExternalMode::Off,
        "No validator: naga, with glslang only as the way in for what naga cannot read (f16, OpenGL GLSL, stages naga lacks)",
    ),
];

/// The parser of `--external`: one of [`EXTERNAL_MODES`], as its [`ExternalMode`].
fn external_mode() -> impl TypedValueParser<Value = ExternalMode> {
    let values = EXTERNAL_MODES.map(|(name, _, help)| PossibleValue::new(name).help(help));
    PossibleValuesParser::new(values).map(|name| {
        EXTERNAL_MODES
            .iter()
            .find(|(n, ..)| *n == name)
            .map(|(_, mode, _)| *mode)
            .expect("one of the possible values")
    })
}

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The project file [default: the nearest luz.toml in the current folder or above it].
    #[arg(long, value_name = "FILE", conflicts_with = "shaders")]
    pub config: Option<PathBuf>,
    /// Check only the entry points these files are or include (a pre-commit hook passes the
    /// staged files); the snapshots are then not checked [default: every entry point].
    #[arg(value_name = "FILES")]
    pub files: Vec<PathBuf>,
    /// Validate this folder of shaders, with no project file (`.vert`, `.frag`, `.comp`, …
    /// are entry points, each spanned by the light counts; no snapshot or scene is checked).
    #[arg(long, value_name = "DIR")]
    pub shaders: Option<PathBuf>,
    /// Check every count 0..=N of each light type, where the project's rules span the light
    /// counts [default: the rules' `lights`, 3 with --shaders].
    #[arg(long, value_name = "N",
          value_parser = clap::value_parser!(u32).range(0..=MAX_LIGHTS_AXIS as i64))]
    pub max_lights: Option<u32>,
    #[arg(long, value_enum, default_value_t = Format::Human)]
    pub format: Format,
    /// Write DIR/<shader>/<permutation>.{glsl,wgsl,spv,es.glsl} (the .glsl is the expanded
    /// source, the .es.glsl naga's GLSL ES output).
    /// DIR must be outside the shader folder.
    #[arg(long, value_name = "DIR", conflicts_with = "list")]
    pub emit: Option<PathBuf>,
    /// Print the permutations and their defines, and stop.
    #[arg(long)]
    pub list: bool,
    /// Print each permutation's bindings and uniform-block layout.
    #[arg(long)]
    pub reflect: bool,
    #[arg(long, default_value = "auto", value_parser = external_mode())]
    pub external: ExternalMode,
    /// What the shaders are validated for, comma-separated: `spirv` (Vulkan), `wgsl`, `glsl`
    /// (GLSL ES 3.20, wgpu's GL backend). The validator allows what the targets can express
    /// (push constants, f16; f64 with SPIR-V).
    /// [default: the project's `targets`, else spirv,wgsl,glsl]
    #[arg(long, value_name = "LIST", value_parser = Targets::parse)]
    pub targets: Option<Targets>,
    /// An include folder (repeat for more, searched in order): `#include "file"` looks next to
    /// the including file, then in these; `#include <file>` in these only.
    #[arg(short = 'I', long = "include-dir", value_name = "DIR")]
    pub include_dirs: Vec<PathBuf>,
    /// A define added to every permutation, as `#define NAME VALUE` after `#version` (VALUE
    /// is 1 when not given, as with glslc). Not one luz sets for a shader's permutations (its
    /// light counts and FOG).
    #[arg(short = 'D', long = "define", value_name = "NAME[=VALUE]", value_parser = luz_shader::parse_define)]
    pub defines: Vec<(String, String)>,
    /// The Vulkan environment glslang compiles for and spirv-val validates against:
    /// vulkan1.0, vulkan1.1, vulkan1.2 or vulkan1.3 [default: the project's `target_env`, else
    /// vulkan1.1].
    #[arg(long, value_name = "ENV", value_parser = VulkanEnv::parse)]
    pub target_env: Option<VulkanEnv>,
    /// The GLSL the `glsl` target is written in: es300, es310, es320 (wgpu's GL backend), or
    /// gl330, gl400 … gl460 [default: the project's `glsl`, else es320].
    #[arg(long, value_name = "VERSION", value_parser = GlslVersion::parse)]
    pub glsl: Option<GlslVersion>,
    /// Make a valid shader that naga does not carry to a target (`not-transpiled`,
    /// `target-unsupported`: warnings) an error, for a project that needs every target.
    #[arg(long)]
    pub deny_not_transpiled: bool,
    /// Make the whole run again: take no report and no Khronos tool answer from the cache
    /// (`target/luz-cache`, or `LUZ_CACHE_DIR`), and keep none.
    #[arg(long)]
    pub no_cache: bool,
}

pub fn run(args: &Args) -> Result<(), CommandError> {
    let mut reported = false;
    let result = check(args, &mut reported);
    // A failure before any report (a usage or I/O error, a bad scene) is also an answer on
    // stdout in the machine formats: with --format json one JSON object, with --format sarif a
    // SARIF log whose invocation failed, so that a consumer always gets something to read.
    if let Err(f) = &result
        && !f.message.is_empty()
    {
        match args.format {
            // After the report, its summary already carries the failure and its exit code.
            Format::Json if !reported => {
                // The failure is said on stderr too, whether or not this is written.
                let _ = print_out(&format!("{}\n", error_json(&f.message, f.code)));
            }
            Format::Sarif if !reported => {
                let log = sarif::failure_log(&f.message, i32::from(f.code), &sarif_paths(args));
                let _ = print_out(&format!("{log}\n"));
            }
            _ => {}
        }
    }
    result
}

/// How SARIF names files: relative to `SRCROOT`, the git repository that holds the project
/// file (else the file's folder); with `--shaders DIR`, the repository of the current folder
/// (else the current folder). A project's own file names are relative to its file's folder.
fn sarif_paths(args: &Args) -> SarifPaths {
    let cwd = project::current_dir();
    let project_dir = match (&args.shaders, &args.config) {
        (Some(_), _) => None,
        (None, Some(file)) => Some(
            file.parent()
                .filter(|p| !p.as_os_str().is_empty())
                .map_or_else(|| cwd.clone(), |p| cwd.join(p)),
        ),
        (None, None) => Some(project::root()),
    };
    match project_dir {
        Some(dir) => SarifPaths::new(&dir, &dir),
        None => SarifPaths::new(&cwd, &cwd),
    }
}

/// The targets of the run: `--targets`, `--target-env` and `--glsl` over the project's.
fn targets(args: &Args, project: &Project) -> Targets {
    let of_project = project.run_targets();
    args.targets
        .unwrap_or(of_project)
        .with_vulkan(args.target_env.unwrap_or(of_project.vulkan()))
        .with_glsl(args.glsl.unwrap_or(of_project.glsl()))
}

/// The permutations of the run: the project's rules over `set`, each with the project's
/// defines and `-D`, validated for `targets`.
fn planned(
    args: &Args,
    project: &Project,
    entries: &[luz_shader::Entry],
    extra: &[luz_shader::LightConfig],
    targets: Targets,
) -> Result<Vec<Planned>, CommandError> {
    let mut planned = plan_project(entries, project, extra).map_err(CommandError::usage)?;
    for p in &mut planned {
        p.targets = targets;
        p.permutation = p
            .permutation
            .clone()
            .with_defines_from("[shaders] defines", &project.defines)
            .and_then(|p| p.with_user_defines(&args.defines))
            .map_err(CommandError::usage)?;
    }
    Ok(planned)
}

/// The run; `reported` is set once the report is on stdout.
fn check(args: &Args, reported: &mut bool) -> Result<(), CommandError> {
    luz_shader::tool::khronos::check_environment().map_err(CommandError::usage)?;
    let source = Source {
        config: args.config.as_deref(),
        shaders: args.shaders.as_deref(),
        max_lights: args.max_lights,
    };
    let project = project::load(&source)?;
    // The project's folder (luz.toml's, else the current one), never a `--shaders` folder:
    // the cache is not written among the shaders.
    let _settled = tool_cache::configure(!args.no_cache, &project::root());
    let set = project::shader_set(&project, &args.include_dirs)?;
    let extra = project::scene_configs(&project)?;
    // A run that writes files, or only lists, is made whatever was kept.
    let kept_key = (!args.no_cache && args.emit.is_none() && !args.list)
        .then(|| run_cache::key(&set, &project));
    if let Some(kept) = kept_key.as_deref().and_then(run_cache::lookup) {
        print_out(&from_the_cache(args.format, &kept.text))?;
        *reported = true;
        return exit_result(kept.code);
    }
    if let Some(dir) = &args.emit {
        prepare_emit(dir, &project.shader_folders())?;
    }
    project::check_matches(&project, &set)?;
    let entries = files::selected(
        &set,
        luz_shader::entries(&set),
        &args.files,
        project.file.as_deref(),
    )?;
    if entries.is_empty() && args.format == Format::Human {
        // A pre-commit hook's files, none of them a shader of the project (the machine
        // formats get their empty report).
        println!("nothing to check: no entry point is, or includes, one of the files given");
        return Ok(());
    }
    let targets = targets(args, &project);
    let planned = planned(
        args,
        &project::spanned(&project, args.max_lights),
        &entries,
        &extra,
        targets,
    )?;
    if args.list {
        return list(args, &planned);
    }

    let tools = ExternalTools::find(args.external).map_err(CommandError::usage)?;
    // OpenGL GLSL needs glslangValidator as its front end, whatever --external says.
    luz_shader::require_glslang(&set, &entries).map_err(CommandError::usage)?;

    let (mut outcomes, emit_error) = check_permutations(args, &set, &planned, &tools, &project);
    if args.deny_not_transpiled {
        outcomes.iter_mut().for_each(Outcome::deny_not_transpiled);
    }
    let mut report = reported_on(&set, &entries, outcomes, &tools, targets);
    if project.snapshots.is_some() && args.files.is_empty() {
        check_snapshots(&set, &project, targets, &mut report)?;
    }
    // The report (its summary's exit code, the SARIF invocation) tells of a failed write.
    report.io_error = emit_error.map(String::into_boxed_str);
    let text = rendered(args, &set, &report);
    print_out(&text)?;
    *reported = true;
    if let Some(e) = &report.io_error {
        return Err(CommandError::usage(e.to_string()));
    }
    let code = u8::try_from(report.exit_code()).unwrap_or(2);
    // A tool that could not be run is no answer to keep.
    if let Some(key) = kept_key.filter(|_| code != 2) {
        run_cache::keep(&key, &run_cache::Kept { text, code });
    }
    exit_result(code)
}

/// The report of `outcomes`: the tools that ran, the set's problems and sources, the cache's
/// counts.
fn reported_on(
    set: &ShaderSet,
    entries: &[luz_shader::Entry],
    outcomes: Vec<Outcome>,
    tools: &ExternalTools,
    targets: Targets,
) -> Report {
    // spirv-val reads naga's SPIR-V, and glslang's where naga rejected a shader (the second
    // opinion, the fallback) or has no stage for it: without any of those it never ran.
    let spirv_val_ran = targets.contains(Target::Spirv)
        || outcomes
            .iter()
            .any(|o| o.second_opinion || o.through_fallback || o.stage.naga().is_none());
    let mut report = Report::for_entries(set, entries, outcomes);
    report.external = tools
        .names()
        .into_iter()
        .filter(|&tool| tool != "spirv-val" || spirv_val_ran)
        .collect();
    // The form the run's tools take, the validators' and the glslang paths' alike; with
    // `--external off` no validator runs, but a glslang path may.
    report.external_linked =
        luz_shader::tool::khronos::form() == Ok(luz_shader::tool::khronos::Form::Library);
    report.other.extend(set.problems().iter().cloned());
    report.add_sources(set);
    report.tool_cache =
        luz_shader::tool::cache::folder().map(|_| luz_shader::tool::cache::counts());
    report
}

/// The command's result for a report's exit code.
fn exit_result(code: u8) -> Result<(), CommandError> {
    match code {
        0 => Ok(()),
        // An external tool that crashed, hung or could not run (`tool`, shown above).
        2 => Err(CommandError::usage("")),
        _ => Err(CommandError::invalid("")),
    }
}

/// A kept report's `text` as this run prints it: in JSON, the summary's `tool_cache` says
/// that the whole report came from the cache, and no tool ran.
fn from_the_cache(format: Format, text: &str) -> String {
    let trimmed = text.trim_end();
    let (head, last) = trimmed.rsplit_once('\n').unwrap_or(("", trimmed));
    match (format, serde_json::from_str::<serde_json::Value>(last)) {
        (Format::Json, Ok(mut summary)) if summary["kind"] == "summary" => {
            summary["tool_cache"] = serde_json::json!({"hits": 0, "runs": 0, "whole_report": true});
            let head = if head.is_empty() {
                String::new()
            } else {
                format!("{head}\n")
            };
            format!("{head}{summary}\n")
        }
        _ => text.to_string(),
    }
}

/// Every planned permutation checked, in parallel, with a progress bar; each one's files
/// written as soon as it is checked under `--emit` (the first failure to write is kept for
/// the report). Only the outcomes the report needs whole (reflection, snapshots) keep their
/// code. The outcomes, and the first failed write.
fn check_permutations(
    args: &Args,
    set: &ShaderSet,
    planned: &[Planned],
    tools: &ExternalTools,
    project: &Project,
) -> (Vec<Outcome>, Option<String>) {
    let bar = progress::bar(planned.len() as u64, "validating");
    let emit_error = Mutex::new(None);
    let done = |o: &Outcome| {
        bar.inc(1);
        if let Some(dir) = &args.emit
            && let Err(e) = emit(dir, o)
        {
            emit_error
                .lock()
                .unwrap_or_else(|p| p.into_inner())
                .get_or_insert(e);
        }
    };
    let keep = |o: &Outcome| {
        args.reflect
            || project
                .snapshots
                .as_ref()
                .is_some_and(|s| s.selects(&o.permutation.shader, &o.permutation.name))
    };
    let outcomes = with_quiet_panics(|| check_streaming(set, planned, tools, &done, &keep));
    bar.finish_and_clear();

    let emit_error = emit_error.into_inner().unwrap_or_else(|p| p.into_inner());
    (outcomes, emit_error)
}

/// The report as `--format` asks (with the reflection first under `--reflect`, in text).
fn rendered(args: &Args, set: &ShaderSet, report: &Report) -> String {
    match args.format {
        Format::Human => {
            let mut out = String::new();
            if args.reflect {
                out.push_str(&reflection_text(report));
            }
            out.push_str(&report.to_human());
            out
        }
        Format::Json => report.to_json_lines(args.reflect),
        Format::Sarif => report.to_sarif(&sarif_paths(args).for_set(set)) + "\n",
    }
}

/// `--list`: the permutations and their defines.
fn list(args: &Args, planned: &[Planned]) -> Result<(), CommandError> {
    if args.format == Format::Sarif {
        return Err(CommandError::usage(
            "--list prints permutations, not findings: use --format human or json with it",
        ));
    }
    let mut out = String::new();
    for p in planned {
        match args.format {
            Format::Json => {
                out.push_str(&format!("{}\n", permutation_json(p.stage, &p.permutation)))
            }
            _ => {
                let defines: Vec<String> = p
                    .permutation
                    .defines
                    .iter()
                    .map(|(k, v)| format!("{k}={v}"))
                    .collect();
                let mut line = format!(
                    "{:<16} {:<16} {}",
                    p.permutation.shader,
                    p.permutation.name,
                    defines.join(" ")
                );
                if !p.permutation.fixed.is_empty() {
                    let fixed: Vec<String> = p
                        .permutation
                        .fixed
                        .iter()
                        .map(|(k, v)| format!("{k}={v}"))
                        .collect();
                    line.push_str(&format!(" (fixed by the file: {})", fixed.join(" ")));
                }
                out.push_str(line.trim_end());
                out.push('\n');
            }
        }
    }
    print_out(&out)
}

/// The snapshot check, added to `report`. The snapshotted permutations are checked whatever
/// the matrix: those a narrower `--max-lights` left out are compiled for the comparison alone.
fn check_snapshots(
    set: &ShaderSet,
    project: &Project,
    targets: Targets,
    report: &mut Report,
) -> Result<(), CommandError> {
    let Some(snapshots) = &project.snapshots else {
        return Ok(());
    };
    let planned = snapshot::planned(set, project, targets).map_err(CommandError::usage)?;
    let missing: Vec<_> = planned
        .iter()
        .filter(|p| {
            !report
                .outcomes
                .iter()
                .any(|o| o.permutation == p.permutation)
        })
        .map(|p| luz_shader::check_one(set, p, &ExternalTools::default()))
        .collect();
    let cases = snapshot::cases(
        report
            .outcomes
            .iter()
            .chain(&missing)
            .filter_map(|o| o.compiled.as_ref()),
        |p| snapshots.selects(&p.shader, &p.name),
    );
    let expected = snapshot::expected_names(set, &planned);
    let (diagnostics, matched) =
        snapshot::check(&project::shown(&snapshots.dir), &cases, &expected);
    report.snapshots = Some((cases.len(), matched));
    report.other.extend(diagnostics);
    Ok(())
}

/// `--reflect` in human form: each permutation's bindings and block layouts.
fn reflection_text(report: &Report) -> String {
    let mut out = String::new();
    for o in &report.outcomes {
        if let Some(c) = &o.compiled {
            out.push_str(&format!(
                "{}\n{}\n",
                o.permutation.label(),
                c.reflection.to_text()
            ));
        }
    }
    out
}

/// `text` on standard output; a report that could not be written there (a full disk) is an
/// error, exit 2: it would be lost.
fn print_out(text: &str) -> Result<(), CommandError> {
    write_stdout(text).map_err(|e| {
        CommandError::usage(format!(
            "the report could not be written to standard output: {e}"
        ))
    })
}

/// Runs `work` with the panic hook silenced: a naga panic is caught and reported as a
/// diagnostic, so the default hook's message would only be noise.
fn with_quiet_panics<T>(work: impl FnOnce() -> T) -> T {
    let previous = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let out = work();
    std::panic::set_hook(previous);
    out
}

/// `--emit DIR`, before the run: DIR must not be the shader folder or inside it (the emitted
/// `<shader>/` folders would collide with the shaders, and their `.glsl` be read as shaders
/// the next run), and it must be creatable. Both fail now, not after the whole run.
fn prepare_emit(dir: &Path, shader_dirs: &[&Path]) -> Result<(), CommandError> {
    for shader_dir in shader_dirs {
        let shaders =
            std::fs::canonicalize(shader_dir).unwrap_or_else(|_| shader_dir.to_path_buf());
        if real_path(dir).starts_with(&shaders) {
            return Err(CommandError::usage(format!(
                "--emit {}: that is inside the shader folder {}: the emitted files would be mixed with the shaders; choose a folder outside it",
                dir.display(),
                shader_dir.display()
            )));
        }
    }
    std::fs::create_dir_all(dir).map_err(|e| {
        CommandError::usage(format!("--emit {}: cannot create it: {e}", dir.display()))
    })
}

/// The real path of `path`, which may not exist yet: its longest existing ancestor resolved,
/// the rest folded onto it as written.
fn real_path(path: &Path) -> PathBuf {
    let absolute = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    for ancestor in absolute.ancestors() {
        if let Ok(mut real) = std::fs::canonicalize(ancestor) {
            // What does not exist yet is no link: its `..` folds as written.
            let rest = absolute.strip_prefix(ancestor).unwrap_or(Path::new(""));
            for part in rest.components() {
                match part {
                    std::path::Component::ParentDir => {
                        real.pop();
                    }
                    std::path::Component::Normal(name) => real.push(name),
                    _ => {}
                }
            }
            return real;
        }
    }
    absolute
}

/// `--emit DIR`: the expanded GLSL, WGSL, SPIR-V and naga's GLSL ES (`.es.glsl`) of a
/// permutation, written atomically.
/// An error names the file or folder it happened on.
fn emit(dir: &Path, o: &Outcome) -> Result<(), String> {
    let named = |path: &Path| {
        let path = path.to_path_buf();
        move |e: std::io::Error| format!("cannot write {}: {e}", path.display())
    };
    let base = dir.join(&o.permutation.shader);
    std::fs::create_dir_all(&base).map_err(named(&base))?;
    let file = |ext: &str| base.join(format!("{}.{ext}", o.permutation.name));
    let write =
        |path: PathBuf, bytes: &[u8]| luz_io::write_atomic(&path, bytes).map_err(named(&path));
    if let Some(e) = &o.expanded {
        write(file("glsl"), e.text.as_bytes())?;
    }
    for target in Target::ALL {
        // A failed read-back's output is the file its diagnostic points into.
        let written = o.compiled.as_ref().and_then(|c| c.output(target));
        let bytes = match written.or_else(|| o.sources.emitted(target).map(Output::Text)) {
            Some(Output::Text(text)) => text.as_bytes().to_vec(),
            Some(Output::Words(words)) => words.iter().flat_map(|w| w.to_le_bytes()).collect(),
            None => continue,
        };
        let targets = o
            .compiled
            .as_ref()
            .map_or_else(Targets::default, |c| c.targets);
        write(file(targets.emit_extension(target)), &bytes)?;
    }
    Ok(())
}
