use std::path::Path;

use super::*;
use crate::source::Stage;

fn parse(text: &str) -> Result<Project, ProjectError> {
    Project::parse(text, Path::new("proj/luz.toml"))
}

fn refused(text: &str) -> ProjectError {
    parse(text).expect_err("refused")
}

#[test]
fn a_whole_file_is_read_with_paths_relative_to_its_folder() {
    let p = parse(
        r#"
targets = ["spirv", "wgsl"]
target_env = "vulkan1.2"
scenes = ["scenes/*.toml"]

[shaders]
root = "shaders"
exclude = ["third_party/**"]
include = ["shaders/include"]
defines = { QUALITY = 2, USE_FOG = true, NAME = "x" }
stages = { "*.vs" = "vert", "*.fs" = "fragment", "*.vert.glsl" = "vert" }

[[permutations]]
shaders = ["*.fs", "*.frag"]
lights = 2
axes = { USE_SHADOWS = "bool", MAX_LIGHTS = [4, 16], TIER = { range = [0, 2] } }
skip = [{ USE_SHADOWS = 0, MAX_LIGHTS = [16] }]

[snapshots]
dir = "snapshots"
select = [{ shader = "*.fs", permutation = "default" }, { shader = "post.frag" }]
"#,
    )
    .unwrap();
    assert_eq!(p.root, Path::new("proj/shaders"));
    assert_eq!(p.include, [Path::new("proj/shaders/include")]);
    let defines: Vec<(&str, &str)> = p
        .defines
        .iter()
        .map(|(a, b)| (a.as_str(), b.as_str()))
        .collect();
    assert_eq!(defines, [("QUALITY", "2"), ("USE_FOG", "1"), ("NAME", "x")]);
    assert_eq!(p.layout.stage_of("a.vs"), Some(Stage::Vertex));
    assert_eq!(p.layout.stage_of("a.fs"), Some(Stage::Fragment));
    assert_eq!(p.layout.stage_of("third_party/b.frag"), None);
    assert_eq!(p.target_env, Some(crate::target::VulkanEnv::Vulkan1_2));
    let axes = p.axes_for("lit.fs").unwrap();
    assert_eq!(axes.lights, Some(2));
    // 2 × 2 × 3, less USE_SHADOWS=0 with MAX_LIGHTS=16 (3).
    assert_eq!(axes.combinations.len(), 9);
    assert_eq!(p.axes_for("lit.vs").unwrap().combinations, vec![Vec::new()]);
    assert_eq!(p.axes_for("lit.vs").unwrap().lights, None);
    let snapshots = p.snapshots.as_ref().unwrap();
    assert_eq!(snapshots.dir, Path::new("proj/snapshots"));
    assert!(snapshots.selects("a.fs", "default") && !snapshots.selects("a.fs", "p1"));
    assert!(snapshots.selects("post.frag", "anything"));
    assert_eq!(
        p.with_max_lights(5).axes_for("x.frag").unwrap().lights,
        Some(5)
    );
}

#[test]
fn an_unknown_key_is_refused_with_its_line_and_column() {
    let e = refused("[shaders]\nroot = \"s\"\nrooot = \"t\"\n");
    assert_eq!((e.line, e.column), (3, 1), "{e}");
    assert!(e.to_string().contains("unknown field `rooot`"), "{e}");
    assert!(e.to_string().starts_with("proj/luz.toml:3:1: "), "{e}");
    assert!(e.to_string().contains("rooot = \"t\""), "{e}");
    let e = refused("tragets = []\n");
    assert!(e.to_string().contains("unknown field `tragets`"), "{e}");
}

// Long: a table of cases, one a line.
#[test]
fn bad_values_are_refused_with_their_field_and_place() {
    let cases: &[(&str, (usize, usize), &str)] = &[
        ("[shaders]\nroot = 5\n", (2, 8), "invalid type"),
        (
            "[shaders]\nstages = { \"*.vs\" = \"vertx\" }\n",
            (2, 21),
            "[shaders] stages: `vertx` is no stage",
        ),
        (
            "[shaders]\nexclude = [\"a[\"]\n",
            (2, 12),
            "[shaders] exclude: `a[` is not a glob",
        ),
        (
            "[shaders]\ndefines = { \"2X\" = 1 }\n",
            (2, 13),
            "[shaders] defines: `2X` is not a macro name",
        ),
        (
            "[shaders]\ndefines = { A = [1] }\n",
            (2, 17),
            "defines.A: a define's value is",
        ),
        ("targets = [\"metal\"]\n", (1, 11), "targets: "),
        ("target_env = \"vulkan2\"\n", (1, 14), "target_env: "),
        (
            "[[permutations]]\nshaders = \"*\"\nlights = 17\n",
            (3, 10),
            "lights: 17 is not a light count",
        ),
        (
            "[[permutations]]\nshaders = \"*\"\naxes = { A = \"boolean\" }\n",
            (3, 14),
            "axes.A: an axis is",
        ),
        (
            "[[permutations]]\nshaders = \"*\"\naxes = { A = { range = [3, 1] } }\n",
            (3, 14),
            "the range 3..=1",
        ),
        (
            "[[permutations]]\nshaders = \"*\"\naxes = { A = { range = [0, 100000] } }\n",
            (3, 14),
            "is not 1 to 4096 values",
        ),
        (
            "[[permutations]]\nshaders = \"*\"\naxes = { A = [1, 1] }\n",
            (3, 14),
            "the value 1 is given twice",
        ),
        (
            "[[permutations]]\nshaders = \"*\"\naxes = { A = \"bool\" }\nskip = [{ B = 1 }]\n",
            (4, 11),
            "skip.B: not an axis of this rule",
        ),
        (
            "[[permutations]]\nshaders = \"*\"\naxes = { A = \"bool\" }\nskip = [{ A = 2 }]\n",
            (4, 15),
            "skip.A: 2 is not one of the axis's values (0, 1)",
        ),
        (
            "[[permutations]]\nshaders = \"*\"\naxes = { A = \"bool\" }\nskip = [{}]\n",
            (4, 9),
            "an empty entry",
        ),
        (
            "[[permutations]]\nshaders = []\n",
            (2, 11),
            "name at least one glob",
        ),
        (
            "[[permutations]]\naxes = { A = \"bool\" }\n",
            (1, 1),
            "missing field `shaders`",
        ),
        (
            "[snapshots]\ndir = \"s\"\nselect = [{ shader = \"{a\" }]\n",
            (3, 22),
            "shader: `{a` is not a glob",
        ),
    ];
    for (text, place, message) in cases {
        let e = refused(text);
        assert!(e.to_string().contains(message), "{text}: {e}");
        assert_eq!((e.line, e.column), *place, "{text}: {e}");
    }
}

#[test]
fn an_axis_two_rules_span_for_one_shader_is_refused_when_it_is_planned() {
    let p = parse(
        "[[permutations]]\nshaders = \"*.frag\"\naxes = { A = \"bool\" }\n\n[[permutations]]\nshaders = \"lit.*\"\naxes = { A = [1, 2] }\n",
    )
    .unwrap();
    let e = p.axes_for("lit.frag").unwrap_err();
    assert!(
        e.contains("`A` is spanned twice, by the rules of lines 1 and 5"),
        "{e}"
    );
    assert_eq!(p.axes_for("other.frag").unwrap().combinations.len(), 2);
}

#[test]
fn an_axis_on_a_light_define_is_refused_only_where_the_light_counts_span_the_shader() {
    let p = parse(
        "[[permutations]]\nshaders = \"*\"\naxes = { FOG = [\"NONE\", \"EXP\"] }\n\n[[permutations]]\nshaders = \"lit.*\"\nlights = 2\n",
    )
    .unwrap();
    assert_eq!(p.axes_for("post.frag").unwrap().combinations.len(), 2);
    let e = p.axes_for("lit.frag").unwrap_err();
    assert!(e.contains("the axis `FOG` (line 1 of luz.toml) is a define the light counts set (`lights` of the rule of line 5)"), "{e}");
}

#[test]
fn too_many_combinations_are_refused_before_they_are_built() {
    let p = parse(
        "[[permutations]]\nshaders = \"*\"\naxes = { A = { range = [0, 999] }, B = { range = [0, 999] } }\n",
    )
    .unwrap();
    assert!(
        p.axes_for("a.frag")
            .unwrap_err()
            .contains("span 1000000 permutations")
    );
}

#[test]
fn the_project_file_is_found_in_the_folder_or_above() {
    let dir = tempfile::tempdir().unwrap();
    let deep = dir.path().join("a/b");
    std::fs::create_dir_all(&deep).unwrap();
    assert_eq!(find(&deep).filter(|f| f.starts_with(dir.path())), None);
    std::fs::write(dir.path().join(FILE_NAME), "").unwrap();
    assert_eq!(find(&deep), Some(dir.path().join(FILE_NAME)));
}

/// The keys serde takes in the table `table` of a file (read from the refusal of an unknown
/// one: "expected one of `a`, `b`" or "expected `a` or `b`").
fn keys_taken(prefix: &str, suffix: &str) -> Vec<String> {
    let e = refused(&format!("{prefix}zz_unknown = 1\n{suffix}")).to_string();
    let (_, expected) = e.split_once("expected ").unwrap_or_else(|| panic!("{e}"));
    let expected = expected.lines().next().unwrap();
    let mut keys: Vec<String> = expected
        .split('`')
        .skip(1)
        .step_by(2)
        .map(str::to_string)
        .collect();
    keys.sort();
    keys
}

#[test]
fn the_json_schema_has_the_keys_the_parser_takes_table_by_table() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/luz.schema.json");
    let schema: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let keys_of = |v: &serde_json::Value| {
        let mut k: Vec<String> = v["properties"]
            .as_object()
            .unwrap()
            .keys()
            .cloned()
            .collect();
        k.sort();
        k
    };
    let p = &schema["properties"];
    let tables = [
        (keys_of(&schema), keys_taken("", "")),
        (keys_of(&p["shaders"]), keys_taken("[shaders]\n", "")),
        (
            keys_of(&p["permutations"]["items"]),
            keys_taken("[[permutations]]\n", "shaders = \"*\"\n"),
        ),
        (
            keys_of(&p["snapshots"]),
            keys_taken("[snapshots]\n", "dir = \"s\"\n"),
        ),
        (
            keys_of(&p["snapshots"]["properties"]["select"]["items"]),
            keys_taken("[[snapshots.select]]\n", "shader = \"*\"\n"),
        ),
    ];
    for (in_schema, taken) in tables {
        assert_eq!(in_schema, taken);
    }
}

#[test]
fn what_a_hostile_file_tried_is_refused_with_its_place() {
    let cases: &[(&str, &str)] = &[
        // A range of 2^63 values overflowed (a panic in a debug build).
        (
            "[[permutations]]\nshaders = \"*\"\naxes = { A = { range = [0, 9223372036854775807] } }\n",
            "is not 1 to 4096 values",
        ),
        (
            "[[permutations]]\nshaders = \"*\"\naxes = { A = { range = [-9223372036854775808, -1] } }\n",
            "is not 1 to 4096 values",
        ),
        // Values are file names in the snapshot folder: `/` and `..` wrote outside it, and
        // `,` and `=` made two permutations one name.
        (
            "[[permutations]]\nshaders = \"*\"\naxes = { A = [\"x/../../victim\"] }\n",
            "the value `x/../../victim` is not one token",
        ),
        (
            "[[permutations]]\nshaders = \"*\"\naxes = { A = [\"1,B=2\", \"1\"] }\n",
            "the value `1,B=2` is not one token",
        ),
        // `luz snapshot --accept` removes strays from the snapshot folder.
        (
            "[snapshots]\ndir = \".\"\n",
            "may not be the project's folder",
        ),
        (
            "[shaders]\nroot = \"shaders\"\n[snapshots]\ndir = \"shaders\"\n",
            "nor hold its shaders",
        ),
        (
            "[shaders]\nroot = \"a/b\"\n[snapshots]\ndir = \"a\"\n",
            "nor hold its shaders",
        ),
        ("targets = []\n", "targets: name at least one"),
    ];
    for (text, says) in cases {
        let e = refused(text);
        assert!(e.to_string().contains(says), "{text}: {e}");
        assert!(e.line > 0, "{text}: {e}");
    }
    assert!(parse("[shaders]\nroot = \"shaders\"\n[snapshots]\ndir = \"shaders/snap\"\n").is_ok());
    assert!(
        parse("[[permutations]]\nshaders = \"*\"\naxes = { A = [\"-1.5\", \"ACES\", \"x+y\"] }\n")
            .is_ok()
    );
}

#[test]
fn a_skip_of_every_combination_and_too_many_permutations_with_the_light_counts_are_refused() {
    let p = parse(
        "[[permutations]]\nshaders = \"*\"\naxes = { A = \"bool\" }\nskip = [{ A = [0, 1] }]\n",
    )
    .unwrap();
    let e = p.axes_for("a.frag").unwrap_err();
    assert!(e.contains("leave none of its combinations"), "{e}");
    let p = parse("[[permutations]]\nshaders = \"*\"\nlights = 16\naxes = { A = { range = [0, 99] }, B = { range = [0, 9] } }\n").unwrap();
    let e = p.axes_for("a.frag").unwrap_err();
    assert!(e.contains("span 9826000 permutations"), "{e}");
}

#[test]
fn a_glob_that_matches_no_entry_point_is_named_with_its_line() {
    let p = parse(
        "[[permutations]]\nshaders = \"shaders/*.fs\"\naxes = { A = \"bool\" }\n\n[snapshots]\ndir = \"snap\"\nselect = [{ shader = \"lit.vs\" }, { shader = \"nope.vs\" }]\n",
    )
    .unwrap();
    let unmatched = p.unmatched(&["lit.fs", "lit.vs"]);
    assert_eq!(unmatched.len(), 2, "{unmatched:?}");
    assert!(unmatched[0].contains("the rule of line 1"), "{unmatched:?}");
    assert!(
        unmatched[1].contains("selection of line 7") && unmatched[1].contains("nope.vs"),
        "{unmatched:?}"
    );
    assert!(
        Project::of_folder(Path::new("s"), 3)
            .unmatched(&["a.frag"])
            .is_empty()
    );
}
