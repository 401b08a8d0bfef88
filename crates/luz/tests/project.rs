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
