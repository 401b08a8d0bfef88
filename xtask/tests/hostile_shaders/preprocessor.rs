//! The preprocessor: includes and macros that multiply, the light counts a file fixes itself,
//! and errors on lines that use luz's defines.

use super::{HEAD, assert_good_kept, diagnostics, folder, place, validate_json};
use crate::common::{fixture, json_lines, validate_fixture, xtask};
use serde_json::Value;

#[test]
fn an_include_bomb_is_refused_by_the_expansion_bound() {
    let mut files: Vec<(String, Vec<u8>)> = vec![(
        "bomb.frag".into(),
        format!("{HEAD}#include \"l0.glsl\"\nvoid main() {{ fragColor = vec4(1.0); }}\n").into(),
    )];
    for i in 0..30 {
        let text = format!(
            "#include \"l{}.glsl\"\n#include \"l{}.glsl\"\n",
            i + 1,
            i + 1
        );
        files.push((format!("l{i}.glsl"), text.into()));
    }
    files.push((
        "l30.glsl".into(),
        b"// a leaf of the include tree\n".to_vec(),
    ));
    let refs: Vec<(&str, &[u8])> = files
        .iter()
        .map(|(n, b)| (n.as_str(), b.as_slice()))
        .collect();
    let dir = folder(&refs);
    let started = std::time::Instant::now();
    let (code, lines) = validate_json(dir.path(), &[]);
    assert_eq!(code, Some(1), "{lines:?}");
    let d = diagnostics(&lines);
    assert_eq!(d.len(), 1, "{d:?}");
    assert_eq!(d[0]["code"], "limit");
    assert!(
        d[0]["message"].as_str().unwrap().contains("10000 includes"),
        "{}",
        d[0]
    );
    assert!(
        d[0]["file"].as_str().unwrap().ends_with(".glsl"),
        "{}",
        d[0]
    );
    assert_good_kept(&lines);
    // Not a benchmark: only that 2^30 copies were not made (that takes hours).
    assert!(started.elapsed().as_secs() < 120);
}

#[test]
fn a_macro_bomb_is_refused_at_the_line_that_expands_it() {
    let mut text = format!("{HEAD}#define A0 1.0\n");
    for i in 1..=30 {
        text.push_str(&format!("#define A{i} A{} + A{}\n", i - 1, i - 1));
    }
    text.push_str("void main() {\n    float x = A30;\n    fragColor = vec4(x);\n}\n");
    let dir = folder(&[("macros.frag", text.as_bytes())]);
    let (code, lines) = validate_json(dir.path(), &[]);
    assert_eq!(code, Some(1));
    let d = diagnostics(&lines);
    assert_eq!(d.len(), 1, "{d:?}");
    assert_eq!(place(d[0]), ("limit".into(), "macros.frag".into(), 35, 1));
    assert_good_kept(&lines);
}

#[test]
fn the_file_s_own_light_counts_are_its_choice() {
    let path = "tests/fixtures/shaders/own-defines";
    let out = xtask(&[
        "validate",
        "--shaders",
        path,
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
    let lines = json_lines(&out);
    let permutations: Vec<&Value> = lines
        .iter()
        .filter(|v| v["kind"] == "permutation")
        .collect();
    // FOG is left open (a default under #ifndef): two permutations, not 128.
    let names: Vec<&str> = permutations
        .iter()
        .map(|p| p["permutation"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["nofog", "fog"]);
    assert_eq!(
        permutations[0]["fixed_by_file"],
        serde_json::json!({"NUM_PLIGHTS": "2", "NUM_DLIGHTS": "1", "NUM_SLIGHTS": "1"})
    );
    let human = xtask(&["validate", "--shaders", path, "--external", "off"]);
    let text = String::from_utf8_lossy(&human.stdout);
    assert!(
        text.contains("NUM_PLIGHTS=2 NUM_DLIGHTS=1 NUM_SLIGHTS=1 fixed by the file"),
        "{text}"
    );
}

/// An error on a line that uses a light define is on the user's line, at the define's name (the
/// fixture's `expect.toml`), in SARIF too: no location names the defines luz prepends.
#[test]
fn an_error_on_a_line_using_a_light_define_points_at_no_line_luz_wrote() {
    let f = fixture("shaders", "define-use");
    let sarif = validate_fixture(&f, &["--format", "sarif"]);
    assert_eq!(sarif.status.code(), Some(f.exit()));
    let text = String::from_utf8_lossy(&sarif.stdout);
    assert!(text.contains("uses.frag"), "{text}");
    assert!(!text.contains("<defines"), "{text}");
}
