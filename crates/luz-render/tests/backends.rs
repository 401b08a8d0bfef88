//! Every shipped scene (`scenes/*.toml`) on every backend the machine has (Vulkan: lavapipe;
//! GL: llvmpipe through EGL, where wgpu runs naga's GLSL output), each image held against the
//! f64 reference (the interior within 1 LSB, as `reference.rs` holds the default adapter) and
//! the backends against each other. A backend the machine lacks is skipped with a message,
//! except under CI (`CI=true`), where every backend must be there (`.ci/run` installs them).
//!
//! At half each scene's size (320×240 for the shipped ones): the interior of the surfaces is
//! what is compared, and it is there at that size; the time is a quarter.

use crate::common;

use luz_compare::compare_rgba8;
use luz_reference::{ReferenceOptions, render};
use luz_render::{Backend, ColorFormat, FRAGMENT_TIER, render_scene_tier};

/// The shipped scenes, by file name.
fn shipped_scenes() -> Vec<(String, luz_scene::Scene)> {
    let dir = common::root().join("scenes");
    let mut paths: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.expect("a directory entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    paths.sort();
    assert!(paths.len() >= 4, "the shipped scenes: {paths:?}");
    paths
        .iter()
        .map(|p| {
            let name = p.file_stem().unwrap().to_string_lossy().into_owned();
            let mut scene = luz_scene::load_scene(p).unwrap_or_else(|e| panic!("{e}"));
            scene.width = scene.width.div_ceil(2);
            scene.height = scene.height.div_ceil(2);
            (name, scene)
        })
        .collect()
}

#[test]
fn every_scene_on_every_backend_matches_the_reference_and_the_other_backends() {
    let gpus = common::gpus();
    let mut failures = Vec::new();
    for (name, scene) in shipped_scenes() {
        let reference = render(&scene, &ReferenceOptions::default(), &|_| {});
        let mask = reference.interior_mask();
        let (w, h) = (scene.width, scene.height);
        let mut images: Vec<(Backend, Vec<u8>)> = Vec::new();
        for (backend, gpu) in gpus {
            let rendered = render_scene_tier(gpu, &scene, ColorFormat::Rgba8Unorm, FRAGMENT_TIER)
                .unwrap_or_else(|e| panic!("{name} on {backend}: {e}"));
            let pixels = rendered.image.as_rgba8().expect("an 8-bit render").to_vec();
            let label = format!("{name}-{backend}");
            let (stats, verdict) = common::against_reference(&label, &pixels, &reference);
            eprintln!("{label}: against the reference: {stats}");
            // Enough of the image is interior for the comparison to mean something.
            if stats.compared < (w * h / 4) as usize {
                failures.push(format!("{label}: too few interior pixels: {stats}"));
            }
            if let Err(pictures) = verdict {
                failures.push(format!(
                    "{label}: against the reference: {stats}; {pictures}"
                ));
            }
            images.push((*backend, pixels));
        }
        for pair in images.windows(2) {
            let [(a, x), (b, y)] = pair else {
                unreachable!()
            };
            let label = format!("{name}-{b}-against-{a}");
            let interior = compare_rgba8(y, x, Some(&mask), w, h);
            let whole = compare_rgba8(y, x, None, w, h);
            eprintln!("{label}: interior: {interior}; whole image: {whole}");
            if interior.max_difference > common::MAX_DIFFERENCE {
                let pictures = luz_compare::write_comparison(
                    &common::output_dir(),
                    &label,
                    y,
                    x,
                    Some(&mask),
                    w,
                    h,
                );
                failures.push(format!(
                    "{label}: interior: {interior}; pictures: {pictures:?}"
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
