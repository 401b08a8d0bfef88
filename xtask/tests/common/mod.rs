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
