//! The scene files of the repository, defaults, matrices and lights in view space.

use glam::{DMat3, DMat4, DVec3, DVec4, dvec3};
use luz_scene::{
    DirectionalLight, LightConfig, LightKind, PointLight, Shape, SpotLight, ViewDirectionalLight,
    ViewLight, ViewLights, ViewPointLight, ViewSpotLight, load_scene, parse_scene,
};
use std::path::{Path, PathBuf};

fn scenes_dir() -> PathBuf {
    luz_test_support::path("scenes")
}

fn assert_mat_eq(a: DMat4, b: DMat4, tol: f64) {
    let (a, b) = (a.to_cols_array(), b.to_cols_array());
    for i in 0..16 {
        assert!((a[i] - b[i]).abs() <= tol, "{a:?}\n!=\n{b:?}");
    }
}

fn assert_vec_eq(a: DVec3, b: DVec3, tol: f64) {
    assert!((a - b).abs().max_element() <= tol, "{a} != {b}");
}

#[test]
fn practica2_is_the_spec_default_scene() {
    let s = load_scene(scenes_dir().join("practica2.toml")).unwrap();
    assert_eq!((s.width, s.height), (640, 480));
    assert_eq!(s.ambient, dvec3(0.2, 0.2, 0.2));

    let c = &s.camera;
    assert_eq!(c.eye, DVec3::ZERO);
    assert_eq!(c.target, dvec3(0.0, 0.0, -1.0));
    assert_eq!(c.up, DVec3::Y);
    assert_eq!((c.fov, c.near, c.far), (45.0, 0.1, 100.0));
    assert_mat_eq(s.view_matrix(), DMat4::IDENTITY, 0.0);

    assert_eq!(s.meshes.len(), 1);
    let m = &s.meshes[0];
    assert_eq!(m.shape, Shape::Cube);
    assert_eq!(m.material.ka, dvec3(0.8, 0.4, 0.2));
    assert_eq!(m.material.kd, dvec3(0.8, 0.4, 0.2));
    assert_eq!(m.material.ks, dvec3(0.5, 0.5, 0.5));
    assert_eq!(m.material.shininess, 32.0);
    let expected = DMat4::from_translation(dvec3(0.0, 0.0, -6.0))
        * DMat4::from_rotation_y((-30f64).to_radians())
        * DMat4::from_rotation_x(20f64.to_radians());
    assert_mat_eq(s.model_matrix(0), expected, 1e-15);
    assert_mat_eq(s.model_view_matrix(0), expected, 1e-15);

    let point_lights: Vec<&PointLight> = s.lights_of().collect();
    let directional_lights: Vec<&DirectionalLight> = s.lights_of().collect();
    let spot_lights: Vec<&SpotLight> = s.lights_of().collect();
    assert_eq!(point_lights.len(), 2);
    assert_eq!(point_lights[0].position, dvec3(0.0, 0.0, 1.0));
    assert_eq!(point_lights[1].position, dvec3(3.0, 0.0, -6.0));
    for l in &point_lights {
        assert_eq!(l.intensity, DVec3::ONE);
        assert_eq!(l.attenuation, dvec3(1.0, 0.0, 0.2));
    }
    assert_eq!(directional_lights.len(), 1);
    assert_vec_eq(
        directional_lights[0].direction,
        dvec3(-1.0, -1.0, -1.0) / 3f64.sqrt(),
        1e-15,
    );
    assert_eq!(directional_lights[0].intensity, dvec3(0.3, 0.3, 0.3));
    assert_eq!(spot_lights.len(), 1);
    let sp = &spot_lights[0];
    assert_eq!(sp.position, dvec3(0.0, 4.0, -6.0));
    assert_eq!(sp.direction, dvec3(0.0, -1.0, 0.0));
    assert_eq!(sp.half_angle, 20.0);
    assert_eq!(sp.intensity, DVec3::ONE);
    assert_eq!(sp.attenuation, dvec3(1.0, 0.0, 0.2));
    let fog = s.fog.unwrap();
    assert_eq!((fog.density, fog.color), (0.1, DVec3::ZERO));

    assert_eq!(
        s.light_config(),
        LightConfig::none()
            .with(LightKind::Point, 2)
            .with(LightKind::Directional, 1)
            .with(LightKind::Spot, 1)
            .with_fog(true)
    );

    // View = identity: the lights in view space are the world-space ones.
    let v = s.lights_in_view_space();
    assert_eq!(points(&v)[1].position, dvec3(3.0, 0.0, -6.0));
    assert_vec_eq(
        directionals(&v)[0].direction,
        dvec3(-1.0, -1.0, -1.0) / 3f64.sqrt(),
        1e-15,
    );
    assert_eq!(spots(&v)[0].position, dvec3(0.0, 4.0, -6.0));
    assert!((spots(&v)[0].cos_cutoff - 20f64.to_radians().cos()).abs() < 1e-15);
}

#[test]
fn practica2_projection_is_webgpu_perspective() {
    let s = load_scene(scenes_dir().join("practica2.toml")).unwrap();
    let p = s.projection();
    let f = 1.0 / (22.5f64.to_radians().tan());
    let ndc = |v: DVec3| {
        let c = p * DVec4::from((v, 1.0));
        c.truncate() / c.w
    };
    // near -> depth 0, far -> depth 1, y up, aspect 4:3.
    assert!(ndc(dvec3(0.0, 0.0, -0.1)).z.abs() < 1e-12);
    assert!((ndc(dvec3(0.0, 0.0, -100.0)).z - 1.0).abs() < 1e-12);
    let q = ndc(dvec3(1.0, 1.0, -10.0));
    assert!((q.y - f / 10.0).abs() < 1e-12);
    assert!((q.x - f / 10.0 / (640.0 / 480.0)).abs() < 1e-12);
}

#[test]
fn spheres_scene_parses() {
    let s = load_scene(scenes_dir().join("spheres.toml")).unwrap();
    assert_eq!((s.width, s.height), (640, 480));
    assert_eq!(
        s.meshes[0].shape,
        Shape::Sphere {
            segments: 64,
            rings: 32
        }
    );
    assert_eq!(s.meshes[1].shape, Shape::Plane { subdivisions: 16 });
    let c = s.light_config();
    assert!(
        c.count(LightKind::Point) >= 2
            && c.count(LightKind::Directional) >= 1
            && c.count(LightKind::Spot) >= 1
            && c.fog
    );
}

#[test]
fn every_scene_in_the_repository_parses() {
    let mut n = 0;
    for e in std::fs::read_dir(scenes_dir()).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "toml") {
            load_scene(&p).unwrap_or_else(|e| panic!("{e}"));
            n += 1;
        }
    }
    assert!(n >= 2);
}

#[test]
fn defaults() {
    let s = parse_scene(
        "[[mesh]]\nshape = \"sphere\"\n[mesh.material]\nkd = [1, 1, 1]\n\
         [[point_light]]\nposition = [0, 0, 0]\n\
         [[spot_light]]\nposition = [0, 0, 0]\ndirection = [0, 0, -2]\nhalf_angle = 90\n\
         [[directional_light]]\ndirection = [0, 0, -5]\n\
         [fog]\ndensity = 0\n",
        Path::new("d.toml"),
    )
    .unwrap();
    assert_eq!((s.width, s.height), (640, 480));
    assert_eq!(s.ambient, DVec3::ZERO);
    assert_eq!(s.camera, luz_scene::Camera::default());
    let m = &s.meshes[0];
    assert_eq!(
        m.shape,
        Shape::Sphere {
            segments: 64,
            rings: 32
        }
    );
    assert_eq!(
        (m.translate, m.rotate, m.scale),
        (DVec3::ZERO, DVec3::ZERO, DVec3::ONE)
    );
    assert_eq!(m.material.ka, DVec3::ZERO);
    assert_eq!(m.material.ks, DVec3::ZERO);
    assert_eq!(m.material.shininess, 32.0);
    let point_lights: Vec<&PointLight> = s.lights_of().collect();
    let directional_lights: Vec<&DirectionalLight> = s.lights_of().collect();
    let spot_lights: Vec<&SpotLight> = s.lights_of().collect();
    assert_eq!(point_lights[0].intensity, DVec3::ONE);
    assert_eq!(point_lights[0].attenuation, dvec3(1.0, 0.0, 0.0));
    assert_eq!(spot_lights[0].attenuation, dvec3(1.0, 0.0, 0.0));
    assert_eq!(spot_lights[0].direction, dvec3(0.0, 0.0, -1.0));
    assert_eq!(directional_lights[0].direction, dvec3(0.0, 0.0, -1.0));
    assert_eq!(s.fog.unwrap().color, DVec3::ZERO);
    let p = parse_scene(
        "[[mesh]]\nshape = \"plane\"\n[mesh.material]\nkd = [1, 1, 1]\n",
        Path::new("d.toml"),
    )
    .unwrap();
    assert_eq!(p.meshes[0].shape, Shape::Plane { subdivisions: 16 });
    assert_eq!(p.light_config(), LightConfig::none());
}

#[test]
fn integers_are_accepted_for_floats() {
    let s = parse_scene(
        "ambient = [0, 1, 0.5]\n[camera]\nfov = 60\nnear = 1\nfar = 10\n",
        Path::new("i.toml"),
    )
    .unwrap();
    assert_eq!(s.ambient, dvec3(0.0, 1.0, 0.5));
    assert_eq!(
        (s.camera.fov, s.camera.near, s.camera.far),
        (60.0, 1.0, 10.0)
    );
}

#[test]
fn model_matrix_order_is_t_rz_ry_rx_s() {
    let s = parse_scene(
        "[[mesh]]\nshape = \"cube\"\ntranslate = [1, 2, 3]\nrotate = [10, 20, 30]\n\
         scale = [2, 3, 4]\n[mesh.material]\nkd = [1, 1, 1]\n",
        Path::new("m.toml"),
    )
    .unwrap();
    let expected = DMat4::from_translation(dvec3(1.0, 2.0, 3.0))
        * DMat4::from_rotation_z(30f64.to_radians())
        * DMat4::from_rotation_y(20f64.to_radians())
        * DMat4::from_rotation_x(10f64.to_radians())
        * DMat4::from_scale(dvec3(2.0, 3.0, 4.0));
    assert_mat_eq(s.model_matrix(0), expected, 1e-15);
    let nm = s.normal_matrix(0);
    let upper = DMat3::from_mat4(expected);
    // The normal matrix keeps normals perpendicular to transformed tangents.
    let (t, n) = (dvec3(1.0, -1.0, 0.0), dvec3(1.0, 1.0, 0.0));
    assert!((upper * t).dot(nm * n).abs() < 1e-12);
}

#[test]
fn lights_in_view_space_with_a_moved_camera() {
    let s = parse_scene(
        "[camera]\neye = [0, 0, 5]\ntarget = [0, 0, 0]\nup = [0, 2, 0]\n\
         [[point_light]]\nposition = [1, 2, 3]\n\
         [[directional_light]]\ndirection = [0, 0, -3]\n\
         [[spot_light]]\nposition = [0, 0, 0]\ndirection = [1, 0, 0]\nhalf_angle = 60\n",
        Path::new("v.toml"),
    )
    .unwrap();
    let v = s.lights_in_view_space();
    assert_vec_eq(points(&v)[0].position, dvec3(1.0, 2.0, -2.0), 1e-12);
    assert_vec_eq(directionals(&v)[0].direction, dvec3(0.0, 0.0, -1.0), 1e-12);
    assert_vec_eq(spots(&v)[0].position, dvec3(0.0, 0.0, -5.0), 1e-12);
    assert_vec_eq(spots(&v)[0].direction, dvec3(1.0, 0.0, 0.0), 1e-12);
    assert!((spots(&v)[0].cos_cutoff - 0.5).abs() < 1e-12);
}

#[test]
fn the_example_in_docs_scenes_md_parses() {
    let doc_path = luz_test_support::path("docs/scenes.md");
    let doc = std::fs::read_to_string(&doc_path).unwrap();
    let start = doc.find("```toml\n").expect("a toml example") + "```toml\n".len();
    let end = start + doc[start..].find("```").unwrap();
    let s = parse_scene(&doc[start..end], &doc_path).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.meshes.len(), 2);
    assert_eq!(
        s.light_config(),
        LightConfig::none()
            .with(LightKind::Point, 1)
            .with(LightKind::Directional, 1)
            .with(LightKind::Spot, 1)
            .with_fog(true)
    );
}

fn points(v: &ViewLights) -> Vec<ViewPointLight> {
    v.iter()
        .filter_map(|l| match l {
            ViewLight::Point(p) => Some(*p),
            _ => None,
        })
        .collect()
}

fn directionals(v: &ViewLights) -> Vec<ViewDirectionalLight> {
    v.iter()
        .filter_map(|l| match l {
            ViewLight::Directional(d) => Some(*d),
            _ => None,
        })
        .collect()
}

fn spots(v: &ViewLights) -> Vec<ViewSpotLight> {
    v.iter()
        .filter_map(|l| match l {
            ViewLight::Spot(s) => Some(*s),
            _ => None,
        })
        .collect()
}

#[test]
fn the_normal_matrix_is_rescaled_into_f32s_range_whatever_the_scale() {
    // The inverse transpose of a uniform scale s is 1/s: 1e18 and 1e-20 would give entries
    // whose squares leave f32 (normalize overflows or flushes to 0). Rescaled so that the
    // largest entry is 1, the directions are the same.
    for s in ["1e-20", "1e18", "1"] {
        let text = format!(
            "[[mesh]]\nshape = \"cube\"\nrotate = [10, 20, 30]\nscale = [{s}, {s}, {s}]\n\
             [mesh.material]\nkd = [1, 1, 1]\n"
        );
        let scene = parse_scene(&text, Path::new("n.toml")).unwrap();
        let nm = scene.normal_matrix(0);
        let largest = nm.abs().to_cols_array().into_iter().fold(0.0, f64::max);
        assert!((largest - 1.0).abs() < 1e-12, "{s}: {nm}");
        let exact = DMat3::from_mat4(scene.model_view_matrix(0))
            .inverse()
            .transpose();
        for n in [dvec3(1.0, 0.0, 0.0), dvec3(0.3, -0.5, 0.8)] {
            let (a, b) = ((nm * n).normalize(), (exact * n).normalize());
            assert!((a - b).length() < 1e-12, "{s}: {a} vs {b}");
        }
    }
}
