//! OpenGL GLSL (`#version 330 core`, loose uniforms) through glslangValidator and naga: the
//! practical's lights, written in that style (`tests/fixtures/opengl/lights`), validate and
//! transpile, and the WGSL emitted reads back. Two glslang runs per compiled permutation.
use luz_shader::{
    LightConfig, LightKind, Permutation, ShaderSet, Stage, Target, UsedDefines, compile, define_use,
};
use naga::valid::{Capabilities, ValidationFlags, Validator};

fn fixture(name: &str) -> ShaderSet {
    let dir = luz_test_support::path("tests/fixtures/opengl").join(name);
    ShaderSet::load(&dir).unwrap()
}

#[test]
fn the_practicals_lights_in_glsl_330_validate_and_their_wgsl_reads_back() {
    let set = fixture("lights");
    // The light defines (left open with `#ifndef` defaults) span the matrix, as in Vulkan GLSL.
    let (used, fixed) = define_use(&set, "lights.frag");
    assert_eq!(used, UsedDefines::ALL);
    assert!(fixed.is_empty(), "{fixed:?}");
    let lights = LightConfig::none()
        .with(LightKind::Point, 2)
        .with(LightKind::Directional, 1)
        .with(LightKind::Spot, 1)
        .with_fog(true);
    let permutation = Permutation::with_lights("lights.frag", used, lights);
    let compiled = compile(&set, Stage::Fragment, &permutation)
        .unwrap_or_else(|f| panic!("{:#?}", f.diagnostics));
    assert!(
        compiled.unsupported.is_empty(),
        "{:?}",
        compiled.unsupported
    );

    let wgsl = compiled.text(Target::Wgsl).expect("WGSL emitted");
    let reread = naga::front::wgsl::parse_str(wgsl).expect("the WGSL reads back");
    Validator::new(ValidationFlags::all(), Capabilities::default())
        .validate(&reread)
        .expect("the WGSL read back validates");
    assert_eq!(reread.entry_points.len(), 1);
    assert_eq!(reread.entry_points[0].stage, naga::ShaderStage::Fragment);
    assert!(compiled.spirv().is_some_and(|s| !s.is_empty()));

    // The loose uniforms are glslang's default uniform block, at the binding glslang chose,
    // with the light arrays at the permutation's lengths.
    let block = compiled
        .reflection
        .bindings
        .iter()
        .find(|b| b.fields.iter().any(|f| f.path == "shininess"))
        .unwrap_or_else(|| panic!("{}", compiled.reflection.to_text()));
    for field in [
        "Ia",
        "Kd",
        "plights[1].attenuation",
        "dlights[0].direction",
        "slights[0].cosCutoff",
        "fog.density",
    ] {
        assert!(
            block.field(field).is_some(),
            "{field}: {}",
            compiled.reflection.to_text()
        );
    }
    assert!(block.field("plights[2].position").is_none());
}

#[test]
fn the_vertex_stage_in_glsl_330_validates() {
    let set = fixture("lights");
    let compiled = compile(
        &set,
        Stage::Vertex,
        &Permutation::default_for("lights.vert"),
    )
    .unwrap_or_else(|f| panic!("{:#?}", f.diagnostics));
    assert!(
        compiled
            .text(Target::Wgsl)
            .is_some_and(|w| w.contains("@vertex"))
    );
}
