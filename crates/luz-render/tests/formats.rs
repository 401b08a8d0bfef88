//! The two outputs: `.exr` holds the shader's exact f32 output (an `Rgba32Float` target),
//! `.png` the `Rgba8Unorm` result; the readback handles rows that are not a multiple of 256
//! bytes; a renderer draws many frames.

use crate::common;

use luz_compare::compare_rgba8;
use luz_reference::{ReferenceOptions, render};
use luz_render::pixels::quantize;
use luz_render::{
    ColorFormat, Renderer, SceneBuffers, Target, check_scene, render_scene, render_to_file,
};

#[test]
fn exr_holds_the_f32_output_and_quantizes_to_the_png() {
    let scene = common::scene("practica2");
    let gpu = common::gpu();
    let dir = tempfile::tempdir().unwrap();
    let exr = dir.path().join("practica2.exr");
    let png = dir.path().join("practica2.png");
    render_to_file(gpu, &scene, &exr).unwrap_or_else(|e| panic!("{e}"));
    render_to_file(gpu, &scene, &png).unwrap_or_else(|e| panic!("{e}"));
    let floats = luz_io::image::read_exr(&exr).unwrap();
    let bytes = luz_io::image::read_png(&png).unwrap();
    assert_eq!(floats.dimensions(), (scene.width, scene.height));

    // The file holds exactly what the f32 target held.
    let direct = render_scene(gpu, &scene, ColorFormat::Rgba32Float).unwrap();
    assert_eq!(floats.pixels.as_slice(), direct.image.as_rgba32f().unwrap());

    // Quantized as the spec says, the f32 output is the 8-bit output.
    let quantized: Vec<u8> = floats.pixels.iter().map(|&x| quantize(x)).collect();
    let stats = compare_rgba8(&quantized, &bytes.pixels, None, scene.width, scene.height);
    eprintln!("EXR quantized against PNG: {stats}");
    assert!(stats.meets(0.9999, 1), "{stats}");

    // Against the f64 reference, the f32 output is close to f32 precision on the interior.
    let reference = render(&scene, &ReferenceOptions::default(), &|_| {});
    let mask = reference.interior_mask();
    let worst = reference
        .color
        .iter()
        .zip(floats.pixels.chunks_exact(4))
        .zip(&mask)
        .filter(|(_, m)| **m)
        .map(|((r, g), _)| {
            (0..3)
                .map(|c| (r[c] - f64::from(g[c])).abs())
                .fold(0.0, f64::max)
        })
        .fold(0.0, f64::max);
    eprintln!("EXR against the f64 reference: largest interior difference {worst:e}");
    assert!(worst < 1e-3, "largest interior difference {worst:e}");
}

#[test]
fn odd_widths_are_read_back_without_row_padding() {
    let base = common::scene("practica2");
    let gpu = common::gpu();
    for (w, h) in [(1, 1), (63, 17), (65, 9), (333, 200)] {
        let mut scene = base.clone();
        scene.width = w;
        scene.height = h;
        for format in [ColorFormat::Rgba8Unorm, ColorFormat::Rgba32Float] {
            let img = render_scene(gpu, &scene, format)
                .unwrap_or_else(|e| panic!("{e}"))
                .image;
            assert_eq!((img.width, img.height), (w, h));
            let gpu8 = img.to_rgba8();
            assert_eq!(gpu8.len(), (4 * w * h) as usize);
            let reference = render(&scene, &ReferenceOptions::default(), &|_| {});
            let stats = compare_rgba8(
                &gpu8,
                &reference.to_rgba8(),
                Some(&reference.interior_mask()),
                w,
                h,
            );
            assert!(stats.max_difference <= 1, "{w}×{h} {format:?}: {stats}");
        }
    }
}

#[test]
fn one_renderer_draws_many_frames_alike() {
    let scene = common::scene("spheres");
    let gpu = common::gpu();
    let checked = check_scene(gpu, &scene).unwrap();
    let renderer = Renderer::new(gpu, &checked, ColorFormat::Rgba8Unorm).unwrap();
    let buffers = SceneBuffers::new(gpu, &renderer, &checked).unwrap();
    let target = Target::new(gpu, &checked, ColorFormat::Rgba8Unorm).unwrap();
    let first = renderer.draw(gpu, &buffers, &target).unwrap().image;
    for _ in 0..3 {
        assert_eq!(renderer.draw(gpu, &buffers, &target).unwrap().image, first);
    }
    // Buffers of another permutation are refused.
    let other = common::shapes();
    let other = check_scene(gpu, &other).unwrap();
    let err = SceneBuffers::new(gpu, &renderer, &other).unwrap_err();
    assert!(err.to_string().contains("p1-d2-s0-nofog"), "{err}");
}
