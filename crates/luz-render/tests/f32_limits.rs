//! The scenes at the bounds of what f32 renders (luz-scene's `f32_limits`, derived in
//! docs/scenes.md, "f32 limits"): each rendered on the GPU to an `.exr` (the shader's f32
//! output), read back, and held against the f64 reference: no NaN, no Inf, every value in
//! [0, 1], and the quantized image within 1 LSB of the reference's on the interior. Just
//! beyond each bound, the scene is refused with its field and line (the fixtures under
//! `tests/fixtures/scenes/`), so that no scene renders silently wrong.

use crate::common;

use luz_compare::compare_rgba8;
use luz_reference::{ReferenceOptions, render};
use luz_scene::Scene;
use luz_scene::f32_limits::{MAX_FAR_OVER_NEAR, MAX_SCALE_RATIO, MIN_PIXEL_SIZE};

/// A cube lit by a point light, a directional light and a spot light; `camera` and `mesh` are
/// the camera's fields and the mesh's placement.
fn scene_text(camera: &str, mesh: &str) -> String {
    format!(
        r#"ambient = [0.1, 0.1, 0.1]

[image]
width = 160
height = 120

[camera]
{camera}

[[mesh]]
shape = "cube"
{mesh}
[mesh.material]
ka = [0.8, 0.4, 0.2]
kd = [0.8, 0.4, 0.2]
ks = [0.5, 0.5, 0.5]
shininess = 32

[[point_light]]
position = [0, 2, 1]
attenuation = [1, 0, 0.01]

[[directional_light]]
direction = [-1, -1, -1]
intensity = [0.3, 0.3, 0.3]

[[spot_light]]
position = [0, 0, 2]
direction = [0, 0, -1]
half_angle = 30
"#
    )
}

/// The GPU's 8-bit image against the reference's on the interior of the surfaces: (compared,
/// within 1 LSB).
fn agreement(scene: &Scene) -> (usize, usize) {
    let rendered =
        luz_render::render_scene(common::gpu(), scene, luz_render::ColorFormat::Rgba8Unorm)
            .unwrap_or_else(|e| panic!("{e}"));
    let reference = render(scene, &ReferenceOptions::default(), &|_| {});
    let mask: Vec<bool> = reference
        .interior_mask()
        .iter()
        .zip(&reference.surface)
        .map(|(&m, s)| m && s.is_some())
        .collect();
    let stats = compare_rgba8(
        rendered.image.as_rgba8().unwrap(),
        &reference.to_rgba8(),
        Some(&mask),
        scene.width,
        scene.height,
    );
    eprintln!("beyond the bound: {stats}");
    (stats.compared, stats.within_one)
}

/// Renders `scene` to `<name>.exr` on the GPU, reads the file back, and holds it against the
/// reference. Returns how many interior pixels of the surfaces were compared.
fn holds_against_the_reference(name: &str, scene: &Scene) -> usize {
    let gpu = common::gpu();
    let dir = tempfile::tempdir().unwrap();
    let exr = dir.path().join(format!("{name}.exr"));
    luz_render::render_to_file(gpu, scene, &exr).unwrap_or_else(|e| panic!("{name}: {e}"));
    let image = luz_io::image::read_exr(&exr).unwrap();
    assert_eq!(image.dimensions(), (scene.width, scene.height));
    let floats = &image.pixels;
    let bad = floats
        .iter()
        .filter(|c| !c.is_finite() || !(0.0..=1.0).contains(*c))
        .count();
    assert_eq!(
        bad, 0,
        "{name}: {bad} channels are NaN, Inf or outside [0, 1]"
    );
    let reference = render(scene, &ReferenceOptions::default(), &|_| {});
    assert!(
        reference
            .color
            .iter()
            .all(|c| c.is_finite() && c.min_element() >= 0.0 && c.max_element() <= 1.0),
        "{name}: the reference is not finite and within [0, 1]"
    );
    let quantized: Vec<u8> = floats
        .iter()
        .map(|&c| (c.clamp(0.0, 1.0) * 255.0).round() as u8)
        .collect();
    let mask: Vec<bool> = reference
        .interior_mask()
        .iter()
        .zip(&reference.surface)
        .map(|(&m, s)| m && s.is_some())
        .collect();
    let stats = compare_rgba8(
        &quantized,
        &reference.to_rgba8(),
        Some(&mask),
        scene.width,
        scene.height,
    );
    eprintln!("{name}: interior of the surfaces: {stats}");
    assert!(
        stats.meets(0.999, 1),
        "{name}: need 99.9% identical and all within 1 LSB: {stats}"
    );
    stats.compared
}

#[test]
fn the_largest_far_over_near_draws_a_cube_at_half_the_far_distance() {
    // Where 1 − depth is smallest within the guarantee: the front face at far/2.
    let near = 100.0 / MAX_FAR_OVER_NEAR;
    let text = scene_text(
        &format!("near = {near:e}\nfar = 100"),
        "translate = [0, 0, -50]\nrotate = [20, -30, 0]\nscale = [8, 8, 8]",
    )
    .replace("position = [0, 2, 1]", "position = [0, 2, -30]");
    let scene = common::parse(&text, "near-bound.toml");
    let compared = holds_against_the_reference("near-bound", &scene);
    assert!(compared > 2000, "the cube is missing: {compared} pixels");
    // Well beyond the bound (the huge-distance scene, the parser bypassed), the GPU loses the cube:
    // that is what the bound refuses.
    let mut beyond = scene.clone();
    beyond.camera.near = 1e-12;
    let (compared, within) = agreement(&beyond);
    assert!(
        within < compared * 9 / 10,
        "near = 1e-12 rendered right: {within} of {compared}"
    );
    // Twice the ratio is refused.
    let text = text.replace(
        &format!("near = {near:e}"),
        &format!("near = {:e}", near / 2.0),
    );
    let e = luz_scene::parse_scene(&text, "near-beyond.toml".as_ref()).unwrap_err();
    assert_eq!(e.field, "camera.near", "{e}");
}

#[test]
fn the_narrowest_field_of_view_draws_a_cube_edge_as_the_reference() {
    // 2·tan(fov/2)/height = 2^-18 · 1.01, and the cube's edge across the middle of the view.
    let fov = 2.0 * (1.01 * MIN_PIXEL_SIZE * 120.0 / 2.0f64).atan().to_degrees();
    let half = 5.0 * (fov.to_radians() / 2.0).tan();
    let text = scene_text(
        &format!("fov = {fov}"),
        &format!("translate = [{}, 0, -6]", 1.0 + 0.4 * half),
    );
    let scene = common::parse(&text, "fov-bound.toml");
    let compared = holds_against_the_reference("fov-bound", &scene);
    assert!(compared > 2000, "the cube is missing: {compared} pixels");
    // Beyond it, even a scene built without the parser (or a --height that makes the pixels
    // smaller) is refused by the GPU path's own check, at the height.
    let mut beyond = scene.clone();
    beyond.camera.fov = 1e-30;
    let e = luz_render::check_scene(common::gpu(), &beyond).unwrap_err();
    assert!(e.to_string().contains("image.height"), "{e}");
    let text = text.replace(&format!("fov = {fov}"), &format!("fov = {}", fov / 2.0));
    let e = luz_scene::parse_scene(&text, "fov-beyond.toml".as_ref()).unwrap_err();
    assert_eq!(e.field, "camera.fov", "{e}");
}

#[test]
fn the_thinnest_scale_draws_a_sheet_as_the_reference() {
    // The scale factors 2^60 apart: a sheet, seen at an angle.
    let s = 1.5 / MAX_SCALE_RATIO;
    let text = scene_text(
        "",
        &format!("translate = [0, 0, -6]\nrotate = [20, -60, 0]\nscale = [{s:e}, 1.5, 1.5]"),
    );
    let scene = common::parse(&text, "scale-bound.toml");
    let compared = holds_against_the_reference("scale-bound", &scene);
    assert!(compared > 2000, "the sheet is missing: {compared} pixels");
    let mut beyond = scene.clone();
    beyond.meshes[0].scale.x = 1e-45;
    // Issue 8's scale of 1e-45, forced past the parser: with the normal matrix rescaled
    // (Scene::normal_matrix) it renders right too; it is refused all the same (a subnormal
    // factor, and factors 10^45 apart, which can make a normal NaN on other meshes).
    let (compared, within) = agreement(&beyond);
    assert_eq!(within, compared, "scale 1e-45");
    let text = scene_text("", "translate = [0, 0, -6]\nscale = [1e-45, 1, 1]");
    let e = luz_scene::parse_scene(&text, "scale-beyond.toml".as_ref()).unwrap_err();
    assert_eq!(e.field, "mesh[0].scale", "{e}");
}

#[test]
fn the_default_scene_as_an_exr_holds_against_the_reference() {
    let scene = common::scene("practica2");
    holds_against_the_reference("practica2", &scene);
}

/// Whether the f64 point `p` (world space) is within `eps` of the cone edge of a spot light:
/// there f32 and f64 may fall on different sides of −L·D > cos α (a documented discontinuity).
fn near_a_cone_edge(scene: &Scene, p: glam::DVec3, eps: f64) -> bool {
    scene.lights_of::<luz_scene::SpotLight>().any(|s| {
        let l = (s.position - p).normalize();
        let cos = (-l).dot(s.direction.normalize());
        (cos - s.half_angle.to_radians().cos()).abs() < eps
    })
}

#[test]
fn the_default_scene_differs_only_where_f32_and_f64_may_fall_on_either_side() {
    // Issue 8: "on the default scene 3 pixels differ". Every pixel of the whole image (edges
    // included) that differs by more than 1 LSB is explained here: a silhouette or face edge,
    // where the rasterizer's f32 (fixed-point) edge test and the reference's f64 ray may
    // decide a pixel centre differently, or the spot light's cone edge.
    let scene = common::scene("practica2");
    let gpu = common::gpu();
    let rendered = luz_render::render_scene(gpu, &scene, luz_render::ColorFormat::Rgba8Unorm)
        .unwrap_or_else(|e| panic!("{e}"));
    let actual = rendered.image.as_rgba8().unwrap();
    let reference = render(&scene, &ReferenceOptions::default(), &|_| {});
    let expected = reference.to_rgba8();
    let interior = reference.interior_mask();
    let tracer = luz_reference::Tracer::new(&scene);
    let to_world = scene.view_matrix().inverse();
    let (mut edges, mut cones, mut unexplained) = (0, 0, Vec::new());
    for y in 0..scene.height {
        for x in 0..scene.width {
            let i = reference.index(x, y);
            let diff = (0..3)
                .map(|c| actual[4 * i + c].abs_diff(expected[4 * i + c]))
                .max()
                .unwrap();
            if diff <= 1 {
                continue;
            }
            let hit = tracer.trace_pixel(f64::from(x) + 0.5, f64::from(y) + 0.5);
            let on_cone = hit.is_some_and(|h| {
                near_a_cone_edge(&scene, to_world.transform_point3(h.position), 1e-5)
            });
            if !interior[i] {
                edges += 1;
            } else if on_cone {
                cones += 1;
            } else {
                unexplained.push((x, y, diff));
            }
        }
    }
    eprintln!(
        "practica2: {} pixels differ by more than 1 LSB: {edges} on an edge, {cones} on the \
         cone's edge",
        edges + cones + unexplained.len()
    );
    assert!(
        unexplained.is_empty(),
        "unexplained differences: {unexplained:?}"
    );
}
