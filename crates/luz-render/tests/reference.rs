//! The GPU path held against the f64 reference: on the default scene and the sphere scene,
//! at least 99.9% of the interior pixels identical after quantization and every one of them
//! within 1 LSB.

use crate::common;

use crate::common::{MAX_DIFFERENCE, MIN_IDENTICAL};
use luz_compare::compare_rgba8;
use luz_reference::{ReferenceOptions, render};
use luz_render::{ColorFormat, render_scene};

/// The largest difference, in LSB (1/255), of the shader's f32 output from the f64 colour on
/// the interior: so small that the quantized images can differ only where the f64 value is
/// within this much of a rounding tie (k + ½)/255.
const MAX_F32_ERROR_LSB: f64 = 0.01;

fn gpu_matches_reference(name: &str, scene: &luz_scene::Scene) {
    let gpu = common::gpu();
    let rendered =
        render_scene(gpu, scene, ColorFormat::Rgba8Unorm).unwrap_or_else(|e| panic!("{e}"));
    let actual = rendered.image.as_rgba8().expect("an 8-bit render");
    let reference = render(scene, &ReferenceOptions::default(), &|_| {});
    let expected = reference.to_rgba8();
    let mask = reference.interior_mask();
    let (stats, pictures) = common::against_reference(name, actual, &reference);
    // The same over the surfaces alone: the background matches trivially and must not make
    // up for the shaded pixels.
    let surfaces: Vec<bool> = mask
        .iter()
        .zip(&reference.surface)
        .map(|(&m, s)| m && s.is_some())
        .collect();
    let shaded = compare_rgba8(
        actual,
        &expected,
        Some(&surfaces),
        scene.width,
        scene.height,
    );
    eprintln!("{name}: interior: {stats}");
    eprintln!("{name}: interior of the surfaces: {shaded}");
    assert!(
        shaded.compared > (scene.width * scene.height / 20) as usize,
        "{name}: too few shaded interior pixels: {shaded}"
    );
    // The unquantized output: how far the f32 shader is from the f64 formulas.
    let floats =
        render_scene(gpu, scene, ColorFormat::Rgba32Float).unwrap_or_else(|e| panic!("{e}"));
    let floats = floats.image.as_rgba32f().expect("an f32 render");
    let f32_error = reference
        .color
        .iter()
        .zip(floats.chunks_exact(4))
        .zip(&mask)
        .filter(|(_, m)| **m)
        .flat_map(|((r, g), _)| (0..3).map(move |c| (r[c] - f64::from(g[c])).abs() * 255.0))
        .fold(0.0, f64::max);
    eprintln!("{name}: largest f32 − f64 difference on the interior: {f32_error:.2e} LSB");
    if pictures.is_err()
        || !shaded.meets(MIN_IDENTICAL, MAX_DIFFERENCE)
        || f32_error > MAX_F32_ERROR_LSB
    {
        let written = match pictures {
            Err(p) => p,
            Ok(()) => luz_compare::write_comparison(
                &common::output_dir(),
                name,
                actual,
                &expected,
                Some(&mask),
                scene.width,
                scene.height,
            )
            .map_or_else(|e| e, |w| format!("pictures: {w:?}")),
        };
        panic!(
            "{name}: the GPU render does not match the reference (need {:.1}% identical and all \
             within {MAX_DIFFERENCE} LSB, f32 output within {MAX_F32_ERROR_LSB} LSB of f64): \
             interior: {stats}; surfaces: {shaded}; f32 error {f32_error:.2e} LSB; {written}",
            100.0 * MIN_IDENTICAL
        );
    }
}

#[test]
fn practica2_matches_the_reference() {
    gpu_matches_reference("practica2", &common::scene("practica2"));
}

#[test]
fn spheres_match_the_reference() {
    gpu_matches_reference("spheres", &common::scene("spheres"));
}

/// Three shapes, no fog, a shininess of 0 on the floor.
#[test]
fn three_shapes_match_the_reference() {
    gpu_matches_reference("shapes", &common::shapes());
}

/// A light with a tiny k0 (below f32's range: the GPU flushes it to 0) right in front of the
/// cube: the attenuation is huge but finite, the terms clamp, and no pixel is NaN.
#[test]
fn a_tiny_k0_still_gives_finite_colours_that_match_the_reference() {
    let text = common::SHAPES.replacen(
        "attenuation = [1, 0.05, 0.05]",
        "attenuation = [1e-45, 0, 0]",
        1,
    );
    assert_ne!(
        text,
        common::SHAPES,
        "the shapes scene has the light to change"
    );
    let scene = common::parse(&text, "tiny-k0.toml");
    let floats = render_scene(common::gpu(), &scene, ColorFormat::Rgba32Float)
        .unwrap_or_else(|e| panic!("{e}"));
    let floats = floats.image.as_rgba32f().expect("an f32 render");
    assert!(
        floats
            .iter()
            .all(|c| c.is_finite() && (0.0..=1.0).contains(c))
    );
    gpu_matches_reference("tiny-k0", &scene);
}
