//! Sizes and limits: nesting, operands, functions, blocks and long files, each either validated
//! or refused at the place luz's limit is passed, never a crashed or exhausted run.

use super::{HEAD, assert_good_kept, diagnose, diagnostics, folder, place, summary, validate_json};
use crate::common::{json_lines, xtask};
use serde_json::Value;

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
    assert_eq!(code, Some(0));
    let d = diagnostics(&lines);
    assert_eq!(d.len(), 1, "{d:?}");
    assert_eq!(d[0]["code"], "target-unsupported");
    assert_good_kept(&lines);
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
    // 5,000 functions that share their constants are read back (without the merge, 500 would
    // pass the read-back's bound).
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

/// Empty blocks cost naga's SPIR-V writer and reader several hundred bytes each (a million `{}`,
/// 2 MB of text, would take a gigabyte). Past 100,000 braces a shader is refused with `limit` at the brace,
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

/// A 130-arm `else if` chain (3 KB) nests past WGSL's braces, and a chain of 20,000 `?:` (418 KB)
/// would cost naga's text writers n²/2 of indentation for n arms and its SPIR-V front end a walk
/// of the enclosing blocks. WGSL's limit of 127 nested braces is what WGSL cannot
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
    assert_eq!(code, Some(0));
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
    assert_eq!(code, Some(0));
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
