//! `luz` in a user's project: the fixture `tests/fixtures/projects/lantern` (its own luz.toml,
//! an include folder, two axes and a skip, `.vs`/`.fs` names mapped by glob, a GL 3.3 file,
//! snapshots and a scene), run as a user runs it.

use std::process::Command;

use serde_json::Value;

use crate::common::{Copy, json_lines, lantern, text};

/// The permutations `validate --list` plans for `shader`.
fn listed(c: &Copy, shader: &str) -> Vec<String> {
    let o = c.run(&["validate", "--list", "--format", "json"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    json_lines(&o)
        .into_iter()
        .filter(|p| p["shader"] == shader)
        .map(|p| p["permutation"].as_str().unwrap().to_string())
        .collect()
}

#[test]
fn the_copied_binary_validates_the_project_and_its_snapshots() {
    let c = lantern();
    let o = c.run(&["--version"]);
    assert_eq!(o.status.code(), Some(0));
    assert!(text(&o).starts_with("luz "), "{}", text(&o));
    let o = c.run(&["validate", "--external", "require", "--format", "json"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let summary = json_lines(&o).pop().unwrap();
    // lit.fs: 2 × 3 less the skipped one; lit.vs and legacy/blit.frag once; the vendored
    // broken file is excluded.
    assert_eq!(summary["permutations"], 7, "{summary}");
    assert_eq!(summary["snapshots"]["matched"], 6, "{summary}");
    // From a subfolder the project file is found upward.
    let o = c.run_in("shaders/include", &["snapshot", "--check"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
}

#[test]
fn an_axis_of_three_values_triples_the_permutations_and_a_skip_removes_what_it_names() {
    let c = lantern();
    let before = listed(&c, "lit.fs");
    assert_eq!(before.len(), 5, "{before:?}");
    assert!(!before.contains(&"USE_SHADOWS=0,QUALITY=2".to_string()));
    assert_eq!(listed(&c, "lit.vs"), ["default"]);
    c.edit(
        "luz.toml",
        "axes = { USE_SHADOWS",
        "axes = { FOG = [\"NONE\", \"LINEAR\", \"EXP\"], USE_SHADOWS",
    );
    let tripled = listed(&c, "lit.fs");
    assert_eq!(tripled.len(), 15, "{tripled:?}");
    c.edit(
        "luz.toml",
        "skip = [{ USE_SHADOWS = 0, QUALITY = 2 }]",
        "skip = [{ USE_SHADOWS = 0, QUALITY = 2 }, { FOG = \"EXP\", USE_SHADOWS = 0 }]",
    );
    let skipped = listed(&c, "lit.fs");
    let gone: Vec<&String> = tripled.iter().filter(|p| !skipped.contains(p)).collect();
    assert_eq!(
        gone,
        [
            "FOG=EXP,USE_SHADOWS=0,QUALITY=0",
            "FOG=EXP,USE_SHADOWS=0,QUALITY=1"
        ]
    );
}

#[test]
fn snapshot_check_fails_on_a_change_with_a_diff_and_accept_takes_it() {
    let c = lantern();
    c.edit("shaders/lit.vs", "out_uv = in_uv;", "out_uv = in_uv * 2.0;");
    std::fs::write(
        c.project.join("snapshots/old_vs@default.wgsl.snap"),
        "---\n---\nx\n",
    )
    .unwrap();
    let o = c.run(&["snapshot", "--check"]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let out = text(&o);
    assert!(
        out.contains(
            "--- snapshots/lit_vs@default.wgsl.snap\n+++ snapshots/lit_vs@default.wgsl.snap.new"
        ),
        "{out}"
    );
    assert!(out.contains("+    out_uv = (_e"), "{out}");
    assert!(
        out.contains("stray: snapshots/old_vs@default.wgsl.snap"),
        "{out}"
    );
    let pending = c.project.join("snapshots/lit_vs@default.wgsl.snap.new");
    assert!(pending.exists());
    // What validate says of the same change.
    let o = c.run(&["validate", "--external", "off", "--format", "json"]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let codes: Vec<Value> = json_lines(&o)
        .into_iter()
        .filter(|l| l["kind"] == "diagnostic")
        .map(|l| l["code"].clone())
        .collect();
    assert!(
        codes.iter().all(|c| c == "snapshot") && !codes.is_empty(),
        "{codes:?}"
    );
    // insta's own reader takes the file luz wrote, with the new output in it.
    let read = insta::Snapshot::from_file(&pending).unwrap();
    let contents = read.contents().as_text().unwrap().to_string();
    assert!(
        contents.contains("uv * 2") || contents.contains("2f"),
        "{contents}"
    );
    let o = c.run(&["snapshot", "--accept"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert!(
        !pending.exists()
            && !c
                .project
                .join("snapshots/old_vs@default.wgsl.snap")
                .exists()
    );
    let o = c.run(&["snapshot", "--check"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    for entry in std::fs::read_dir(c.project.join("snapshots")).unwrap() {
        let path = entry.unwrap().path();
        insta::Snapshot::from_file(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    }
}

#[test]
fn a_bad_project_file_or_none_is_a_usage_error_that_says_where() {
    let c = lantern();
    c.edit(
        "luz.toml",
        "root = \"shaders\"",
        "root = \"shaders\"\nrooot = 1",
    );
    for args in [&["validate"][..], &["snapshot", "--check"]] {
        let o = c.run(args);
        assert_eq!(o.status.code(), Some(2), "{}", text(&o));
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains("luz.toml:8:1: unknown field `rooot`"), "{err}");
        assert!(err.contains("    8 | rooot = 1"), "{err}");
    }
    let empty = tempfile::tempdir().unwrap();
    let o = Command::new(&c.luz)
        .arg("validate")
        .current_dir(empty.path())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).contains("no luz.toml in"), "{}", text(&o));
}

#[test]
fn render_draws_the_project_s_scene_and_the_built_in_one() {
    let c = lantern();
    let o = c.run(&["render", "--scene", "scenes/room.toml", "--out", "room.png"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert!(c.project.join("room.png").metadata().unwrap().len() > 0);
    let o = c.run(&["render", "--width", "32", "--height", "24"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert!(
        c.project.join("target/luz/practica2.png").exists(),
        "{}",
        text(&o)
    );
}

/// `snapshot --accept` removes only snapshot files no permutation refers to: whatever else
/// the folder holds stays (it removed every file that was not an expected `.snap`).
#[test]
fn accept_removes_only_stray_snapshot_files() {
    let c = lantern();
    let notes = c.project.join("snapshots/README.md");
    std::fs::write(&notes, "the reviewed outputs\n").unwrap();
    let stray = c.project.join("snapshots/gone_fs@default.wgsl.snap");
    std::fs::write(&stray, "---\n---\nx\n").unwrap();
    let o = c.run(&["snapshot", "--accept"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert!(notes.exists() && !stray.exists(), "{}", text(&o));
    // The snapshot folder may not be the shader root: refused before anything is written.
    c.edit("luz.toml", "dir = \"snapshots\"", "dir = \"shaders\"");
    let o = c.run(&["snapshot", "--accept"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("nor hold its shaders"), "{}", text(&o));
    assert!(c.project.join("shaders/lit.fs").exists());
}

/// Links to `..` in the project folder made the walk for its scenes endless.
#[test]
fn links_to_folders_above_are_not_followed() {
    let c = lantern();
    std::fs::create_dir_all(c.project.join("assets")).unwrap();
    std::os::unix::fs::symlink("..", c.project.join("assets/up")).unwrap();
    std::os::unix::fs::symlink("..", c.project.join("assets/up2")).unwrap();
    let o = c.run(&["validate", "--external", "off", "--no-cache"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
}

/// Files given to `validate`: a folder selects what is under it, the project file
/// everything, a missing file is refused; a glob that matches nothing is refused; the
/// machine formats always print their report.
#[test]
fn the_files_given_and_the_globs_written_select_what_they_say() {
    let c = lantern();
    let count = |args: &[&str]| {
        let o = c.run(&[&["validate", "--external", "off", "--format", "json"], args].concat());
        assert_eq!(o.status.code(), Some(0), "{args:?}: {}", text(&o));
        json_lines(&o).pop().unwrap()["permutations"].clone()
    };
    assert_eq!(count(&["shaders/legacy"]), 1);
    assert_eq!(count(&["luz.toml"]), 7);
    assert_eq!(count(&["scenes/room.toml"]), 0);
    let o = c.run(&["validate", "nope.fs"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    c.edit(
        "luz.toml",
        "shaders = \"*.fs\"",
        "shaders = \"shaders/*.fs\"",
    );
    let o = c.run(&["validate", "--external", "off"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(
        text(&o).contains(
            "the rule of line 16 of luz.toml (shaders = [\"shaders/*.fs\"]) matches no entry point"
        ),
        "{}",
        text(&o)
    );
}

/// A snapshot finding in SARIF is named from the repository that holds the project, and its
/// fingerprint is the same from whichever folder the run starts (both depended on it).
#[test]
fn sarif_names_a_snapshot_finding_the_same_from_every_folder() {
    let c = lantern();
    let repo = c.project.parent().unwrap().to_path_buf();
    std::fs::create_dir_all(repo.join(".git")).unwrap();
    std::fs::write(
        c.project.join("snapshots/stray_fs@default.wgsl.snap"),
        "---\n---\nx\n",
    )
    .unwrap();
    let sarif = |dir: &std::path::Path, config: &str| {
        let o = Command::new(&c.luz)
            .args([
                "validate",
                "--external",
                "off",
                "--format",
                "sarif",
                "--config",
                config,
            ])
            .current_dir(dir)
            .env("LUZ_CACHE_DIR", c.project.join("target/cache"))
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(1), "{}", text(&o));
        let log: Value = serde_json::from_slice(&o.stdout).unwrap();
        let r = log["runs"][0]["results"][0].clone();
        (
            r["locations"][0]["physicalLocation"]["artifactLocation"]["uri"].clone(),
            r["partialFingerprints"]["luz/v1"].clone(),
        )
    };
    let from_repo = sarif(&repo, "lantern/luz.toml");
    let from_shaders = sarif(&c.project.join("shaders/legacy"), "../../luz.toml");
    assert_eq!(from_repo.0, "lantern/snapshots/stray_fs@default.wgsl.snap");
    assert_eq!(from_repo, from_shaders);
}

/// The GLSL target in another version: desktop GLSL 3.30, written and checked by
/// glslangValidator, in files named by the version.
#[test]
fn the_glsl_target_is_written_in_the_version_asked() {
    let c = lantern();
    let emit = c.project.join("target/emit");
    // The vertex shader's GLSL, written with `extra` arguments, in the file of `extension`.
    let written = |extra: &[&str], extension: &str| {
        let dir = emit.to_str().unwrap();
        let fixed = [
            "validate",
            "--external",
            "require",
            "--emit",
            dir,
            "shaders/lit.vs",
        ];
        let o = c.run(&[&fixed[..], extra].concat());
        assert_eq!(o.status.code(), Some(0), "{}", text(&o));
        std::fs::read_to_string(emit.join(format!("lit.vs/default.{extension}"))).unwrap()
    };
    let glsl = written(&["--glsl", "gl330"], "gl330.glsl");
    assert!(glsl.starts_with("#version 330 core"), "{glsl}");
    let o = c.run(&["validate", "--glsl", "es200"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    c.edit(
        "luz.toml",
        "target_env = \"vulkan1.2\"",
        "target_env = \"vulkan1.2\"\nglsl = \"es310\"",
    );
    let glsl = written(&[], "es310.glsl");
    assert!(glsl.starts_with("#version 310 es"), "{glsl}");
}
