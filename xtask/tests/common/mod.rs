//! Running the built `xtask` binary from the workspace root, as a user runs `cargo xtask`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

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
#[allow(dead_code)] // not every test file reads JSON
pub fn json_lines(out: &Output) -> Vec<Value> {
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("not JSON ({e}): {l}")))
        .collect()
}

/// Asserts that a `validate --format json` run on the fixture folder `dir` (under `fixtures`,
/// the repository's fixture folder of its kind) exited 1 with exactly one diagnostic, of `code`,
/// at `file`:`line`:`column`; returns the run's JSON lines.
#[allow(dead_code)] // only the fixture tests
pub fn assert_one_diagnostic(
    out: &Output,
    fixtures: &str,
    (dir, code, file, line, column): (&str, &str, &str, u32, u32),
) -> Vec<Value> {
    assert_eq!(
        out.status.code(),
        Some(1),
        "{dir}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let lines = json_lines(out);
    let diagnostics: Vec<&Value> = lines.iter().filter(|v| v["kind"] == "diagnostic").collect();
    assert_eq!(diagnostics.len(), 1, "{dir}: {lines:?}");
    let d = diagnostics[0];
    assert_eq!(d["code"], code, "{dir}");
    assert_eq!(d["file"], format!("{fixtures}/{file}"), "{dir}");
    assert_eq!(
        (d["line"].as_u64(), d["column"].as_u64()),
        (Some(line.into()), Some(column.into())),
        "{dir}"
    );
    lines
}
