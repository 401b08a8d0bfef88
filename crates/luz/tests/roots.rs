//! Several shader roots: the fixture `tests/fixtures/projects/atlas` keeps an engine's shaders
//! and a game's in two folders (`[shaders] roots`), beside a tool's scratch shader that is in
//! neither. Files are named by their path under the project's folder.

use crate::common::{Copy, json_lines, project, text};

/// What `validate` says, refusing the project with `roots` in place of the fixture's (exit 2).
fn refused(c: &Copy, roots: &str) -> String {
    c.edit(
        "luz.toml",
        r#"roots = ["engine/shaders", "game/shaders"]"#,
        roots,
    );
    let o = c.run(&["validate"]);
    assert_eq!(o.status.code(), Some(2), "{roots}: {}", text(&o));
    text(&o)
}

#[test]
fn both_roots_are_read_and_nothing_else_of_the_folder() {
    let c = project("atlas");
    let o = c.run(&["validate", "--list", "--format", "json"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let mut listed: Vec<String> = json_lines(&o)
        .iter()
        .map(|p| {
            format!(
                "{} {}",
                p["shader"].as_str().unwrap(),
                p["permutation"].as_str().unwrap()
            )
        })
        .collect();
    listed.sort();
    // The rule's glob, a path under the project's folder, spans terrain.frag alone; the
    // excluded work in progress and the tool's scratch shader are not entry points.
    assert_eq!(
        listed,
        [
            "engine/shaders/fullscreen.vs default",
            "engine/shaders/tonemap.fs default",
            "game/shaders/terrain.frag USE_FOG=0",
            "game/shaders/terrain.frag USE_FOG=1",
            "game/shaders/terrain.vert default",
        ]
    );
    let o = c.run(&["validate", "--external", "require", "--format", "json"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert_eq!(json_lines(&o).pop().unwrap()["permutations"], 5);
}

#[test]
fn an_error_in_the_second_root_is_named_by_its_path_and_line() {
    let c = project("atlas");
    c.edit(
        "game/shaders/terrain.frag",
        "    vec3 color = mix(grass, rock, w);",
        "    vec3 color = mix(grass, rock, weight);",
    );
    let o = c.run(&["validate", "--external", "off"]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(
        text(&o).contains("\n   ┌─ game/shaders/terrain.frag:19:35\n"),
        "{}",
        text(&o)
    );
    // The files given select by the same names: the engine's shaders alone are valid.
    let o = c.run(&[
        "validate",
        "--external",
        "off",
        "--format",
        "json",
        "engine",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert_eq!(json_lines(&o).pop().unwrap()["permutations"], 2);
    // A file outside the roots selects nothing.
    let o = c.run(&["validate", "--external", "off", "engine/tools/scratch.frag"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert!(text(&o).contains("nothing to check"), "{}", text(&o));
}

#[test]
fn roots_that_overlap_leave_the_folder_or_come_with_root_are_refused_where_written() {
    for (roots, at, says) in [
        (
            r#"roots = ["engine/shaders", "engine"]"#,
            "luz.toml:7:28:",
            "`engine` and `engine/shaders` overlap",
        ),
        (
            r#"roots = ["../elsewhere"]"#,
            "luz.toml:7:10:",
            "is not a folder under the project's",
        ),
        (r#"roots = []"#, "luz.toml:7:9:", "name at least one folder"),
        (
            "root = \"engine/shaders\"\nroots = [\"game/shaders\"]",
            "luz.toml:8:9:",
            "give `root` (one folder) or `roots` (several), not both",
        ),
    ] {
        let c = project("atlas");
        let said = refused(&c, roots);
        assert!(said.contains(at), "{roots}: {said}");
        assert!(said.contains(says), "{roots}: {said}");
    }
}

#[test]
fn a_root_through_a_symbolic_link_is_named_by_its_link_and_selected_by_it() {
    let c = project("atlas");
    std::os::unix::fs::symlink("game/shaders", c.project.join("g")).unwrap();
    c.edit(
        "luz.toml",
        r#"roots = ["engine/shaders", "game/shaders"]"#,
        r#"roots = ["engine/shaders", "g"]"#,
    );
    c.edit(
        "luz.toml",
        r#"exclude = ["game/shaders/wip/**"]"#,
        r#"exclude = ["g/wip/**"]"#,
    );
    c.edit(
        "luz.toml",
        r#"shaders = "game/shaders/*.frag""#,
        r#"shaders = "g/*.frag""#,
    );
    let count = |args: &[&str]| {
        let o = c.run(&[&["validate", "--external", "off", "--format", "json"], args].concat());
        assert_eq!(o.status.code(), Some(0), "{args:?}: {}", text(&o));
        json_lines(&o).pop().unwrap()["permutations"].clone()
    };
    assert_eq!(count(&[]), 5);
    // The file given by the link's path or by its own: the same two permutations.
    assert_eq!(count(&["g/terrain.frag"]), 2);
    assert_eq!(count(&["game/shaders/terrain.frag"]), 2);
    assert_eq!(count(&["g"]), 3);
}

#[test]
fn a_link_out_of_the_project_onto_another_root_or_onto_the_project_is_refused() {
    let outside = tempfile::tempdir().unwrap();
    for (link, to, roots, says) in [
        (
            "ext",
            outside.path().to_path_buf(),
            r#"roots = ["engine/shaders", "ext"]"#,
            "not a folder under the project's",
        ),
        (
            "alias",
            "game/shaders".into(),
            r#"roots = ["game/shaders", "alias"]"#,
            "`alias` and `game/shaders` overlap (through a symbolic link)",
        ),
        (
            "self",
            ".".into(),
            r#"roots = ["self"]"#,
            "not a folder under the project's",
        ),
    ] {
        let c = project("atlas");
        std::os::unix::fs::symlink(&to, c.project.join(link)).unwrap();
        let said = refused(&c, roots);
        assert!(said.contains("luz.toml:7:"), "{roots}: {said}");
        assert!(said.contains(says), "{roots}: {said}");
    }
}

#[test]
fn one_root_in_roots_names_files_under_the_project_folder_too() {
    let c = project("atlas");
    c.edit(
        "luz.toml",
        r#"roots = ["engine/shaders", "game/shaders"]"#,
        r#"roots = ["game/shaders"]"#,
    );
    let o = c.run(&["validate", "--list", "--format", "json"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let shaders: Vec<String> = json_lines(&o)
        .iter()
        .map(|p| p["shader"].as_str().unwrap().to_string())
        .collect();
    assert!(
        shaders.contains(&"game/shaders/terrain.frag".to_string()),
        "{shaders:?}"
    );
}

#[test]
fn accept_never_removes_a_shader_from_a_snapshot_folder_among_the_shaders() {
    let c = project("atlas");
    let mut toml = std::fs::read_to_string(c.project.join("luz.toml")).unwrap();
    toml = toml.replace(
        r#"stages = { "*.vs" = "vert", "*.fs" = "frag" }"#,
        r#"stages = { "*.vs" = "vert", "*.fs" = "frag", "*.snap" = "frag" }"#,
    );
    toml += "\n[snapshots]\ndir = \"game/shaders/snaps\"\nselect = [{ shader = \"game/shaders/terrain.vert\" }]\n";
    std::fs::write(c.project.join("luz.toml"), toml).unwrap();
    let precious = c.project.join("game/shaders/snaps/precious.snap");
    std::fs::create_dir_all(precious.parent().unwrap()).unwrap();
    std::fs::copy(c.project.join("game/shaders/terrain.frag"), &precious).unwrap();
    let o = c.run(&["snapshot", "--accept"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert!(text(&o).contains("kept "), "{}", text(&o));
    assert!(precious.exists(), "{}", text(&o));
}

#[test]
fn emitted_files_inside_a_root_are_refused_through_a_folder_not_made_yet() {
    let c = project("atlas");
    // `..` after a folder that does not exist yet lands in a root all the same.
    let o = c.run(&[
        "validate",
        "--external",
        "off",
        "--emit",
        "game/nothere/../shaders/out",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(
        text(&o).contains("inside the shader folder"),
        "{}",
        text(&o)
    );
    assert!(!c.project.join("game/shaders/out").exists());
    assert!(!c.project.join("game/nothere").exists());
}
