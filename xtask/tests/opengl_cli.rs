//! `cargo xtask validate` on OpenGL GLSL (`#version 330 core`, loose uniforms): the fixtures
//! under `tests/fixtures/opengl/`, each checked by glslangValidator (its OpenGL rules, and its
//! relaxed Vulkan rules to SPIR-V) and naga. glslangValidator runs on this path whatever
//! `--external` says: it is the front end. Each fixture is a single permutation (two glslang
//! runs; `type-error` two permutations), the valid one a small matrix.

mod common;

use std::path::Path;
use std::process::Output;

use common::{assert_one_diagnostic, json_lines, xtask};
use serde_json::Value;

/// (fixture folder, diagnostic code, file the finding is in, line, column)
const FIXTURES: &[(&str, &str, &str, u32, u32)] = &[
    // An error in an included file, below the `#define FOG 1` luz writes (FOG spans the
    // matrix; only the `fog` permutation includes the error): at its own line.
    ("type-error", "opengl-glsl", "type-error/fog.glsl", 11, 13),
    // On the line that uses the light define the file fixes.
    ("undeclared", "opengl-glsl", "undeclared/point.frag", 16, 71),
    // Valid OpenGL GLSL that the path cannot carry: shown at the `#version` line.
    (
        "sampler-struct",
        "opengl-path",
        "sampler-struct/textured.frag",
        1,
        1,
    ),
    ("version-120", "opengl-path", "version-120/old.frag", 1, 1),
    // GLSL ES 1.00 has no SPIR-V path: one finding at `#version`, no follow-on at `varying`.
    ("version-100", "opengl-path", "version-100/s.frag", 1, 1),
    // A plain `uniform sampler2D`: glslang's combined image sampler, said as such.
    ("sampler2d", "opengl-path", "sampler2d/s.frag", 1, 1),
    // A location on some inputs only: the clash, with what to do.
    (
        "partial-locations",
        "opengl-path",
        "partial-locations/m.vert",
        1,
        1,
    ),
    // No `main`: an error in the shader, not of the path.
    ("no-main", "opengl-glsl", "no-main/nomain.frag", 1, 1),
    // `nope` is undeclared; the caret is on it, not inside the `nope2` before it.
    ("substring", "opengl-glsl", "substring/m.frag", 5, 37),
];

#[test]
fn each_opengl_fixture_exits_1_at_its_line_and_its_human_report_matches_its_snapshot() {
    let snapshot_dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/snapshots/opengl");
    let mut names = Vec::new();
    for &(dir, code, file, line, column) in FIXTURES {
        let path = format!("tests/fixtures/opengl/{dir}");
        let args = ["validate", "--shaders", &path, "--external", "off"];
        let out = xtask(&[&args[..], &["--format", "json"]].concat());
        let lines = assert_one_diagnostic(
            &out,
            "tests/fixtures/opengl",
            (dir, code, file, line, column),
        );
        assert_eq!(lines.last().unwrap()["exit_code"], 1, "{dir}");

        let human = xtask(&args);
        assert_eq!(human.status.code(), Some(1), "{dir}");
        insta::with_settings!({
            snapshot_path => snapshot_dir.clone(),
            prepend_module_to_snapshot => false,
            omit_expression => true,
        }, {
            insta::assert_snapshot!(dir, String::from_utf8_lossy(&human.stdout));
        });
        names.push(format!("{dir}.snap"));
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
        "tests/fixtures/opengl/sampler-struct",
        "--format",
        "sarif",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let log: Value = serde_json::from_slice(&out.stdout).unwrap();
    let result = &log["runs"][0]["results"][0];
    assert_eq!(result["ruleId"], "opengl-path");
    let text = result["message"]["text"].as_str().unwrap();
    assert!(
        text.contains("naga's SPIR-V front end cannot read"),
        "{text}"
    );
    let shown = String::from_utf8_lossy(
        &xtask(&[
            "validate",
            "--shaders",
            "tests/fixtures/opengl/sampler-struct",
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
    let out = xtask(&[
        "validate",
        "--shaders",
        "tests/fixtures/opengl/core-450",
        "--external",
        "require",
        "--format",
        "json",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let lines = json_lines(&out);
    let d = lines.iter().find(|v| v["kind"] == "diagnostic").unwrap();
    assert_eq!(d["code"], "glsl", "{d}");
    assert_eq!(
        (d["line"].as_u64(), d["column"].as_u64()),
        (Some(3), Some(14))
    );
    let notes = d["notes"].to_string();
    assert!(notes.contains("`#version 430 core` or below"), "{notes}");
}
