//! Buffer layouts: where naga's WGSL moves a member, and where naga and glslangValidator lay a
//! block out differently.

use super::diagnose;

/// A uniform block with an f16 array, whose SPIR-V stride (16) naga's WGSL writer cannot keep
/// (it writes `array<f16, 3>`, stride 2), is not an invalid shader at a line of the emitted
/// WGSL: it is the target that cannot express the shader, with the member and both offsets, at the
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
    assert_eq!(code, Some(0));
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

/// A std140 storage buffer's `float` array (stride 16) comes out of naga's WGSL writer with
/// stride 4, which WGSL's storage rules allow: WGSL that reads other bytes than the shader. The
/// layouts are compared across the
/// round trip: every buffer whose layout changed is named, at its declaration, and the other
/// targets are left.
#[test]
fn a_layout_the_wgsl_changes_is_named_for_every_buffer_even_where_wgsl_allows_it() {
    let storage = "#version 450\nlayout(location = 0) out vec4 o;\nlayout(set = 0, binding = 0, std140) readonly buffer B { vec3 tint; float w[3]; } b;\nvoid main() { o = vec4(b.tint * b.w[1], 1.0); }\n";
    let (code, places, d) = diagnose("s.frag", storage, &["--external", "off"]);
    assert_eq!(code, Some(0));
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
    assert_eq!(code, Some(0));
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

/// naga's std140 layouter does not round a struct member up to 16
/// (`struct S { float a; }` then `float b` in a std140 buffer: naga's SPIR-V puts `b` at 4,
/// glslangValidator's at 16), and it lays a push-constant block out by std140 where Vulkan
/// GLSL's default is std430. Each module alone is valid, so spirv-val cannot tell: the two
/// compilers' layouts are compared.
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
            .contains("`bb.b` has an offset of 4 in naga's SPIR-V, 16 in glslang's"),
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
            .contains("`pc.w` has an offset of 16 in naga's SPIR-V, 12 in glslang's"),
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
