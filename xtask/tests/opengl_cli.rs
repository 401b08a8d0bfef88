//! `cargo xtask validate` on OpenGL GLSL (`#version 330 core`, loose uniforms): the fixtures
//! under `tests/fixtures/opengl/`, each checked by glslangValidator (its OpenGL rules, and its
//! relaxed Vulkan rules to SPIR-V) and naga. glslangValidator runs on this path whatever
//! `--external` says: it is the front end. Each fixture says what it must report in its
//! `expect.toml`; each is a single permutation (two glslang runs; `type-error` two
//! permutations), the valid one a small matrix.

use crate::common;

use std::path::Path;
use std::process::Output;

use crate::common::expect::External;
use crate::common::{assert_reported, fixture, fixtures, json_lines, validate_fixture, xtask};
use serde_json::Value;

/// Each fixture of `tests/fixtures/opengl/` reports what its `expect.toml` says, and a failing
/// one's human report matches its snapshot.
#[test]
fn each_opengl_fixture_reports_what_its_expect_toml_says_and_matches_its_snapshot() {
    let snapshot_dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/snapshots/opengl");
    let mut names = Vec::new();
    for f in fixtures("opengl") {
        let out = validate_fixture(&f, &["--format", "json"]);
        assert_reported(&out, &f);
        if f.error.is_none() {
            continue;
        }
        let human = validate_fixture(&f, &[]);
        assert_eq!(human.status.code(), Some(f.exit()), "{}", f.name);
        insta::with_settings!({
            snapshot_path => snapshot_dir.clone(),
            prepend_module_to_snapshot => false,
            omit_expression => true,
        }, {
            insta::assert_snapshot!(f.name.as_str(), String::from_utf8_lossy(&human.stdout));
        });
        names.push(format!("{}.snap", f.name));
    }
    for entry in std::fs::read_dir(&snapshot_dir).unwrap() {
        let file = entry.unwrap().file_name().to_string_lossy().into_owned();
        assert!(
            names.contains(&file),
            "unreferenced snapshot {file}: delete it or add its fixture"
        );
    }
}

#[test]
fn a_limitation_of_the_path_is_not_reported_as_an_error_in_the_shader() {
    let out = xtask(&[
        "validate",
        "--shaders",
        "tests/fixtures/opengl/sampler-struct-argument",
        "--format",
        "sarif",
    ]);
    assert_eq!(out.status.code(), Some(0));
    let log: Value = serde_json::from_slice(&out.stdout).unwrap();
    let result = &log["runs"][0]["results"][0];
    assert_eq!(result["ruleId"], "opengl-path");
    let text = result["message"]["text"].as_str().unwrap();
    assert!(text.contains("inside a struct"), "{text}");
    let shown = String::from_utf8_lossy(
        &xtask(&[
            "validate",
            "--shaders",
            "tests/fixtures/opengl/sampler-struct-argument",
        ])
        .stdout,
    )
    .into_owned();
    assert!(shown.contains("not an error in the shader"), "{shown}");
}

#[test]
fn the_practicals_lights_in_glsl_330_validate_over_the_matrix_and_emit_wgsl() {
    let path = "tests/fixtures/opengl/lights";
    // The light defines span the matrix for an OpenGL shader too: 2^3 counts × fog at N = 1.
    let list = xtask(&["validate", "--shaders", path, "--max-lights", "1", "--list"]);
    assert_eq!(list.status.code(), Some(0));
    let listed = String::from_utf8_lossy(&list.stdout);
    assert_eq!(
        listed
            .lines()
            .filter(|l| l.starts_with("lights.frag"))
            .count(),
        16
    );
    assert!(listed.contains("p1-d1-s1-fog"), "{listed}");

    // Checked at N = 0 (three permutations, six glslang runs); the lights themselves are
    // compiled by crates/luz-shader/tests/opengl.rs.
    let emit = tempfile::tempdir().unwrap();
    let emit_dir = emit.path().to_str().unwrap();
    let out = xtask(&[
        "validate",
        "--shaders",
        path,
        "--max-lights",
        "0",
        "--external",
        "require",
        "--format",
        "json",
        "--emit",
        emit_dir,
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    let lines = json_lines(&out);
    let summary = lines.last().unwrap();
    assert_eq!(summary["permutations"], 3, "{summary}");
    assert_eq!(summary["invalid"], 0, "{summary}");
    for file in [
        "lights.frag/p0-d0-s0-fog.wgsl",
        "lights.frag/p0-d0-s0-fog.spv",
        "lights.frag/p0-d0-s0-fog.glsl",
        "lights.vert/default.wgsl",
    ] {
        assert!(emit.path().join(file).is_file(), "{file}");
    }
    let wgsl = std::fs::read_to_string(emit.path().join("lights.frag/p0-d0-s0-fog.wgsl")).unwrap();
    assert!(wgsl.contains("@fragment"), "{wgsl}");

    // `--reflect` names glslang's unnamed default uniform block by its type alone, and the
    // summary says that glslangValidator ran although `--external off`.
    let shown = xtask(&[
        "validate",
        "--shaders",
        path,
        "--max-lights",
        "0",
        "--external",
        "off",
        "--reflect",
    ]);
    let shown = String::from_utf8_lossy(&shown.stdout);
    assert!(
        shown.contains("binding 0: uniform (gl_DefaultUniformBlock)"),
        "{shown}"
    );
    assert!(!shown.contains("naga only"), "{shown}");
}

#[test]
fn without_glslang_an_opengl_shader_is_a_missing_prerequisite_naming_its_package() {
    let empty = tempfile::tempdir().unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args([
            "validate",
            "--shaders",
            "tests/fixtures/opengl/version-120",
            "--external",
            "off",
        ])
        .current_dir(common::root())
        .env("PATH", empty.path())
        .env("LUZ_KHRONOS", "binaries")
        .env_remove("CI")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("glslangValidator"), "{err}");
    assert!(err.contains("glslang-tools"), "{err}");
    assert!(err.contains("old.frag"), "{err}");
}

/// `xtask validate --shaders DIR --external off --format json` with `tool` as the only
/// glslangValidator on PATH (a shell script).
fn validate_with_fake_glslang(dir: &str, tool: &str, env: &[(&str, &str)]) -> Output {
    use std::os::unix::fs::PermissionsExt;
    let bin = tempfile::tempdir().unwrap();
    let fake = bin.path().join("glslangValidator");
    std::fs::write(&fake, format!("#!/bin/sh\n{tool}\n")).unwrap();
    std::fs::set_permissions(&fake, std::fs::Permissions::from_mode(0o755)).unwrap();
    let path = format!("{}:/usr/bin:/bin", bin.path().display());
    let mut command = std::process::Command::new(env!("CARGO_BIN_EXE_xtask"));
    command
        .args(["validate", "--shaders", dir, "--external", "off"])
        .current_dir(common::root())
        .env("PATH", path)
        .env("LUZ_KHRONOS", "binaries")
        .env_remove("CI");
    for (k, v) in env {
        command.env(k, v);
    }
    command.output().unwrap()
}

#[test]
fn a_glslang_that_crashes_or_hangs_is_a_tool_failure_not_an_error_in_the_shader() {
    // Killed by SIGSEGV, in both permutations of `type-error`: exit 2, `tool`, "crashed".
    let out = validate_with_fake_glslang("tests/fixtures/opengl/type-error", "kill -SEGV $$", &[]);
    let shown = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(2), "{shown}");
    assert!(shown.contains("error[tool]"), "{shown}");
    assert!(shown.contains("crashed (killed by signal 11)"), "{shown}");
    assert!(!shown.contains("opengl-glsl"), "{shown}");
    assert!(
        shown.contains("the same error in 1 more permutation\n"),
        "{shown}"
    );
    assert!(shown.contains("type-error/fogged.frag:1:1"), "{shown}");

    // One that hangs is stopped at the timeout (1 s here, 60 s by default).
    let out = validate_with_fake_glslang(
        "tests/fixtures/opengl/substring",
        "exec sleep 30",
        &[("LUZ_TOOL_TIMEOUT_SECS", "1")],
    );
    let shown = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(2), "{shown}");
    assert!(shown.contains("error[tool]"), "{shown}");
    assert!(
        shown.contains("ran for more than 1 s and was stopped"),
        "{shown}"
    );
}

#[test]
fn a_glsl_450_core_shader_with_loose_uniforms_is_told_to_take_an_opengl_version() {
    // Its `expect.toml`: `glsl` at the loose uniform, with the Khronos tools (`require`).
    let f = fixture("opengl", "core-450");
    assert_eq!(f.external, External::Require);
    let out = validate_fixture(&f, &["--format", "json"]);
    let lines = assert_reported(&out, &f);
    let d = lines.iter().find(|v| v["kind"] == "diagnostic").unwrap();
    assert_eq!(d["code"], "glsl", "{d}");
    let notes = d["notes"].to_string();
    assert!(notes.contains("`#version 430 core` or below"), "{notes}");
}
