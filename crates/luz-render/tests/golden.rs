//! GPU renders against the golden PNGs in `tests/golden/` (repository root), with FLIP.
//!
//! Each case bounds the mean, the 99.9th percentile and the maximum of the FLIP error: a mean
//! alone lets a dimmed highlight through. The bounds were set from two measurements on
//! lavapipe (recorded in docs/performance.md):
//! - an independent correct renderer, the f64 reference point-sampled at the pixel centres,
//!   is at mean ≤ 0.00002, 99.9th percentile ≤ 0.0013, max ≤ 0.11 from the GPU render on all
//!   three cases (a few silhouette pixels differ): within the bounds, with room for another
//!   GPU's rounding, so the three cases share them;
//! - small changes of the scene (shininess 32 → 40, a directional light 0.3 → 0.28, a spot
//!   light's cone 20° → 19°) reach a 99.9th percentile of 0.07 or more: outside them.
//!
//! A missing golden image fails with a message saying how to create it: run with
//! `LUZ_BLESS=1` (which writes it from this render), look at it, commit it.

use crate::common;

use std::path::PathBuf;

use luz_compare::{FlipTolerance, GoldenOutcome, bless_requested, check_golden, flip};
use luz_reference::{ReferenceOptions, render};
use luz_render::{ColorFormat, render_scene};
use luz_scene::Scene;

/// The bounds of the default and the sphere scene.
const SCENE_BOUNDS: FlipTolerance = FlipTolerance {
    mean: 0.0005,
    p999: 0.02,
    max: 0.35,
};

fn golden_path(name: &str) -> PathBuf {
    common::root()
        .join("tests/golden")
        .join(format!("{name}.png"))
}

fn gpu_rgba8(scene: &Scene) -> Vec<u8> {
    render_scene(common::gpu(), scene, ColorFormat::Rgba8Unorm)
        .unwrap_or_else(|e| panic!("{e}"))
        .image
        .to_rgba8()
}

fn check(name: &str, scene: &Scene, bounds: &FlipTolerance) {
    let actual = gpu_rgba8(scene);
    let outcome = check_golden(
        name,
        &golden_path(name),
        &actual,
        scene.width,
        scene.height,
        bounds,
        &common::output_dir(),
        bless_requested(),
    );
    match outcome {
        Ok(GoldenOutcome::Matched(stats)) => eprintln!("{name}: {stats}"),
        Ok(GoldenOutcome::Blessed(path)) => eprintln!("{name}: wrote {}", path.display()),
        Err(message) => panic!("{message}"),
    }
}

#[test]
fn practica2_matches_its_golden_image() {
    check("practica2", &common::scene("practica2"), &SCENE_BOUNDS);
}

#[test]
fn spheres_match_their_golden_image() {
    check("spheres", &common::scene("spheres"), &SCENE_BOUNDS);
}

#[test]
fn three_shapes_match_their_golden_image() {
    check("shapes", &common::shapes(), &SCENE_BOUNDS);
}

fn golden_rgba8(name: &str) -> Vec<u8> {
    let path = golden_path(name);
    luz_io::image::read_png(&path)
        .unwrap_or_else(|e| {
            panic!(
                "cannot read {}: {e} (create it with LUZ_BLESS=1 cargo test -p luz-render --test it golden::)",
                path.display()
            )
        })
        .pixels
}

/// The bounds admit a correct renderer that rounds differently: the f64 reference.
#[test]
fn the_reference_renderer_is_within_the_bounds() {
    for (name, scene) in [
        ("practica2", common::scene("practica2")),
        ("spheres", common::scene("spheres")),
        ("shapes", common::shapes()),
    ] {
        let reference = render(&scene, &ReferenceOptions::default(), &|_| {}).to_rgba8();
        let (stats, _) = flip(&golden_rgba8(name), &reference, scene.width, scene.height);
        eprintln!("{name}, reference against the golden image: {stats}");
        assert!(
            stats.within(&SCENE_BOUNDS),
            "{name}: {stats} is outside {SCENE_BOUNDS:?}"
        );
    }
}

/// The bounds reject small changes of a highlight or a light.
#[test]
fn a_dimmed_or_narrowed_highlight_is_outside_the_bounds() {
    let scene = common::scene("practica2");
    let golden = golden_rgba8("practica2");
    for (from, to) in [
        ("shininess = 32", "shininess = 40"),
        (
            "intensity = [0.3, 0.3, 0.3]",
            "intensity = [0.28, 0.28, 0.28]",
        ),
        ("half_angle = 20", "half_angle = 19"),
    ] {
        assert!(
            scene.source.contains(from),
            "scenes/practica2.toml has no `{from}`"
        );
        let changed = common::parse(&scene.source.replace(from, to), "practica2-changed.toml");
        let (stats, _) = flip(&golden, &gpu_rgba8(&changed), scene.width, scene.height);
        eprintln!("practica2 with {to}: {stats}");
        assert!(
            !stats.within(&SCENE_BOUNDS),
            "`{to}` passes the bounds: {stats}"
        );
    }
}
