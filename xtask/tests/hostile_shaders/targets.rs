//! What a target cannot express (push constants, f16, f64, the point size): said of that target
//! alone, the others still checked.

use super::{HEAD, diagnose};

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
    assert_eq!(code, Some(0));
    // No span of naga's: shown at `main` (a place in the file, always).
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
    assert_eq!(code, Some(0));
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
    assert_eq!(code, Some(0));
    assert_eq!(places.len(), 1, "{d:?}");
    // At the built-in WGSL lacks, where the shader writes it.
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
