//! `cargo xtask validate` as a user runs it: exit codes, the reported positions of the failing
//! fixtures under `tests/fixtures/shaders/`, and the three output formats.

mod common;

use std::path::Path;
use std::process::{Command, Output};

use common::{root, xtask};

use serde_json::Value;

fn json_lines(out: &Output) -> Vec<Value> {
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("not JSON ({e}): {l}")))
        .collect()
}

/// (fixture folder, diagnostic code, file the error is in, line, column)
const FIXTURES: &[(&str, &str, &str, u32, u32)] = &[
    ("syntax-error", "glsl", "syntax-error/syntax.frag", 6, 5),
    ("practica-fog", "glsl", "practica-fog/fog.frag", 19, 33),
    (
        "undefined-function",
        "glsl",
        "undefined-function/call.frag",
        7,
        22,
    ),
    (
        "type-mismatch",
        "validate",
        "type-mismatch/mismatch.frag",
        7,
        15,
    ),
    (
        "include-cycle",
        "include-cycle",
        "include-cycle/b.glsl",
        2,
        10,
    ),
    ("not-utf8", "not-utf8", "not-utf8/latin1.frag", 2, 6),
    ("empty-file", "empty-file", "empty-file/empty.frag", 1, 1),
    (
        "include-outside-root/shaders",
        "include",
        "include-outside-root/shaders/main.frag",
        2,
        10,
    ),
];

#[test]
fn each_failing_fixture_exits_1_at_its_exact_line_and_column() {
    for &(dir, code, file, line, column) in FIXTURES {
        let path = format!("tests/fixtures/shaders/{dir}");
        let out = xtask(&[
            "validate",
            "--shaders",
            &path,
            "--external",
            "off",
            "--format",
            "json",
        ]);
        assert_eq!(
            out.status.code(),
            Some(1),
            "{dir}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let lines = json_lines(&out);
        let diagnostics: Vec<&Value> = lines.iter().filter(|v| v["kind"] == "diagnostic").collect();
        assert_eq!(diagnostics.len(), 1, "{dir}: {lines:?}");
        let d = diagnostics[0];
        assert_eq!(d["code"], code, "{dir}");
        assert_eq!(d["file"], format!("tests/fixtures/shaders/{file}"), "{dir}");
        assert_eq!(
            (d["line"].as_u64(), d["column"].as_u64()),
            (Some(line.into()), Some(column.into())),
            "{dir}"
        );
        let summary = lines.last().unwrap();
        assert_eq!(summary["kind"], "summary");
        assert_eq!(summary["exit_code"], 1);
        assert_eq!(summary["invalid"], 1);
    }
}

#[test]
fn glslang_catches_what_naga_lets_through_at_the_original_line() {
    let path = "tests/fixtures/shaders/reserved-word";
    let naga_only = xtask(&["validate", "--shaders", path, "--external", "off"]);
    assert_eq!(
        naga_only.status.code(),
        Some(0),
        "naga accepts the reserved word"
    );
    // CI installs glslang-tools and spirv-tools: `require` makes their absence a failure.
    let out = xtask(&[
        "validate",
        "--shaders",
        path,
        "--external",
        "require",
        "--format",
        "json",
    ]);
    assert_eq!(
        out.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let lines = json_lines(&out);
    let d = lines
        .iter()
        .find(|v| v["kind"] == "diagnostic")
        .expect("a diagnostic");
    assert_eq!(d["code"], "glslang");
    assert!(
        d["message"].as_str().unwrap().contains("Reserved word"),
        "{d}"
    );
    assert_eq!(
        d["file"],
        "tests/fixtures/shaders/reserved-word/reserved.frag"
    );
    assert_eq!(
        (d["line"].as_u64(), d["column"].as_u64()),
        (Some(5), Some(11))
    );
}

#[test]
fn the_practicals_fog_names_the_field_that_does_not_exist() {
    let out = xtask(&[
        "validate",
        "--shaders",
        "tests/fixtures/shaders/practica-fog",
        "--external",
        "off",
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("Unknown field: df"), "{text}");
    assert!(text.contains("fog.frag:19:33"), "{text}");
    assert!(
        text.contains("fog.df * z"),
        "the source line is shown: {text}"
    );
}

#[test]
fn human_diagnostics_match_their_reviewed_snapshots() {
    let snapshot_dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/snapshots/diagnostics");
    let mut names = Vec::new();
    for &(dir, ..) in FIXTURES {
        let path = format!("tests/fixtures/shaders/{dir}");
        let out = xtask(&["validate", "--shaders", &path, "--external", "off"]);
        assert_eq!(out.status.code(), Some(1));
        let name = dir.replace('/', "-");
        insta::with_settings!({
            snapshot_path => snapshot_dir.clone(),
            prepend_module_to_snapshot => false,
            omit_expression => true,
        }, {
            insta::assert_snapshot!(name.as_str(), String::from_utf8_lossy(&out.stdout));
        });
        names.push(format!("{name}.snap"));
    }
    // No snapshot without a fixture.
    for entry in std::fs::read_dir(&snapshot_dir).unwrap() {
        let file = entry.unwrap().file_name().to_string_lossy().into_owned();
        assert!(
            names.contains(&file),
            "unreferenced snapshot {file}: delete it or add its fixture"
        );
    }
}

#[test]
fn the_repository_validates_with_its_snapshots() {
    let out = xtask(&["validate", "--external", "off", "--format", "json"]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    let lines = json_lines(&out);
    let summary = lines.last().unwrap();
    let permutations = summary["permutations"].as_u64().unwrap();
    assert!(permutations >= 129, "{summary}");
    assert_eq!(summary["valid"].as_u64(), Some(permutations));
    assert_eq!(summary["errors"], 0);
    assert_eq!(
        summary["snapshots"]["checked"],
        summary["snapshots"]["matched"]
    );
    assert!(summary["snapshots"]["checked"].as_u64().unwrap() >= 16);
    let first = &lines[0];
    assert_eq!(first["kind"], "permutation");
    assert!(first["defines"].is_object());
}

#[test]
fn list_prints_every_permutation_with_its_defines() {
    let out = xtask(&[
        "validate",
        "--list",
        "--format",
        "json",
        "--max-lights",
        "1",
    ]);
    assert_eq!(out.status.code(), Some(0));
    let lines = json_lines(&out);
    let frag: Vec<&Value> = lines
        .iter()
        .filter(|v| v["shader"] == "phong.frag")
        .collect();
    // 2 × 2 × 2 counts × fog, plus what the scenes need beyond that.
    assert!(frag.len() >= 16, "{}", frag.len());
    assert!(
        frag.iter()
            .any(|v| v["permutation"] == "p1-d1-s1-fog" && v["defines"]["FOG"] == "1")
    );
    let vert: Vec<&Value> = lines
        .iter()
        .filter(|v| v["shader"] == "phong.vert")
        .collect();
    assert_eq!(vert.len(), 1);
    assert_eq!(vert[0]["permutation"], "default");
}

#[test]
fn sarif_output_is_sarif_2_1_0_with_regions() {
    let out = xtask(&[
        "validate",
        "--shaders",
        "tests/fixtures/shaders/syntax-error",
        "--external",
        "off",
        "--format",
        "sarif",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let log: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(log["version"], "2.1.0");
    let result = &log["runs"][0]["results"][0];
    assert_eq!(result["ruleId"], "glsl");
    assert_eq!(result["level"], "error");
    let location = &result["locations"][0]["physicalLocation"];
    assert_eq!(
        location["artifactLocation"]["uri"],
        "tests/fixtures/shaders/syntax-error/syntax.frag"
    );
    assert_eq!(location["region"]["startLine"], 6);
    assert_eq!(location["region"]["startColumn"], 5);
    assert_eq!(log["runs"][0]["tool"]["driver"]["name"], "luz");
    assert_eq!(location["artifactLocation"]["uriBaseId"], "SRCROOT");
    let base = log["runs"][0]["originalUriBaseIds"]["SRCROOT"]["uri"]
        .as_str()
        .unwrap();
    assert!(
        base.starts_with("file:///") && base.ends_with('/'),
        "{base}"
    );
}

#[test]
fn a_narrower_matrix_still_checks_every_snapshot() {
    let out = xtask(&[
        "validate",
        "--max-lights",
        "1",
        "--external",
        "off",
        "--format",
        "json",
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    let summary = json_lines(&out).pop().unwrap();
    assert!(summary["permutations"].as_u64().unwrap() < 129);
    assert_eq!(
        summary["snapshots"]["matched"],
        summary["snapshots"]["checked"]
    );
    assert!(summary["snapshots"]["checked"].as_u64().unwrap() >= 16);
}

#[test]
fn usage_and_io_errors_exit_2() {
    assert_eq!(
        xtask(&["validate", "--format", "yaml"]).status.code(),
        Some(2)
    );
    assert_eq!(
        xtask(&["validate", "--max-lights", "17"]).status.code(),
        Some(2)
    );
    assert_eq!(
        xtask(&["validate", "--list", "--format", "sarif"])
            .status
            .code(),
        Some(2)
    );
    let out = xtask(&["validate", "--shaders", "tests/fixtures/no-such-folder"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no-such-folder"));
    // With --format json the error is a JSON object on stdout too.
    let out = xtask(&[
        "validate",
        "--shaders",
        "tests/fixtures/no-such-folder",
        "--format",
        "json",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let error = &json_lines(&out)[0];
    assert_eq!(error["kind"], "error");
    assert_eq!(error["exit_code"], 2);
    assert!(
        error["message"]
            .as_str()
            .unwrap()
            .contains("no-such-folder")
    );
}

#[test]
fn external_require_without_the_tools_says_what_to_install() {
    let out = Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(["validate", "--external", "require"])
        .current_dir(root())
        .env("PATH", "/nonexistent")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("spirv-tools") && err.contains("glslang-tools"),
        "{err}"
    );
}

#[test]
fn emit_writes_expanded_glsl_that_glslang_accepts_and_spirv_that_spirv_val_accepts() {
    let dir = tempfile::tempdir().unwrap();
    let out = xtask(&[
        "validate",
        "--external",
        "off",
        "--emit",
        dir.path().to_str().unwrap(),
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    let base = dir.path().join("phong.frag");
    let glsl = std::fs::read_to_string(base.join("p2-d1-s1-fog.glsl")).unwrap();
    assert!(
        glsl.starts_with("#version 450\n#define NUM_PLIGHTS 2\n"),
        "{}",
        &glsl[..80]
    );
    assert!(!glsl.contains("#include"), "includes are resolved");
    assert!(base.join("p2-d1-s1-fog.wgsl").is_file());
    let count = std::fs::read_dir(&base).unwrap().count();
    assert!(count >= 3 * 128, "{count} files");
    // The emitted files are read by Khronos' tools as they are (CI installs both).
    let glslang = Command::new("glslangValidator")
        .args(["-V", "-S", "frag", "-o", "/dev/null"])
        .arg(base.join("p2-d1-s1-fog.glsl"))
        .output()
        .expect("glslangValidator is installed (apt-get install glslang-tools)");
    assert!(
        glslang.status.success(),
        "{}",
        String::from_utf8_lossy(&glslang.stdout)
    );
    let spirv_val = Command::new("spirv-val")
        .args(["--target-env", "vulkan1.1"])
        .arg(base.join("p2-d1-s1-fog.spv"))
        .output()
        .expect("spirv-val is installed (apt-get install spirv-tools)");
    assert!(
        spirv_val.status.success(),
        "{}",
        String::from_utf8_lossy(&spirv_val.stderr)
    );
}
