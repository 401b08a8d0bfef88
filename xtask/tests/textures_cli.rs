//! Real projects' textured shaders (`tests/fixtures/projects/textured`): combined image samplers
//! split into a texture and a sampler, with the bindings the split gave in the reflection; what
//! naga's GLSL front end refuses carried through glslang's SPIR-V; what naga cannot carry at
//! all, valid and not transpiled.

use serde_json::Value;

use crate::common::{json_lines, xtask};

const SHADERS: &str = "tests/fixtures/projects/textured/shaders";

/// `validate` on the project with `--reflect`, as JSON lines.
fn validate(extra: &[&str]) -> (Option<i32>, Vec<Value>) {
    let mut args = vec![
        "validate",
        "--shaders",
        SHADERS,
        "--external",
        "require",
        "--reflect",
        "--format",
        "json",
    ];
    args.extend_from_slice(extra);
    let out = xtask(&args);
    (out.status.code(), json_lines(&out))
}

/// The permutation line of `shader`.
fn permutation<'a>(lines: &'a [Value], shader: &str) -> &'a Value {
    lines
        .iter()
        .find(|v| v["kind"] == "permutation" && v["shader"] == shader)
        .unwrap_or_else(|| panic!("a permutation of {shader}: {lines:?}"))
}

/// `(binding, variable, type, combined)` of each binding of set `group`.
fn bindings(p: &Value, group: u64) -> Vec<(u64, String, String, String)> {
    p["reflection"]["bindings"]
        .as_array()
        .unwrap_or_else(|| panic!("a reflection: {p}"))
        .iter()
        .filter(|b| b["group"] == group)
        .map(|b| {
            let s = |k: &str| b[k].as_str().unwrap_or_default().to_string();
            (
                b["binding"].as_u64().unwrap(),
                s("variable"),
                s("type_name"),
                s("combined"),
            )
        })
        .collect()
}

#[test]
fn combined_image_samplers_are_split_and_their_bindings_reflected() {
    let (code, lines) = validate(&[]);
    assert_eq!(code, Some(0), "{lines:?}");
    let frag = permutation(&lines, "textured.frag");
    assert_eq!(frag["glslang_fallback"], true, "{frag}");
    assert_eq!(frag["targets"]["spirv"], "valid", "{frag}");
    assert_eq!(frag["targets"]["wgsl"], "valid", "{frag}");
    // GLSL ES has no arrays of textures (`decals[2]`).
    assert_eq!(frag["targets"]["glsl"], "not-transpiled", "{frag}");
    let b = |binding, variable: &str, ty: &str, combined: &str| {
        (
            binding,
            variable.to_string(),
            ty.to_string(),
            combined.to_string(),
        )
    };
    // The textures keep their bindings; the samplers follow the set's last binding, in the
    // order of the textures'.
    assert_eq!(
        bindings(frag, 1),
        [
            b(0, "albedoMap", "texture_2d<f32>", "albedoMap"),
            b(1, "normalMap", "texture_2d<f32>", "normalMap"),
            b(
                2,
                "metallicRoughnessMap",
                "texture_2d<f32>",
                "metallicRoughnessMap"
            ),
            b(3, "albedoMap_sampler", "sampler", "albedoMap"),
            b(4, "normalMap_sampler", "sampler", "normalMap"),
            b(
                5,
                "metallicRoughnessMap_sampler",
                "sampler",
                "metallicRoughnessMap"
            ),
        ]
    );
    assert_eq!(
        bindings(frag, 0)[2..],
        [
            b(
                2,
                "shadowCascades",
                "texture_depth_2d_array",
                "shadowCascades"
            ),
            b(3, "irradianceMap", "texture_cube<f32>", "irradianceMap"),
            b(
                4,
                "shadowCascades_sampler",
                "sampler_comparison",
                "shadowCascades"
            ),
            b(5, "irradianceMap_sampler", "sampler", "irradianceMap"),
        ]
    );
    assert_eq!(
        bindings(frag, 2),
        [
            b(0, "decals", "binding_array<texture_2d<f32>, 2>", "decals"),
            b(1, "decals_sampler", "binding_array<sampler, 2>", "decals"),
        ]
    );
    // naga's GLSL front end refuses the vertex shader's `gl_PerVertex` block beside an output
    // at location 0: the fallback carries it to every target.
    let vert = permutation(&lines, "mesh.vert");
    assert_eq!(vert["glslang_fallback"], true, "{vert}");
    assert_eq!(vert["verdict"], "valid", "{vert}");
}

#[test]
fn what_naga_cannot_carry_at_all_is_valid_and_not_transpiled_with_the_fallback_s_reason() {
    let (code, lines) = validate(&[]);
    assert_eq!(code, Some(0));
    let comp = permutation(&lines, "particles-bda.comp");
    assert_eq!(comp["verdict"], "not-transpiled", "{comp}");
    assert!(comp.get("glslang_fallback").is_none(), "{comp}");
    let d: Vec<&Value> = lines
        .iter()
        .filter(|v| v["kind"] == "diagnostic" && v["file"].as_str().unwrap().ends_with(".comp"))
        .collect();
    assert_eq!(
        (
            d[0]["code"].as_str(),
            d[0]["line"].as_u64(),
            d[0]["column"].as_u64()
        ),
        (Some("not-transpiled"), Some(7), Some(70)),
        "{d:?}"
    );
    let notes = d[0]["notes"].to_string();
    assert!(
        notes.contains("did not carry it either")
            && notes.contains("naga's SPIR-V front end cannot read")
            && notes.contains("SPV_KHR_physical_storage_buffer"),
        "{notes}"
    );
    // Said once, not on each of naga's rejections.
    assert!(
        !d[1]["notes"]
            .to_string()
            .contains("did not carry it either")
    );
    // A user who needs WGSL makes it an error.
    let (code, _) = validate(&["--deny-not-transpiled", "--targets", "spirv,wgsl"]);
    assert_eq!(code, Some(1));
}
