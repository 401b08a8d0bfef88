//! The repository's shaders: the default matrix is what it should be; the half-precision shader
//! computes its lighting in f16. That every permutation of the matrix is valid is held by
//! `the_repository_validates_with_its_snapshots` (xtask/tests/validate_cli.rs, the command a
//! user runs, with the snapshots) and by `cargo xtask validate --external require` in CI, not
//! a third time here.

use luz_shader::{DEFAULT_MAX_LIGHTS, ShaderSet, Target, compile, plan};

#[test]
fn the_default_matrix_has_the_permutations_of_its_shaders() {
    let set = ShaderSet::builtin();
    let planned = plan(&set, DEFAULT_MAX_LIGHTS, &[]);
    assert_eq!(
        planned.len(),
        772,
        "128 permutations each of phong.frag, its approximations phong_cull.frag, \
         phong_blinn.frag and phong_half.frag, gouraud.vert (the vertex tier) and the lighting probe; one each of \
         phong.vert and gouraud.frag, which use no light define, and of uber.frag and \
         override.frag, which fix their own maxima"
    );
}

/// `phong_half.frag` (the `half` approximation) is what it says: every arithmetic operation
/// and built-in function of its lighting works on f16, none on f32 (a bare f32 literal next to
/// an f16 value would make one f32), and it reaches naga through glslang (naga's GLSL front
/// end has no f16 built-ins) for SPIR-V and WGSL, as its `#pragma luz targets` says.
#[test]
fn the_half_shader_lights_in_f16() {
    use naga::{Expression, Scalar, ScalarKind};
    let set = ShaderSet::builtin();
    let planned = plan(&set, DEFAULT_MAX_LIGHTS, &[])
        .into_iter()
        .find(|p| p.permutation.shader == "phong_half.frag" && p.permutation.name == "p2-d1-s1-fog")
        .expect("phong_half.frag in the matrix");
    let c = compile(&set, planned.stage, &planned.permutation)
        .unwrap_or_else(|f| panic!("{:?}", f.diagnostics));
    assert!(c.text(Target::Wgsl).unwrap().contains("enable f16;"));
    assert!(c.spirv().is_some());
    assert!(
        c.text(Target::Glsl).is_none(),
        "GLSL ES is not a target of the file"
    );
    assert!(c.unsupported.is_empty(), "{:?}", c.unsupported);
    let module = &c.module;
    let (mut f16_ops, mut f32_ops) = (0, Vec::new());
    let functions = module.functions.iter().map(|(h, f)| (f, &c.info[h])).chain(
        module
            .entry_points
            .iter()
            .enumerate()
            .map(|(i, e)| (&e.function, c.info.get_entry_point(i))),
    );
    for (function, info) in functions {
        for (h, e) in function.expressions.iter() {
            let arithmetic = match e {
                Expression::Binary { op, .. } => !matches!(
                    op,
                    naga::BinaryOperator::Equal
                        | naga::BinaryOperator::NotEqual
                        | naga::BinaryOperator::Less
                        | naga::BinaryOperator::LessEqual
                        | naga::BinaryOperator::Greater
                        | naga::BinaryOperator::GreaterEqual
                        | naga::BinaryOperator::LogicalAnd
                        | naga::BinaryOperator::LogicalOr
                ),
                Expression::Math { .. } | Expression::Unary { .. } => true,
                _ => false,
            };
            if !arithmetic {
                continue;
            }
            match info[h].ty.inner_with(&module.types).scalar() {
                Some(Scalar {
                    kind: ScalarKind::Float,
                    width: 2,
                }) => f16_ops += 1,
                Some(Scalar {
                    kind: ScalarKind::Float,
                    width: 4,
                }) => f32_ops.push(format!("{:?}: {e:?}", function.name)),
                _ => {}
            }
        }
    }
    assert!(
        f32_ops.is_empty(),
        "f32 arithmetic in the half shader: {f32_ops:#?}"
    );
    assert!(f16_ops > 40, "only {f16_ops} f16 operations");
}

/// `override.frag` (the override-specialized variant of the trade) keeps its specialization
/// constants as WGSL `override`s, and its GLSL, which has none, is written at their defaults
/// and says so after its `#version`; SPIR-V takes the defaults too (naga's writer has no
/// specialization constants), and spirv-val's and naga's read-back accept it.
#[test]
fn the_override_shader_keeps_its_constants_in_wgsl_and_names_their_defaults_in_glsl() {
    let set = ShaderSet::builtin();
    let c = luz_shader::compile_for(&set, "override.frag", luz_shader::LightConfig::none())
        .unwrap_or_else(|r| panic!("{r:?}"));
    assert_eq!(c.module.overrides.len(), 4);
    let wgsl = c.text(Target::Wgsl).unwrap();
    for line in [
        "@id(0) override FOG_ON: bool = false;",
        "@id(1) override POINT_LIGHTS: i32 = 0i;",
        "@id(2) override DIRECTIONAL_LIGHTS: i32 = 0i;",
        "@id(3) override SPOT_LIGHTS: i32 = 0i;",
    ] {
        assert!(wgsl.contains(line), "{line}");
    }
    let glsl = c.text(Target::Glsl).unwrap();
    let second = glsl.lines().nth(1).unwrap();
    assert_eq!(
        second,
        "// luz: GLSL has no specialization constants; written at their defaults: FOG_ON (id 0) \
         = false, POINT_LIGHTS (id 1) = 0, DIRECTIONAL_LIGHTS (id 2) = 0, SPOT_LIGHTS (id 3) = 0"
    );
    assert!(glsl.starts_with("#version"));
    assert!(c.spirv().is_some());
    // A shader without overrides has no such line.
    let plain = luz_shader::compile_for(&set, "uber.frag", luz_shader::LightConfig::none())
        .unwrap_or_else(|r| panic!("{r:?}"));
    assert!(
        !plain
            .text(Target::Glsl)
            .unwrap()
            .contains("specialization constants")
    );
}
