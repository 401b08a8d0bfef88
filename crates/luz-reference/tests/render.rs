//! `render` on the repository's scenes and small synthetic ones, checked against an
//! independent analytic ray-cube intersection, a brute-force trace, and the spec.

use glam::{DMat3, DVec3, DVec4, dvec3};
use luz_reference::{ReferenceImage, ReferenceOptions, Tracer, render, shade};
use luz_scene::{Scene, load_scene, parse_scene};
use std::path::Path;
use std::sync::Mutex;

fn scene(name: &str) -> Scene {
    load_scene(luz_test_support::path("scenes").join(name)).unwrap()
}

fn draw(s: &Scene, supersample: u32) -> ReferenceImage {
    render(
        s,
        &ReferenceOptions {
            supersample,
            ..Default::default()
        },
        &|_| {},
    )
}

fn ndc(s: &Scene, x: f64, y: f64) -> (f64, f64) {
    (
        2.0 * x / f64::from(s.width) - 1.0,
        1.0 - 2.0 * y / f64::from(s.height),
    )
}

/// The view-space ray direction (z = −1) through screen position (x, y) in pixels.
fn ray(s: &Scene, x: f64, y: f64) -> DVec3 {
    let (nx, ny) = ndc(s, x, y);
    let t = (s.camera.fov_radians() / 2.0).tan();
    dvec3(nx * t * s.aspect(), ny * t, -1.0)
}

#[test]
fn practica2_basic_properties() {
    let s = scene("practica2.toml");
    let img = draw(&s, 1);
    assert_eq!((img.width, img.height), (640, 480));
    assert_eq!(img.color.len(), 640 * 480);
    assert_eq!(img.surface.len(), 640 * 480);
    // The centre pixel hits the cube; the corners are background (black: black fog).
    assert_eq!(img.surface[img.index(320, 240)].map(|s| s.0), Some(0));
    for (x, y) in [(0, 0), (639, 0), (0, 479), (639, 479)] {
        assert_eq!(img.surface[img.index(x, y)], None);
        assert_eq!(img.pixel(x, y), DVec3::ZERO);
    }
    for c in &img.color {
        assert!(
            c.is_finite() && c.min_element() >= 0.0 && c.max_element() <= 1.0,
            "{c}"
        );
    }
    // Three faces of the rotated cube are visible, and the cube covers a good part of the
    // image.
    let mut faces: Vec<u32> = img.surface.iter().flatten().map(|s| s.1).collect();
    let covered = faces.len();
    faces.sort();
    faces.dedup();
    assert_eq!(faces.len(), 3, "{faces:?}");
    assert!(
        covered > 640 * 480 / 10 && covered < 640 * 480 / 2,
        "{covered}"
    );
    let rgba = img.to_rgba8();
    assert_eq!(rgba.len(), 640 * 480 * 4);
    assert!(rgba.chunks(4).all(|p| p[3] == 255));
}

/// Independent ground truth for the cube: slab intersection in object space.
#[test]
fn practica2_matches_an_analytic_ray_cube_intersection() {
    let s = scene("practica2.toml");
    let img = draw(&s, 1);
    let interior = img.interior_mask();
    let mv = s.model_view_matrix(0);
    let inv = mv.inverse();
    let nm = DMat3::from_mat4(mv).inverse().transpose();
    let lights = s.lights_in_view_space();
    let mat = s.meshes[0].material;
    let mut compared = 0;
    for y in (0..480).step_by(3) {
        for x in (0..640).step_by(3) {
            let d = ray(&s, f64::from(x) + 0.5, f64::from(y) + 0.5);
            let o = (inv * DVec4::new(0.0, 0.0, 0.0, 1.0)).truncate();
            let dd = inv.transform_vector3(d);
            let (mut t0, mut t1, mut axis) = (f64::NEG_INFINITY, f64::INFINITY, 0);
            for a in 0..3 {
                let (ta, tb) = ((-1.0 - o[a]) / dd[a], (1.0 - o[a]) / dd[a]);
                let (lo, hi) = (ta.min(tb), ta.max(tb));
                if lo > t0 {
                    t0 = lo;
                    axis = a;
                }
                t1 = t1.min(hi);
            }
            let hit = t0 <= t1 && t0 > 0.0;
            let i = img.index(x, y);
            if !interior[i] {
                continue;
            }
            assert_eq!(hit, img.surface[i].is_some(), "pixel ({x}, {y})");
            if !hit {
                assert_eq!(img.color[i], DVec3::ZERO);
                continue;
            }
            let mut n_obj = DVec3::ZERO;
            n_obj[axis] = -dd[axis].signum();
            let face = [0, 2, 4][axis] + u32::from(n_obj[axis] < 0.0);
            assert_eq!(img.surface[i], Some((0, face)), "pixel ({x}, {y})");
            let p = t0 * d;
            let n = (nm * n_obj).normalize();
            let c = shade(&mat, s.ambient, &lights, s.fog.as_ref(), p, n);
            assert!(
                (c - img.color[i]).abs().max_element() < 1e-9,
                "pixel ({x}, {y}): {c} vs {}",
                img.color[i]
            );
            compared += 1;
        }
    }
    assert!(compared > 3000, "{compared}");
}

#[test]
fn supersampling_is_close_in_the_interior() {
    let s = scene("practica2.toml");
    let one = draw(&s, 1);
    let two = draw(&s, 2);
    let mask = one.interior_mask();
    let diffs: Vec<f64> = (0..one.color.len())
        .filter(|&i| mask[i])
        .map(|i| (one.color[i] - two.color[i]).abs().max_element())
        .collect();
    assert!(diffs.len() > 200_000);
    let mean = diffs.iter().sum::<f64>() / diffs.len() as f64;
    let small = diffs.iter().filter(|&&d| d < 2.0 / 255.0).count();
    // The spot light's cone edge is a step inside a face: only there may they differ more.
    assert!(mean < 1e-3, "mean {mean}");
    assert!(
        small as f64 > 0.995 * diffs.len() as f64,
        "{small} of {}",
        diffs.len()
    );
    for c in &two.color {
        assert!(c.is_finite() && c.min_element() >= 0.0 && c.max_element() <= 1.0);
    }
}

#[test]
fn tiles_give_the_same_hits_as_testing_every_triangle() {
    for name in ["practica2.toml", "spheres.toml"] {
        let s = scene(name);
        let tracer = Tracer::new(&s);
        for y in (0..s.height).step_by(5) {
            for x in (0..s.width).step_by(5) {
                for (dx, dy) in [(0.5, 0.5), (0.1, 0.9)] {
                    let (sx, sy) = (f64::from(x) + dx, f64::from(y) + dy);
                    assert_eq!(
                        tracer.trace_pixel(sx, sy),
                        tracer.trace_all(sx, sy),
                        "{name} ({sx}, {sy})"
                    );
                }
            }
        }
    }
}

#[test]
fn spheres_scene() {
    let s = scene("spheres.toml");
    let img = draw(&s, 1);
    let fog = s.fog.unwrap();
    // The sphere in the middle, the floor at the bottom, the fog colour at the top.
    assert_eq!(img.surface[img.index(320, 220)], Some((0, 0)));
    assert_eq!(img.surface[img.index(320, 470)], Some((1, 0)));
    assert_eq!(img.surface[img.index(320, 2)], None);
    assert_eq!(img.pixel(320, 2), fog.color);
    for c in &img.color {
        assert!(
            c.is_finite() && c.min_element() >= 0.0 && c.max_element() <= 1.0,
            "{c}"
        );
    }
    // Smooth shading: the interpolated normal at the sphere's hits is close to the true
    // sphere normal (the hit point minus the centre, in view space).
    let tracer = Tracer::new(&s);
    let view = s.view_matrix();
    let centre = (view * DVec4::new(0.0, 0.0, 0.0, 1.0)).truncate();
    for (x, y) in [(320, 220), (250, 200), (380, 280), (300, 140)] {
        let h = tracer
            .trace_pixel(f64::from(x) + 0.5, f64::from(y) + 0.5)
            .unwrap();
        assert_eq!(h.mesh, 0);
        let true_n = (h.position - centre).normalize();
        assert!(h.normal.dot(true_n) > 0.999, "({x}, {y})");
        assert!((h.normal.length() - 1.0).abs() < 1e-12);
    }
}

#[test]
fn progress_counts_every_row() {
    let s = parse_scene(
        "[image]\nwidth = 40\nheight = 30\n[[mesh]]\nshape = \"cube\"\ntranslate = [0, 0, -5]\n\
         [mesh.material]\nkd = [1, 1, 1]\n",
        Path::new("p.toml"),
    )
    .unwrap();
    let seen = Mutex::new(Vec::new());
    let img = render(&s, &ReferenceOptions::default(), &|n| {
        seen.lock().unwrap().push(n)
    });
    let mut seen = seen.into_inner().unwrap();
    seen.sort();
    assert_eq!(seen, (1..=30).collect::<Vec<u32>>());
    assert_eq!(img.color.len(), 40 * 30);
}

fn one_mesh(mesh: &str, camera: &str) -> Scene {
    parse_scene(
        &format!(
            "ambient = [1, 1, 1]\n[image]\nwidth = 64\nheight = 48\n[camera]\n{camera}\n\
             [[mesh]]\n{mesh}\n[mesh.material]\nka = [0.5, 0.5, 0.5]\nkd = [0, 0, 0]\n"
        ),
        Path::new("t.toml"),
    )
    .unwrap()
}

#[test]
fn back_faces_are_culled() {
    // From inside the cube every face points away: nothing is drawn.
    let s = one_mesh("shape = \"cube\"\nscale = [3, 3, 3]", "");
    assert!(draw(&s, 1).surface.iter().all(|s| s.is_none()));
    // A floor seen from below is culled, from above it is drawn.
    let below = one_mesh(
        "shape = \"plane\"\ntranslate = [0, 1, -5]\nscale = [3, 1, 3]",
        "",
    );
    assert!(draw(&below, 1).surface.iter().all(|s| s.is_none()));
    let above = one_mesh(
        "shape = \"plane\"\ntranslate = [0, -1, -5]\nscale = [3, 1, 3]",
        "",
    );
    let img = draw(&above, 1);
    assert_eq!(img.surface[img.index(32, 40)], Some((0, 0)));
    assert_eq!(img.pixel(32, 40), DVec3::splat(0.5));
}

#[test]
fn depth_range_is_near_to_far() {
    // A wall facing the camera closer than near, or beyond far, is not drawn.
    let wall = |z: f64| {
        one_mesh(
            &format!(
                "shape = \"plane\"\nrotate = [90, 0, 0]\ntranslate = [0, 0, {z}]\nscale = [5, 1, 5]"
            ),
            "near = 0.5\nfar = 10",
        )
    };
    for (z, drawn) in [(-0.4, false), (-0.6, true), (-9.9, true), (-10.5, false)] {
        let img = draw(&wall(z), 1);
        assert_eq!(img.surface[img.index(32, 24)].is_some(), drawn, "z = {z}");
    }
}

#[test]
fn a_floor_crossing_the_near_plane() {
    // A huge floor under the camera: its triangles reach behind the eye, so they are tested
    // everywhere. The bottom rows hit it where the ray meets y = −1.
    let s = one_mesh(
        "shape = \"plane\"\nsubdivisions = 2\ntranslate = [0, -1, 0]\nscale = [100, 1, 100]",
        "far = 1000",
    );
    let tracer = Tracer::new(&s);
    let img = draw(&s, 1);
    for y in [30, 40, 47] {
        for x in [0, 20, 63] {
            let (sx, sy) = (f64::from(x) + 0.5, f64::from(y) + 0.5);
            let h = tracer.trace_pixel(sx, sy).expect("the floor");
            let d = ray(&s, sx, sy);
            let t = -1.0 / d.y;
            assert!((h.position - t * d).length() < 1e-9 * t);
            assert_eq!(img.surface[img.index(x, y)], Some((0, 0)));
        }
    }
    assert_eq!(img.surface[img.index(32, 5)], None);
}

#[test]
fn interior_mask_and_quantization() {
    let (w, h) = (5u32, 4u32);
    let mut surface = vec![None; 20];
    // A 3 × 3 block of surface (1, 2) with its corner at (1, 1): only its centre (2, 2) is
    // interior among its pixels; background pixels next to it are not.
    for y in 1..4 {
        for x in 1..4 {
            surface[y * 5 + x] = Some((1, 2));
        }
    }
    let img = ReferenceImage {
        width: w,
        height: h,
        color: vec![DVec3::new(0.5, 1.0 / 255.0 * 0.49, 2.0); 20],
        surface,
    };
    let mask = img.interior_mask();
    let interior: Vec<usize> = (0..20).filter(|&i| mask[i]).collect();
    assert_eq!(interior, vec![2 * 5 + 2]);
    let rgba = img.to_rgba8();
    assert_eq!(&rgba[..4], &[128, 0, 255, 255]);
}

#[test]
fn supersample_zero_is_one() {
    let s = one_mesh("shape = \"cube\"\ntranslate = [0, 0, -5]", "");
    assert_eq!(draw(&s, 0), draw(&s, 1));
}
