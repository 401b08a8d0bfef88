//! The uber-shader (every kind at a maximum count, the counts and the fog switch in a uniform)
//! renders what the specialized shader renders: every pixel within 1 LSB, on the shipped scenes
//! and on scenes that leave kinds and the fog out.

use crate::common;

use luz_render::{ColorFormat, RenderError, Shaders, UBER_MAX, check_scene, render_scene_with};
use luz_scene::{LightKind, Scene};

fn uber_matches_specialized(name: &str, scene: &Scene) {
    common::matches_specialized(name, scene, |_| Shaders::compile_uber(1).unwrap());
}

#[test]
fn the_uber_shader_renders_the_shipped_scenes_as_the_specialized_shader() {
    uber_matches_specialized("practica2", &common::scene("practica2"));
    uber_matches_specialized("spheres", &common::scene("spheres"));
}

#[test]
fn the_uber_shader_leaves_out_what_a_scene_lacks() {
    // No fog, no spot lights.
    uber_matches_specialized("shapes", &common::shapes());
    // No lights at all: ambient only.
    let dark = common::parse(
        "ambient = [0.3, 0.2, 0.1]\n[[mesh]]\nshape = \"cube\"\ntranslate = [0, 0, -5]\n[mesh.material]\nkd = [1, 1, 1]\nka = [1, 1, 1]\n",
        "dark.toml",
    );
    uber_matches_specialized("dark", &dark);
}

#[test]
fn a_scene_beyond_the_uber_shaders_maxima_is_refused() {
    let n = UBER_MAX.count(LightKind::Directional) + 1;
    let mut text = String::from(
        "[[mesh]]\nshape = \"cube\"\ntranslate = [0, 0, -5]\n[mesh.material]\nkd = [1, 1, 1]\n",
    );
    for _ in 0..n {
        text.push_str(
            "[[directional_light]]\ndirection = [0, 0, -1]\nintensity = [0.01, 0.01, 0.01]\n",
        );
    }
    let scene = common::parse(&text, "many.toml");
    let gpu = common::gpu();
    let checked = check_scene(gpu, &scene).unwrap();
    let err = render_scene_with(
        gpu,
        &checked,
        ColorFormat::Rgba8Unorm,
        Shaders::compile_uber(1).unwrap(),
    )
    .unwrap_err();
    assert!(
        matches!(err, RenderError::PermutationMismatch { .. }),
        "{err}"
    );
}

#[test]
fn the_uber_shader_fixes_the_maxima_the_renderer_lays_its_block_out_for() {
    // uber.frag sets its counts itself (one permutation, not spanned by validate's matrix);
    // UBER_MAX is what the Lights block's bytes are written for. The two must agree.
    let shaders = Shaders::compile_uber(1).unwrap();
    assert_eq!(shaders.fragment.permutation.lights, Some(UBER_MAX));
    assert_eq!(shaders.fragment.permutation.name, "default");
    assert_eq!(shaders.fragment.permutation.fixed.len(), 4);
    // ... and its Lights block is as long as the bytes written for it, the counts included.
    let block = shaders.fragment.reflection.binding(0, 1).expect("Lights");
    let size = block.size as usize;
    assert_eq!(size, luz_render::uniforms::uber_lights_size(UBER_MAX));
    assert_eq!(
        block.field("counts[0]").map(|f| f.offset as usize),
        Some(size - luz_render::uniforms::UBER_COUNTS_BYTES)
    );
}
