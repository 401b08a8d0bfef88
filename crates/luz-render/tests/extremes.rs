//! Numerical stability at the extremes, on the GPU against the f64 reference: a light on the
//! surface, a light very far away, shininess 0, fog densities 0 and 10⁶, spot cones of 0° and
//! 180° and a cone edge across a face. Every case: no NaN and no Inf in the shader's f32 output,
//! every value in [0, 1], and a bounded difference from the reference on the interior.

use crate::common;

use luz_compare::compare_rgba8;
use luz_reference::{ReferenceOptions, render};
use luz_render::{ColorFormat, render_scene};

/// A cube facing the camera (its front face at z = −5), lit by what `lights` adds.
fn cube_scene(lights: &str) -> String {
    format!(
        r#"ambient = [0.1, 0.1, 0.1]

[image]
width = 160
height = 120

[[mesh]]
shape = "cube"
translate = [0, 0, -6]
rotate = [0, 20, 0]
[mesh.material]
ka = [0.8, 0.4, 0.2]
kd = [0.8, 0.4, 0.2]
ks = [0.5, 0.5, 0.5]
shininess = 32
{lights}"#
    )
}

/// Renders `text` on the GPU (f32 and 8-bit) and with the reference; checks that the f32 output
/// is finite and in [0, 1] everywhere, and that at least `min_identical` of the interior
/// pixels are identical after quantization, none differing by more than `max_difference`.
/// Returns the reference image.
fn check(
    name: &str,
    text: &str,
    min_identical: f64,
    max_difference: u8,
) -> luz_reference::ReferenceImage {
    let scene = common::parse(text, &format!("{name}.toml"));
    let gpu = common::gpu();
    let floats =
        render_scene(gpu, &scene, ColorFormat::Rgba32Float).unwrap_or_else(|e| panic!("{e}"));
    let floats = floats.image.as_rgba32f().expect("an f32 render");
    let bad = floats
        .iter()
        .filter(|c| !c.is_finite() || !(0.0..=1.0).contains(*c))
        .count();
    assert_eq!(
        bad, 0,
        "{name}: {bad} channels are NaN, Inf or outside [0, 1]"
    );
    let bytes =
        render_scene(gpu, &scene, ColorFormat::Rgba8Unorm).unwrap_or_else(|e| panic!("{e}"));
    let actual = bytes.image.as_rgba8().expect("an 8-bit render");
    let reference = render(&scene, &ReferenceOptions::default(), &|_| {});
    assert!(
        reference.color.iter().all(|c| c.is_finite()),
        "{name}: the reference is not finite"
    );
    let mask = reference.interior_mask();
    let stats = compare_rgba8(
        actual,
        &reference.to_rgba8(),
        Some(&mask),
        scene.width,
        scene.height,
    );
    eprintln!("{name}: {stats}");
    assert!(
        stats.meets(min_identical, max_difference),
        "{name}: need {:.2}% identical and all within {max_difference}: {stats}",
        100.0 * min_identical
    );
    reference
}

#[test]
fn a_light_on_the_surface() {
    // On the plane of the front face, at its centre: d = 0 there, tiny around it.
    let lights = "[[point_light]]\nposition = [0, 0, -5.0]\nattenuation = [1, 0, 0.2]\n";
    check("light-on-surface", &cube_scene(lights), 0.999, 1);
}

#[test]
fn a_light_very_far_away() {
    let lights =
        "[[point_light]]\nposition = [0, 0, 1e6]\nintensity = [1, 1, 1]\nattenuation = [1, 0, 0]\n";
    check("far-light", &cube_scene(lights), 0.999, 1);
    // So far that d² overflows f32: the attenuation goes to 0, as it nearly does in f64.
    let lights = "[[point_light]]\nposition = [0, 0, 1e20]\nattenuation = [1, 0, 0.2]\n";
    check("farther-than-f32", &cube_scene(lights), 0.999, 1);
}

#[test]
fn shininess_zero_where_the_highlight_is_everywhere() {
    let text = cube_scene("[[point_light]]\nposition = [0, 1, 0]\nattenuation = [1, 0, 0.05]\n")
        .replace("shininess = 32", "shininess = 0");
    check("shininess-0", &text, 0.999, 1);
}

#[test]
fn fog_of_density_zero_and_a_million() {
    // The fog colour is kept away from rounding ties (0.3 · 255 = 76.5 is one: f32's 0.3 rounds
    // up, f64's down, and at density 10⁶ every pixel would be that tie).
    let light = "[[point_light]]\nposition = [0, 0, 1]\nattenuation = [1, 0, 0.2]\n";
    check(
        "fog-0",
        &cube_scene(&format!(
            "{light}[fog]\ndensity = 0\ncolor = [0.2, 0.25, 0.4]\n"
        )),
        0.999,
        1,
    );
    check(
        "fog-1e6",
        &cube_scene(&format!(
            "{light}[fog]\ndensity = 1e6\ncolor = [0.2, 0.25, 0.4]\n"
        )),
        0.999,
        1,
    );
}

#[test]
fn spot_cones_of_zero_and_180_degrees() {
    for (name, angle) in [("cone-0", 0), ("cone-180", 180)] {
        let lights = format!(
            "[[spot_light]]\nposition = [0, 0, 1]\ndirection = [0, 0, -1]\nhalf_angle = {angle}\nattenuation = [1, 0, 0.05]\n"
        );
        check(name, &cube_scene(&lights), 0.999, 1);
    }
}

#[test]
fn a_cone_edge_across_a_face() {
    // The cone's edge crosses the front face: a pixel whose centre lies within f32 rounding of
    // the edge may be lit on one side and not on the other, so a few may differ by the whole
    // light's contribution; the rest must match.
    let lights = "[[spot_light]]\nposition = [0, 0, 1]\ndirection = [0, 0, -1]\nhalf_angle = 6\nattenuation = [1, 0, 0.05]\n";
    let reference = check("cone-edge", &cube_scene(lights), 0.995, u8::MAX);
    // The edge does cross the face: it has pixels inside the cone and pixels outside it (lit by
    // the ambient term alone, 0.1 · 0.8 in red).
    let on_face = |c: &glam::DVec3| c.x > 0.0;
    let outside = reference
        .color
        .iter()
        .filter(|c| on_face(c) && (c.x - 0.08).abs() < 1e-9)
        .count();
    let inside = reference.color.iter().filter(|c| c.x > 0.2).count();
    assert!(
        outside > 100 && inside > 100,
        "outside the cone {outside}, inside {inside}"
    );
}
