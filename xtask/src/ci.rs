//! `cargo xtask ci`: everything CI checks, in one command. `.ci/run` installs the prerequisites
//! and runs this.

use std::process::Command;
use std::time::Instant;

use luz::CommandError;
use luz::project::root as workspace_root;

/// The steps, in order; the first failure stops the run.
const STEPS: &[(&str, &[&str])] = &[
    ("formatting", &["fmt", "--all", "--", "--check"]),
    (
        "clippy",
        &[
            "clippy",
            "--workspace",
            "--all-targets",
            "--",
            "-D",
            "warnings",
        ],
    ),
    ("tests", &["test", "--workspace"]),
    (
        "validate",
        &[
            "run",
            "--quiet",
            "--package",
            "xtask",
            "--",
            "validate",
            "--external",
            "require",
            "--deny-not-transpiled",
        ],
    ),
];

pub fn run() -> Result<(), CommandError> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string());
    let start = Instant::now();
    for (name, args) in STEPS {
        println!("== {name}: cargo {}", args.join(" "));
        let step = Instant::now();
        let status = Command::new(&cargo)
            .args(*args)
            .current_dir(workspace_root())
            .status()
            .map_err(|e| CommandError::usage(format!("cannot run {cargo}: {e}")))?;
        if !status.success() {
            return Err(CommandError::invalid(format!(
                "ci: step `{name}` failed ({status}) after {:.1} s",
                step.elapsed().as_secs_f64()
            )));
        }
        println!("== {name}: ok in {:.1} s", step.elapsed().as_secs_f64());
    }
    println!(
        "ci: all steps passed in {:.1} s",
        start.elapsed().as_secs_f64()
    );
    Ok(())
}
