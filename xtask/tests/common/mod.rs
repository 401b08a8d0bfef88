//! Running the built `xtask` binary from the workspace root, as a user runs `cargo xtask`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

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
