//! The text of a shader: line ends, literals, and a declaration split over lines, each
//! diagnostic at the same place in every format.

use super::{HEAD, diagnose};
use crate::common::{fixture, validate_fixture};

#[test]
fn the_trailing_carriage_return_moves_no_column_between_human_and_json() {
    // The JSON report's place is the sidecar's (`each_fixture_reports_what_its_expect_toml_says`);
    // the human report names the same.
    let f = fixture("shaders", "trailing-cr");
    let e = f.error.as_ref().expect("a failing fixture");
    let human = validate_fixture(&f, &[]);
    let text = String::from_utf8_lossy(&human.stdout);
    assert!(
        text.contains(&format!("{}:{}:{}", e.file, e.line, e.column)),
        "{text}\n{e:?}"
    );
}

#[test]
fn literals_naga_or_glslang_refuse_are_placed_at_the_literal() {
    let text =
        format!("{HEAD}void main() {{\n    uint i = 1ul;\n    fragColor = vec4(float(i));\n}}\n");
    let (code, places, d) = diagnose("s.frag", &text, &["--external", "off"]);
    assert_eq!(code, Some(1));
    // One error: naga's follow-on "Unknown variable: ul" (its parser reading the suffix as a
    // name) is dropped.
    assert_eq!(places, [("glsl".into(), 4, 14)], "{d:?}");
    let text = format!(
        "{HEAD}void main() {{\n    double d = 1.0lf;\n    fragColor = vec4(float(d));\n}}\n"
    );
    let (_, places, d) = diagnose("s.frag", &text, &["--external", "off"]);
    assert_eq!(places, [("glsl".into(), 4, 16)], "{d:?}");
    // naga takes an overflowing literal; glslang refuses it without naming it.
    let text = format!(
        "{HEAD}void main() {{\n    int i = 99999999999;\n    fragColor = vec4(float(i));\n}}\n"
    );
    let (code, places, _) = diagnose("s.frag", &text, &["--external", "require"]);
    assert_eq!(code, Some(1));
    assert_eq!(places, [("glslang".into(), 4, 13)]);
}

/// A diagnostic without a span of naga's is shown at `main`, also when `main` is on the line
/// after `void` (not at `#version`, 1:1).
#[test]
fn a_place_less_diagnostic_finds_main_on_a_line_of_its_own() {
    let text = format!(
        "{HEAD}void\nmain() {{\n    double d = double(fragColor.x);\n    fragColor = vec4(float(d * 2.0));\n}}\n"
    );
    let (code, places, d) = diagnose(
        "s.frag",
        &text,
        &["--external", "off", "--targets", "spirv,glsl"],
    );
    assert_eq!(code, Some(0));
    assert_eq!(places, [("target-unsupported".into(), 4, 1)], "{d:?}");
}
