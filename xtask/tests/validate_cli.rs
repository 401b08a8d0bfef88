//! `cargo xtask validate` as a user runs it: exit codes, what each fixture under
//! `tests/fixtures/shaders/` must report (its `expect.toml`: code, file, line, column), and the
//! three output formats.

use std::path::Path;
use std::process::{Command, Output};

use crate::common::expect::{External, Fixture};
use crate::common::{
    assert_reported, fixture, fixtures, json_lines, root, validate_fixture, xtask,
};

use serde_json::Value;

/// The fixtures of `tests/fixtures/shaders/`, each with its `expect.toml`.
fn shader_fixtures() -> Vec<Fixture> {
    fixtures("shaders")
}

#[test]
fn each_fixture_reports_what_its_expect_toml_says() {
    for f in shader_fixtures() {
        let out = validate_fixture(&f, &["--format", "json"]);
        assert_reported(&out, &f);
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
    // CI installs glslang-tools and spirv-tools: its `expect.toml` says `external = "require"`,
    // which makes their absence a failure.
    let f = fixture("shaders", "reserved-word");
    assert_eq!(f.shown, path);
    assert_eq!(f.external, External::Require);
    let out = validate_fixture(&f, &["--format", "json"]);
    let lines = assert_reported(&out, &f);
    let d = lines
        .iter()
        .find(|v| v["kind"] == "diagnostic")
        .expect("a diagnostic");
    assert_eq!(d["code"], "glslang");
    assert!(
        d["message"].as_str().unwrap().contains("Reserved word"),
        "{d}"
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

/// The name of a fixture's snapshot: the folder validated, under `tests/fixtures/shaders/`,
/// with `-` for `/`.
fn snapshot_name(f: &Fixture) -> String {
    let dir = f.shown.strip_prefix("tests/fixtures/shaders/").unwrap();
    dir.replace('/', "-")
}

/// Every fixture's human report that has a diagnostic, as its `expect.toml` says to run it.
#[test]
fn human_diagnostics_match_their_reviewed_snapshots() {
    let snapshot_dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/snapshots/diagnostics");
    let mut names = Vec::new();
    for f in shader_fixtures().iter().filter(|f| f.error.is_some()) {
        let out = validate_fixture(f, &[]);
        assert_eq!(out.status.code(), Some(f.exit()), "{}", f.shown);
        let name = snapshot_name(f);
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
        // The binaries, which PATH decides (the libraries would need none).
        .env("LUZ_KHRONOS", "binaries")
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
    // naga's GLSL ES beside them, which glslang reads with the ES rules of its #version.
    let es = base.join("p2-d1-s1-fog.es.glsl");
    assert!(
        std::fs::read_to_string(&es)
            .unwrap()
            .starts_with("#version 320 es\n")
    );
    let glslang = Command::new("glslangValidator")
        .args(["-S", "frag"])
        .arg(&es)
        .output()
        .expect("glslangValidator is installed (apt-get install glslang-tools)");
    assert!(
        glslang.status.success(),
        "{}",
        String::from_utf8_lossy(&glslang.stdout)
    );
}

/// `xtask ARGS` run in `dir`, with `CI` unset.
fn xtask_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(args)
        .current_dir(dir)
        .env_remove("CI")
        .output()
        .expect("xtask runs")
}

fn sarif_log(out: &Output) -> Value {
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "not a SARIF log ({e}): {}",
            String::from_utf8_lossy(&out.stdout)
        )
    })
}

/// The `SRCROOT` base of a SARIF run.
fn srcroot(log: &Value) -> url::Url {
    let base = log["runs"][0]["originalUriBaseIds"]["SRCROOT"]["uri"]
        .as_str()
        .unwrap_or_else(|| panic!("no SRCROOT: {log}"));
    url::Url::parse(base).unwrap()
}

/// The file a SARIF artifact location names, resolved against `SRCROOT` as a consumer does.
fn artifact_path(log: &Value, artifact: &Value) -> std::path::PathBuf {
    let uri = artifact["uri"].as_str().unwrap();
    let url = match artifact["uriBaseId"].as_str() {
        Some("SRCROOT") => srcroot(log).join(uri).unwrap(),
        Some(other) => panic!("unknown uriBaseId {other}"),
        None => url::Url::parse(uri).unwrap(),
    };
    assert_eq!(url.fragment(), None, "{uri} has a fragment");
    assert_eq!(url.query(), None, "{uri} has a query");
    url.to_file_path().unwrap()
}

#[test]
fn sarif_uris_of_awkward_file_names_resolve_to_those_files() {
    let dir = tempfile::tempdir().unwrap();
    let names = ["my shader#1.frag", "ä b.frag"];
    for name in names {
        std::fs::write(
            dir.path().join(name),
            "#version 450\nvoid main() {\n  x = ;\n}\n",
        )
        .unwrap();
    }
    let out = xtask_in(
        dir.path(),
        &[
            "validate",
            "--shaders",
            ".",
            "--external",
            "off",
            "--format",
            "sarif",
        ],
    );
    assert_eq!(
        out.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let log = sarif_log(&out);
    let mut files: Vec<std::path::PathBuf> = log["runs"][0]["results"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            artifact_path(
                &log,
                &r["locations"][0]["physicalLocation"]["artifactLocation"],
            )
        })
        .collect();
    files.sort();
    files.dedup();
    let dir = dir.path().canonicalize().unwrap();
    let mut expected: Vec<_> = names.iter().map(|n| dir.join(n)).collect();
    expected.sort();
    let files: Vec<_> = files.iter().map(|f| f.canonicalize().unwrap()).collect();
    assert_eq!(files, expected);
    for r in log["runs"][0]["results"].as_array().unwrap() {
        let uri = r["locations"][0]["physicalLocation"]["artifactLocation"]["uri"]
            .as_str()
            .unwrap();
        assert!(
            uri.is_ascii() && !uri.contains(' ') && !uri.contains('#'),
            "{uri}"
        );
    }
}

#[test]
fn sarif_regions_have_an_end_rules_a_full_description_and_help() {
    let out = xtask(&[
        "validate",
        "--shaders",
        "tests/fixtures/shaders/undefined-function",
        "--external",
        "off",
        "--format",
        "sarif",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let log = sarif_log(&out);
    let region = &log["runs"][0]["results"][0]["locations"][0]["physicalLocation"]["region"];
    assert_eq!(
        (region["startLine"].as_u64(), region["startColumn"].as_u64()),
        (Some(7), Some(22))
    );
    let end = (region["endLine"].as_u64(), region["endColumn"].as_u64());
    assert!(
        matches!(end, (Some(7), Some(c)) if c > 22),
        "the region ends after it starts, on the same line: {region}"
    );
    let rule = &log["runs"][0]["tool"]["driver"]["rules"][0];
    assert_eq!(rule["id"], "glsl");
    for field in ["shortDescription", "fullDescription", "help"] {
        assert!(
            rule[field]["text"].as_str().is_some_and(|t| !t.is_empty()),
            "{field}: {rule}"
        );
    }
}

#[test]
fn sarif_results_carry_labels_as_related_locations_and_the_notes() {
    // naga's validator names the function and the expression: one primary place, one label.
    let path = "tests/fixtures/shaders/type-mismatch";
    let json = xtask(&[
        "validate",
        "--shaders",
        path,
        "--external",
        "off",
        "--format",
        "json",
    ]);
    let lines = json_lines(&json);
    let d = lines.iter().find(|v| v["kind"] == "diagnostic").unwrap();
    let labels = d["labels"].as_array().unwrap();
    assert!(!labels.is_empty(), "the fixture has labels: {d}");
    let out = xtask(&[
        "validate",
        "--shaders",
        path,
        "--external",
        "off",
        "--format",
        "sarif",
    ]);
    let log = sarif_log(&out);
    let result = &log["runs"][0]["results"][0];
    let related = result["relatedLocations"].as_array().unwrap();
    assert_eq!(related.len(), labels.len(), "{result}");
    for (r, l) in related.iter().zip(labels) {
        assert_eq!(r["message"]["text"], l["message"]);
        let location = &r["physicalLocation"];
        assert_eq!(location["artifactLocation"]["uri"], l["file"]);
        assert_eq!(location["region"]["startLine"], l["line"]);
        assert_eq!(location["region"]["startColumn"], l["column"]);
        assert!(location["region"]["endColumn"].is_u64(), "{r}");
    }
    let text = result["message"]["text"].as_str().unwrap();
    for note in d["notes"].as_array().unwrap() {
        assert!(text.contains(note.as_str().unwrap()), "{note} in {text}");
    }
    assert_eq!(result["properties"]["notes"], d["notes"]);
}

#[test]
fn a_failure_before_the_report_is_a_sarif_log_of_a_failed_invocation() {
    for args in [
        &["validate", "--shaders", "/nonexistent", "--format", "sarif"][..],
        &["validate", "--list", "--format", "sarif"][..],
    ] {
        let out = xtask(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let log = sarif_log(&out);
        assert_eq!(log["version"], "2.1.0");
        let run = &log["runs"][0];
        assert_eq!(run["tool"]["driver"]["name"], "luz");
        assert_eq!(run["results"], serde_json::json!([]));
        let invocation = &run["invocations"][0];
        assert_eq!(invocation["executionSuccessful"], false, "{log}");
        let notification = &invocation["toolExecutionNotifications"][0];
        assert_eq!(notification["level"], "error");
        let message = notification["message"]["text"].as_str().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(
            stderr.contains(message),
            "{message} is on stderr too: {stderr}"
        );
    }
    let out = xtask(&["validate", "--shaders", "/nonexistent", "--format", "sarif"]);
    let log = sarif_log(&out);
    let message = &log["runs"][0]["invocations"][0]["toolExecutionNotifications"][0]["message"];
    assert!(
        message["text"].as_str().unwrap().contains("/nonexistent"),
        "{message}"
    );
}

#[test]
fn sarif_srcroot_is_the_repository_root_when_run_from_a_subfolder() {
    let out = xtask_in(
        &root().join("tests"),
        &[
            "validate",
            "--shaders",
            "fixtures/shaders/syntax-error",
            "--external",
            "off",
            "--format",
            "sarif",
        ],
    );
    assert_eq!(out.status.code(), Some(1));
    let log = sarif_log(&out);
    assert_eq!(
        srcroot(&log),
        url::Url::from_directory_path(root()).unwrap()
    );
    let artifact =
        &log["runs"][0]["results"][0]["locations"][0]["physicalLocation"]["artifactLocation"];
    assert_eq!(artifact["uriBaseId"], "SRCROOT");
    assert_eq!(
        artifact["uri"],
        "tests/fixtures/shaders/syntax-error/syntax.frag"
    );
    // The repository's own shaders, named relative to the workspace root, from a subfolder.
    let out = xtask_in(
        &root().join("tests"),
        &[
            "validate",
            "--max-lights",
            "0",
            "--external",
            "off",
            "--format",
            "sarif",
        ],
    );
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    assert_eq!(
        srcroot(&sarif_log(&out)),
        url::Url::from_directory_path(root()).unwrap()
    );
}

/// The SARIF Multitool (`npm install @microsoft/sarif-multitool-linux`), as `.ci/run` installs
/// it: `LUZ_SARIF_MULTITOOL` names its binary. Absent, the test is skipped, except under CI.
fn sarif_multitool() -> Option<std::path::PathBuf> {
    let tool = std::env::var_os("LUZ_SARIF_MULTITOOL").map(std::path::PathBuf::from);
    match tool {
        Some(t) if t.is_file() => Some(t),
        _ => {
            assert!(
                std::env::var_os("CI").is_none(),
                "CI needs the SARIF Multitool: set LUZ_SARIF_MULTITOOL to its binary (.ci/run installs it), got {tool:?}"
            );
            eprintln!("skipped: LUZ_SARIF_MULTITOOL is not set to the SARIF Multitool");
            None
        }
    }
}

/// The errors `Sarif.Multitool validate` finds in `log`, with SARIF's own rules and GitHub's: its
/// exit code is 0 whatever it finds, so the findings are read from the SARIF log it writes (as
/// results of level `error`; warnings, asked for with `--level`, are printed).
fn multitool_errors(tool: &Path, dir: &Path, name: &str, log: &[u8]) -> Vec<String> {
    let input = dir.join(format!("{name}.sarif"));
    let output = dir.join(format!("{name}.validation.sarif"));
    std::fs::write(&input, log).unwrap();
    let run = Command::new(tool)
        .arg("validate")
        .arg(&input)
        .arg("--output")
        .arg(&output)
        .args(["--log", "ForceOverwrite", "--rule-kind", "Sarif;Gh"])
        .args(["--level", "Error;Warning"])
        .output()
        .expect("the SARIF Multitool runs");
    assert!(
        run.status.success(),
        "{name}: {}{}",
        String::from_utf8_lossy(&run.stdout),
        String::from_utf8_lossy(&run.stderr)
    );
    let findings: Value = serde_json::from_slice(&std::fs::read(&output).unwrap()).unwrap();
    let run = &findings["runs"][0];
    assert_eq!(
        run["invocations"][0]["executionSuccessful"], true,
        "{name}: {run}"
    );
    let mut errors = Vec::new();
    for r in run["results"].as_array().into_iter().flatten() {
        // A result without a level has its rule's default level, else `warning` (SARIF 3.27.10).
        let rule = r["ruleIndex"]
            .as_u64()
            .map(|i| &run["tool"]["driver"]["rules"][i as usize]);
        let level = r["level"]
            .as_str()
            .or_else(|| rule?["defaultConfiguration"]["level"].as_str())
            .unwrap_or("warning");
        let finding = format!("{name}: {level} {} {}", r["ruleId"], r["message"]);
        match level {
            // Warnings are shown, not failed on: SARIF2005 asks for an `informationUri`, and
            // luz has no public home page to give.
            "warning" | "note" | "none" => eprintln!("{finding}"),
            _ => errors.push(finding),
        }
    }
    errors
}

#[test]
fn sarif_of_the_failing_fixtures_passes_the_sarif_multitool() {
    let Some(tool) = sarif_multitool() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    // The check itself: a log that breaks the schema (a driver without a name) is refused, and
    // so is one that breaks GitHub's rules (a result without a location). A schema error stops
    // the other rules, hence two logs.
    let no_name = br#"{"version": "2.1.0", "runs": [{"tool": {"driver": {}}, "results": []}]}"#;
    let refused = multitool_errors(&tool, dir.path(), "no-name", no_name);
    assert!(
        refused.iter().any(|e| e.contains("JSON1002")),
        "{refused:?}"
    );
    let no_location = br#"{"version": "2.1.0", "runs": [{"tool": {"driver": {"name": "x"}}, "results": [{"message": {"text": "x."}}]}]}"#;
    let refused = multitool_errors(&tool, dir.path(), "no-location", no_location);
    assert!(refused.iter().any(|e| e.contains("\"GH")), "{refused:?}");
    let mut errors = Vec::new();
    for f in shader_fixtures().iter().filter(|f| f.error.is_some()) {
        let out = validate_fixture(f, &["--format", "sarif"]);
        assert_eq!(out.status.code(), Some(f.exit()), "{}", f.shown);
        errors.extend(multitool_errors(
            &tool,
            dir.path(),
            &snapshot_name(f),
            &out.stdout,
        ));
    }
    let out = xtask(&["validate", "--shaders", "/nonexistent", "--format", "sarif"]);
    errors.extend(multitool_errors(&tool, dir.path(), "failure", &out.stdout));
    // File names that need percent-encoding.
    let shaders = tempfile::tempdir().unwrap();
    for name in ["my shader#1.frag", "ä b.frag"] {
        std::fs::write(
            shaders.path().join(name),
            "#version 450\nvoid main() {\n  x = ;\n}\n",
        )
        .unwrap();
    }
    let args = [
        "validate",
        "--shaders",
        ".",
        "--external",
        "off",
        "--format",
        "sarif",
    ];
    let out = xtask_in(shaders.path(), &args);
    assert_eq!(out.status.code(), Some(1));
    errors.extend(multitool_errors(
        &tool,
        dir.path(),
        "awkward-names",
        &out.stdout,
    ));
    assert!(errors.is_empty(), "{errors:#?}");
}

/// spirv-val reads naga's SPIR-V only, so without the `spirv` target it
/// never runs and the summary must not say that it checked the shaders.
#[test]
fn the_summary_names_only_the_external_tools_that_ran() {
    let path = "tests/fixtures/shaders/bom";
    let external = |targets: &str| {
        let out = xtask(&[
            "validate",
            "--shaders",
            path,
            "--targets",
            targets,
            "--format",
            "json",
        ]);
        assert_eq!(out.status.code(), Some(0), "{out:?}");
        let lines = json_lines(&out);
        let summary = lines.iter().find(|v| v["kind"] == "summary").unwrap();
        summary["external"].clone()
    };
    assert_eq!(external("wgsl"), serde_json::json!(["glslangValidator"]));
    assert_eq!(
        external("spirv"),
        serde_json::json!(["glslangValidator", "spirv-val"])
    );
    let out = xtask(&["validate", "--shaders", path, "--targets", "wgsl"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{text}");
    assert!(
        text.contains("by glslang (linked in)") && !text.contains("spirv-val"),
        "{text}"
    );
}

/// The summary names glslang as the run has it, also where it is only the way in (a stage
/// naga lacks, `--external off`): `glslang`, the library, unless `LUZ_KHRONOS=binaries`. With
/// `off` it said glslangValidator whatever ran.
#[test]
fn the_summary_names_glslang_as_it_ran_with_external_off_too() {
    let path = "tests/fixtures/projects/stages/shaders";
    for (form, name) in [("", "glslang"), ("binaries", "glslangValidator")] {
        let out = Command::new(env!("CARGO_BIN_EXE_xtask"))
            .args([
                "validate",
                "--shaders",
                path,
                "--external",
                "off",
                "--no-cache",
            ])
            .current_dir(root())
            .env_remove("CI")
            .env("LUZ_KHRONOS", form)
            .output()
            .expect("xtask runs");
        let text = String::from_utf8_lossy(&out.stdout);
        let said = format!("none of by {name} alone");
        assert!(text.contains(&said), "{form:?}: {text}");
    }
}

/// An f16 shader that says `#pragma luz targets(spirv, wgsl)`: valid under the default targets
/// (naga cannot write f16 as GLSL ES, and the file left it out), written for its own targets
/// only; under `--targets glsl` still validated and written for none. Without the pragma the
/// GLSL ES target is what cannot express it.
#[test]
fn a_file_narrows_its_targets_with_a_pragma() {
    let dir = tempfile::tempdir().unwrap();
    let shaders = dir.path().join("shaders");
    std::fs::create_dir(&shaders).unwrap();
    let body = "layout(location = 0) out vec4 fragColor;\nvoid main() { f16vec3 c = f16vec3(0.5); fragColor = vec4(vec3(normalize(c)), 1.0); }\n";
    let head =
        "#version 450\n#extension GL_EXT_shader_explicit_arithmetic_types_float16 : require\n";
    let file = shaders.join("s.frag");
    std::fs::write(
        &file,
        format!("{head}#pragma luz targets(spirv, wgsl)\n{body}"),
    )
    .unwrap();
    let shaders = shaders.to_str().unwrap();
    let emitted = |targets: &[&str]| {
        let out_dir = dir.path().join(format!("out-{}", targets.len()));
        let emit = out_dir.to_str().unwrap();
        let out = xtask(
            &[
                &[
                    "validate",
                    "--shaders",
                    shaders,
                    "--emit",
                    emit,
                    "--external",
                    "require",
                ][..],
                targets,
            ]
            .concat(),
        );
        let mut files: Vec<String> = std::fs::read_dir(out_dir.join("s.frag"))
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        files.sort();
        (
            out.status.code(),
            files,
            String::from_utf8_lossy(&out.stdout).into_owned(),
        )
    };
    let (code, files, text) = emitted(&[]);
    assert_eq!(code, Some(0), "{text}");
    assert_eq!(
        files,
        ["default.glsl", "default.spv", "default.wgsl"],
        "{text}"
    );
    assert!(text.contains("f16 arithmetic through glslang"), "{text}");
    // The file's choice is said (hostile test D4): in the summary and in the JSON.
    assert!(
        text.contains("for spirv and wgsl only (its #pragma luz targets)"),
        "{text}"
    );
    let json = xtask(&["validate", "--shaders", shaders, "--format", "json"]);
    let summary = json_lines(&json).pop().unwrap();
    assert_eq!(
        summary["file_targets"]["s.frag"],
        serde_json::json!(["spirv", "wgsl"])
    );
    let (code, files, text) = emitted(&["--targets", "glsl"]);
    assert_eq!(code, Some(0), "{text}");
    assert_eq!(files, ["default.glsl"], "{text}");
    std::fs::write(&file, format!("{head}{body}")).unwrap();
    let out = xtask(&["validate", "--shaders", shaders, "--format", "json"]);
    assert_eq!(out.status.code(), Some(0));
    let lines = json_lines(&out);
    let codes: Vec<&str> = lines
        .iter()
        .filter(|l| l["kind"] == "diagnostic")
        .filter_map(|l| l["code"].as_str())
        .collect();
    assert_eq!(codes, ["target-unsupported"], "{lines:?}");
}

/// naga's validation of a module read from glslang's SPIR-V is not placed by the SPIR-V's
/// spans (they are no offsets in the GLSL): it is shown at the line that chose the path,
/// `#version` here.
#[test]
fn a_validation_error_on_the_glslang_path_is_shown_at_the_line_that_chose_it() {
    let f = fixture("shaders", "glslang-span");
    let error = f.error.as_ref().unwrap();
    assert_eq!(
        (error.code.as_str(), error.line, error.column),
        ("validate", 1, 1),
        "at the #version line"
    );
    assert_eq!(f.targets.as_deref(), Some("wgsl"));
    let out = validate_fixture(&f, &["--format", "json"]);
    let lines = assert_reported(&out, &f);
    let d = lines.iter().find(|v| v["kind"] == "diagnostic").unwrap();
    let notes = d["notes"].to_string();
    assert!(notes.contains("shown at the #version line"), "{d}");
}

/// Each diagnostic of a JSON report as (code, file:line:column), and the exit code.
fn findings(out: &Output) -> (Option<i32>, Vec<(String, String)>) {
    let found = json_lines(out)
        .iter()
        .filter(|v| v["kind"] == "diagnostic")
        .map(|d| {
            let at = format!(
                "{}:{}:{}",
                d["file"].as_str().unwrap_or("?"),
                d["line"],
                d["column"]
            );
            (d["code"].as_str().unwrap_or("?").to_string(), at)
        })
        .collect();
    (out.status.code(), found)
}

#[test]
fn an_include_folder_and_defines_are_what_the_shaders_are_checked_with() {
    let project = "tests/fixtures/projects/include-folder";
    let shaders = format!("{project}/shaders");
    let include = format!("{project}/include");
    let run = |extra: &[&str]| {
        let mut args = vec!["validate", "--shaders", &shaders, "--format", "json"];
        args.extend_from_slice(extra);
        findings(&xtask(&args))
    };
    // `#include <…>` has no folder to come from.
    assert_eq!(
        run(&[]),
        (
            Some(1),
            vec![("include".into(), format!("{shaders}/pbr.frag:3:10"))]
        )
    );
    assert_eq!(run(&["-I", &include]), (Some(0), vec![]));
    assert_eq!(
        run(&["-I", &include, "-D", "USE_NORMAL_MAP"]),
        (Some(0), vec![])
    );
    // The define opens the shadow path, whose error is in the include folder's file.
    assert_eq!(
        run(&["--include-dir", &include, "--define", "USE_SHADOWS=1"]),
        (
            Some(1),
            vec![("glsl".into(), format!("{include}/common/shadows.glsl:9:12"))]
        )
    );
    // A define luz sets per permutation, and a folder that is not there: usage errors.
    let out = xtask(&["validate", "-D", "FOG=1"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("luz sets `FOG`"));
    // A value GLSL cannot read names -D, not a place in the shader.
    let out = xtask(&["validate", "--shaders", &shaders, "-D", "F=\"x\""]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&out.stderr)
            .contains("'--define <NAME[=VALUE]>': the value of `F` holds `\"`")
    );
    let out = xtask(&["validate", "--shaders", &shaders, "-I", "no/such/folder"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("in the include folder no/such/folder"));
}

#[test]
fn the_target_environment_is_what_glslang_and_spirv_val_check_for() {
    let notes = |env: &str| {
        let out = xtask(&[
            "validate",
            "--shaders",
            "tests/fixtures/projects/target-env",
            "--external",
            "require",
            "--target-env",
            env,
            "--format",
            "json",
        ]);
        let lines = json_lines(&out);
        let d = lines
            .iter()
            .find(|v| v["kind"] == "diagnostic")
            .unwrap_or_else(|| panic!("a diagnostic: {lines:?}"));
        assert_eq!(
            (d["file"].as_str(), d["line"].as_u64(), d["column"].as_u64()),
            (
                Some("tests/fixtures/projects/target-env/cull.comp"),
                Some(6),
                Some(9)
            )
        );
        (out.status.code(), d["notes"].to_string())
    };
    // A subgroup operation needs SPIR-V 1.3: Vulkan 1.0 has none.
    let (code, n) = notes("vulkan1.0");
    assert_eq!(code, Some(1));
    assert!(n.contains("glslang rejects it too"), "{n}");
    let (_, n) = notes("vulkan1.2");
    assert!(
        n.contains("glslang accepts and spirv-val --target-env vulkan1.2 accepts"),
        "{n}"
    );
    let out = xtask(&["validate", "--target-env", "vulkan9"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("one of vulkan1.0, vulkan1.1"));
}

#[test]
fn every_stage_is_checked_by_the_khronos_tools_and_none_is_skipped() {
    let shaders = "tests/fixtures/projects/stages/shaders";
    let out = xtask(&[
        "validate",
        "--shaders",
        shaders,
        "--external",
        "require",
        "--format",
        "json",
    ]);
    let (code, found) = findings(&out);
    let at = |file: &str, line: u32| {
        (
            "not-transpiled".to_string(),
            format!("{shaders}/{file}:{line}:6"),
        )
    };
    assert_eq!(
        (code, found),
        (
            Some(0),
            vec![
                at("billboard.geom", 12),
                at("rt/shadow.rgen", 11),
                at("rt/shadow.rmiss", 6),
                at("terrain/terrain.tesc", 15),
                at("terrain/terrain.tese", 13),
            ]
        )
    );
    let lines = json_lines(&out);
    let stages: Vec<&str> = lines
        .iter()
        .filter(|v| v["kind"] == "permutation")
        .map(|v| v["stage"].as_str().unwrap())
        .collect();
    assert_eq!(
        stages,
        [
            "geometry",
            "ray-generation",
            "miss",
            "tess-control",
            "tess-evaluation"
        ]
    );
    let summary = lines.last().unwrap();
    assert_eq!(summary["not_transpiled"]["wgsl"], 5, "{summary}");
    // Ray tracing is checked for Vulkan 1.2 whatever the run's environment.
    let rgen = lines
        .iter()
        .find(|v| v["kind"] == "diagnostic" && v["file"].as_str().unwrap().ends_with("rgen"))
        .unwrap();
    assert!(
        rgen["notes"]
            .to_string()
            .contains("glslang -V and spirv-val --target-env vulkan1.2 accept it"),
        "{rgen}"
    );
    // An OpenGL geometry shader (a loose uniform) is held to glslang's OpenGL rules, not Vulkan's.
    let gl = xtask(&[
        "validate",
        "--shaders",
        "tests/fixtures/projects/opengl-geometry",
        "--format",
        "json",
    ]);
    let gl_lines = json_lines(&gl);
    assert_eq!(
        findings(&gl),
        (
            Some(0),
            vec![(
                "not-transpiled".into(),
                "tests/fixtures/projects/opengl-geometry/explode.geom:6:6".into()
            )]
        ),
        "{gl_lines:?}"
    );
    assert!(
        gl_lines[1]["notes"]
            .to_string()
            .contains("glslang's OpenGL rules accept it")
    );
    // An error in a geometry shader is at its line; the run fails.
    let broken = xtask(&[
        "validate",
        "--shaders",
        "tests/fixtures/projects/broken-geometry",
        "--format",
        "json",
    ]);
    assert_eq!(
        findings(&broken),
        (
            Some(1),
            vec![(
                "glslang".into(),
                "tests/fixtures/projects/broken-geometry/outline.geom:11:5".into()
            )]
        )
    );
}

#[test]
fn a_shader_not_transpiled_is_so_for_the_targets_its_pragma_leaves() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("t.frag"),
        "#version 450\n#extension GL_EXT_buffer_reference : require\n#pragma luz targets(spirv)\nlayout(location = 0) out vec4 o;\nlayout(buffer_reference, std430) buffer Data { vec4 v; };\nlayout(push_constant) uniform Push { Data data; } push;\nvoid main() { o = push.data.v; }\n",
    )
    .unwrap();
    let shaders = dir.path().to_str().unwrap();
    let out = xtask(&[
        "validate",
        "--shaders",
        shaders,
        "--external",
        "require",
        "--format",
        "json",
    ]);
    assert_eq!(out.status.code(), Some(0));
    let lines = json_lines(&out);
    let permutation = &lines[0];
    assert_eq!(
        permutation["targets"],
        serde_json::json!({"spirv": "not-transpiled"})
    );
    let d = lines.iter().find(|v| v["kind"] == "diagnostic").unwrap();
    assert!(
        d["message"]
            .as_str()
            .unwrap()
            .starts_with("valid, not transpiled to SPIR-V: "),
        "{d}"
    );
    let summary = lines.last().unwrap();
    assert_eq!(summary["not_transpiled"], serde_json::json!({"spirv": 1}));
}

/// A report that cannot be written (standard output on a full disk) is exit 2, said on stderr:
/// it was lost in silence, exit 0.
#[test]
fn a_report_that_cannot_be_written_is_an_error() {
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .expect("/dev/full");
    for format in ["human", "json", "sarif"] {
        let out = Command::new(env!("CARGO_BIN_EXE_xtask"))
            .args(["validate", "--shaders", "tests/fixtures/shaders/bom"])
            .args(["--external", "off", "--no-cache", "--format", format])
            .current_dir(root())
            .env_remove("CI")
            .stdout(full.try_clone().unwrap())
            .output()
            .expect("xtask runs");
        assert_eq!(out.status.code(), Some(2), "{format}: {out:?}");
        let said = String::from_utf8_lossy(&out.stderr);
        assert!(
            said.contains("could not be written to standard output"),
            "{said}"
        );
    }
}
