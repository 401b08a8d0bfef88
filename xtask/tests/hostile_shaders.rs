//! `cargo xtask validate` on shaders it was not written for (issue 9): each input a user can
//! write is refused with a place, or accepted, and never crashes the run or loses the other
//! shaders' results. The large inputs are generated into a temporary folder.

use crate::common;

use std::path::Path;

use crate::common::{json_lines, xtask};
use serde_json::Value;

fn validate_json(dir: &Path, extra: &[&str]) -> (Option<i32>, Vec<Value>) {
    let mut args = vec![
        "validate",
        "--shaders",
        dir.to_str().unwrap(),
        "--external",
        "off",
        "--format",
        "json",
    ];
    args.extend_from_slice(extra);
    let out = xtask(&args);
    (out.status.code(), json_lines(&out))
}

fn diagnostics(lines: &[Value]) -> Vec<&Value> {
    lines.iter().filter(|v| v["kind"] == "diagnostic").collect()
}

fn summary(lines: &[Value]) -> &Value {
    let last = lines.last().expect("a summary");
    assert_eq!(last["kind"], "summary", "{lines:?}");
    last
}

/// (code, file name, line, column) of a diagnostic.
fn place(d: &Value) -> (String, String, u64, u64) {
    let file = d["file"].as_str().unwrap_or("<none>");
    (
        d["code"].as_str().unwrap().to_string(),
        file.rsplit('/').next().unwrap().to_string(),
        d["line"].as_u64().unwrap_or(0),
        d["column"].as_u64().unwrap_or(0),
    )
}

const HEAD: &str = "#version 450\nlayout(location = 0) out vec4 fragColor;\n";

/// A folder with `good.frag` (valid) and the given files beside it.
fn folder(files: &[(&str, &[u8])]) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let good = format!("{HEAD}void main() {{ fragColor = vec4(1.0); }}\n");
    std::fs::write(dir.path().join("good.frag"), good).unwrap();
    for (name, bytes) in files {
        let path = dir.path().join(name);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, bytes).unwrap();
    }
    dir
}

/// The other shader's result is kept: `good.frag` has its valid permutation in the report.
fn assert_good_kept(lines: &[Value]) {
    assert!(
        lines.iter().any(|v| v["kind"] == "permutation"
            && v["shader"] == "good.frag"
            && v["valid"] == true),
        "{lines:?}"
    );
}

#[test]
fn twenty_thousand_parentheses_are_refused_at_the_limit_not_a_stack_overflow() {
    let deep = format!(
        "{HEAD}void main() {{\n    float x = {}1.0{};\n    fragColor = vec4(x);\n}}\n",
        "(".repeat(20_000),
        ")".repeat(20_000)
    );
    let dir = folder(&[("deep.frag", deep.as_bytes())]);
    let (code, lines) = validate_json(dir.path(), &[]);
    assert_eq!(code, Some(1), "{lines:?}");
    let d = diagnostics(&lines);
    assert_eq!(d.len(), 1, "{d:?}");
    // The 256th parenthesis is the last allowed (the block's `{` is the first level).
    assert_eq!(
        place(d[0]),
        ("limit".into(), "deep.frag".into(), 4, 15 + 256 - 1)
    );
    assert_good_kept(&lines);
}

#[test]
fn a_sum_of_a_hundred_thousand_terms_validates_for_spirv_and_wgsl_says_it_cannot() {
    let terms = vec!["v"; 100_000].join(" + ");
    let sum = format!(
        "{HEAD}layout(location = 0) in float v;\nvoid main() {{\n    float x = {terms};\n    fragColor = vec4(x);\n}}\n"
    );
    assert!(sum.len() > 400_000);
    let dir = folder(&[("sum.frag", sum.as_bytes())]);
    let (code, lines) = validate_json(dir.path(), &["--targets", "spirv"]);
    assert_eq!(code, Some(0), "{:?}", diagnostics(&lines));
    assert_eq!(summary(&lines)["valid"], 2);
    // glslangValidator crashed (SIGSEGV) on it at its default 8 MiB stack, which made the run a
    // `tool` failure (exit 2): luz gives the tools a stack of TOOL_STACK_KIB, and both Khronos
    // tools check it.
    let out = xtask(&[
        "validate",
        "--shaders",
        dir.path().to_str().unwrap(),
        "--external",
        "require",
        "--targets",
        "spirv",
        "--format",
        "json",
    ]);
    let lines = json_lines(&out);
    assert_eq!(out.status.code(), Some(0), "{:?}", diagnostics(&lines));
    assert_eq!(
        summary(&lines)["external"],
        serde_json::json!(["glslangValidator", "spirv-val"])
    );
    // naga's WGSL reader stops at 200 levels: WGSL is reported as the target that cannot take
    // it, not as a crash nor as an invalid shader.
    let (code, lines) = validate_json(dir.path(), &[]);
    assert_eq!(code, Some(1));
    let d = diagnostics(&lines);
    assert_eq!(d.len(), 1, "{d:?}");
    assert_eq!(d[0]["code"], "target-unsupported");
    assert_good_kept(&lines);
}

#[test]
fn five_thousand_functions_validate_with_the_spirv_read_back_skipped() {
    let mut text = String::from(HEAD);
    for i in 0..5000 {
        text.push_str(&format!(
            "float f{i}(float x) {{ return x * {i}.0 + 1.0; }}\n"
        ));
    }
    text.push_str("void main() {\n    float x = 0.0;\n");
    for i in 0..5000 {
        text.push_str(&format!("    x += f{i}(x);\n"));
    }
    text.push_str("    fragColor = vec4(x);\n}\n");
    let dir = folder(&[("many.frag", text.as_bytes())]);
    let (code, lines) = validate_json(dir.path(), &[]);
    assert_eq!(code, Some(0), "{:?}", diagnostics(&lines));
    let d = diagnostics(&lines);
    assert_eq!(d.len(), 1, "{d:?}");
    assert_eq!(d[0]["code"], "read-back-skipped");
    assert_eq!(d[0]["severity"], "warning");
    assert_eq!(summary(&lines)["valid"], 2);
}

#[test]
fn five_thousand_functions_sharing_their_constants_are_read_back() {
    // What naga's SPIR-V front end costs grows with functions × module-scope constants; naga's
    // writer gives each local its own null constant, which luz merges for the read-back, so
    // 5,000 functions that share their constants are read back (they were skipped at 500
    // functions).
    let mut text = String::from(HEAD);
    for i in 0..5000 {
        text.push_str(&format!(
            "float f{i}(float x) {{ return x * 2.0 + 1.0; }}\n"
        ));
    }
    text.push_str("void main() {\n    float x = 0.0;\n");
    for i in 0..5000 {
        text.push_str(&format!("    x += f{i}(x);\n"));
    }
    text.push_str("    fragColor = vec4(x);\n}\n");
    let dir = folder(&[("many.frag", text.as_bytes())]);
    let (code, lines) = validate_json(dir.path(), &["--targets", "spirv"]);
    assert_eq!(code, Some(0), "{:?}", diagnostics(&lines));
    assert_eq!(diagnostics(&lines), Vec::<&Value>::new());
    assert_eq!(summary(&lines)["valid"], 2);
}

#[test]
fn a_statement_past_the_operand_limit_is_refused_at_the_operand() {
    let terms = vec!["v"; 200_001].join(" + ");
    let sum = format!(
        "{HEAD}layout(location = 0) in float v;\nvoid main() {{\n    float x = {terms};\n    fragColor = vec4(x);\n}}\n"
    );
    let dir = folder(&[("sum.frag", sum.as_bytes())]);
    let (code, lines) = validate_json(dir.path(), &[]);
    assert_eq!(code, Some(1));
    let d = diagnostics(&lines);
    assert_eq!(d.len(), 1, "{d:?}");
    // `float` and `x` are the first two operands: the limit is passed at the 199,999th `v`.
    let column = 5 + "float x = ".len() as u64 + 4 * (200_000 - 2);
    assert_eq!(place(d[0]), ("limit".into(), "sum.frag".into(), 5, column));
    assert_good_kept(&lines);
    // The human report shows a window of the 800 KB line around the place, with the column of
    // the whole line (it echoed the line whole).
    let out = xtask(&[
        "validate",
        "--shaders",
        dir.path().to_str().unwrap(),
        "--external",
        "off",
    ]);
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        text.contains(&format!("sum.frag:5:{column}")),
        "{}",
        &text[..text.len().min(2000)]
    );
    let longest = text.lines().map(str::len).max().unwrap();
    assert!(longest < 400, "a line of {longest} bytes");
}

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
fn a_large_file_without_macros_is_read_and_an_error_far_down_is_placed() {
    // 1,100,000 `;` are more tokens than the macro bound, and no macro adds any: the bound was
    // counting every token, and refused this as a macro bomb.
    let semis = format!(
        "{HEAD}void main() {{ fragColor = vec4(1.0); {} }}\n",
        ";".repeat(1_100_000)
    );
    // An error after a million blank lines is placed on its line (the compact line map).
    let far = format!(
        "{HEAD}{}void main() {{ fragColor = vec4(nope); }}\n",
        "\n".repeat(1_000_000)
    );
    let dir = folder(&[
        ("semis.frag", semis.as_bytes()),
        ("far.frag", far.as_bytes()),
    ]);
    let (code, lines) = validate_json(dir.path(), &[]);
    assert_eq!(code, Some(1));
    let d = diagnostics(&lines);
    assert_eq!(d.len(), 1, "{d:?}");
    assert_eq!(
        place(d[0]),
        ("glsl".into(), "far.frag".into(), 1_000_003, 32)
    );
    assert!(
        lines.iter().any(|v| v["kind"] == "permutation"
            && v["shader"] == "semis.frag"
            && v["valid"] == true),
        "{d:?}"
    );
    assert_good_kept(&lines);
}

#[test]
fn a_symbolic_link_out_of_the_root_is_refused_unread() {
    let outside = tempfile::tempdir().unwrap();
    let secret = outside.path().join("secret.glsl");
    std::fs::write(&secret, "THE RUNNER'S SECRET\n").unwrap();
    let dir = folder(&[(
        "main.frag",
        format!("{HEAD}#include \"lib.glsl\"\nvoid main() {{ fragColor = vec4(1.0); }}\n")
            .as_bytes(),
    )]);
    std::os::unix::fs::symlink(&secret, dir.path().join("lib.glsl")).unwrap();
    let out = xtask(&[
        "validate",
        "--shaders",
        dir.path().to_str().unwrap(),
        "--external",
        "off",
        "--format",
        "json",
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(!text.contains("SECRET"), "{text}");
    assert_eq!(out.status.code(), Some(1));
    let lines = json_lines(&out);
    let d = diagnostics(&lines);
    assert_eq!(d.len(), 1, "{d:?}");
    assert_eq!(place(d[0]), ("include".into(), "main.frag".into(), 3, 10));
    assert!(
        d[0]["message"]
            .as_str()
            .unwrap()
            .contains("outside the shader root")
    );
}

#[test]
fn names_that_are_not_utf8_are_each_reported_with_their_own_uri() {
    use std::os::unix::ffi::OsStrExt;
    let dir = folder(&[]);
    // Two names that a lossy conversion makes the same (`caf�.frag`), one of them broken.
    let broken = format!("{HEAD}void main() {{ fragColor = vec4(1.0) }}\n");
    let valid = format!("{HEAD}void main() {{ fragColor = vec4(1.0); }}\n");
    let a = dir
        .path()
        .join(std::ffi::OsStr::from_bytes(b"caf\xe9.frag"));
    let b = dir
        .path()
        .join(std::ffi::OsStr::from_bytes(b"caf\xe8.frag"));
    std::fs::write(&a, broken).unwrap();
    std::fs::write(&b, valid).unwrap();
    let (code, lines) = validate_json(dir.path(), &[]);
    assert_eq!(code, Some(1), "{lines:?}");
    let d = diagnostics(&lines);
    assert_eq!(d.len(), 2, "{d:?}");
    let files: Vec<&str> = d.iter().map(|d| d["file"].as_str().unwrap()).collect();
    assert!(
        files[0].ends_with("caf\\xe8.frag") && files[1].ends_with("caf\\xe9.frag"),
        "{files:?}"
    );
    assert!(d.iter().all(|d| d["code"] == "not-utf8"));
    // SARIF: each URI is the file's own bytes, percent-encoded.
    let out = common::xtask(&[
        "validate",
        "--shaders",
        dir.path().to_str().unwrap(),
        "--external",
        "off",
        "--format",
        "sarif",
    ]);
    let log: Value = serde_json::from_slice(&out.stdout).unwrap();
    let uris: Vec<String> = log["runs"][0]["results"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            r["locations"][0]["physicalLocation"]["artifactLocation"]["uri"]
                .as_str()
                .unwrap()
                .to_string()
        })
        .collect();
    assert_eq!(uris.len(), 2);
    assert!(
        uris[0].ends_with("/caf%E8.frag") && uris[1].ends_with("/caf%E9.frag"),
        "{uris:?}"
    );
}

#[test]
fn an_unreadable_file_deep_inside_the_folder_is_named() {
    let dir = folder(&[]);
    let deep = dir.path().join("a/b");
    std::fs::create_dir_all(&deep).unwrap();
    // A dangling link: unreadable whoever runs the test (a permission is no obstacle to root).
    std::os::unix::fs::symlink(dir.path().join("gone.glsl"), deep.join("lib.glsl")).unwrap();
    let out = xtask(&["validate", "--shaders", dir.path().to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("a/b/lib.glsl"), "{err}");
}

#[test]
fn list_with_emit_is_a_usage_error() {
    let dir = tempfile::tempdir().unwrap();
    let out = xtask(&["validate", "--list", "--emit", dir.path().to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--emit") && err.contains("--list"), "{err}");
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

#[test]
fn emit_into_the_shader_folder_is_refused_before_the_run() {
    let dir = folder(&[]);
    for target in [dir.path().to_path_buf(), dir.path().join("out")] {
        let out = xtask(&[
            "validate",
            "--shaders",
            dir.path().to_str().unwrap(),
            "--emit",
            target.to_str().unwrap(),
            "--format",
            "json",
        ]);
        assert_eq!(out.status.code(), Some(2));
        let lines = json_lines(&out);
        // Refused before the run: no report, one error.
        assert_eq!(lines.len(), 1, "{lines:?}");
        assert_eq!(lines[0]["kind"], "error");
        assert!(
            lines[0]["message"]
                .as_str()
                .unwrap()
                .contains("inside the shader folder")
        );
    }
    assert!(!dir.path().join("out").exists());
    assert!(!dir.path().join("good.frag").is_dir());
}

#[test]
fn a_failed_emit_is_in_the_report_with_exit_code_2() {
    let dir = folder(&[]);
    let emit = tempfile::tempdir().unwrap();
    // `good.frag` must become a folder of the emitted files: a file there makes that fail.
    std::fs::write(emit.path().join("good.frag"), "in the way").unwrap();
    let (code, lines) = validate_json(dir.path(), &["--emit", emit.path().to_str().unwrap()]);
    assert_eq!(code, Some(2));
    let s = summary(&lines);
    assert_eq!(s["exit_code"], 2, "{s}");
    assert!(s["error"].as_str().unwrap().contains("good.frag"), "{s}");
    let out = xtask(&[
        "validate",
        "--shaders",
        dir.path().to_str().unwrap(),
        "--external",
        "off",
        "--format",
        "sarif",
        "--emit",
        emit.path().to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let log: Value = serde_json::from_slice(&out.stdout).unwrap();
    let invocation = &log["runs"][0]["invocations"][0];
    assert_eq!(invocation["executionSuccessful"], false);
    assert_eq!(invocation["exitCode"], 2);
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

#[test]
fn the_trailing_carriage_return_moves_no_column_between_human_and_json() {
    let path = "tests/fixtures/shaders/trailing-cr";
    let out = xtask(&[
        "validate",
        "--shaders",
        path,
        "--external",
        "off",
        "--format",
        "json",
    ]);
    let lines = json_lines(&out);
    let d = diagnostics(&lines);
    assert_eq!(d.len(), 1, "{d:?}");
    let (_, _, line, column) = place(d[0]);
    let human = xtask(&["validate", "--shaders", path, "--external", "off"]);
    let text = String::from_utf8_lossy(&human.stdout);
    assert!(
        text.contains(&format!("trailing.frag:{line}:{column}")),
        "{text}\n{:?}",
        d[0]
    );
}

#[test]
fn a_line_directive_does_not_lose_glslangs_file_and_line() {
    // CI installs glslang-tools: `require` makes its absence a failure.
    let path = "tests/fixtures/shaders/line-directive";
    let out = xtask(&[
        "validate",
        "--shaders",
        path,
        "--external",
        "require",
        "--format",
        "json",
    ]);
    assert_eq!(
        out.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let lines = json_lines(&out);
    let d = diagnostics(&lines);
    assert_eq!(d.len(), 1, "{d:?}");
    assert_eq!(place(d[0]), ("glslang".into(), "line.frag".into(), 8, 11));
}

#[test]
fn a_bom_and_a_commented_include_are_accepted() {
    for path in [
        "tests/fixtures/shaders/bom",
        "tests/fixtures/shaders/include-in-comment",
    ] {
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
            "{path}: {}",
            String::from_utf8_lossy(&out.stdout)
        );
        assert_eq!(summary(&json_lines(&out))["valid"], 1, "{path}");
    }
}

#[test]
fn an_error_on_a_line_using_a_light_define_is_shown_on_that_line() {
    let path = "tests/fixtures/shaders/define-use";
    let out = xtask(&[
        "validate",
        "--shaders",
        path,
        "--external",
        "off",
        "--format",
        "json",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let lines = json_lines(&out);
    let d = diagnostics(&lines);
    // One per permutation (p0 … p3), each on the user's line, at the define's name.
    assert_eq!(d.len(), 4, "{d:?}");
    for d in d {
        assert_eq!(place(d), ("glsl".into(), "uses.frag".into(), 8, 5), "{d}");
    }
    let sarif = xtask(&[
        "validate",
        "--shaders",
        path,
        "--external",
        "off",
        "--format",
        "sarif",
    ]);
    assert!(!String::from_utf8_lossy(&sarif.stdout).contains("<defines"));
}

/// The exit code, (code, line, column) of each diagnostic, and the diagnostics.
type Diagnosed = (Option<i32>, Vec<(String, u64, u64)>, Vec<Value>);

/// (code, line, column) of each diagnostic of one shader `s.frag`/`s.vert` validated with `args`.
fn diagnose(name: &str, text: &str, args: &[&str]) -> Diagnosed {
    diagnose_with_path(name, text, args, None)
}

/// [`diagnose`] with `PATH` set to `path` (where the external tools are looked up).
fn diagnose_with_path(name: &str, text: &str, args: &[&str], path: Option<&str>) -> Diagnosed {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join(name), text).unwrap();
    let mut all = vec![
        "validate",
        "--shaders",
        dir.path().to_str().unwrap(),
        "--format",
        "json",
    ];
    all.extend_from_slice(args);
    let out = match path {
        None => xtask(&all),
        Some(path) => std::process::Command::new(env!("CARGO_BIN_EXE_xtask"))
            .args(&all)
            .current_dir(common::root())
            .env("PATH", path)
            .env_remove("CI")
            .output()
            .expect("xtask runs"),
    };
    let lines = json_lines(&out);
    let d: Vec<Value> = diagnostics(&lines).into_iter().cloned().collect();
    let places = d.iter().map(|d| {
        let (code, _, line, column) = place(d);
        (code, line, column)
    });
    (out.status.code(), places.collect(), d)
}

#[test]
fn capabilities_follow_the_targets() {
    let push = format!(
        "{HEAD}layout(push_constant) uniform P {{ vec4 c; }} pc;\nvoid main() {{ fragColor = pc.c; }}\n"
    );
    let f16 = "#version 450\n#extension GL_EXT_shader_explicit_arithmetic_types_float16 : enable\nlayout(location = 0) out vec4 fragColor;\nvoid main() { float16_t h = float16_t(fragColor.x); fragColor = vec4(float(h * h)); }\n".to_string();
    let f64 = format!(
        "{HEAD}void main() {{ double d = double(fragColor.x); fragColor = vec4(float(d * 2.0)); }}\n"
    );
    // CI installs the Khronos tools: `require` makes them part of the verdict.
    let (code, places, _) = diagnose("s.frag", &push, &["--external", "require"]);
    assert_eq!((code, places), (Some(0), vec![]), "push constants");
    let (code, places, _) = diagnose(
        "s.frag",
        &f16,
        &["--external", "require", "--targets", "spirv,wgsl"],
    );
    assert_eq!((code, places), (Some(0), vec![]), "f16 for SPIR-V and WGSL");
    // GLSL ES has no f16: the GLSL target says so, and only it.
    let (code, places, d) = diagnose("s.frag", &f16, &["--external", "require"]);
    assert_eq!(code, Some(1));
    // No span of naga's: shown at `main` (issue 9, item 7: at least a place in the file).
    assert_eq!(places, [("target-unsupported".into(), 4, 6)], "{d:?}");
    assert!(
        d[0]["message"]
            .as_str()
            .unwrap()
            .starts_with("GLSL cannot express"),
        "{d:?}"
    );
    let (code, places, _) = diagnose(
        "s.frag",
        &f64,
        &["--external", "require", "--targets", "spirv"],
    );
    assert_eq!((code, places), (Some(0), vec![]), "f64 for SPIR-V");
    // Neither WGSL nor GLSL ES has f64.
    let (code, places, d) = diagnose("s.frag", &f64, &["--external", "off"]);
    assert_eq!(code, Some(1));
    assert_eq!(places.len(), 2, "{d:?}");
    assert!(places.iter().all(|p| p.0 == "target-unsupported"), "{d:?}");
    let messages: Vec<&str> = d.iter().map(|d| d["message"].as_str().unwrap()).collect();
    assert!(messages[0].contains("FLOAT64"), "{d:?}");
    assert!(
        messages[1].starts_with("GLSL cannot express") && messages[1].contains("DOUBLE_TYPE"),
        "{d:?}"
    );
}

#[test]
fn a_point_size_is_what_wgsl_cannot_express_and_spirv_still_checks_it() {
    let text =
        "#version 450\nvoid main() {\n    gl_PointSize = 2.0;\n    gl_Position = vec4(0.0);\n}\n";
    let (code, places, d) = diagnose("s.vert", text, &["--external", "require"]);
    assert_eq!(code, Some(1));
    assert_eq!(places.len(), 1, "{d:?}");
    // At the built-in WGSL lacks, where the shader writes it (it
    // had no place).
    assert_eq!(places[0], ("target-unsupported".into(), 3, 5), "{d:?}");
    assert!(
        d[0]["message"]
            .as_str()
            .unwrap()
            .starts_with("WGSL cannot express"),
        "{d:?}"
    );
    let (code, places, _) = diagnose(
        "s.vert",
        text,
        &["--external", "require", "--targets", "spirv"],
    );
    assert_eq!((code, places), (Some(0), vec![]));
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

/// A folder holding the real glslangValidator (a symbolic link) and, when given, a fake
/// spirv-val: the shell script `spirv_val`.
fn tools_folder(spirv_val: Option<&str>) -> tempfile::TempDir {
    use std::os::unix::fs::PermissionsExt;
    let bin = tempfile::tempdir().unwrap();
    let path = std::env::var_os("PATH").unwrap();
    let glslang = std::env::split_paths(&path)
        .map(|d| d.join("glslangValidator"))
        .find(|p| p.is_file())
        .expect("glslangValidator on PATH (`.ci/run` installs glslang-tools)");
    std::os::unix::fs::symlink(glslang, bin.path().join("glslangValidator")).unwrap();
    if let Some(script) = spirv_val {
        let fake = bin.path().join("spirv-val");
        // The run's PATH is this folder alone: the script finds its own tools.
        std::fs::write(&fake, format!("#!/bin/sh\nPATH=/usr/bin:/bin\n{script}\n")).unwrap();
        std::fs::set_permissions(&fake, std::fs::Permissions::from_mode(0o755)).unwrap();
    }
    bin
}

#[test]
fn glslang_says_whether_it_agrees_with_a_naga_rejection() {
    // naga's preprocessor refuses the `lf` suffix; glslang takes it, and spirv-val takes the
    // SPIR-V glslang compiles it to.
    let text = format!(
        "{HEAD}void main() {{\n    double d = 1.0lf;\n    fragColor = vec4(float(d));\n}}\n"
    );
    let spirv = ["--targets", "spirv"];
    let (code, places, d) = diagnose(
        "s.frag",
        &text,
        &[&["--external", "require"][..], &spirv].concat(),
    );
    assert!(!places.is_empty(), "{d:?}");
    assert_eq!(code, Some(1), "{d:?}");
    assert!(places.iter().all(|p| p.0 == "glsl"), "{d:?}");
    for d in &d {
        assert_eq!(
            d["notes"][0],
            "naga rejects; glslangValidator accepts and spirv-val --target-env vulkan1.1 accepts \
             its SPIR-V: this may be a limitation of naga rather than an error in the shader",
            "{d:?}"
        );
    }
    // spirv-val is given glslang's SPIR-V (the fake prints its magic number) and its
    // rejection is quoted.
    let bin = tools_folder(Some(
        "printf 'error: magic %s\\n' \"$(head -c 4 | od -An -tx1 | tr -d ' ')\"; exit 1",
    ));
    let path = bin.path().to_str().unwrap();
    let (code, _, d) = diagnose_with_path(
        "s.frag",
        &text,
        &[&["--external", "require"][..], &spirv].concat(),
        Some(path),
    );
    assert_eq!(code, Some(1), "{d:?}");
    assert_eq!(
        d[0]["notes"][0],
        "naga rejects; glslangValidator accepts, but spirv-val --target-env vulkan1.1 rejects \
         glslang's SPIR-V: error: magic 03022307",
        "{d:?}"
    );
    // A spirv-val that crashes gives no verdict: a failure of the tool, exit 2.
    let bin = tools_folder(Some("kill -SEGV $$"));
    let (code, places, d) = diagnose_with_path(
        "s.frag",
        &text,
        &[&["--external", "require"][..], &spirv].concat(),
        Some(bin.path().to_str().unwrap()),
    );
    assert_eq!(code, Some(2), "{d:?}");
    assert!(places.iter().any(|p| p.0 == "tool"), "{d:?}");
    assert!(
        !d.iter()
            .any(|d| d["notes"].to_string().contains("naga rejects")),
        "{d:?}"
    );
    // `auto` without spirv-val on PATH: glslang's verdict alone, saying so.
    let bin = tools_folder(None);
    let (code, _, d) = diagnose_with_path(
        "s.frag",
        &text,
        &[&["--external", "auto"][..], &spirv].concat(),
        Some(bin.path().to_str().unwrap()),
    );
    assert_eq!(code, Some(1), "{d:?}");
    assert!(
        d[0]["notes"][0]
            .as_str()
            .unwrap()
            .starts_with("naga rejects; glslangValidator accepts (spirv-val, not on PATH, was not run on its SPIR-V)"),
        "{d:?}"
    );
    // `off`: neither is asked.
    let (code, _, d) = diagnose(
        "s.frag",
        &text,
        &[&["--external", "off"][..], &spirv].concat(),
    );
    assert_eq!(code, Some(1), "{d:?}");
    assert!(d[0]["notes"].as_array().unwrap().is_empty(), "{d:?}");
    let text = format!("{HEAD}void main() {{ fragColor = vec4(nope); }}\n");
    let (_, _, d) = diagnose("s.frag", &text, &["--external", "require"]);
    assert!(
        d[0]["notes"]
            .to_string()
            .contains("glslangValidator rejects it too"),
        "{d:?}"
    );
}

/// Hostile test D9 of the f16 path: a uniform block with an f16 array, whose SPIR-V stride
/// (16) naga's WGSL writer cannot keep (it writes `array<f16, 3>`, stride 2), was reported as
/// "Global variable [2] 'u' is invalid", an invalid shader, at a line of the emitted WGSL. It
/// is the target that cannot express the shader, with the member and both offsets, at the
/// line that chose the f16 path (the module comes from glslang's SPIR-V, which has no GLSL
/// positions); SPIR-V is still checked and written.
#[test]
fn a_layout_wgsl_cannot_keep_is_the_target_that_cannot_express_it() {
    let text = "#version 450\n#extension GL_EXT_shader_explicit_arithmetic_types_float16 : require\n#extension GL_EXT_shader_16bit_storage : require\nlayout(location = 0) out vec4 o;\nlayout(set = 0, binding = 0) uniform U { f16vec3 a; float16_t b; float16_t arr[3]; } u;\nvoid main() { o = vec4(vec3(u.a * u.b * u.arr[2]), 1.0); }\n";
    let emit = tempfile::tempdir().unwrap();
    let emit_dir = emit.path().join("out");
    let (code, places, d) = diagnose(
        "s.frag",
        text,
        &[
            "--targets",
            "spirv,wgsl",
            "--emit",
            emit_dir.to_str().unwrap(),
        ],
    );
    assert_eq!(code, Some(1));
    assert_eq!(places, [("target-unsupported".into(), 2, 1)], "{d:?}");
    let message = d[0]["message"].as_str().unwrap();
    assert!(
        message.starts_with("WGSL cannot express")
            && message.contains(
                "`u.arr` is at offset 16 in naga's module of the shader, but the WGSL naga writes has it at 8"
            ),
        "{message}"
    );
    // Without WGSL the shader is valid; SPIR-V was written beside the expanded GLSL.
    assert!(emit_dir.join("s.frag/default.spv").exists());
    assert!(emit_dir.join("s.frag/default.glsl").exists());
    assert!(!emit_dir.join("s.frag/default.wgsl").exists());
    let (code, places, d) = diagnose("s.frag", text, &["--targets", "spirv"]);
    assert_eq!((code, places), (Some(0), vec![]), "{d:?}");
}

/// A std140 storage buffer's `float` array (stride 16) came out of
/// naga's WGSL writer with stride 4, which WGSL's storage rules allow, so `validate` said "all
/// valid" of WGSL that reads other bytes than the shader. The layouts are compared across the
/// round trip: every buffer whose layout changed is named, at its declaration, and the other
/// targets are left.
#[test]
fn a_layout_the_wgsl_changes_is_named_for_every_buffer_even_where_wgsl_allows_it() {
    let storage = "#version 450\nlayout(location = 0) out vec4 o;\nlayout(set = 0, binding = 0, std140) readonly buffer B { vec3 tint; float w[3]; } b;\nvoid main() { o = vec4(b.tint * b.w[1], 1.0); }\n";
    let (code, places, d) = diagnose("s.frag", storage, &["--external", "off"]);
    assert_eq!(code, Some(1));
    assert_eq!(places, [("target-unsupported".into(), 3, 54)], "{d:?}");
    let message = d[0]["message"].as_str().unwrap();
    assert!(
        message
            .contains("`b.w` is at offset 16 in naga's module of the shader, but the WGSL naga writes has it at 12"),
        "{message}"
    );
    assert!(
        d[0]["notes"].to_string().contains("`--targets spirv,glsl`"),
        "{d:?}"
    );
    let (code, places, d) = diagnose(
        "s.frag",
        storage,
        &["--external", "require", "--targets", "spirv,glsl"],
    );
    assert_eq!((code, places), (Some(0), vec![]), "{d:?}");
    // Two blocks: both named (naga's validator stops at the first it refuses).
    let two = "#version 450\nlayout(location = 0) out vec4 o;\nlayout(set = 0, binding = 0) uniform A { float w[3]; } a;\nlayout(set = 0, binding = 1) uniform B { vec2 v[3]; } b;\nvoid main() { o = vec4(a.w[1] + b.v[1].x); }\n";
    let (code, places, d) = diagnose("s.frag", two, &["--external", "off"]);
    assert_eq!(code, Some(1));
    let lines: Vec<u64> = places.iter().map(|p| p.1).collect();
    assert_eq!(lines, [3, 4], "{d:?}");
    assert!(
        d[1]["message"]
            .as_str()
            .unwrap()
            .contains("`b.v` has a stride of 16"),
        "{d:?}"
    );
}

/// A 127-arm `else if` chain (3 KB) failed the default run as
/// `wgsl-reparse`, placed in the emitted WGSL; and a chain of 20,000 `?:` (418 KB) took 43 s
/// and 11 GB, as naga's text writers indent each nested level (n²/2 for n arms) and its SPIR-V
/// front end walks the enclosing blocks. WGSL's limit of 127 nested braces is what WGSL cannot
/// express; past 64 MiB of indentation a text target is not written; past the nesting bound
/// the SPIR-V read-back is skipped with a warning.
#[test]
fn long_conditional_chains_are_what_the_text_targets_cannot_take_not_an_exhausted_machine() {
    let head = "#version 450\nlayout(location = 0) in vec4 v4;\nlayout(location = 0) out vec4 o;\n";
    let mut chain = format!(
        "{head}void main() {{\n    int i = int(v4.x);\n    float x = 0.0;\n    if (i == 0) x = 0.0;\n"
    );
    for arm in 1..130 {
        chain.push_str(&format!("    else if (i == {arm}) x = {arm}.0;\n"));
    }
    chain.push_str("    o = vec4(x);\n}\n");
    let (code, places, d) = diagnose("s.frag", &chain, &["--external", "off"]);
    assert_eq!(code, Some(1));
    // Shown at `main`: the function whose blocks nest too deep.
    assert_eq!(places, [("target-unsupported".into(), 4, 6)], "{d:?}");
    assert!(
        d[0]["message"]
            .as_str()
            .unwrap()
            .contains("at most 127 levels"),
        "{d:?}"
    );
    let (code, places, d) = diagnose(
        "s.frag",
        &chain,
        &["--external", "off", "--targets", "spirv,glsl"],
    );
    assert_eq!((code, places), (Some(0), vec![]), "{d:?}");

    let arms: String = (0..20_000)
        .map(|i| format!("v4.x > {i}.0 ? {i}.0 : "))
        .collect();
    let ternary = format!("{head}void main() {{\n    float x = {arms}0.0;\n    o = vec4(x);\n}}\n");
    assert!(ternary.len() > 400_000);
    let (code, places, d) = diagnose("s.frag", &ternary, &["--external", "off"]);
    assert_eq!(code, Some(1));
    let codes: Vec<&str> = places.iter().map(|p| p.0.as_str()).collect();
    assert_eq!(
        codes,
        [
            "target-unsupported",
            "read-back-skipped",
            "target-unsupported"
        ],
        "{d:?}"
    );
    assert!(
        d[2]["message"]
            .as_str()
            .unwrap()
            .contains("MiB of indentation"),
        "{d:?}"
    );
    // Both text targets are out: the note says which target is left.
    assert!(
        d[0]["notes"].to_string().contains("`--targets spirv`"),
        "{d:?}"
    );
    let (code, places, _) = diagnose(
        "s.frag",
        &ternary,
        &["--external", "off", "--targets", "spirv"],
    );
    assert_eq!(code, Some(0));
    assert_eq!(places.len(), 1);
    assert_eq!(places[0].0, "read-back-skipped");
}

/// naga's std140 layouter does not round a struct member up to 16
/// (`struct S { float a; }` then `float b` in a std140 buffer: naga's SPIR-V put `b` at 4,
/// glslangValidator's at 16), and it lays a push-constant block out by std140 where Vulkan
/// GLSL's default is std430. Each module alone is valid, so spirv-val said nothing and
/// `validate --external require` said "all valid". The two compilers' layouts are compared.
#[test]
fn a_buffer_naga_lays_out_otherwise_than_glslang_is_a_layout_mismatch_at_its_block() {
    let after_struct = "#version 450\nlayout(location = 0) out vec4 o;\nstruct S { float a; };\nlayout(set = 0, binding = 0, std140) readonly buffer B { S s; float b; } bb;\nvoid main() { o = vec4(bb.s.a, bb.b, 0.0, 1.0); }\n";
    let (code, places, d) = diagnose(
        "s.frag",
        after_struct,
        &["--external", "require", "--targets", "spirv"],
    );
    assert_eq!(code, Some(1));
    assert_eq!(places, [("layout-mismatch".into(), 4, 54)], "{d:?}");
    assert!(
        d[0]["message"]
            .as_str()
            .unwrap()
            .contains("`bb.b` has an offset of 4 in naga's SPIR-V, 16 in glslangValidator's"),
        "{d:?}"
    );
    let push = "#version 450\nlayout(location = 0) out vec4 o;\nlayout(push_constant) uniform P { vec3 tint; float w[3]; } pc;\nvoid main() { o = vec4(pc.tint * pc.w[1], 1.0); }\n";
    let (code, places, d) = diagnose(
        "s.frag",
        push,
        &["--external", "require", "--targets", "spirv"],
    );
    assert_eq!(code, Some(1));
    assert_eq!(places.len(), 1, "{d:?}");
    assert_eq!(places[0].0, "layout-mismatch");
    assert!(
        d[0]["message"]
            .as_str()
            .unwrap()
            .contains("`pc.w` has an offset of 16 in naga's SPIR-V, 12 in glslangValidator's"),
        "{d:?}"
    );
    // Where both agree (std430, explicit), nothing is said.
    let agreed = "#version 450\nlayout(location = 0) out vec4 o;\nlayout(set = 0, binding = 0, std430) readonly buffer B { vec3 tint; float w[3]; } b;\nvoid main() { o = vec4(b.tint * b.w[1], 1.0); }\n";
    let (code, places, d) = diagnose(
        "s.frag",
        agreed,
        &["--external", "require", "--targets", "spirv"],
    );
    assert_eq!((code, places), (Some(0), vec![]), "{d:?}");
}

/// The summary of a run whose permutation naga rejected said the
/// Khronos tools ran "on the 0 naga accepted", while the diagnostic's note gave their opinion
/// of it. The summary says they were asked.
#[test]
fn the_summary_says_the_khronos_tools_were_asked_about_what_naga_rejected() {
    let text = format!(
        "{HEAD}void main() {{\n    double d = 1.0lf;\n    fragColor = vec4(float(d));\n}}\n"
    );
    let dir = folder(&[("s.frag", text.as_bytes())]);
    let out = xtask(&[
        "validate",
        "--shaders",
        dir.path().to_str().unwrap(),
        "--external",
        "require",
        "--targets",
        "spirv",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("on the 1 naga accepted, and asked about the 1 it rejected"),
        "{text}"
    );
}

/// A million empty `{}` (2 MB, which glslangValidator takes in
/// 0.4 s and 43 MB) took 4.2 s and 1.07 GB, naga's SPIR-V writer and reader holding several
/// hundred bytes a block. Past 100,000 braces a shader is refused with `limit` at the brace,
/// before naga reads it, and past 100,000 blocks (`if`s without braces counted) at `main`,
/// before any writer runs; at the bound it validates.
#[test]
fn a_shader_past_the_block_bound_is_refused_before_naga_writes_it() {
    let head = "#version 450\nlayout(location = 0) out vec4 o;\n";
    let blocks = |n: usize| {
        format!(
            "{head}void main() {{\n    {}\n    o = vec4(1.0);\n}}\n",
            "{}".repeat(n)
        )
    };
    // `main`'s own brace and 100,000 more: refused at the last, before naga reads it.
    let (code, places, d) = diagnose("s.frag", &blocks(100_000), &["--external", "off"]);
    assert_eq!(code, Some(1));
    let column = 5 + 2 * (100_000 - 1);
    assert_eq!(places, [("limit".into(), 4, column)], "{d:?}");
    assert!(
        d[0]["message"]
            .as_str()
            .unwrap()
            .contains("limit of 100000 braces"),
        "{d:?}"
    );
    // `if`s without braces are blocks too: counted on naga's IR, refused at `main`.
    let ifs = format!(
        "{head}layout(location = 0) in float v;\nvoid main() {{\n    float x = 0.0;\n{}    o = vec4(x);\n}}\n",
        "    if (v > 0.0) x += 1.0;\n".repeat(100_001)
    );
    let (code, places, d) = diagnose("s.frag", &ifs, &["--external", "off"]);
    assert_eq!(code, Some(1));
    assert_eq!(places, [("limit".into(), 4, 6)], "{d:?}");
    assert!(
        d[0]["message"]
            .as_str()
            .unwrap()
            .contains("past luz's limit of 100000"),
        "{d:?}"
    );
    let (code, places, d) = diagnose("s.frag", &blocks(99_999), &["--external", "off"]);
    assert_eq!((code, places), (Some(0), vec![]), "{d:?}");
}

/// A diagnostic without a span of naga's was shown at `#version`
/// (1:1) when `main` was on the line after `void`; it is shown at `main`.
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
    assert_eq!(code, Some(1));
    assert_eq!(places, [("target-unsupported".into(), 4, 1)], "{d:?}");
}
