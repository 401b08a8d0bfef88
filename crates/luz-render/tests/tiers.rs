//! The quality tiers, each held against what it must reproduce:
//! - `vertex` (Gouraud) against the f64 reference shading per vertex and interpolating, the
//!   same method: its own correctness, apart from what per-vertex lighting loses;
//! - `msaa4` against the fragment tier: the same shading inside the surfaces, and closer to the
//!   supersampled reference over the whole image (the edges anti-aliased);
//! - the scene's `[render]` table selects the tier, and what a tier cannot do is refused.

use crate::common;

use luz_compare::{compare_rgba8, error_stats, write_comparison};
use luz_reference::{ReferenceImage, ReferenceOptions, Shading, render};
use luz_render::{ColorFormat, GpuTier, RenderError, Tier, render_scene, render_scene_tier};
use luz_scene::Scene;

fn gpu_tier(tier: Tier) -> GpuTier {
    tier.gpu().expect("a GPU tier")
}

fn draw(scene: &Scene, tier: Tier) -> Vec<u8> {
    let rendered = render_scene_tier(
        common::gpu(),
        scene,
        ColorFormat::Rgba8Unorm,
        gpu_tier(tier),
    )
    .unwrap_or_else(|e| panic!("{tier}: {e}"));
    rendered.image.as_rgba8().expect("an 8-bit render").to_vec()
}

fn reference(scene: &Scene, shading: Shading, supersample: u32) -> ReferenceImage {
    render(
        scene,
        &ReferenceOptions {
            supersample,
            shading,
        },
        &|_| {},
    )
}

/// The interior of the surfaces: pixels whose 3×3 neighbourhood shows one face of one mesh.
fn surface_interior(reference: &ReferenceImage) -> Vec<bool> {
    reference
        .interior_mask()
        .iter()
        .zip(&reference.surface)
        .map(|(&m, s)| m && s.is_some())
        .collect()
}

fn vertex_tier_is_gouraud(name: &str, scene: &Scene) {
    let actual = draw(scene, Tier::Vertex);
    let expected = reference(scene, Shading::Vertex, 1);
    let expected_rgba = expected.to_rgba8();
    let mask = surface_interior(&expected);
    let (w, h) = (scene.width, scene.height);
    let stats = compare_rgba8(&actual, &expected_rgba, Some(&mask), w, h);
    eprintln!("{name}: vertex tier against per-vertex f64: {stats}");
    if stats.max_difference > 1 {
        let dir = common::output_dir();
        let _ = write_comparison(
            &dir,
            &format!("{name}-vertex"),
            &actual,
            &expected_rgba,
            Some(&mask),
            w,
            h,
        );
    }
    assert!(stats.compared > (w * h / 20) as usize, "{name}: {stats}");
    assert!(stats.max_difference <= 1, "{name}: {stats}");
    // And it is not the per-pixel image: on these scenes Gouraud loses highlights.
    let phong = reference(scene, Shading::Fragment, 1).to_rgba8();
    let lost = compare_rgba8(&actual, &phong, Some(&mask), w, h);
    assert!(
        lost.max_difference > 8,
        "{name}: Gouraud looks like Phong: {lost}"
    );
}

#[test]
fn the_vertex_tier_matches_the_reference_shading_per_vertex_within_one_lsb() {
    vertex_tier_is_gouraud("practica2", &common::scene("practica2"));
    vertex_tier_is_gouraud("spheres", &common::scene("spheres"));
}

#[test]
fn msaa4_shades_as_the_fragment_tier_and_antialiases_the_edges() {
    let scene = common::scene("practica2");
    let (w, h) = (scene.width, scene.height);
    let fragment = draw(&scene, Tier::Fragment);
    let msaa = draw(&scene, Tier::Msaa4);
    let centres = reference(&scene, Shading::Fragment, 1);
    let inside = surface_interior(&centres);
    let same = compare_rgba8(&msaa, &fragment, Some(&inside), w, h);
    eprintln!("msaa4 against fragment, interior: {same}");
    assert!(same.max_difference <= 1, "{same}");
    let truth = reference(&scene, Shading::Fragment, 4).to_rgba8();
    let aliased = error_stats(&fragment, &truth, None, w, h);
    let smoothed = error_stats(&msaa, &truth, None, w, h);
    eprintln!("against the 4×4 reference: fragment {aliased}; msaa4 {smoothed}");
    assert!(
        smoothed.mean_abs_lsb < 0.8 * aliased.mean_abs_lsb,
        "msaa4 {smoothed} is not closer to the anti-aliased reference than fragment {aliased}"
    );
}

#[test]
fn the_scene_selects_its_tier() {
    let base = std::fs::read_to_string(common::root().join("scenes/practica2.toml")).unwrap();
    let vertex = common::parse(&format!("{base}\n[render]\ntier = \"vertex\"\n"), "v.toml");
    assert_eq!(vertex.render.tier, Tier::Vertex);
    let drawn = render_scene(common::gpu(), &vertex, ColorFormat::Rgba8Unorm).unwrap();
    assert_eq!(
        drawn.image.as_rgba8().unwrap(),
        draw(&vertex, Tier::Vertex).as_slice()
    );
    let cpu = common::parse(
        &format!("{base}\n[render]\ntier = \"reference\"\n"),
        "r.toml",
    );
    match render_scene(common::gpu(), &cpu, ColorFormat::Rgba8Unorm) {
        Err(RenderError::NotAGpuTier(Tier::Reference)) => {}
        other => panic!("the reference tier reached the GPU: {other:?}"),
    }
}

#[test]
fn multisampling_an_f32_target_is_refused_clearly() {
    let scene = common::scene("practica2");
    let err = render_scene_tier(
        common::gpu(),
        &scene,
        ColorFormat::Rgba32Float,
        gpu_tier(Tier::Msaa4),
    )
    .unwrap_err();
    assert!(
        matches!(err, RenderError::Samples { samples: 4, .. }),
        "{err}"
    );
    assert_eq!(err.exit_code(), 2);
    assert!(err.to_string().contains(".png"), "{err}");
}
