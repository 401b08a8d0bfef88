//! Every rule under "Bad parameters" of the spec, TOML errors, and device limits: each error
//! names the field as a path and the exact line (and column) of the value.

use luz_scene::{LightKind, SceneError, SceneErrorKind, SceneLimits, parse_scene};
use std::path::Path;

const BASE: &str = r#"ambient = [0.2, 0.2, 0.2]

[image]
width = 64
height = 48

[camera]
eye = [0, 0, 0]
target = [0, 0, -1]
up = [0, 1, 0]
fov = 45
near = 0.1
far = 100

[[mesh]]
shape = "cube"
translate = [0, 0, -6]
rotate = [20, -30, 0]
[mesh.material]
kd = [0.8, 0.4, 0.2]
ks = [0.5, 0.5, 0.5]
shininess = 32

[[point_light]]
position = [0, 0, 1]
attenuation = [1, 0, 0.2]

[[point_light]]
position = [3, 0, -6]
attenuation = [1, 0, 0.2]

[[directional_light]]
direction = [-1, -1, -1]

[[spot_light]]
position = [0, 4, -6]
direction = [0, -1, 0]
half_angle = 20
attenuation = [1, 0, 0.2]

[fog]
density = 0.1
color = [0, 0, 0]
"#;

/// The base scene with the `nth` (0-based) line equal to `old` replaced by `new`, and the
/// 1-based number of that line.
fn replace(old: &str, nth: usize, new: &str) -> (String, u32) {
    let mut seen = 0;
    let mut found = None;
    let lines: Vec<String> = BASE
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if l == old {
                seen += 1;
                if seen == nth + 1 {
                    found = Some(i + 1);
                    return new.to_string();
                }
            }
            l.to_string()
        })
        .collect();
    (
        lines.join("\n") + "\n",
        found.expect("line not in the base scene") as u32,
    )
}

fn parse(text: &str) -> Result<luz_scene::Scene, SceneError> {
    parse_scene(text, Path::new("scenes/x.toml"))
}

/// Replaces a line, expects an error at that line, at the column where `at` starts in the new
/// line, naming `field`.
#[track_caller]
fn bad(old: &str, nth: usize, new: &str, field: &str, at: &str) -> SceneError {
    let (text, line) = replace(old, nth, new);
    let e = parse(&text).expect_err("the scene must be rejected");
    assert_eq!(e.field, field, "{e}");
    assert_eq!(e.line, line, "{e}");
    let col = new.find(at).expect("`at` not in the new line") as u32 + 1;
    assert_eq!(e.column, col, "{e}");
    assert_eq!(e.path, Path::new("scenes/x.toml"));
    // The headline starts with path:line:col: field.
    assert!(
        e.headline()
            .starts_with(&format!("scenes/x.toml:{line}:{col}: {field}")),
        "{e}"
    );
    // The display is codespan's: error[code]: field ..., the place, the line with a caret.
    let shown = e.to_string();
    assert!(
        shown.starts_with(&format!("error[{}]: {field}", e.code())),
        "{shown}"
    );
    assert!(
        shown.contains(&format!("┌─ scenes/x.toml:{line}:{col}\n")),
        "{shown}"
    );
    assert!(shown.contains(new), "{shown}");
    let caret = shown.lines().last().unwrap();
    assert_eq!(
        caret.find('^').unwrap(),
        caret.find('│').unwrap() + '│'.len_utf8() + col as usize,
        "{shown}"
    );
    assert!(caret.ends_with(&format!(" {field}")), "{shown}");
    e
}

#[test]
fn base_scene_is_valid() {
    parse(BASE).unwrap();
}

#[test]
fn attenuation_k0_zero() {
    let e = bad(
        "attenuation = [1, 0, 0.2]",
        1,
        "attenuation = [0, 0, 0]",
        "point_light[1].attenuation",
        "[0",
    );
    assert_eq!(e.kind, SceneErrorKind::Invalid);
    assert_eq!(e.value, "[0, 0, 0]");
    assert!(e.message.contains("k0 must be > 0"), "{e}");
    assert!(
        e.headline().starts_with(
            "scenes/x.toml:30:15: point_light[1].attenuation = [0, 0, 0]: k0 must be > 0 (the \
             denominator k0 + k1·d + k2·d² must stay positive for every d ≥ 0)"
        ),
        "{e}"
    );
    assert!(
        e.to_string().starts_with(
            "error[scene-invalid]: point_light[1].attenuation = [0, 0, 0]: k0 must be > 0 (the \
             denominator k0 + k1·d + k2·d² must stay positive for every d ≥ 0)\n   ┌─ \
             scenes/x.toml:30:15\n"
        ),
        "{e}"
    );
}

#[test]
fn attenuation_k0_negative() {
    bad(
        "attenuation = [1, 0, 0.2]",
        0,
        "attenuation = [-1, 0, 1]",
        "point_light[0].attenuation",
        "[",
    );
}

#[test]
fn attenuation_k1_negative() {
    let e = bad(
        "attenuation = [1, 0, 0.2]",
        2,
        "attenuation = [1, -0.5, 0.2]",
        "spot_light[0].attenuation",
        "[",
    );
    assert!(e.message.contains("k1"), "{e}");
}

#[test]
fn attenuation_k2_negative() {
    let e = bad(
        "attenuation = [1, 0, 0.2]",
        0,
        "attenuation = [1, 0, -0.2]",
        "point_light[0].attenuation",
        "[",
    );
    assert!(e.message.contains("k2"), "{e}");
}

#[test]
fn attenuation_tiny_k0_is_allowed() {
    // The spec allows any k0 > 0, however small (even below f32's range: the shader keeps the
    // attenuation finite when the GPU flushes k0 to 0).
    for k0 in ["1e-30", "1e-50", "5e-324"] {
        let (text, _) = replace(
            "attenuation = [1, 0, 0.2]",
            0,
            &format!("attenuation = [{k0}, 0, 0]"),
        );
        parse(&text).unwrap();
    }
}

#[test]
fn shininess_negative() {
    let e = bad(
        "shininess = 32",
        0,
        "shininess = -1",
        "mesh[0].material.shininess",
        "-1",
    );
    assert_eq!(e.value, "-1");
    // n = 0 is fine.
    let (text, _) = replace("shininess = 32", 0, "shininess = 0");
    parse(&text).unwrap();
}

#[test]
fn half_angle_out_of_range() {
    bad(
        "half_angle = 20",
        0,
        "half_angle = 180.5",
        "spot_light[0].half_angle",
        "180.5",
    );
    bad(
        "half_angle = 20",
        0,
        "half_angle = -1",
        "spot_light[0].half_angle",
        "-1",
    );
    for ok in ["half_angle = 0", "half_angle = 180"] {
        let (text, _) = replace("half_angle = 20", 0, ok);
        parse(&text).unwrap();
    }
}

#[test]
fn zero_length_directions() {
    bad(
        "direction = [-1, -1, -1]",
        0,
        "direction = [0, 0, 0]",
        "directional_light[0].direction",
        "[",
    );
    bad(
        "direction = [0, -1, 0]",
        0,
        "direction = [0, 0.0, 0]",
        "spot_light[0].direction",
        "[",
    );
}

#[test]
fn zero_length_up() {
    bad("up = [0, 1, 0]", 0, "up = [0, 0, 0]", "camera.up", "[");
}

#[test]
fn eye_equals_target() {
    bad(
        "target = [0, 0, -1]",
        0,
        "target = [0, 0, 0]",
        "camera.target",
        "[",
    );
}

#[test]
fn up_parallel_to_the_view_direction() {
    let e = bad("up = [0, 1, 0]", 0, "up = [0, 0, 3]", "camera.up", "[");
    assert!(e.message.contains("parallel"), "{e}");
}

#[test]
fn fog_density_negative() {
    bad("density = 0.1", 0, "density = -0.1", "fog.density", "-0.1");
}

#[test]
fn non_finite_numbers() {
    let e = bad(
        "position = [3, 0, -6]",
        0,
        "position = [3, inf, -6]",
        "point_light[1].position[1]",
        "inf",
    );
    assert_eq!(e.value, "inf");
    bad("density = 0.1", 0, "density = nan", "fog.density", "nan");
    bad(
        "ambient = [0.2, 0.2, 0.2]",
        0,
        "ambient = [0.2, 0.2, -inf]",
        "ambient[2]",
        "-inf",
    );
    bad("fov = 45", 0, "fov = +inf", "camera.fov", "+inf");
    bad(
        "shininess = 32",
        0,
        "shininess = nan",
        "mesh[0].material.shininess",
        "nan",
    );
    // Finite in f64 but not in f32: the GPU would see an infinity.
    bad(
        "translate = [0, 0, -6]",
        0,
        "translate = [0, 0, -1e39]",
        "mesh[0].translate[2]",
        "-1e39",
    );
}

#[test]
fn zero_width_or_height() {
    bad("width = 64", 0, "width = 0", "image.width", "0");
    bad("height = 48", 0, "height = 0", "image.height", "0");
}

#[test]
fn camera_fov_near_far() {
    bad("fov = 45", 0, "fov = 180", "camera.fov", "180");
    bad("fov = 45", 0, "fov = 0", "camera.fov", "0");
    bad("near = 0.1", 0, "near = 0", "camera.near", "0");
    bad("far = 100", 0, "far = 0.05", "camera.far", "0.05");
}

#[test]
fn scale_must_be_positive() {
    bad(
        "translate = [0, 0, -6]",
        0,
        "scale = [1, 0, 1]",
        "mesh[0].scale",
        "[",
    );
}

#[test]
fn unknown_shape_and_misplaced_shape_fields() {
    bad(
        "shape = \"cube\"",
        0,
        "shape = \"torus\"",
        "mesh[0].shape",
        "\"torus\"",
    );
    bad(
        "translate = [0, 0, -6]",
        0,
        "segments = 12",
        "mesh[0].segments",
        "12",
    );
    let (text, _) = replace("shape = \"cube\"", 0, "shape = \"sphere\"");
    let text = text.replace("rotate = [20, -30, 0]", "rings = 1");
    let e = parse(&text).unwrap_err();
    assert_eq!((e.field.as_str(), e.line), ("mesh[0].rings", 18), "{e}");
}

#[test]
fn unknown_field() {
    let e = bad(
        "attenuation = [1, 0, 0.2]",
        1,
        "attenuaton = [1, 0, 0.2]",
        "point_light[1].attenuaton",
        "attenuaton",
    );
    assert_eq!(e.kind, SceneErrorKind::Format);
    assert!(e.message.contains("unknown field `attenuaton`"), "{e}");
    // At top level, and in a nested table.
    bad(
        "ambient = [0.2, 0.2, 0.2]",
        0,
        "ambiant = [0.2, 0.2, 0.2]",
        "ambiant",
        "ambiant",
    );
    bad(
        "ks = [0.5, 0.5, 0.5]",
        0,
        "kss = 1",
        "mesh[0].material.kss",
        "kss",
    );
    bad("[fog]", 0, "[fogg]", "fogg", "fogg");
}

#[test]
fn missing_field() {
    let (text, line) = replace("half_angle = 20", 0, "");
    let e = parse(&text).unwrap_err();
    assert_eq!(e.kind, SceneErrorKind::Format);
    assert_eq!(e.field, "spot_light[0].half_angle", "{e}");
    // Reported at the table's header.
    assert_eq!(e.line, line - 3, "{e}");
    assert!(e.message.contains("missing field `half_angle`"), "{e}");
}

#[test]
fn wrong_type_and_length() {
    let e = bad("fov = 45", 0, "fov = \"wide\"", "camera.fov", "\"wide\"");
    assert_eq!(e.kind, SceneErrorKind::Format);
    bad(
        "position = [0, 0, 1]",
        0,
        "position = [0, 1]",
        "point_light[0].position",
        "[",
    );
    bad("width = 64", 0, "width = -3", "image.width", "-3");
    bad("width = 64", 0, "width = 64.5", "image.width", "64.5");
}

#[test]
fn toml_syntax_errors_have_their_line() {
    let (text, line) = replace("near = 0.1", 0, "near = = 0.1");
    let e = parse(&text).unwrap_err();
    assert_eq!(e.kind, SceneErrorKind::Syntax);
    assert_eq!(e.line, line, "{e}");
    assert!(e.column > 1, "{e}");

    let (text, line) = replace("[[spot_light]]", 0, "[[spot_light]");
    let e = parse(&text).unwrap_err();
    assert_eq!(e.kind, SceneErrorKind::Syntax);
    assert_eq!(e.line, line, "{e}");

    let (text, line) = replace("fov = 45", 0, "near = 0.2");
    let e = parse(&text).unwrap_err();
    assert_eq!(e.kind, SceneErrorKind::Syntax);
    assert!(e.message.contains("duplicate"), "{e}");
    assert_eq!(e.line, line + 1, "{e}"); // the second `near`
}

#[test]
fn io_error() {
    let e = luz_scene::load_scene("/nonexistent/scene.toml").unwrap_err();
    assert_eq!(e.kind, SceneErrorKind::Io);
    assert_eq!((e.line, e.column), (0, 0));
    assert!(
        e.to_string()
            .starts_with("error[scene-io]: /nonexistent/scene.toml: "),
        "{e}"
    );
}

const ROOMY: SceneLimits = SceneLimits {
    max_dimension: 8192,
    max_lights: [8; LightKind::COUNT],
};

#[test]
fn limits_ok() {
    parse(BASE).unwrap().check_limits(&ROOMY).unwrap();
}

#[test]
fn limits_dimension() {
    let s = parse(BASE).unwrap();
    let e = s
        .check_limits(&SceneLimits {
            max_dimension: 50,
            ..ROOMY
        })
        .unwrap_err();
    assert_eq!(e.kind, SceneErrorKind::Limit);
    assert_eq!(
        (e.field.as_str(), e.line, e.column),
        ("image.width", 4, 9),
        "{e}"
    );
    assert_eq!(e.value, "64");
    let (text, _) = replace("width = 64", 0, "width = 32");
    let e = parse(&text)
        .unwrap()
        .check_limits(&SceneLimits {
            max_dimension: 40,
            ..ROOMY
        })
        .unwrap_err();
    assert_eq!((e.field.as_str(), e.line), ("image.height", 5), "{e}");
    assert!(e.to_string().contains("height = 48\n"), "{e}");
}

#[test]
fn limits_lights() {
    let s = parse(BASE).unwrap();
    let e = s
        .check_limits(&ROOMY.with_max(LightKind::Point, 1))
        .unwrap_err();
    assert_eq!(e.kind, SceneErrorKind::Limit);
    assert_eq!(
        (e.field.as_str(), e.line, e.column),
        ("point_light", 24, 1),
        "{e}"
    );
    assert!(e.message.contains("at most 1"), "{e}");
    assert!(e.message.contains("point_light[1]"), "{e}");
    assert!(e.message.contains("line 28"), "{e}");
    let e = s
        .check_limits(&ROOMY.with_max(LightKind::Directional, 0))
        .unwrap_err();
    assert_eq!((e.field.as_str(), e.line), ("directional_light", 32), "{e}");
    let e = s
        .check_limits(&ROOMY.with_max(LightKind::Spot, 0))
        .unwrap_err();
    assert_eq!((e.field.as_str(), e.line), ("spot_light", 35), "{e}");
    // Zero lights of a kind pass with a limit of 0.
    let no_spot = BASE.split("[[spot_light]]").next().unwrap().to_string();
    parse(&no_spot)
        .unwrap()
        .check_limits(&ROOMY.with_max(LightKind::Spot, 0))
        .unwrap();
}

/// When one of a pair of camera fields is left at its default, the error names the one the file
/// has, at its line.
#[test]
fn camera_errors_name_the_field_written_in_the_file() {
    let e = parse_scene("[camera]\nnear = 200\n", Path::new("n.toml")).unwrap_err();
    assert_eq!((e.field.as_str(), e.line, e.column), ("camera.near", 2, 8));
    assert!(e.message.contains("default far"), "{}", e.message);
    let e = parse_scene("[camera]\nfar = 0.01\n", Path::new("f.toml")).unwrap_err();
    assert_eq!((e.field.as_str(), e.line), ("camera.far", 2));
    let e = parse_scene("[camera]\neye = [0, 0, -1]\n", Path::new("e.toml")).unwrap_err();
    assert_eq!((e.field.as_str(), e.line, e.column), ("camera.eye", 2, 7));
    let e = parse_scene("[camera]\ntarget = [0, 0, 0]\n", Path::new("t.toml")).unwrap_err();
    assert_eq!((e.field.as_str(), e.line), ("camera.target", 2));
}

#[test]
fn every_code_is_documented() {
    let doc = std::fs::read_to_string(luz_test_support::path("docs/scenes.md")).unwrap();
    for kind in SceneErrorKind::ALL {
        assert!(
            doc.contains(&format!("| `{}` |", kind.code())),
            "{} is not in docs/scenes.md's table of codes",
            kind.code()
        );
    }
}

#[test]
fn arrays_longer_than_three_are_refused_at_their_field() {
    // Short ones always were; long ones lost their extra elements unread.
    for (old, new, field) in [
        ("eye = [0, 0, 0]", "eye = [0, 0, 0, 0]", "camera.eye"),
        ("up = [0, 1, 0]", "up = [0, 1, 0, 1]", "camera.up"),
        (
            "position = [0, 0, 1]",
            "position = [0, 0, 1, 99, \"junk\"]",
            "point_light[0].position",
        ),
        (
            "kd = [0.8, 0.4, 0.2]",
            "kd = [0.8, 0.4, 0.2, 1]",
            "mesh[0].material.kd",
        ),
        (
            "ambient = [0.2, 0.2, 0.2]",
            "ambient = [0.2, 0.2, 0.2, []]",
            "ambient",
        ),
        (
            "color = [0, 0, 0]",
            "color = [0, 0, 0, 0, 0, 0]",
            "fog.color",
        ),
    ] {
        let e = bad(old, 0, new, field, "[");
        assert_eq!(e.kind, SceneErrorKind::Format, "{e}");
        assert!(e.message.contains("expected an array of 3 numbers"), "{e}");
        let n = new.matches(',').count() + 1;
        assert!(e.message.contains(&format!("invalid length {n}")), "{e}");
    }
}

#[test]
fn inline_tables_and_dotted_keys_name_the_whole_field() {
    let e = parse("[[mesh]]\nshape = \"cube\"\nmaterial = { kd = [1, 1] }\n").unwrap_err();
    assert_eq!(
        (e.field.as_str(), e.line, e.column),
        ("mesh[0].material.kd", 3, 19),
        "{e}"
    );
    let e =
        parse("[[mesh]]\nshape = \"cube\"\nmaterial = { kd = [1, 1, 1], ks = 2 }\n").unwrap_err();
    assert_eq!(e.field, "mesh[0].material.ks", "{e}");
    let e = parse("[[mesh]]\nshape = \"cube\"\nmaterial = { ks = [1, 1, 1] }\n").unwrap_err();
    assert_eq!(e.field, "mesh[0].material.kd", "{e}");
    assert!(e.message.contains("missing field `kd`"), "{e}");
    let e =
        parse("[[mesh]]\nshape = \"cube\"\nmaterial = { kd = [1, 1, 1], kx = 1 }\n").unwrap_err();
    assert_eq!(e.field, "mesh[0].material.kx", "{e}");
    let e = parse("[camera]\nup.x = 1\n").unwrap_err();
    assert_eq!((e.field.as_str(), e.line), ("camera.up", 2), "{e}");
    let e = parse("camera.fov = \"wide\"\n").unwrap_err();
    assert_eq!((e.field.as_str(), e.line), ("camera.fov", 1), "{e}");
    let e = parse("point_light = [{ position = [0, 0] }]\n").unwrap_err();
    assert_eq!(e.field, "point_light[0].position", "{e}");
    let e = parse("[camera]\neye = [0, \"a\", 0]\n").unwrap_err();
    assert_eq!(e.field, "camera.eye[1]", "{e}");
}

#[test]
fn an_error_is_named_after_its_own_table_not_the_next_one() {
    // A table missing a field, followed by another table: the field of the first.
    let text = "[[mesh]]\nshape = \"cube\"\n\n[[point_light]]\nposition = [0, 0, 1]\n";
    let e = parse(text).unwrap_err();
    assert_eq!(e.field, "mesh[0].material", "{e}");
    assert_eq!(e.line, 1, "{e}");
    let text =
        "[[mesh]]\nshape = \"cube\"\n[mesh.material]\nks = [1, 1, 1]\n\n[fog]\ndensity = 1\n";
    let e = parse(text).unwrap_err();
    assert_eq!(e.field, "mesh[0].material.kd", "{e}");
    assert_eq!(e.line, 3, "{e}");
    // An array left open at the end of a table: TOML sees the error at the next header; it
    // is the open array's, at its `[`.
    let text = "[[mesh]]\nshape = \"cube\"\n[mesh.material]\nkd = [1, 1, 1\n\n[[point_light]]\n";
    let e = parse(text).unwrap_err();
    assert_eq!(e.kind, SceneErrorKind::Syntax);
    assert_eq!(
        (e.field.as_str(), e.line, e.column),
        ("mesh[0].material.kd", 4, 6),
        "{e}"
    );
    let text = "[camera]\neye = { x = 1\n# a comment\n[fog]\ndensity = 1\n";
    let e = parse(text).unwrap_err();
    assert_eq!(
        (e.field.as_str(), e.line, e.column),
        ("camera.eye", 2, 7),
        "{e}"
    );
    // A duplicate key is named with its table.
    let e = parse("[camera]\nfov = 45\nfov = 50\n").unwrap_err();
    assert_eq!((e.field.as_str(), e.line), ("camera.fov", 3), "{e}");
    // A header that is itself wrong stays at the header.
    let e = parse("[camera]\nfov = 45\n[camera]\n").unwrap_err();
    assert_eq!(e.line, 3, "{e}");
}

#[test]
fn a_scene_that_is_not_utf8_is_a_syntax_error_at_its_first_invalid_byte() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("latin1.toml");
    std::fs::write(&path, b"ambient = [0.2, 0.2, 0.2]\n# Fr\xe9d\xe9ric\n").unwrap();
    let e = luz_scene::load_scene(&path).unwrap_err();
    assert_eq!(e.kind, SceneErrorKind::Syntax, "{e}");
    assert_eq!((e.line, e.column), (2, 5), "{e}");
    assert!(
        e.message
            .contains("not valid UTF-8: byte 0xE9 at offset 30"),
        "{e}"
    );
    assert!(
        e.to_string().contains("2 │ # Fr\u{fffd}d\u{fffd}ric"),
        "{e}"
    );
}

#[test]
fn scenes_that_f32_cannot_render_are_refused_with_the_reason() {
    let e = bad("near = 0.1", 0, "near = 1e-12", "camera.near", "1e-12");
    assert!(
        e.message
            .starts_with("the near/far ratio 1e-14 leaves no depth precision in f32"),
        "{e}"
    );
    let e = bad("far = 100", 0, "far = 1e30", "camera.far", "1e30");
    assert!(e.message.contains("near/far ratio 1e-31"), "{e}");
    // At the bound itself: accepted.
    let near = 100.0 / luz_scene::f32_limits::MAX_FAR_OVER_NEAR;
    parse(&replace("near = 0.1", 0, &format!("near = {near:e}")).0).unwrap();

    let e = bad("fov = 45", 0, "fov = 1e-30", "camera.fov", "1e-30");
    assert!(
        e.message.contains("the field of view must be at least"),
        "{e}"
    );
    // The base image is 48 pixels high: 2·tan(fov/2)/48 ≥ 2^-18.
    let min = 2.0
        * (48.0 * luz_scene::f32_limits::MIN_PIXEL_SIZE / 2.0f64)
            .atan()
            .to_degrees();
    parse(&replace("fov = 45", 0, &format!("fov = {}", min * 1.0001)).0).unwrap();
    bad(
        "fov = 45",
        0,
        &format!("fov = {}", min * 0.999),
        "camera.fov",
        "0.0",
    );

    let e = bad(
        "rotate = [20, -30, 0]",
        0,
        "scale = [1e-45, 1, 1]",
        "mesh[0].scale",
        "[",
    );
    assert!(
        e.message
            .contains("1e-45 is below f32's smallest normal number"),
        "{e}"
    );
    let e = bad(
        "rotate = [20, -30, 0]",
        0,
        "scale = [1e-10, 1e10, 1]",
        "mesh[0].scale",
        "[",
    );
    assert!(e.message.contains("1e20 apart"), "{e}");
    parse(&replace("rotate = [20, -30, 0]", 0, "scale = [1e-9, 1e9, 1]").0).unwrap();
}

#[test]
fn a_height_that_makes_the_pixels_too_small_is_refused_by_the_limits_check() {
    // A --height on the command line changes the scene after it was parsed: check_limits
    // holds the field of view against the final height.
    let (text, _) = replace("fov = 45", 0, "fov = 0.1");
    let mut scene = parse(&text).unwrap();
    scene.check_limits(&ROOMY).unwrap();
    scene.height = 4000;
    let e = scene.check_limits(&ROOMY).unwrap_err();
    assert_eq!(
        (e.kind, e.field.as_str()),
        (SceneErrorKind::Limit, "image.height"),
        "{e}"
    );
    assert!(e.message.contains("4000-pixel-high"), "{e}");
}

/// A mesh table: `shape` and its size fields, with a material.
fn mesh_table(fields: &str) -> String {
    format!("[[mesh]]\n{fields}\n[mesh.material]\nkd = [1, 1, 1]\n")
}

#[test]
fn the_mesh_that_crosses_the_triangle_budget_is_refused_at_its_size() {
    use luz_scene::mesh_budget::MAX_SCENE_TRIANGLES;
    // Exactly the budget: accepted.
    let at_budget = mesh_table("shape = \"sphere\"\nsegments = 2048\nrings = 1025");
    let scene = parse(&at_budget).unwrap();
    assert_eq!(scene.meshes[0].shape.triangle_count(), MAX_SCENE_TRIANGLES);
    // One more mesh of the default size, or a cube: refused at its shape (no size is written).
    for extra in ["shape = \"cube\"", "shape = \"sphere\""] {
        let text = format!("{at_budget}{}", mesh_table(extra));
        let e = parse(&text).unwrap_err();
        assert_eq!(e.kind, SceneErrorKind::Invalid, "{e}");
        assert_eq!(
            (e.field.as_str(), e.line, e.column),
            ("mesh[1].shape", 8, 9),
            "{e}"
        );
        assert!(
            e.message
                .contains("over the scene's budget of 4,194,304 triangles"),
            "{e}"
        );
    }
    // A mesh alone over it: at its segments (whichever line they are on), its subdivisions.
    let e = parse(&mesh_table(
        "shape = \"sphere\"\nrings = 4096\nsegments = 4096",
    ))
    .unwrap_err();
    assert_eq!(
        (e.field.as_str(), e.line, e.column),
        ("mesh[0].segments", 4, 12),
        "{e}"
    );
    assert!(
        e.message.contains("4096 rings: 33,546,240 triangles, over"),
        "{e}"
    );
    let e = parse(&mesh_table("shape = \"plane\"\nsubdivisions = 1449")).unwrap_err();
    assert_eq!(
        (e.field.as_str(), e.line, e.column),
        ("mesh[0].subdivisions", 3, 16),
        "{e}"
    );
    parse(&mesh_table("shape = \"plane\"\nsubdivisions = 1448")).unwrap();
}

#[test]
fn a_mesh_past_the_most_meshes_is_refused_at_its_table() {
    use luz_scene::mesh_budget::MAX_MESHES;
    let cube = mesh_table("shape = \"cube\"");
    let at_most = cube.repeat(MAX_MESHES);
    assert_eq!(parse(&at_most).unwrap().meshes.len(), MAX_MESHES);
    let e = parse(&format!("{at_most}{cube}")).unwrap_err();
    assert_eq!(e.kind, SceneErrorKind::Invalid, "{e}");
    assert_eq!(e.field, format!("mesh[{MAX_MESHES}]"), "{e}");
    assert_eq!(e.line as usize, 4 * MAX_MESHES + 1, "{e}");
    assert!(e.message.contains("at most 16,384 meshes"), "{e}");
}
