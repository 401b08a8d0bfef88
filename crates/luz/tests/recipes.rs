//! The CI recipes of docs/ci.md and the pre-commit hook of `.pre-commit-hooks.yaml`, run as
//! written on the fixture project: every `luz` line of the documented workflow, and the hook's
//! command on staged files. A recipe that drifts from what luz does fails here.

use std::process::{Command, Output};

use crate::common::{Copy, lantern, text};

/// `command` through the shell in the project, with the copied `luz` first on PATH.
fn shell(c: &Copy, command: &str) -> Output {
    let path = format!(
        "{}:{}",
        c.luz.parent().unwrap().display(),
        std::env::var("PATH").unwrap_or_default()
    );
    Command::new("sh")
        .args(["-c", command])
        .current_dir(&c.project)
        .env("PATH", path)
        .env_remove("CI")
        .env("LUZ_CACHE_DIR", c.project.join("target/cache"))
        .output()
        .expect("sh runs")
}

/// The lines `run: luz …` of the first YAML block of docs/ci.md.
fn workflow_commands() -> Vec<String> {
    let doc = std::fs::read_to_string(luz_test_support::root().join("docs/ci.md")).unwrap();
    let block = doc
        .split("```yaml\n")
        .nth(1)
        .and_then(|b| b.split("```").next())
        .expect("docs/ci.md has a YAML workflow");
    block
        .lines()
        .filter_map(|l| l.trim().strip_prefix("run: "))
        .filter(|cmd| cmd.starts_with("luz "))
        .map(str::to_string)
        .collect()
}

/// The value of `key:` in `.pre-commit-hooks.yaml`.
fn hook(key: &str) -> String {
    let hooks =
        std::fs::read_to_string(luz_test_support::root().join(".pre-commit-hooks.yaml")).unwrap();
    hooks
        .lines()
        .find_map(|l| l.trim().strip_prefix(&format!("{key}: ")))
        .unwrap_or_else(|| panic!("the hook has no `{key}`"))
        .to_string()
}

#[test]
fn the_documented_workflow_runs_and_its_sarif_is_for_code_scanning() {
    let c = lantern();
    let commands = workflow_commands();
    assert!(
        commands.iter().any(|c| c.starts_with("luz validate"))
            && commands
                .iter()
                .any(|c| c.starts_with("luz snapshot --check")),
        "{commands:?}"
    );
    for command in &commands {
        let o = shell(&c, command);
        assert_eq!(o.status.code(), Some(0), "{command}: {}", text(&o));
    }
    let log: serde_json::Value =
        serde_json::from_slice(&std::fs::read(c.project.join("luz.sarif")).unwrap()).unwrap();
    let run = &log["runs"][0];
    assert_eq!(run["automationDetails"]["id"], "luz/validate/");
    // SRCROOT is the project (no repository holds the copy), and files are named from it.
    let root = url_of(&c.project);
    assert_eq!(run["originalUriBaseIds"]["SRCROOT"]["uri"], root.as_str());
    // A failing run, with the same command: its result is named relative to SRCROOT and
    // fingerprinted.
    c.edit(
        "shaders/lit.fs",
        "float visibility = 1.0;",
        "float visibility = 1.0 +;",
    );
    let validate = commands
        .iter()
        .find(|c| c.starts_with("luz validate"))
        .unwrap();
    let o = shell(&c, validate);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let log: serde_json::Value =
        serde_json::from_slice(&std::fs::read(c.project.join("luz.sarif")).unwrap()).unwrap();
    let result = &log["runs"][0]["results"][0];
    let artifact = &result["locations"][0]["physicalLocation"]["artifactLocation"];
    assert_eq!(artifact["uri"], "shaders/lit.fs", "{result}");
    assert_eq!(artifact["uriBaseId"], "SRCROOT");
    let fingerprint = result["partialFingerprints"]["luz/v1"].as_str().unwrap();
    assert_eq!(fingerprint.len(), 32, "{fingerprint}");
    // The same finding on another line keeps its fingerprint.
    c.edit("shaders/lit.fs", "void main() {", "\n\nvoid main() {");
    shell(&c, validate);
    let moved: serde_json::Value =
        serde_json::from_slice(&std::fs::read(c.project.join("luz.sarif")).unwrap()).unwrap();
    let moved = &moved["runs"][0]["results"][0];
    assert_ne!(
        moved["locations"][0]["physicalLocation"]["region"]["startLine"],
        result["locations"][0]["physicalLocation"]["region"]["startLine"]
    );
    assert_eq!(moved["partialFingerprints"]["luz/v1"], fingerprint);
}

fn url_of(dir: &std::path::Path) -> String {
    format!("file://{}/", dir.display())
}

#[test]
fn the_pre_commit_hook_validates_the_staged_shaders_it_is_given() {
    let c = lantern();
    let entry = hook("entry");
    // An include selects the entry points that include it; a file that is no shader, nothing.
    let o = shell(
        &c,
        &format!("{entry} shaders/include/frame.glsl scenes/room.toml"),
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert!(
        text(&o).contains("6 permutations of 2 shaders"),
        "{}",
        text(&o)
    );
    c.edit("shaders/lit.vs", "out_uv = in_uv;", "out_uv = in_uvv;");
    let o = shell(&c, &format!("{entry} shaders/lit.vs"));
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("shaders/lit.vs:"), "{}", text(&o));
    // The broken vertex shader is not among the files given: nothing of it is checked.
    let o = shell(&c, &format!("{entry} shaders/legacy/blit.frag"));
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    // The hook's file pattern takes every extension luz reads, and the project's .vs/.fs.
    let files = hook("files");
    for ext in luz_shader::source::SOURCE_EXTENSIONS
        .iter()
        .chain(&["vs", "fs"])
    {
        assert!(
            files.contains(&format!("|{ext}|"))
                || files.contains(&format!("({ext}|"))
                || files.contains(&format!("|{ext})")),
            "{ext}: {files}"
        );
    }
}
