//! The approximations, each held to what it claims:
//! - `cull` skips a light only where its whole contribution is below ε = 0.25/255, so its f32
//!   output differs from the exact shader's by less than ε per culled light, in every channel of
//!   every pixel; and on the many-lights scene it does skip lights;
//! - `blinn-phong` lights the same scene as Phong except the highlights;
//! - `half` lights every shipped scene in f16 with no NaN or infinity, differently from f32
//!   and within its measured error of the f64 reference, and is refused clearly by a device
//!   without f16 arithmetic;
//! - an approximation on the vertex tier is refused clearly.

use crate::common;

use luz_render::{Approximation, CULL_EPSILON, ColorFormat, RenderError, Tier, render_scene_tier};
use luz_scene::Scene;

fn draw_f32(scene: &Scene, approximation: Option<Approximation>) -> Vec<f32> {
    let tier = Tier::Fragment.gpu().unwrap().with(approximation);
    let r = render_scene_tier(common::gpu(), scene, ColorFormat::Rgba32Float, tier)
        .unwrap_or_else(|e| panic!("{approximation:?}: {e}"));
    r.image.as_rgba32f().unwrap().to_vec()
}

fn max_difference(a: &[f32], b: &[f32]) -> f32 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f32::max)
}

#[test]
fn culling_stays_within_its_stated_bound_and_culls() {
    let scene = common::scene("many-lights");
    // The lights with a distance attenuation: those culling can leave out.
    let cullable = scene
        .lights_in_view_space()
        .iter()
        .filter(|l| l.position_and_attenuation().is_some())
        .count();
    let exact = draw_f32(&scene, None);
    let culled = draw_f32(&scene, Some(Approximation::Cull));
    let d = max_difference(&exact, &culled);
    let bound = cullable as f64 * CULL_EPSILON;
    eprintln!("cull: max difference {d:e} (bound {bound:e}, {cullable} lights)");
    assert!(
        f64::from(d) <= bound,
        "culling broke its bound: {d} > {bound}"
    );
    assert!(d > 0.0, "nothing was culled on the many-lights scene");
    // Nothing is culled where every light is near: the practical's scene is unchanged.
    let practica = common::scene("practica2");
    let d = max_difference(
        &draw_f32(&practica, None),
        &draw_f32(&practica, Some(Approximation::Cull)),
    );
    assert_eq!(d, 0.0, "culling changed the practical's scene");
}

#[test]
fn blinn_phong_changes_the_highlights_only() {
    let scene = common::scene("practica2");
    let phong = draw_f32(&scene, None);
    let blinn = draw_f32(&scene, Some(Approximation::BlinnPhong));
    let d = max_difference(&phong, &blinn);
    eprintln!("blinn-phong against phong: max difference {d}");
    assert!(d > 0.0, "Blinn-Phong drew Phong");
    // Without specular reflection the two are the same model.
    let matte = common::parse(
        "[[mesh]]\nshape = \"sphere\"\ntranslate = [0, 0, -4]\n[mesh.material]\nkd = [0.8, 0.5, 0.2]\nks = [0, 0, 0]\n[[point_light]]\nposition = [2, 2, 0]\n",
        "matte.toml",
    );
    assert_eq!(
        max_difference(
            &draw_f32(&matte, None),
            &draw_f32(&matte, Some(Approximation::BlinnPhong))
        ),
        0.0
    );
}

#[test]
fn an_approximation_on_the_vertex_tier_is_refused() {
    let scene = common::scene("practica2");
    let tier = Tier::Vertex.gpu().unwrap().with(Some(Approximation::Cull));
    let err = render_scene_tier(common::gpu(), &scene, ColorFormat::Rgba8Unorm, tier).unwrap_err();
    assert!(matches!(err, RenderError::Approximation(_)), "{err}");
    assert_eq!(err.exit_code(), 2);
}

/// The largest mean absolute error of `half` over the interior pixels of a shipped scene (at
/// half size) against the f64 reference, in 8-bit LSB: about twice the worst measured on
/// lavapipe (0.11 on `spheres`; docs/performance.md). f16's 11-bit significand is finer than
/// 8-bit output almost everywhere; where it is not (a highlight's pow(R·V, n) with a large n,
/// R·V near 1 in steps of 2⁻¹¹) single pixels are off by much more (213 LSB on `highlight`),
/// which is why the bound is on the mean and on the share below.
const HALF_MEAN_LSB: f64 = 0.25;
/// The share of interior pixels within 1 LSB of the reference, at least (measured: 0.9927 on
/// `spheres`, the worst).
const HALF_WITHIN_1_LSB: f64 = 0.98;

#[test]
fn half_precision_lights_every_scene_in_f16_within_its_measured_error() {
    let gpu = common::gpu();
    assert!(gpu.has_shader_f16(), "lavapipe has SHADER_F16");
    let half = Tier::Fragment
        .gpu()
        .unwrap()
        .with(Some(Approximation::Half));
    for name in ["practica2", "spheres", "many-lights", "highlight"] {
        let mut scene = common::scene(name);
        scene.width = scene.width.div_ceil(2);
        scene.height = scene.height.div_ceil(2);
        let f32_image = draw_f32(&scene, None);
        let f16_image = draw_f32(&scene, Some(Approximation::Half));
        assert!(
            f16_image.iter().all(|v| v.is_finite()),
            "{name}: NaN or infinity in f16"
        );
        let d = max_difference(&f32_image, &f16_image);
        assert!(
            d > 0.0,
            "{name}: the half shader drew exactly the f32 image"
        );
        let rgba8 = render_scene_tier(gpu, &scene, ColorFormat::Rgba8Unorm, half)
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let reference =
            luz_reference::render(&scene, &luz_reference::ReferenceOptions::default(), &|_| {});
        let mask = reference.interior_mask();
        let (actual, expected) = (rgba8.image.as_rgba8().unwrap(), reference.to_rgba8());
        let (w, h) = (reference.width, reference.height);
        let errors = luz_compare::error_stats(actual, &expected, Some(&mask), w, h);
        let pixels = luz_compare::compare_rgba8(actual, &expected, Some(&mask), w, h);
        eprintln!(
            "half {name}: max against f32 {d}; against f64, interior: mean {:.3} LSB, max {} LSB, {:.4} within 1 LSB",
            errors.mean_abs_lsb,
            errors.max_abs_lsb,
            pixels.within_one_fraction()
        );
        assert!(
            errors.mean_abs_lsb <= HALF_MEAN_LSB,
            "{name}: mean error {} LSB > {HALF_MEAN_LSB}",
            errors.mean_abs_lsb
        );
        assert!(
            pixels.within_one_fraction() >= HALF_WITHIN_1_LSB,
            "{name}: {} of the interior within 1 LSB < {HALF_WITHIN_1_LSB}",
            pixels.within_one_fraction()
        );
    }
}

#[test]
fn half_precision_is_refused_by_a_device_without_f16() {
    // wgpu's GL backend has no SHADER_F16 (GLSL ES has no f16): CI has it (backends.rs).
    let gl = match luz_render::Gpu::on_backend(luz_render::Backend::Gl) {
        Ok(gl) => gl,
        Err(e) if std::env::var("CI").is_ok_and(|v| v == "true") => panic!("CI has GL: {e}"),
        Err(e) => return eprintln!("skipped: no GL backend here: {e}"),
    };
    assert!(!gl.has_shader_f16());
    let half = Tier::Fragment
        .gpu()
        .unwrap()
        .with(Some(Approximation::Half));
    let err = render_scene_tier(
        &gl,
        &common::scene("practica2"),
        ColorFormat::Rgba8Unorm,
        half,
    )
    .unwrap_err();
    assert!(matches!(err, RenderError::Approximation(_)), "{err}");
    assert!(err.to_string().contains("SHADER_F16"), "{err}");
    assert_eq!(err.exit_code(), 2);
}

#[test]
fn culling_per_object_leaves_out_only_lights_below_epsilon_on_every_vertex() {
    // Each small object of many-lights is out of reach of a good part of the 64 lights (24 to
    // 34 of them when this was written); the floor, whose bounding sphere holds every light,
    // keeps them all.
    let scene = common::scene("many-lights");
    let per_mesh = luz_render::lights_per_mesh(&scene);
    assert_eq!(per_mesh.len(), scene.meshes.len());
    let all = scene.lights_in_view_space();
    assert_eq!(per_mesh[0].culled, 0, "the floor lost a light");
    let culled: usize = per_mesh.iter().map(|m| m.culled).sum();
    assert!(
        per_mesh[1..].iter().all(|m| m.culled > all.len() / 4),
        "{:?}",
        per_mesh.iter().map(|m| m.culled).collect::<Vec<_>>()
    );
    // Held independently of the bounding sphere: every light left out of a mesh contributes
    // less than ε (f64, luz-reference's attenuation) at every vertex of that mesh.
    for (i, m) in per_mesh.iter().enumerate() {
        let mesh = &scene.meshes[i];
        let mv = scene.model_view_matrix(i);
        let points: Vec<_> = mesh
            .shape
            .mesh()
            .positions
            .iter()
            .map(|p| mv.transform_point3(*p))
            .collect();
        let strongest = |l: &luz_model::ViewLight| {
            (l.intensity() * (mesh.material.kd + mesh.material.ks)).max_element()
        };
        for light in all.iter().filter(|l| !m.lights.iter().any(|k| k == *l)) {
            let (position, k) = light.position_and_attenuation().unwrap();
            for p in &points {
                let c =
                    strongest(light) * luz_reference::lights::attenuation(k, p.distance(position));
                assert!(
                    c < CULL_EPSILON,
                    "mesh {i}: a culled light gives {c} at {p}"
                );
            }
        }
    }
    eprintln!("culling per object: {culled} light-mesh pairs left out");
    // And the frame is drawn with more than one permutation.
    let gpu = common::gpu();
    let checked = luz_render::check_scene(gpu, &scene).unwrap();
    let tier = Tier::Fragment
        .gpu()
        .unwrap()
        .with(Some(Approximation::Cull));
    let shaders = luz_render::Shaders::compile_tier(checked.config(), tier).unwrap();
    let draw = luz_render::SceneDraw::new(gpu, &checked, shaders, ColorFormat::Rgba8Unorm).unwrap();
    assert!(draw.renderers().len() > 1, "one pipeline for every mesh");
}

/// f16's `length` of a light 300 units away
/// overflowed (dot(v, v) > 65504) and the light vanished, and a sphere of radius 100 seen from
/// 400 units rendered black. The lighting scales a vector by its largest component before its
/// length: both now light as f32 does. A scene beyond f16's range is refused, naming the light.
#[test]
fn half_precision_lights_what_is_far_and_refuses_what_f16_cannot_hold() {
    let far_light = |z: &str| {
        format!(
            "ambient = [0.1, 0.1, 0.1]\n[image]\nwidth = 80\nheight = 60\n[camera]\neye = [0, 0, 0]\ntarget = [0, 0, -1]\nup = [0, 1, 0]\nfov = 45\nnear = 0.1\nfar = 100\n[[mesh]]\nshape = \"sphere\"\ntranslate = [0, 0, -6]\n[mesh.material]\nkd = [0.8, 0.4, 0.2]\nks = [0.5, 0.5, 0.5]\nshininess = 32\n[[point_light]]\nposition = [0, 0, {z}]\nattenuation = [1, 0, 0]\n"
        )
    };
    let big = "[image]\nwidth = 80\nheight = 60\n[camera]\neye = [0, 0, 400]\ntarget = [0, 0, 0]\nup = [0, 1, 0]\nfov = 45\nnear = 1\nfar = 2000\n[[mesh]]\nshape = \"sphere\"\nscale = [100, 100, 100]\n[mesh.material]\nkd = [0.8, 0.4, 0.2]\nks = [0.5, 0.5, 0.5]\n[[point_light]]\nposition = [0, 0, 400]\n";
    for (name, text) in [
        ("far-light.toml", far_light("300")),
        ("big.toml", big.to_string()),
    ] {
        let scene = common::parse(&text, name);
        let exact = draw_f32(&scene, None);
        let half = draw_f32(&scene, Some(Approximation::Half));
        let d = max_difference(&exact, &half);
        let lit = exact.chunks(4).filter(|p| p[0] > 0.2).count();
        eprintln!("{name}: half against f32 {d} ({lit} lit pixels)");
        assert!(lit > 100, "{name}: the f32 image is not lit");
        assert!(d < 8.0 / 255.0, "{name}: half differs from f32 by {d}");
    }
    let scene = common::parse(&far_light("1e5"), "farther.toml");
    let half = Tier::Fragment
        .gpu()
        .unwrap()
        .with(Some(Approximation::Half));
    let err = render_scene_tier(common::gpu(), &scene, ColorFormat::Rgba8Unorm, half).unwrap_err();
    assert!(matches!(err, RenderError::Approximation(_)), "{err}");
    assert!(
        err.to_string()
            .contains("point_light[0] is 100000 from the eye"),
        "{err}"
    );
    assert_eq!(err.exit_code(), 2);
}
