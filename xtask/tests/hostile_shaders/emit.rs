//! `--emit` and `--list`: what the command line refuses before the run, and a write that fails
//! during it.

use super::{folder, summary, validate_json};
use crate::common::{json_lines, xtask};
use serde_json::Value;

#[test]
fn list_with_emit_is_a_usage_error() {
    let dir = tempfile::tempdir().unwrap();
    let out = xtask(&["validate", "--list", "--emit", dir.path().to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--emit") && err.contains("--list"), "{err}");
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

#[test]
fn emit_into_the_shader_folder_is_refused_before_the_run() {
    let dir = folder(&[]);
    for target in [dir.path().to_path_buf(), dir.path().join("out")] {
        let out = xtask(&[
            "validate",
            "--shaders",
            dir.path().to_str().unwrap(),
            "--emit",
            target.to_str().unwrap(),
            "--format",
            "json",
        ]);
        assert_eq!(out.status.code(), Some(2));
        let lines = json_lines(&out);
        // Refused before the run: no report, one error.
        assert_eq!(lines.len(), 1, "{lines:?}");
        assert_eq!(lines[0]["kind"], "error");
        assert!(
            lines[0]["message"]
                .as_str()
                .unwrap()
                .contains("inside the shader folder")
        );
    }
    assert!(!dir.path().join("out").exists());
    assert!(!dir.path().join("good.frag").is_dir());
}

#[test]
fn a_failed_emit_is_in_the_report_with_exit_code_2() {
    let dir = folder(&[]);
    let emit = tempfile::tempdir().unwrap();
    // `good.frag` must become a folder of the emitted files: a file there makes that fail.
    std::fs::write(emit.path().join("good.frag"), "in the way").unwrap();
    let (code, lines) = validate_json(dir.path(), &["--emit", emit.path().to_str().unwrap()]);
    assert_eq!(code, Some(2));
    let s = summary(&lines);
    assert_eq!(s["exit_code"], 2, "{s}");
    assert!(s["error"].as_str().unwrap().contains("good.frag"), "{s}");
    let out = xtask(&[
        "validate",
        "--shaders",
        dir.path().to_str().unwrap(),
        "--external",
        "off",
        "--format",
        "sarif",
        "--emit",
        emit.path().to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let log: Value = serde_json::from_slice(&out.stdout).unwrap();
    let invocation = &log["runs"][0]["invocations"][0];
    assert_eq!(invocation["executionSuccessful"], false);
    assert_eq!(invocation["exitCode"], 2);
}
