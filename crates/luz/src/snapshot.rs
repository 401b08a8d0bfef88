//! `luz snapshot`: the WGSL, SPIR-V disassembly and GLSL of each permutation a project's
//! `[snapshots]` selects, as insta `.snap` files in its snapshot folder. A difference or a
//! missing snapshot is written beside it as `.snap.new`, for `cargo insta review`; `--check`
//! (CI) also prints each difference as a unified diff and fails on a file no permutation
//! refers to; `--accept` writes the new ones as the snapshots and removes the strays.
//!
//! Exit codes: 0 every snapshot matches (or, with `--accept`, was written); 1 a snapshot
//! differs, is missing or is stray, or a snapshotted permutation does not compile; 2 usage
//! or I/O errors.

use std::path::PathBuf;

use luz_shader::snapshot::{self, Compared, SnapshotCase, State};
use luz_shader::{ExternalTools, Planned, Report, ShaderSet, check_streaming};

use crate::error::CommandError;
use crate::progress;
use crate::project::{self, Source};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The project file [default: the nearest luz.toml in the current folder or above it].
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Write nothing but `.snap.new` files; print each difference as a unified diff; fail on
    /// a difference, a missing snapshot or one no permutation refers to (for CI).
    #[arg(long, conflicts_with = "accept")]
    pub check: bool,
    /// Take the new outputs as the snapshots: write every `.snap` that differs or is missing,
    /// and remove the `.snap.new` files and the snapshots no permutation refers to.
    #[arg(long)]
    pub accept: bool,
    /// An include folder, after the project's (repeat for more).
    #[arg(short = 'I', long = "include-dir", value_name = "DIR")]
    pub include_dirs: Vec<PathBuf>,
}

/// What a run found, counted for its summary line.
#[derive(Default)]
struct Tally {
    matched: usize,
    changed: usize,
    missing: usize,
    strays: usize,
}

pub fn run(args: &Args) -> Result<(), CommandError> {
    let source = Source {
        config: args.config.as_deref(),
        shaders: None,
        max_lights: None,
    };
    let project = project::load(&source)?;
    let Some(snapshots) = &project.snapshots else {
        return Err(CommandError::usage(format!(
            "{}: no [snapshots] table: say where the snapshots go and which permutations have one (docs/config.md)",
            project
                .file
                .as_deref()
                .unwrap_or(project.dir.as_path())
                .display()
        )));
    };
    let set = project::shader_set(&project, &args.include_dirs)?;
    project::check_matches(&project, &set)?;
    let planned =
        snapshot::planned(&set, &project, project.run_targets()).map_err(CommandError::usage)?;
    let cases = compiled_cases(&set, &planned)?;
    let planned_names = snapshot::expected_names(&set, &planned);
    let dir = project::shown(&snapshots.dir);
    std::fs::create_dir_all(&dir)
        .map_err(|e| CommandError::usage(format!("cannot create {}: {e}", dir.display())))?;
    // Before any `.snap.new` is written; a pending change of a snapshot still referred to is
    // settled with it, not a stray.
    let strays: Vec<_> = snapshot::strays(&dir, &planned_names)
        .into_iter()
        .filter(|s| !s.is_pending_for(&planned_names))
        .collect();
    let mut tally = Tally::default();
    for c in snapshot::compare(&dir, &cases) {
        settle(args, &set, &c, &mut tally)?;
    }
    for stray in strays {
        // A file the project reads as a shader (a stage glob may name `*.snap`) is never a
        // stray to remove.
        let is_shader = std::fs::canonicalize(&stray.path).is_ok_and(|real| {
            set.keys_of_real(&real)
                .iter()
                .any(|k| set.file(k).is_some())
        });
        if is_shader {
            println!(
                "kept {}: a shader of the project, in the snapshot folder",
                stray.path.display()
            );
            continue;
        }
        tally.strays += 1;
        if args.accept {
            std::fs::remove_file(&stray.path).map_err(|e| {
                CommandError::usage(format!("cannot remove {}: {e}", stray.path.display()))
            })?;
            println!("removed {}", stray.path.display());
        } else {
            println!(
                "stray: {} (no permutation refers to it)",
                stray.path.display()
            );
        }
    }
    summary(args, &tally, cases.len())
}

/// The selected permutations compiled (naga alone), their outputs as cases; a permutation
/// that does not compile fails the run, with its diagnostics.
fn compiled_cases(set: &ShaderSet, planned: &[Planned]) -> Result<Vec<SnapshotCase>, CommandError> {
    let bar = progress::bar(planned.len() as u64, "compiling");
    let outcomes = check_streaming(
        set,
        planned,
        &ExternalTools::default(),
        &|_| bar.inc(1),
        &|_| true,
    );
    bar.finish_and_clear();
    let (good, bad): (Vec<_>, Vec<_>) = outcomes.into_iter().partition(|o| o.compiled.is_some());
    if !bad.is_empty() {
        let report = Report::for_entries(set, &luz_shader::entries(set), bad);
        eprint!("{}", report.to_human());
        return Err(CommandError::invalid(
            "snapshot: a snapshotted permutation does not compile (above); nothing was written",
        ));
    }
    Ok(snapshot::cases(
        good.iter().filter_map(|o| o.compiled.as_ref()),
        |_| true,
    ))
}

/// One case settled: a match counted; a difference or a missing snapshot written as the
/// snapshot (`--accept`) or beside it as `.snap.new`, and under `--check` its diff printed.
fn settle(
    args: &Args,
    set: &ShaderSet,
    c: &Compared,
    tally: &mut Tally,
) -> Result<(), CommandError> {
    let new_path = c.path.with_extension("snap.new");
    let write = |path: &PathBuf| {
        let source = set.display_path(&c.case.shader);
        luz_io::write_atomic(path, snapshot::snap_file(&source, c.case).as_bytes())
            .map_err(|e| CommandError::usage(format!("cannot write {}: {e}", path.display())))
    };
    let old = match &c.state {
        State::Matches => {
            tally.matched += 1;
            // A change waiting for review that the shaders no longer make.
            let _ = std::fs::remove_file(&new_path);
            return Ok(());
        }
        State::Differs { old } => {
            tally.changed += 1;
            old.as_str()
        }
        State::Missing { .. } => {
            tally.missing += 1;
            ""
        }
    };
    if args.accept {
        write(&c.path)?;
        let _ = std::fs::remove_file(&new_path);
        println!("wrote {}", c.path.display());
        return Ok(());
    }
    write(&new_path)?;
    match &c.state {
        State::Differs { .. } if args.check => {
            print!(
                "{}",
                snapshot::unified_diff(&c.path, old, c.case.contents.trim_end())
            );
        }
        State::Missing { .. } => println!(
            "missing: {} (the output is in {})",
            c.path.display(),
            new_path.display()
        ),
        _ => println!(
            "changed: {} (the output is in {})",
            c.path.display(),
            new_path.display()
        ),
    }
    Ok(())
}

/// The summary line, and the exit code: a difference, a missing snapshot or a stray fails
/// unless `--accept` took care of it.
fn summary(args: &Args, t: &Tally, cases: usize) -> Result<(), CommandError> {
    let line = format!(
        "{cases} snapshots: {} match, {} differ, {} missing, {} stray",
        t.matched, t.changed, t.missing, t.strays
    );
    println!("{line}");
    let open = t.changed + t.missing + t.strays;
    if args.accept || open == 0 {
        return Ok(());
    }
    Err(CommandError::invalid(
        if args.check && t.changed + t.missing == 0 {
            "snapshot --check: snapshot files no permutation refers to (above): remove them, or let `luz snapshot --accept` do it"
        } else if args.check {
            "snapshot --check: the snapshots are not what the shaders emit (above; .snap.new written beside them): review them with `cargo insta review`, or take them with `luz snapshot --accept`"
        } else {
            "snapshot: new outputs are written as .snap.new beside their snapshots: review them with `cargo insta review`, or take them with `luz snapshot --accept`"
        },
    ))
}
