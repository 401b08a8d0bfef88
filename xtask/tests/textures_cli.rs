//! Real projects' textured shaders (`tests/fixtures/projects/textured`): combined image samplers
//! split into a texture and a sampler, with the bindings the split gave in the reflection; what
//! naga's GLSL front end refuses carried through glslang's SPIR-V, with what naga's SPIR-V front
//! end does not read of it lowered (`tests/fixtures/projects/deferred`); what naga cannot carry
//! at all, valid and not transpiled.

use serde_json::Value;

use crate::common::{json_lines, xtask};

const SHADERS: &str = "tests/fixtures/projects/textured/shaders";

/// `validate --external require --reflect --format json` on `shaders` with `extra`: the exit
/// code and the JSON lines.
fn json_run(shaders: &str, extra: &[&str]) -> (Option<i32>, Vec<Value>) {
    let mut args = vec![
        "validate",
        "--shaders",
        shaders,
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

/// `validate` on the project with `--reflect`, as JSON lines.
fn validate(extra: &[&str]) -> (Option<i32>, Vec<Value>) {
    json_run(SHADERS, extra)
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

/// A row of [`bindings`].
fn b(binding: u64, variable: &str, ty: &str, combined: &str) -> (u64, String, String, String) {
    (
        binding,
        variable.to_string(),
        ty.to_string(),
        combined.to_string(),
    )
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
    // The textures keep their bindings; a sampler is at its texture's binding plus one past
    // the highest binding of the set in the project's files (3 in set 0, 2 in set 1): the same
    // in every stage.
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
                6,
                "shadowCascades_sampler",
                "sampler_comparison",
                "shadowCascades"
            ),
            b(7, "irradianceMap_sampler", "sampler", "irradianceMap"),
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
    // The headline names what stopped both ways in: naga's SPIR-V front end, then its GLSL
    // front end.
    let message = d[0]["message"].as_str().unwrap();
    assert!(
        message.starts_with(
            "valid, not transpiled to SPIR-V, WGSL, GLSL: naga's SPIR-V front end cannot read"
        ) && message.contains("SPV_KHR_physical_storage_buffer")
            && message.contains("(and naga's GLSL front end cannot read it: "),
        "{message}"
    );
    assert!(
        d[0]["notes"]
            .to_string()
            .contains("luz went on through glslang's SPIR-V")
    );
    // Said once, not on each of naga's rejections.
    assert!(
        !d[1]["message"]
            .as_str()
            .unwrap()
            .contains("SPIR-V front end")
    );
    // A user who needs WGSL makes it an error.
    let (code, _) = validate(&["--deny-not-transpiled", "--targets", "spirv,wgsl"]);
    assert_eq!(code, Some(1));
}

/// [`json_run`] on one shader `name` of `text`.
fn one(name: &str, text: &str) -> (Option<i32>, Vec<Value>) {
    folder_run(&[(name, text)])
}

/// `(code, line, column)` of each diagnostic.
fn places(lines: &[Value]) -> Vec<(String, u64, u64)> {
    lines
        .iter()
        .filter(|v| v["kind"] == "diagnostic")
        .map(|d| {
            let n = |k: &str| d[k].as_u64().unwrap_or(0);
            (
                d["code"].as_str().unwrap().to_string(),
                n("line"),
                n("column"),
            )
        })
        .collect()
}

#[test]
fn a_combined_sampler_beside_a_separate_sampler_is_split() {
    // glslang declares `OpTypeSampler` after the combined sampler's type: the split's halves
    // must not name it before it is declared.
    let (code, lines) = one(
        "s.frag",
        "#version 450\nlayout(set = 0, binding = 0) uniform sampler2D x;\nlayout(set = 0, binding = 1) uniform texture2D y;\nlayout(set = 0, binding = 2) uniform sampler x_sampler;\nlayout(location = 0) out vec4 o;\nvoid main() { o = texture(x, vec2(0.5)) + texture(sampler2D(y, x_sampler), vec2(0.1)); }\n",
    );
    assert_eq!((code, places(&lines)), (Some(0), vec![]), "{lines:?}");
    let p = permutation(&lines, "s.frag");
    // The user's `x_sampler` keeps its name; the split's takes another.
    assert_eq!(
        bindings(p, 0),
        [
            b(0, "x", "texture_2d<f32>", "x"),
            b(1, "y", "texture_2d<f32>", ""),
            b(2, "x_sampler", "sampler", ""),
            b(3, "x_sampler_1", "sampler", "x"),
        ]
    );
}

#[test]
fn glslang_s_error_is_shown_where_naga_stopped_at_a_sampler() {
    // naga's GLSL front end stops at the `sampler2D`; glslang finds the mistake on line 8.
    let (code, lines) = one(
        "s.frag",
        "#version 450\nlayout(set = 0, binding = 0) uniform sampler2D t;\nlayout(set = 0, binding = 1) uniform sampler2DArray arr;\nlayout(location = 0) in vec3 p;\nlayout(location = 0) out vec4 o;\nvoid main() {\n  o = texture(t, p.xy);\n  o += textureProj(arr, vec4(p, 1.0));\n}\n",
    );
    assert_eq!(code, Some(1));
    let found = places(&lines);
    assert!(
        found
            .iter()
            .any(|(c, line, _)| c == "glslang" && *line == 8),
        "{found:?}"
    );
}

#[test]
fn opengl_struct_samplers_are_hoisted_under_names_the_shader_does_not_use() {
    // The shader already has a `material_diffuse`, and `m.x_y` and `m_x.y` would both be
    // `m_x_y`: valid OpenGL GLSL, no error.
    for text in [
        "#version 330 core\nstruct Material { sampler2D diffuse; float k; };\nuniform Material material;\nuniform sampler2D material_diffuse;\nin vec2 uv;\nout vec4 o;\nvoid main() { o = texture(material.diffuse, uv) * material.k + texture(material_diffuse, uv * 2.0); }\n",
        "#version 330 core\nstruct A { sampler2D x_y; float k; };\nstruct B { sampler2D y; float k; };\nuniform A m;\nuniform B m_x;\nin vec2 uv;\nout vec4 o;\nvoid main() { o = texture(m.x_y, uv) * m.k + texture(m_x.y, uv) * m_x.k; }\n",
    ] {
        let (code, lines) = one("s.frag", text);
        assert_eq!(code, Some(0), "{lines:?}");
        assert!(
            !places(&lines)
                .iter()
                .any(|(c, _, _)| c == "opengl-path" || c == "opengl-glsl"),
            "{lines:?}"
        );
    }
    // A parameter named like the uniform: not hoisted (its `material.diffuse` is the
    // parameter's), so not transpiled, at `#version`, and nothing blamed on line 8.
    let (code, lines) = one(
        "s.frag",
        "#version 330 core\nstruct Material { sampler2D diffuse; float k; };\nstruct Light { vec3 diffuse; vec3 pos; };\nuniform Material material;\nuniform Light light;\nin vec2 uv;\nout vec4 o;\nvec3 lit(Light material) { return material.diffuse; }\nvoid main() { o = texture(material.diffuse, uv) * material.k + vec4(lit(light), 0.0); }\n",
    );
    assert_eq!(
        (code, places(&lines)),
        (Some(0), vec![("opengl-path".to_string(), 1, 1)])
    );
}

#[test]
fn specialization_constants_are_written_for_every_target() {
    // naga's SPIR-V writer refused the overrides glslang's `constant_id` becomes ("overrides
    // should not be present at this stage"), in a diagnostic with no file.
    let (code, lines) = one(
        "s.frag",
        "#version 450\nlayout(constant_id = 0) const int MODEL = 0;\nlayout(constant_id = 1) const float DESATURATION = 0.0;\nlayout(location = 0) in vec3 inColor;\nlayout(location = 0) out vec4 outColor;\nvoid main() {\n    vec3 c = inColor;\n    if (MODEL == 1) { c = mix(c, vec3(dot(c, vec3(0.3))), DESATURATION); }\n    outColor = vec4(c, 1.0);\n}\n",
    );
    assert_eq!((code, places(&lines)), (Some(0), vec![]), "{lines:?}");
    assert_eq!(permutation(&lines, "s.frag")["verdict"], "valid");
}

#[test]
fn what_naga_writes_wrong_on_the_fallback_is_not_transpiled_to_that_target_only() {
    // naga's SPIR-V for a runtime array of textures lacks the `RuntimeDescriptorArray`
    // capability, which spirv-val requires; glslang's own SPIR-V passed spirv-val.
    let (code, lines) = one(
        "s.frag",
        "#version 450\n#extension GL_EXT_nonuniform_qualifier : require\nlayout(set = 0, binding = 0) uniform sampler2D ts[];\nlayout(location = 0) flat in int i;\nlayout(location = 1) in vec2 uv;\nlayout(location = 0) out vec4 o;\nvoid main() { o = texture(ts[nonuniformEXT(i)], uv); }\n",
    );
    assert_eq!(code, Some(0), "{lines:?}");
    let p = permutation(&lines, "s.frag");
    assert_eq!(p["targets"]["spirv"], "not-transpiled", "{p}");
    assert_eq!(p["targets"]["wgsl"], "valid", "{p}");
    let d = lines
        .iter()
        .find(|v| v["kind"] == "diagnostic" && v["message"].as_str().unwrap().contains("spirv-val"))
        .unwrap_or_else(|| panic!("{lines:?}"));
    assert_eq!(
        (d["code"].as_str(), d["line"].as_u64()),
        (Some("not-transpiled"), Some(7))
    );
}

#[test]
fn a_sampler_split_in_two_stages_of_a_pipeline_has_one_binding_in_both() {
    // The vertex shader samples the height map and has no other binding; the fragment shader
    // has a uniform block at binding 1. Module by module, the vertex shader's sampler would
    // take binding 1, the fragment shader's uniform block's.
    let (code, lines) = folder_run(&[
        (
            "terrain.vert",
            "#version 450\nlayout(set = 0, binding = 0) uniform sampler2D heightmap;\nlayout(location = 0) in vec2 p;\nlayout(location = 0) out vec2 uv;\nvoid main() { uv = p; gl_Position = vec4(p, textureLod(heightmap, p, 0.0).r, 1.0); }\n",
        ),
        (
            "terrain.frag",
            "#version 450\nlayout(set = 0, binding = 0) uniform sampler2D heightmap;\nlayout(set = 0, binding = 1) uniform Params { vec4 tint; } params;\nlayout(location = 0) in vec2 uv;\nlayout(location = 0) out vec4 o;\nvoid main() { o = texture(heightmap, uv) * params.tint; }\n",
        ),
    ]);
    assert_eq!(code, Some(0));
    let sampler = |shader: &str| {
        bindings(permutation(&lines, shader), 0)
            .into_iter()
            .find(|b| b.1 == "heightmap_sampler")
            .map(|b| b.0)
    };
    assert_eq!(sampler("terrain.vert"), Some(2));
    assert_eq!(sampler("terrain.frag"), Some(2));
}

#[test]
fn the_summary_names_spirv_val_when_it_checked_glslang_s_spirv_for_a_wgsl_run() {
    let (_, lines) = validate(&["--targets", "wgsl"]);
    let summary = lines.last().unwrap();
    assert_eq!(
        summary["external"],
        serde_json::json!(["glslangValidator", "spirv-val"]),
        "{summary}"
    );
}

#[test]
fn vulkan_glsl_written_at_an_opengl_es_version_is_read_as_vulkan_glsl() {
    // Khronos' samples write their Vulkan shaders as `#version 320 es`: glslang's OpenGL ES
    // rules refuse the push constant and `gl_VertexIndex`, its Vulkan rules accept them.
    let vulkan = "#version 320 es\nprecision mediump float;\nlayout(push_constant) uniform Push { mat4 mvp; } push;\nlayout(location = 0) in vec3 pos;\nlayout(location = 0) out vec2 uv;\nvoid main() {\n    uv = vec2(float(gl_VertexIndex & 1), float(gl_VertexIndex >> 1));\n    gl_Position = push.mvp * vec4(pos, 1.0);\n}\n";
    let (code, lines) = one("s.vert", vulkan);
    assert_eq!((code, places(&lines)), (Some(0), vec![]), "{lines:?}");
    // A mistake in it is the Vulkan rules' error, at its line, not the push constant the
    // OpenGL rules refuse.
    let broken = vulkan.replace("gl_VertexIndex >> 1", "gl_VertexIndx >> 1");
    let (code, lines) = one("s.vert", &broken);
    assert_eq!(code, Some(1));
    let found = places(&lines);
    assert!(
        !found.is_empty()
            && found
                .iter()
                .all(|(c, line, _)| c == "glslang" && *line == 7),
        "{found:?}"
    );
    // An OpenGL ES shader with a mistake keeps the OpenGL rules' error.
    let opengl = "#version 300 es\nprecision mediump float;\nuniform mat4 mvp;\nin vec3 pos;\nvoid main() { gl_Position = mvp * vec4(psos, 1.0); }\n";
    let (code, lines) = one("s.vert", opengl);
    assert_eq!(code, Some(1));
    let found = places(&lines);
    assert!(
        !found.is_empty()
            && found
                .iter()
                .all(|(c, line, _)| c == "opengl-glsl" && *line == 5),
        "{found:?}"
    );
}

#[test]
fn a_vertex_shader_s_integer_output_is_carried_flat() {
    // GLSL needs `flat` on the fragment shader's integer input only; naga's validator wants it
    // on the vertex shader's output too.
    let (code, lines) = one(
        "s.vert",
        "#version 450\nlayout(location = 0) in vec3 pos;\nlayout(location = 1) in int material;\nlayout(location = 0) out vec3 worldPos;\nlayout(location = 1) out int outMaterial;\nout gl_PerVertex { vec4 gl_Position; };\nvoid main() { worldPos = pos; outMaterial = material; gl_Position = vec4(pos, 1.0); }\n",
    );
    assert_eq!((code, places(&lines)), (Some(0), vec![]), "{lines:?}");
}

#[test]
fn a_struct_copy_glslang_writes_for_vulkan_1_2_is_transpiled() {
    // For Vulkan 1.2 glslang writes the struct copy as SPIR-V 1.4's OpCopyLogical, which
    // naga's SPIR-V front end does not read: luz copies it member by member.
    let (code, lines) = folder_run_with(
        &[(
            "s.frag",
            "#version 450\nstruct Light { vec4 position; vec4 color; };\nlayout(set = 0, binding = 0) uniform Lights { Light lights[4]; } ubo;\nlayout(location = 0) out vec4 o;\nvoid main() {\n    Light l = ubo.lights[1];\n    o = l.color * l.position.w * float(1.0lf);\n}\n",
        )],
        &["--target-env", "vulkan1.2", "--targets", "spirv"],
    );
    assert_eq!((code, places(&lines)), (Some(0), vec![]), "{lines:?}");
    assert_eq!(permutation(&lines, "s.frag")["glslang_fallback"], true);
}

#[test]
fn matrix_and_array_inputs_and_outputs_are_split_into_their_locations() {
    // A per-instance `mat4` vertex input, an array output, and their fragment side: WGSL takes
    // scalars and vectors only, one a location, as Vulkan gives a matrix's columns.
    let (code, lines) = folder_run(&[
        (
            "inst.vert",
            "#version 450\nlayout(location = 0) in vec3 inPos;\nlayout(location = 1) in mat4 instanceModel;\nlayout(set = 0, binding = 0) uniform Camera { mat4 viewProj; } camera;\nlayout(location = 0) out vec3 outLightColor[2];\nlayout(location = 2) out vec3 outNormal;\nvoid main() {\n    outLightColor[0] = vec3(1.0);\n    outLightColor[1] = instanceModel[2].xyz;\n    outNormal = mat3(instanceModel) * vec3(0.0, 1.0, 0.0);\n    gl_Position = camera.viewProj * instanceModel * vec4(inPos, 1.0);\n}\n",
        ),
        (
            "inst.frag",
            "#version 450\nlayout(location = 0) in vec3 inLightColor[2];\nlayout(location = 2) in vec3 inNormal;\nlayout(location = 3) in mat2 inM;\nlayout(location = 0) out vec4 o;\nvoid main() { vec3 c = inLightColor[0] + inLightColor[1]; o = vec4(c * inNormal, inM[1].x); }\n",
        ),
    ]);
    assert_eq!((code, places(&lines)), (Some(0), vec![]), "{lines:?}");
    for shader in ["inst.vert", "inst.frag"] {
        assert_eq!(permutation(&lines, shader)["verdict"], "valid");
    }
}

/// The binding in set 0 of `variable` in `shader`'s reflection.
fn binding_of(lines: &[Value], shader: &str, variable: &str) -> Option<u64> {
    bindings(permutation(lines, shader), 0)
        .into_iter()
        .find(|b| b.1 == variable)
        .map(|b| b.0)
}

/// Each file of `files` in a folder of its own, through [`json_run`].
fn folder_run(files: &[(&str, &str)]) -> (Option<i32>, Vec<Value>) {
    folder_run_with(files, &[])
}

/// [`folder_run`] with `extra` arguments.
fn folder_run_with(files: &[(&str, &str)], extra: &[&str]) -> (Option<i32>, Vec<Value>) {
    let dir = tempfile::tempdir().unwrap();
    for (name, text) in files {
        std::fs::write(dir.path().join(name), text).unwrap();
    }
    json_run(dir.path().to_str().unwrap(), extra)
}

#[test]
fn an_opengl_es_shader_s_own_mistakes_are_not_hidden_by_glslang_s_vulkan_rules() {
    // A mistake in the branch glslang -V does not compile (it defines VULKAN), and an OpenGL
    // ES limit Vulkan does not have: the OpenGL rules' errors, exit 1.
    for (text, line) in [
        (
            "#version 310 es\nprecision highp float;\nlayout(location = 0) in vec3 pos;\n#ifdef VULKAN\nlayout(push_constant) uniform PC { mat4 mvp; } pc;\n#define MVP pc.mvp\n#else\nuniform mat4 mvp;\n#define MVP mpv\n#endif\nvoid main() {\n    gl_Position = MVP * vec4(pos, 1.0);\n}\n",
            12,
        ),
        (
            "#version 310 es\nprecision mediump float;\nlayout(binding = 200) uniform sampler2D tex;\nlayout(location = 0) out vec4 color;\nvoid main() { color = texture(tex, vec2(0.5)); }\n",
            3,
        ),
    ] {
        let (code, lines) = one("s.vert", text);
        assert_eq!(code, Some(1), "{lines:?}");
        let found = places(&lines);
        assert!(
            found
                .iter()
                .any(|(c, l, _)| c == "opengl-glsl" && *l == line),
            "{found:?}"
        );
    }
    // Vulkan GLSL at an ES version whose Vulkan errors are shown without the link step's
    // follow-on "Missing entry point".
    let (code, lines) = one(
        "s.vert",
        "#version 310 es\nprecision highp float;\nuniform mat4 mvp;\nlayout(push_constant) uniform PC { vec4 tint; } pc;\nin vec3 pos;\nvoid main() { gl_Position = mvp * vec4(pos, 1.0) + pc.tint; }\n",
    );
    assert_eq!(code, Some(1));
    assert!(
        !format!("{lines:?}").contains("Missing entry point"),
        "{lines:?}"
    );
    // A workgroup size by specialization constant is Vulkan's too: valid.
    let (code, lines) = one(
        "s.comp",
        "#version 310 es\nlayout(local_size_x_id = 0) in;\nlayout(std430, set = 0, binding = 0) buffer B { uint d[]; } b;\nvoid main() { b.d[gl_GlobalInvocationID.x] *= 2u; }\n",
    );
    assert_eq!(code, Some(0), "{lines:?}");
}

#[test]
fn a_sampler_s_binding_is_past_a_binding_another_stage_gives_by_a_macro() {
    let (code, lines) = folder_run(&[
        (
            "a.frag",
            "#version 450\nlayout(set = 0, binding = 0) uniform sampler2D tex;\nlayout(location = 0) in vec2 uv;\nlayout(location = 0) out vec4 c;\nvoid main() { c = texture(tex, uv); }\n",
        ),
        (
            "a.vert",
            "#version 450\n#define UBO_B 1\nlayout(set = 0, binding = UBO_B) uniform U { mat4 mvp; } u;\nlayout(location = 0) in vec3 p;\nlayout(location = 0) out vec2 uv;\nvoid main() { uv = p.xy; gl_Position = u.mvp * vec4(p, 1.0); }\n",
        ),
        // A header nothing includes does not move the samplers.
        (
            "unused.glsl",
            "layout(binding = 60000) uniform sampler2D far;\n",
        ),
    ]);
    assert_eq!(code, Some(0), "{lines:?}");
    let sampler = binding_of(&lines, "a.frag", "tex_sampler");
    assert_eq!(sampler, Some(2));
}

#[test]
fn a_sampler_s_binding_is_past_a_binding_the_run_s_defines_give() {
    // The vertex shader's uniform block is at the binding `-D UBO_BINDING=4` gives.
    let files = [
        (
            "a.frag",
            "#version 450\nlayout(set = 0, binding = 0) uniform sampler2D tex;\nlayout(location = 0) in vec2 uv;\nlayout(location = 0) out vec4 c;\nvoid main() { c = texture(tex, uv); }\n",
        ),
        (
            "a.vert",
            "#version 450\nlayout(set = 0, binding = UBO_BINDING) uniform U { mat4 mvp; } u;\nlayout(location = 0) in vec3 p;\nlayout(location = 0) out vec2 uv;\nvoid main() { uv = p.xy; gl_Position = u.mvp * vec4(p, 1.0); }\n",
        ),
    ];
    let (code, lines) = folder_run_with(&files, &["-D", "UBO_BINDING=4"]);
    assert_eq!(code, Some(0), "{lines:?}");
    let sampler = binding_of(&lines, "a.frag", "tex_sampler");
    assert_eq!(sampler, Some(5));
}

#[test]
fn subgroups_and_a_centroid_integer_output_are_transpiled() {
    let (code, lines) = folder_run(&[
        (
            "sg.comp",
            "#version 450\n#extension GL_KHR_shader_subgroup_arithmetic : require\nlayout(local_size_x = 64) in;\nlayout(set = 0, binding = 0) buffer B { float d[]; } b;\nvoid main() { b.d[gl_GlobalInvocationID.x] = subgroupAdd(b.d[gl_GlobalInvocationID.x]); }\n",
        ),
        (
            "c.vert",
            "#version 450\nlayout(location = 0) in vec3 p;\nlayout(location = 0) centroid out int id;\nvoid main() { id = 1; gl_Position = vec4(p, 1.0); }\n",
        ),
    ]);
    assert_eq!(code, Some(0), "{lines:?}");
    assert_eq!(permutation(&lines, "sg.comp")["targets"]["spirv"], "valid");
    assert_eq!(permutation(&lines, "sg.comp")["targets"]["wgsl"], "valid");
    assert_eq!(permutation(&lines, "c.vert")["verdict"], "valid");
}

/// A fragment shader that samples an array of textures through one sampler, non-uniformly.
const NONUNIFORM: &str = "#version 450\n#extension GL_EXT_nonuniform_qualifier : require\nlayout(set = 0, binding = 0) uniform texture2D textures[];\nlayout(set = 1, binding = 0) uniform sampler linearSampler;\nlayout(location = 0) in vec2 uv;\nlayout(location = 1) flat in int index;\nlayout(location = 0) out vec4 color;\nvoid main() { color = texture(nonuniformEXT(sampler2D(textures[index], linearSampler)), uv); }\n";

#[test]
fn a_nonuniform_combined_sampler_built_from_a_texture_array_is_transpiled_to_wgsl() {
    // `nonuniformEXT(sampler2D(...))`: glslang copies the combined value (OpCopyObject), which
    // naga's SPIR-V front end could not follow ("invalid id").
    let (code, lines) = one("s.frag", NONUNIFORM);
    assert_eq!(code, Some(0), "{lines:?}");
    assert_eq!(
        permutation(&lines, "s.frag")["targets"]["wgsl"],
        "valid",
        "{lines:?}"
    );
}

#[test]
fn denied_not_transpiled_to_one_target_is_invalid_for_that_target_only() {
    // GLSL ES has no arrays of textures, and spirv-val refuses naga's SPIR-V of an unsized
    // one: with --deny-not-transpiled the run fails, and the shader is invalid for those two,
    // still valid for WGSL.
    let (code, lines) = folder_run_with(&[("s.frag", NONUNIFORM)], &["--deny-not-transpiled"]);
    assert_eq!(code, Some(1), "{lines:?}");
    let p = permutation(&lines, "s.frag");
    assert_eq!(
        (&p["verdict"], &p["targets"]),
        (
            &"invalid".into(),
            &serde_json::json!({"glsl": "invalid", "spirv": "invalid", "wgsl": "valid"})
        ),
        "{lines:?}"
    );
}

#[test]
fn what_naga_s_spirv_front_end_does_not_read_of_glslang_s_spirv_is_lowered_for_every_target() {
    // A function that can end without a return (OpUndef), operations and a vector on a
    // specialization constant (OpSpecConstantOp, OpSpecConstantComposite), structs copied out
    // of a buffer and from a constant (OpCopyLogical, from SPIR-V 1.4 on, which the subgroup
    // operation needs), write-only and read-only buffers, a shadow map passed to a PCF
    // function and to one that asks its size; for Vulkan 1.3 a compute shader's size is an
    // OpExecutionModeId.
    for env in ["vulkan1.2", "vulkan1.3"] {
        let (code, lines) = json_run(
            "tests/fixtures/projects/deferred/shaders",
            &[
                "-I",
                "tests/fixtures/projects/deferred/include",
                "--target-env",
                env,
                "--deny-not-transpiled",
            ],
        );
        assert_eq!(
            (code, places(&lines)),
            (Some(0), vec![]),
            "{env}: {lines:?}"
        );
        for shader in [
            "composition.frag",
            "blur.frag",
            "cull.comp",
            "spot_shadow.frag",
        ] {
            let p = permutation(&lines, shader);
            assert_eq!(p["glslang_fallback"], true, "{env}: {shader}");
            for target in ["spirv", "wgsl", "glsl"] {
                assert_eq!(p["targets"][target], "valid", "{env}: {shader}: {target}");
            }
        }
    }
}

#[test]
fn glslang_s_spirv_that_luz_cannot_load_is_said_to_be_that_not_a_failed_sampler_split() {
    // rspirv misreads a swizzle of a specialization-constant vector (OpSpecConstantOp
    // VectorShuffle); the shader has no sampler at all.
    let (code, lines) = folder_run(&[(
        "a.comp",
        "#version 450\n#extension GL_KHR_shader_subgroup_arithmetic : require\nlayout(local_size_x = 64) in;\nlayout(constant_id = 0) const int N = 2;\nconst ivec3 V = ivec3(N, 1, 2);\nconst ivec2 S = V.zx;\nlayout(set = 0, binding = 0) buffer B { int data[]; };\nvoid main() { data[gl_GlobalInvocationID.x] = subgroupAdd(S.x); }\n",
    )]);
    assert_eq!(code, Some(0), "{lines:?}");
    let message = lines
        .iter()
        .find(|l| l["code"] == "not-transpiled")
        .and_then(|l| l["message"].as_str())
        .unwrap_or_else(|| panic!("{lines:?}"))
        .to_string();
    assert!(message.contains("rspirv cannot load it"), "{message}");
    assert!(!message.contains("combined image samplers"), "{message}");
}

#[test]
fn the_summary_says_which_shaders_were_read_from_glslang_s_spirv() {
    let out = xtask(&[
        "validate",
        "--shaders",
        "tests/fixtures/projects/deferred/shaders",
        "-I",
        "tests/fixtures/projects/deferred/include",
        "--target-env",
        "vulkan1.2",
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    let summary = text.lines().last().unwrap_or_default();
    assert!(
        summary.contains("(blur.frag ×1, read from glslang's SPIR-V, composition.frag ×1, read from glslang's SPIR-V,"),
        "{summary}"
    );
    assert!(
        summary.contains(
            "checked by naga (Vulkan GLSL that naga's GLSL front end refuses through glslang first)"
        ),
        "{summary}"
    );
}
