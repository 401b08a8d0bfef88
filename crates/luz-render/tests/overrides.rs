//! The override-specialized shader (one module at the uber-shader's maxima, the counts and the
//! fog switch pipeline constants) renders what the specialized shader renders: every pixel
//! within 1 LSB, on the shipped scenes and on scenes that leave kinds and the fog out; one set
//! of modules serves pipelines of different configurations.

use crate::common;

use luz_render::{
    ColorFormat, Modules, OVERRIDE_FOG_ID, RenderError, Renderer, SceneBuffers, Shaders,
    Specialization, Target, UBER_MAX, check_scene, override_constants,
};
use luz_scene::{LightConfig, LightKind, Scene};

fn override_matches_specialized(name: &str, scene: &Scene) {
    common::matches_specialized(name, scene, |checked| {
        Shaders::compile_override(checked.config(), 1).unwrap()
    });
}

#[test]
fn the_override_shader_renders_the_shipped_scenes_as_the_specialized_shader() {
    override_matches_specialized("practica2", &common::scene("practica2"));
    override_matches_specialized("spheres", &common::scene("spheres"));
}

#[test]
fn the_override_shader_leaves_out_what_a_scene_lacks() {
    // No fog, no spot lights.
    override_matches_specialized("shapes", &common::shapes());
    // No lights at all: ambient only.
    let dark = common::parse(
        "ambient = [0.3, 0.2, 0.1]\n[[mesh]]\nshape = \"cube\"\ntranslate = [0, 0, -5]\n[mesh.material]\nkd = [1, 1, 1]\nka = [1, 1, 1]\n",
        "dark.toml",
    );
    override_matches_specialized("dark", &dark);
}

#[test]
fn one_set_of_override_modules_draws_two_configurations() {
    // The same modules, two pipelines: the scene's own, and one fixed for no lights at all,
    // whose buffers are refused for the scene (its constants would leave the lights out).
    let gpu = common::gpu();
    let scene = common::scene("practica2");
    let checked = check_scene(gpu, &scene).unwrap();
    let format = ColorFormat::Rgba8Unorm;
    let modules =
        Modules::new(gpu, Shaders::compile_override(checked.config(), 1).unwrap()).unwrap();
    let own = Renderer::from_modules(gpu, &modules, checked.config(), format).unwrap();
    assert_eq!(own.specialization(), Specialization::Override);
    SceneBuffers::new(gpu, &own, &checked).unwrap();
    let other = Renderer::from_modules(gpu, &modules, LightConfig::none(), format).unwrap();
    let err = SceneBuffers::new(gpu, &other, &checked).unwrap_err();
    assert!(
        matches!(err, RenderError::PermutationMismatch { .. }),
        "{err}"
    );
    let beyond = UBER_MAX.with(LightKind::Spot, UBER_MAX.count(LightKind::Spot) + 1);
    let err = Renderer::from_modules(gpu, &modules, beyond, format).unwrap_err();
    assert!(
        matches!(err, RenderError::PermutationMismatch { .. }),
        "{err}"
    );
    let target = Target::new(gpu, &checked, format).unwrap();
    let buffers = SceneBuffers::new(gpu, &own, &checked).unwrap();
    let frame = own.draw(gpu, &buffers, &target).unwrap();
    assert!(frame.image.as_rgba8().unwrap().iter().any(|&b| b != 0));
}

#[test]
fn the_override_shaders_constants_are_the_ones_the_pipeline_sets() {
    // override.frag declares a constant id per kind and one for the fog; the renderer sets
    // them by id (override_constants). The two must agree, name for name.
    let shaders = Shaders::compile_override(LightConfig::none(), 1).unwrap();
    assert_eq!(shaders.fragment.permutation.lights, Some(UBER_MAX));
    let module = &shaders.fragment.module;
    let declared: Vec<(String, String)> = module
        .overrides
        .iter()
        .map(|(_, o)| (o.id.unwrap().to_string(), o.name.clone().unwrap()))
        .collect();
    let config = UBER_MAX;
    let set: Vec<String> = override_constants(config)
        .into_iter()
        .map(|(k, _)| k)
        .collect();
    let ids: Vec<&String> = declared.iter().map(|(id, _)| id).collect();
    assert_eq!(ids, set.iter().collect::<Vec<_>>(), "{declared:?}");
    let names: Vec<&str> = declared.iter().map(|(_, n)| n.as_str()).collect();
    assert_eq!(
        names,
        [
            "FOG_ON",
            "POINT_LIGHTS",
            "DIRECTIONAL_LIGHTS",
            "SPOT_LIGHTS"
        ]
    );
    assert_eq!(declared[0].0, OVERRIDE_FOG_ID.to_string());
}
