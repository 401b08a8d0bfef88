//! luz's diagnostics, checked in process: each fixture under `tests/fixtures/shaders/` and
//! `tests/fixtures/opengl/` reports what its `expect.toml` says (the expectation
//! `xtask/tests/validate_cli.rs` and `opengl_cli.rs` hold the built binary to), planned and
//! checked as `cargo xtask validate` does, without spawning it; and a few diagnostics of
//! shaders written here, at their code, line and column.

use luz_shader::{
    Code, DEFAULT_MAX_LIGHTS, Diagnostic, ExternalMode, ExternalTools, Severity, ShaderSet,
    Targets, check_one, plan,
};
use luz_test_support::expect::{self, External, Fixture};
use luz_test_support::root;

/// What checking every permutation of `set` finds (in plan order, then what the set could not
/// take, as the report lists them), and how many permutations are invalid; over `max_lights`,
/// for `targets`, with the Khronos tools of `mode`.
fn check_set(
    set: &ShaderSet,
    max_lights: u32,
    targets: Targets,
    mode: ExternalMode,
) -> (Vec<Diagnostic>, usize) {
    let tools = ExternalTools::find(mode).unwrap_or_else(|e| panic!("{e}"));
    let mut diagnostics = Vec::new();
    let mut invalid = 0;
    for mut planned in plan(set, max_lights, &[]) {
        planned.targets = targets;
        let outcome = check_one(set, &planned, &tools);
        invalid += usize::from(!outcome.is_valid());
        diagnostics.extend(outcome.diagnostics);
    }
    diagnostics.extend(set.problems().iter().cloned());
    (diagnostics, invalid)
}

/// `fixture` checked as its `expect.toml` says, its files named as `validate --shaders` run
/// from the repository root names them.
fn check_fixture(fixture: &Fixture) -> (Vec<Diagnostic>, usize) {
    let set = ShaderSet::load(&fixture.dir)
        .unwrap_or_else(|e| panic!("{}: {e}", fixture.shown))
        .shown_as(&fixture.shown);
    assert!(
        set.file("expect.toml").is_none(),
        "{}: the sidecar is no shader",
        fixture.shown
    );
    let targets = fixture.targets.as_deref().map_or(Targets::default(), |t| {
        Targets::parse(t).unwrap_or_else(|e| panic!("{}: {e}", fixture.shown))
    });
    let mode = match fixture.external {
        External::Off => ExternalMode::Off,
        External::Require => ExternalMode::Require,
    };
    let max_lights = fixture.max_lights.unwrap_or(DEFAULT_MAX_LIGHTS);
    check_set(&set, max_lights, targets, mode)
}

/// A diagnostic's code and place: file, line, column (`None` for one without a place).
type Place = (Code, Option<(String, u32, u32)>);

/// The [`Place`] of `d`.
fn place(d: &Diagnostic) -> Place {
    let at = d
        .location
        .as_ref()
        .map(|l| (l.file.clone(), l.line, l.column));
    (d.code(), at)
}

/// Every fixture of `kind` reports what its `expect.toml` says: as many diagnostics, each an
/// error of its code at its file, line and column, in as many invalid permutations; a valid
/// one, none.
fn each_fixture_reports_its_expectation(kind: &str) {
    for fixture in expect::fixtures(&root(), kind) {
        let (diagnostics, invalid) = check_fixture(&fixture);
        let name = &fixture.shown;
        let Some(e) = &fixture.error else {
            assert!(diagnostics.is_empty(), "{name}: {diagnostics:#?}");
            assert_eq!(invalid, 0, "{name}");
            continue;
        };
        let code = Code::from_name(&e.code)
            .unwrap_or_else(|| panic!("{name}: no diagnostic code `{}`", e.code));
        let severity = if e.warning {
            Severity::Warning
        } else {
            Severity::Error
        };
        let first = diagnostics
            .iter()
            .find(|d| d.severity == severity)
            .unwrap_or_else(|| panic!("{name}: no {severity:?}: {diagnostics:#?}"));
        let expected = (code, Some((e.file.clone(), e.line, e.column)));
        assert_eq!(place(first), expected, "{name}: {first:#?}");
        assert_eq!(diagnostics.len(), e.count, "{name}: {diagnostics:#?}");
        for d in &diagnostics {
            assert_eq!(d.severity, severity, "{name}: {d:#?}");
            assert_eq!(place(d), expected, "{name}: {d:#?}");
        }
        assert_eq!(invalid, fixture.invalid(), "{name}");
    }
}

#[test]
fn each_shader_fixture_reports_what_its_expect_toml_says() {
    each_fixture_reports_its_expectation("shaders");
}

#[test]
fn each_opengl_fixture_reports_what_its_expect_toml_says() {
    each_fixture_reports_its_expectation("opengl");
}

#[test]
fn a_sidecar_with_an_unknown_key_or_a_missing_place_is_refused() {
    let parse = |text: &str| expect::parse(&root(), "tests/fixtures/shaders/x", "x", text);
    let unknown =
        parse("exit = 1\ncode = \"glsl\"\nfile = \"s.frag\"\nline = 1\ncolumn = 1\ncolum = 2\n");
    assert!(
        unknown.as_ref().is_err_and(|e| e.contains("colum")),
        "{unknown:?}"
    );
    let no_column = parse("exit = 1\ncode = \"glsl\"\nfile = \"s.frag\"\nline = 1\n");
    assert!(no_column.is_err(), "{no_column:?}");
    let valid_with_a_place = parse("exit = 0\nline = 1\n");
    assert!(valid_with_a_place.is_err(), "{valid_with_a_place:?}");
    let good =
        parse("exit = 1\ncode = \"glsl\"\nfile = \"s.frag\"\nline = 3\ncolumn = 7\n").unwrap();
    assert_eq!(
        good.error.map(|e| (e.file, e.line, e.column, e.count)),
        Some(("tests/fixtures/shaders/x/s.frag".to_string(), 3, 7, 1))
    );
}

/// The diagnostics of the in-memory `files` (shown under `mem`), naga alone.
fn diagnose(files: &[(&str, &str)]) -> Vec<Place> {
    let set = ShaderSet::from_files("mem", files.iter().copied());
    let (diagnostics, _) = check_set(&set, 0, Targets::default(), ExternalMode::Off);
    diagnostics.iter().map(place).collect()
}

/// `code` at `file` (under `mem`), `line`, `column`.
fn at(code: Code, file: &str, line: u32, column: u32) -> Place {
    (code, Some((format!("mem/{file}"), line, column)))
}

#[test]
fn a_syntax_error_is_at_its_token() {
    let text = "#version 450\nlayout(location = 0) out vec4 o;\nvoid main() {\n    o = ;\n}\n";
    assert_eq!(
        diagnose(&[("s.frag", text)]),
        [at(Code::Glsl, "s.frag", 4, 9)]
    );
}

#[test]
fn an_undeclared_identifier_is_at_its_name() {
    let text = "#version 450\nlayout(location = 0) out vec4 o;\nvoid main() {\n    o = vec4(brightness);\n}\n";
    assert_eq!(
        diagnose(&[("s.frag", text)]),
        [at(Code::Glsl, "s.frag", 4, 14)]
    );
}

#[test]
fn an_include_cycle_is_at_the_include_that_closes_it() {
    let main = "#version 450\n#include \"a.glsl\"\nlayout(location = 0) out vec4 o;\nvoid main() { o = vec4(1.0); }\n";
    let a = "// a\n#include \"b.glsl\"\n";
    let b = "// b\n\n#include \"a.glsl\"\n";
    assert_eq!(
        diagnose(&[("main.frag", main), ("a.glsl", a), ("b.glsl", b)]),
        [at(Code::IncludeCycle, "b.glsl", 3, 10)]
    );
}
