//! Several shader roots: the fixture `tests/fixtures/projects/atlas` keeps an engine's shaders
//! and a game's in two folders (`[shaders] roots`), beside a tool's scratch shader that is in
//! neither. Files are named by their path under the project's folder.

use crate::common::{json_lines, project, text};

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
        c.edit(
            "luz.toml",
            r#"roots = ["engine/shaders", "game/shaders"]"#,
            roots,
        );
        let o = c.run(&["validate"]);
        assert_eq!(o.status.code(), Some(2), "{roots}: {}", text(&o));
        assert!(text(&o).contains(at), "{roots}: {}", text(&o));
        assert!(text(&o).contains(says), "{roots}: {}", text(&o));
    }
}
