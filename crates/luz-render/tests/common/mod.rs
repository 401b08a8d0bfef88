//! Helpers shared by the integration tests: the one device they all use, one device per
//! backend, the repository's scenes, and where pictures of failures go; [`sampling`]: a
//! fragment shader's textures and samplers bound and drawn.

pub mod sampling;

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use luz_render::{Backend, Gpu};
use luz_scene::Scene;
pub use luz_test_support::root;

/// The device all tests of a binary share. These tests need an adapter; CI has lavapipe.
/// Without one they fail with the message that says what to install: they are never skipped.
pub fn gpu() -> &'static Gpu {
    static GPU: OnceLock<Gpu> = OnceLock::new();
    GPU.get_or_init(|| match Gpu::new(None) {
        Ok(gpu) => {
            eprintln!("adapter: {}", gpu.adapter());
            gpu
        }
        Err(e) => panic!("{e}"),
    })
}

/// The devices of [`Backend::ALL`] on this machine, opened once for the whole binary, and why
/// each of the others has none.
struct Devices {
    gpus: Vec<(Backend, Gpu)>,
    missing: Vec<(Backend, String)>,
}

fn devices() -> &'static Devices {
    static DEVICES: OnceLock<Devices> = OnceLock::new();
    DEVICES.get_or_init(|| {
        let ci = std::env::var("CI").is_ok_and(|v| v == "true");
        let (mut gpus, mut missing) = (Vec::new(), Vec::new());
        for backend in Backend::ALL {
            match Gpu::on_backend(backend) {
                Ok(gpu) => {
                    eprintln!("{backend}: {}", gpu.adapter());
                    gpus.push((backend, gpu));
                }
                Err(e) if ci => panic!("CI renders on every backend, and {backend} has none: {e}"),
                Err(e) => {
                    eprintln!("skipped {backend} (this machine lacks it): {e}");
                    missing.push((backend, e.to_string()));
                }
            }
        }
        assert!(!gpus.is_empty(), "no backend has an adapter");
        Devices { gpus, missing }
    })
}

/// One device per backend the machine has. A backend the machine lacks is skipped with a
/// message, except under CI (`CI=true`), where every backend must be there (`.ci/run` installs
/// them).
pub fn gpus() -> &'static [(Backend, Gpu)] {
    &devices().gpus
}

/// The device of every backend in [`Backend::ALL`], from [`gpus`], for the tests that must run
/// on each: they fail, even outside CI, when one is missing.
pub fn every_backend() -> impl Iterator<Item = (Backend, &'static Gpu)> {
    let devices = devices();
    if let Some((backend, why)) = devices.missing.first() {
        panic!("this test runs on every backend, and {backend} has no device: {why}");
    }
    devices.gpus.iter().map(|(b, g)| (*b, g))
}

/// `scenes/<name>.toml`.
pub fn scene(name: &str) -> Scene {
    let path = root().join("scenes").join(format!("{name}.toml"));
    luz_scene::load_scene(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// A scene from TOML text.
pub fn parse(text: &str, name: &str) -> Scene {
    luz_scene::parse_scene(text, Path::new(name)).unwrap_or_else(|e| panic!("{e}"))
}

/// The least fraction of interior pixels of a GPU render that must be identical to the f64
/// reference after quantization.
pub const MIN_IDENTICAL: f64 = 0.999;
/// The largest difference of any channel of an interior pixel from the reference.
pub const MAX_DIFFERENCE: u8 = 1;

/// An 8-bit GPU render against the f64 reference at the pixel centres, over the interior
/// (`ReferenceImage::interior_mask`: no edge in a pixel's 3×3 neighbourhood): the statistics,
/// and whether they meet [`MIN_IDENTICAL`] and [`MAX_DIFFERENCE`]; when they do not, the
/// `-actual`/`-expected`/`-difference` pictures are written (named `name`) and listed.
pub fn against_reference(
    name: &str,
    actual: &[u8],
    reference: &luz_reference::ReferenceImage,
) -> (luz_compare::PixelStats, Result<(), String>) {
    let (w, h) = (reference.width, reference.height);
    let expected = reference.to_rgba8();
    let mask = reference.interior_mask();
    let stats = luz_compare::compare_rgba8(actual, &expected, Some(&mask), w, h);
    if stats.meets(MIN_IDENTICAL, MAX_DIFFERENCE) {
        return (stats, Ok(()));
    }
    let written =
        luz_compare::write_comparison(&output_dir(), name, actual, &expected, Some(&mask), w, h);
    (stats, Err(format!("pictures: {written:?}")))
}

/// Where pictures of failed comparisons go.
pub fn output_dir() -> PathBuf {
    luz_compare::test_output_dir()
}

/// A scene with three shapes, directional and point lights, no fog (another permutation, a
/// black background, a coarse sphere whose facets show in the highlights).
pub const SHAPES: &str = r#"
ambient = [0.15, 0.15, 0.15]
[image]
width = 320
height = 240
[camera]
eye = [0, 2, 6]
target = [0, 0, 0]
fov = 40
[[mesh]]
shape = "cube"
translate = [-1.6, 0, 0]
rotate = [0, 35, 0]
scale = [0.7, 0.7, 0.7]
[mesh.material]
ka = [0.6, 0.2, 0.2]
kd = [0.7, 0.25, 0.2]
ks = [0.6, 0.6, 0.6]
shininess = 16
[[mesh]]
shape = "sphere"
segments = 12
rings = 6
translate = [1.4, 0, 0]
scale = [0.9, 0.9, 0.9]
[mesh.material]
ka = [0.2, 0.5, 0.3]
kd = [0.25, 0.6, 0.35]
ks = [0.8, 0.8, 0.8]
shininess = 48
[[mesh]]
shape = "plane"
subdivisions = 4
translate = [0, -0.8, 0]
scale = [4, 1, 3]
[mesh.material]
ka = [0.3, 0.3, 0.35]
kd = [0.4, 0.4, 0.45]
ks = [0.2, 0.2, 0.2]
shininess = 0
[[directional_light]]
direction = [-0.4, -1, -0.5]
intensity = [0.5, 0.5, 0.45]
[[directional_light]]
direction = [1, -0.3, -0.2]
intensity = [0.2, 0.25, 0.35]
[[point_light]]
position = [0, 2.5, 2]
intensity = [0.9, 0.9, 0.9]
attenuation = [1, 0.05, 0.05]
"#;

/// The [`SHAPES`] scene.
pub fn shapes() -> Scene {
    parse(SHAPES, "shapes.toml")
}

/// Renders `scene` with the shaders `shaders` makes for it (the uber-shader, the
/// override-specialized shader) and holds the image within 1 LSB of the specialized shader's.
pub fn matches_specialized(
    name: &str,
    scene: &Scene,
    shaders: impl FnOnce(&luz_render::CheckedScene<'_>) -> luz_render::Shaders,
) {
    use luz_render::{ColorFormat, check_scene, render_scene, render_scene_with};
    let gpu = gpu();
    let format = ColorFormat::Rgba8Unorm;
    let specialized = render_scene(gpu, scene, format).unwrap_or_else(|e| panic!("{name}: {e}"));
    let checked = check_scene(gpu, scene).unwrap();
    let made = shaders(&checked);
    let what = made.specialization.name();
    let other =
        render_scene_with(gpu, &checked, format, made).unwrap_or_else(|e| panic!("{name}: {e}"));
    let (a, b) = (
        specialized.image.as_rgba8().unwrap(),
        other.image.as_rgba8().unwrap(),
    );
    let stats = luz_compare::compare_rgba8(b, a, None, scene.width, scene.height);
    eprintln!("{name}: {what} against specialized: {stats}");
    assert!(stats.max_difference <= 1, "{name}: {what}: {stats}");
}
