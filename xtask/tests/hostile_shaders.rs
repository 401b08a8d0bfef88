//! `cargo xtask validate` on shaders it was not written for: each input a user can write is
//! refused with a place, or accepted, and never crashes the run or loses the other shaders'
//! results. One module per subject; the large inputs are generated into a temporary folder.
//! What a fixture of `tests/fixtures/shaders/` reports is its `expect.toml`'s (checked by
//! `validate_cli.rs`): the tests here that run a fixture check only what the sidecar does not say.

mod emit;
mod files;
mod layouts;
mod preprocessor;
mod sizes;
mod targets;
mod text;
mod tools;

use std::path::Path;

use crate::common::{json_lines, xtask};
use serde_json::Value;

fn validate_json(dir: &Path, extra: &[&str]) -> (Option<i32>, Vec<Value>) {
    let mut args = vec![
        "validate",
        "--shaders",
        dir.to_str().unwrap(),
        "--external",
        "off",
        "--format",
        "json",
    ];
    args.extend_from_slice(extra);
    let out = xtask(&args);
    (out.status.code(), json_lines(&out))
}

fn diagnostics(lines: &[Value]) -> Vec<&Value> {
    lines.iter().filter(|v| v["kind"] == "diagnostic").collect()
}

fn summary(lines: &[Value]) -> &Value {
    let last = lines.last().expect("a summary");
    assert_eq!(last["kind"], "summary", "{lines:?}");
    last
}

/// (code, file name, line, column) of a diagnostic.
fn place(d: &Value) -> (String, String, u64, u64) {
    let file = d["file"].as_str().unwrap_or("<none>");
    (
        d["code"].as_str().unwrap().to_string(),
        file.rsplit('/').next().unwrap().to_string(),
        d["line"].as_u64().unwrap_or(0),
        d["column"].as_u64().unwrap_or(0),
    )
}

const HEAD: &str = "#version 450\nlayout(location = 0) out vec4 fragColor;\n";

/// A folder with `good.frag` (valid) and the given files beside it.
fn folder(files: &[(&str, &[u8])]) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let good = format!("{HEAD}void main() {{ fragColor = vec4(1.0); }}\n");
    std::fs::write(dir.path().join("good.frag"), good).unwrap();
    for (name, bytes) in files {
        let path = dir.path().join(name);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, bytes).unwrap();
    }
    dir
}

/// The other shader's result is kept: `good.frag` has its valid permutation in the report.
fn assert_good_kept(lines: &[Value]) {
    assert!(
        lines.iter().any(|v| v["kind"] == "permutation"
            && v["shader"] == "good.frag"
            && v["valid"] == true),
        "{lines:?}"
    );
}

/// The exit code, (code, line, column) of each diagnostic, and the diagnostics.
type Diagnosed = (Option<i32>, Vec<(String, u64, u64)>, Vec<Value>);

/// (code, line, column) of each diagnostic of one shader `s.frag`/`s.vert` validated with `args`.
fn diagnose(name: &str, text: &str, args: &[&str]) -> Diagnosed {
    diagnose_with_path(name, text, args, None)
}

/// [`diagnose`] with `PATH` set to `path` (where the external tools are looked up).
fn diagnose_with_path(name: &str, text: &str, args: &[&str], path: Option<&str>) -> Diagnosed {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join(name), text).unwrap();
    let mut all = vec![
        "validate",
        "--shaders",
        dir.path().to_str().unwrap(),
        "--format",
        "json",
    ];
    all.extend_from_slice(args);
    let out = match path {
        None => xtask(&all),
        Some(path) => std::process::Command::new(env!("CARGO_BIN_EXE_xtask"))
            .args(&all)
            .current_dir(crate::common::root())
            .env("PATH", path)
            .env("LUZ_KHRONOS", "binaries")
            .env_remove("CI")
            .output()
            .expect("xtask runs"),
    };
    let lines = json_lines(&out);
    let d: Vec<Value> = diagnostics(&lines).into_iter().cloned().collect();
    let places = d.iter().map(|d| {
        let (code, _, line, column) = place(d);
        (code, line, column)
    });
    (out.status.code(), places.collect(), d)
}
