//! Running the built `xtask` binary from the workspace root, as a user runs `cargo xtask`.

use std::process::{Command, Output};

use luz_test_support::expect::Fixture;
pub use luz_test_support::{expect, fixture, fixtures, root};
use serde_json::Value;

/// `xtask ARGS` in the workspace root, with `CI` unset (so that output does not depend on it).
pub fn xtask(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(args)
        .current_dir(root())
        .env_remove("CI")
        .output()
        .expect("xtask runs")
}

/// Each line of `out`'s stdout as JSON (a command run with `--format json`).
pub fn json_lines(out: &Output) -> Vec<Value> {
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("not JSON ({e}): {l}")))
        .collect()
}

/// `validate` on `fixture` as its `expect.toml` says (`--external`, `--targets`,
/// `--max-lights`), with `extra`.
pub fn validate_fixture(fixture: &Fixture, extra: &[&str]) -> Output {
    let max_lights = fixture.max_lights.map(|n| n.to_string());
    let mut args = vec![
        "validate",
        "--shaders",
        &fixture.shown,
        "--external",
        fixture.external.arg(),
    ];
    if let Some(targets) = &fixture.targets {
        args.extend(["--targets", targets]);
    }
    if let Some(n) = &max_lights {
        args.extend(["--max-lights", n]);
    }
    xtask(&[&args[..], extra].concat())
}

/// Asserts that a `validate --format json` run of `fixture` ([`validate_fixture`]) reported
/// what its `expect.toml` says: the exit code; for a failing one, its number of diagnostics,
/// each of its code at its file, line and column, and as many permutations invalid; for a valid
/// one, no diagnostic, no permutation invalid and some valid. Returns the run's JSON lines.
pub fn assert_reported(out: &Output, fixture: &Fixture) -> Vec<Value> {
    let name = &fixture.shown;
    assert_eq!(
        out.status.code(),
        Some(fixture.exit()),
        "{name}: {}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    let lines = json_lines(out);
    let diagnostics: Vec<&Value> = lines.iter().filter(|v| v["kind"] == "diagnostic").collect();
    let count = fixture.error.as_ref().map_or(0, |e| e.count);
    assert_eq!(diagnostics.len(), count, "{name}: {lines:?}");
    if let Some(e) = &fixture.error {
        for d in &diagnostics {
            assert_eq!(d["code"], e.code.as_str(), "{name}: {d}");
            assert_eq!(d["file"], e.file.as_str(), "{name}: {d}");
            assert_eq!(
                (d["line"].as_u64(), d["column"].as_u64()),
                (Some(e.line.into()), Some(e.column.into())),
                "{name}: {d}"
            );
        }
    }
    let summary = lines.last().unwrap();
    assert_eq!(summary["kind"], "summary", "{name}");
    assert_eq!(summary["exit_code"], fixture.exit(), "{name}: {summary}");
    assert_eq!(summary["invalid"], fixture.invalid(), "{name}: {summary}");
    if let Some(e) = &fixture.error {
        let severity = if e.warning { "warning" } else { "error" };
        assert!(
            diagnostics.iter().all(|d| d["severity"] == severity),
            "{name}: {diagnostics:?}"
        );
    }
    if fixture.exit() == 0 {
        // Valid, not skipped: some permutation was checked.
        assert!(summary["valid"].as_u64() > Some(0), "{name}: {summary}");
    }
    lines
}
