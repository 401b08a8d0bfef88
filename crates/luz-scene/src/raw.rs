//! The scene file as TOML gives it (with byte spans), and its validation into a [`Scene`].

use crate::error::{SceneError, SceneErrorKind};
use crate::lights::{self, Light};
use crate::mesh::{
    DEFAULT_RINGS, DEFAULT_SEGMENTS, DEFAULT_SUBDIVISIONS, RINGS_RANGE, SEGMENTS_RANGE,
    SUBDIVISIONS_RANGE, Shape,
};
use crate::scene::{Camera, Fog, Material, Mesh, RenderSettings, Scene, Spans};
use crate::toml_error::toml_error;
use crate::value::{Checker, RawVector, SceneResult};
use crate::{defaults, f32_limits, mesh_budget};
use glam::DVec3;
use luz_model::LightKind;
use serde::Deserialize;
use std::ops::Range;
use std::path::Path;
use toml::Spanned;

/// `RawScene`, with one `[[key]]` field per light kind of [`lights::light_tables`] (the scene
/// definition of the kinds), and the conversion of all the lights.
macro_rules! raw_scene {
    ($($key:ident: $raw:ty => $kind:expr,)*) => {
        #[derive(Deserialize)]
        #[serde(deny_unknown_fields)]
        struct RawScene {
            ambient: Option<RawVector>,
            image: Option<Spanned<RawImage>>,
            camera: Option<Spanned<RawCamera>>,
            #[serde(default)]
            mesh: Vec<Spanned<RawMesh>>,
            $(
                #[serde(default)]
                $key: Vec<Spanned<$raw>>,
            )*
            fog: Option<Spanned<RawFog>>,
            render: Option<Spanned<RawRender>>,
        }

        impl RawScene {
            /// Every light, kind by kind, with the span of its table.
            fn lights(&self, check: &Checker<'_>) -> SceneResult<Vec<(Light, Range<usize>)>> {
                let mut out = Vec::new();
                $(lights::convert_all(check, $kind, &self.$key, &mut out)?;)*
                Ok(out)
            }
        }

        /// The TOML key of each kind, as `RawScene` spells it.
        #[cfg(test)]
        const RAW_LIGHT_KEYS: &[(&str, LightKind)] = &[$((stringify!($key), $kind)),*];
    };
}
lights::light_tables!(raw_scene);

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawImage {
    width: Option<Spanned<u32>>,
    height: Option<Spanned<u32>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCamera {
    eye: Option<RawVector>,
    target: Option<RawVector>,
    up: Option<RawVector>,
    fov: Option<Spanned<f64>>,
    near: Option<Spanned<f64>>,
    far: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMesh {
    shape: Spanned<String>,
    segments: Option<Spanned<u32>>,
    rings: Option<Spanned<u32>>,
    subdivisions: Option<Spanned<u32>>,
    translate: Option<RawVector>,
    rotate: Option<RawVector>,
    scale: Option<RawVector>,
    material: Spanned<RawMaterial>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMaterial {
    ka: Option<RawVector>,
    kd: RawVector,
    ks: Option<RawVector>,
    shininess: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFog {
    density: Spanned<f64>,
    color: Option<RawVector>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRender {
    tier: Option<Spanned<String>>,
    approximation: Option<Spanned<String>>,
    supersample: Option<Spanned<u32>>,
}

/// Parses and validates a scene (see [`crate::parse_scene`]).
pub(crate) fn parse(text: &str, path: &Path) -> Result<Scene, SceneError> {
    // A first pass for the syntax alone, so that syntax errors and format errors can be told
    // apart.
    if let Err(e) = text.parse::<toml::Table>() {
        return Err(toml_error(&e, text, path, SceneErrorKind::Syntax));
    }
    let raw: RawScene =
        toml::from_str(text).map_err(|e| toml_error(&e, text, path, SceneErrorKind::Format))?;
    let check = Checker { path, src: text };
    convert(&check, raw)
}

fn convert(check: &Checker<'_>, raw: RawScene) -> SceneResult<Scene> {
    let ambient = check.vec3_or(&raw.ambient, "ambient", DVec3::ZERO)?;

    // Image.
    let mut spans = Spans::default();
    let (width, height) = match &raw.image {
        None => (defaults::WIDTH, defaults::HEIGHT),
        Some(img) => {
            let i = img.get_ref();
            spans.width = i.width.as_ref().map_or(img.span(), |w| w.span());
            spans.height = i.height.as_ref().map_or(img.span(), |h| h.span());
            (
                check.dimension(&i.width, "image.width", defaults::WIDTH)?,
                check.dimension(&i.height, "image.height", defaults::HEIGHT)?,
            )
        }
    };

    // Camera.
    let camera = match &raw.camera {
        None => Camera::default(),
        Some(c) => camera(check, c.get_ref())?,
    };

    check_pixel_size(check, &raw, camera.fov, height)?;

    // Meshes, within the budget of `mesh_budget`.
    let mut meshes = Vec::with_capacity(raw.mesh.len().min(mesh_budget::MAX_MESHES));
    let mut triangles = 0;
    for (i, m) in raw.mesh.iter().enumerate() {
        let f = format!("mesh[{i}]");
        if let Some(why) = mesh_budget::too_many(i) {
            return Err(check.invalid(m.span(), &f, why));
        }
        let mesh = mesh(check, m.get_ref(), &f)?;
        if let Some(why) = mesh_budget::over_budget(i, mesh.shape, triangles) {
            let (span, field) = sizing_field(m, &f);
            return Err(check.invalid(span, &field, why));
        }
        triangles += mesh.shape.triangle_count();
        meshes.push(mesh);
    }

    // Lights, kind by kind (the order of the table of kinds).
    let lights = raw.lights(check)?;
    let (lights, light_spans): (Vec<_>, Vec<_>) = lights.into_iter().unzip();
    spans.lights = light_spans;

    // Fog.
    let fog = match &raw.fog {
        None => None,
        Some(f) => {
            let r = f.get_ref();
            let density = check.number(&r.density, "fog.density")?;
            if density < 0.0 {
                return Err(check.invalid(r.density.span(), "fog.density", "must be ≥ 0"));
            }
            Some(Fog {
                density,
                color: check.vec3_or(&r.color, "fog.color", DVec3::ZERO)?,
            })
        }
    };

    let render = match &raw.render {
        None => RenderSettings::default(),
        Some(r) => render_settings(check, r.get_ref())?,
    };

    Ok(Scene {
        path: check.path.to_path_buf(),
        source: check.src.to_string(),
        width,
        height,
        camera,
        ambient,
        meshes,
        lights,
        fog,
        render,
        spans,
    })
}

/// The `[render]` table: the quality tier and the reference's supersampling.
fn render_settings(check: &Checker<'_>, r: &RawRender) -> SceneResult<RenderSettings> {
    let d = RenderSettings::default();
    let tier = match &r.tier {
        None => d.tier,
        Some(t) => t.get_ref().parse().map_err(|e: luz_model::UnknownTier| {
            check.invalid(t.span(), "render.tier", e.to_string())
        })?,
    };
    let supersample = match &r.supersample {
        None => d.supersample,
        Some(n) => {
            let v = *n.get_ref();
            if !defaults::SUPERSAMPLE_RANGE.contains(&v) {
                return Err(check.invalid(
                    n.span(),
                    "render.supersample",
                    format!(
                        "must be between {} and {} (samples a side of each pixel of the reference tier)",
                        defaults::SUPERSAMPLE_RANGE.start(),
                        defaults::SUPERSAMPLE_RANGE.end()
                    ),
                ));
            }
            v
        }
    };
    let approximation = match &r.approximation {
        None => None,
        Some(a) => Some(
            a.get_ref()
                .parse()
                .map_err(|e: String| check.invalid(a.span(), "render.approximation", e))?,
        ),
    };
    Ok(RenderSettings {
        tier,
        approximation,
        supersample,
    })
}

fn camera(check: &Checker<'_>, c: &RawCamera) -> SceneResult<Camera> {
    let d = Camera::default();
    let eye = check.point_or(&c.eye, "camera.eye", d.eye)?;
    let target = check.point_or(&c.target, "camera.target", d.target)?;
    let up = check.vec3_or(&c.up, "camera.up", d.up)?;
    let fov = check.number_or(&c.fov, "camera.fov", d.fov)?;
    let near = check.number_or(&c.near, "camera.near", d.near)?;
    let far = check.number_or(&c.far, "camera.far", d.far)?;
    check_frustum(check, c, fov, near, far)?;
    check_orientation(check, c, eye, target, up)?;
    check_depth_precision(check, c, near, far)?;
    Ok(Camera {
        eye,
        target,
        up,
        fov,
        near,
        far,
    })
}

/// The field of view within (0, 180) degrees, near > 0, far > near.
fn check_frustum(
    check: &Checker<'_>,
    c: &RawCamera,
    fov: f64,
    near: f64,
    far: f64,
) -> SceneResult<()> {
    if let Some(f) = &c.fov
        && !(fov > 0.0 && fov < 180.0)
    {
        return Err(check.invalid(
            f.span(),
            "camera.fov",
            "the vertical field of view must be within (0, 180) degrees",
        ));
    }
    if let Some(n) = &c.near
        && near <= 0.0
    {
        return Err(check.invalid(n.span(), "camera.near", "must be > 0"));
    }
    if far <= near {
        // Name the field that is written in the file (the other may be its default).
        return Err(match (&c.far, &c.near) {
            (Some(f), _) => check.invalid(
                f.span(),
                "camera.far",
                format!("far must be greater than near ({near})"),
            ),
            (None, Some(n)) => check.invalid(
                n.span(),
                "camera.near",
                format!("near must be less than far (the default far, {far})"),
            ),
            (None, None) => check.invalid(0..0, "camera.far", "far must be greater than near"),
        });
    }
    Ok(())
}

/// far/near within what the f32 depth buffer resolves ([`f32_limits::depth_range`]), named
/// at the field written in the file (near first: it is the one that is usually too small).
fn check_depth_precision(
    check: &Checker<'_>,
    c: &RawCamera,
    near: f64,
    far: f64,
) -> SceneResult<()> {
    let Some(why) = f32_limits::depth_range(near, far) else {
        return Ok(());
    };
    // When both are written, the one farther from its default (in orders of magnitude).
    let off = |x: f64, default: f64| (x / default).log10().abs();
    let (span, field) = match (&c.near, &c.far) {
        (Some(_), Some(f)) if off(far, defaults::FAR) > off(near, defaults::NEAR) => {
            (f.span(), "camera.far")
        }
        (Some(n), _) => (n.span(), "camera.near"),
        (None, Some(f)) => (f.span(), "camera.far"),
        (None, None) => (0..0, "camera.near"),
    };
    Err(check.invalid(span, field, why))
}

/// The field of view against the image's height ([`f32_limits::pixel_size`]), at `camera.fov`
/// (or `image.height` when the field of view is the default).
fn check_pixel_size(check: &Checker<'_>, raw: &RawScene, fov: f64, height: u32) -> SceneResult<()> {
    let Some(why) = f32_limits::pixel_size(fov, height) else {
        return Ok(());
    };
    let fov_span = raw
        .camera
        .as_ref()
        .and_then(|c| c.get_ref().fov.as_ref().map(|f| f.span()));
    let height_span = raw
        .image
        .as_ref()
        .and_then(|i| i.get_ref().height.as_ref().map(|h| h.span()));
    Err(match (fov_span, height_span) {
        (Some(span), _) => check.invalid(span, "camera.fov", why),
        (None, span) => check.invalid(span.unwrap_or(0..0), "image.height", why),
    })
}

/// A non-zero up vector and view direction, not parallel to each other.
fn check_orientation(
    check: &Checker<'_>,
    c: &RawCamera,
    eye: DVec3,
    target: DVec3,
    up: DVec3,
) -> SceneResult<()> {
    // A field's span, or none when it was left at its default.
    let span_of = |v: &Option<RawVector>| v.as_ref().map(|v| v.span());
    if up.normalize_or_zero() == DVec3::ZERO {
        return Err(check.invalid(
            span_of(&c.up).unwrap_or(0..0),
            "camera.up",
            "the up vector must have a non-zero length",
        ));
    }
    let forward = target - eye;
    if forward.normalize_or_zero() == DVec3::ZERO {
        let why = "(the view direction target − eye has zero length)";
        return Err(match (span_of(&c.target), span_of(&c.eye)) {
            (Some(span), _) => check.invalid(
                span,
                "camera.target",
                format!(
                    "the target must differ from the eye [{}, {}, {}] {why}",
                    eye.x, eye.y, eye.z
                ),
            ),
            (None, span) => check.invalid(
                span.unwrap_or(0..0),
                "camera.eye",
                format!(
                    "the eye must differ from the target (the default target [{}, {}, {}]) {why}",
                    target.x, target.y, target.z
                ),
            ),
        });
    }
    let sin = forward.normalize().cross(up.normalize()).length();
    if sin < 1e-6 {
        let span = span_of(&c.up)
            .or(span_of(&c.target))
            .or(span_of(&c.eye))
            .unwrap_or(0..0);
        return Err(check.invalid(
            span,
            "camera.up",
            format!(
                "the up vector is parallel to the view direction target − eye = [{}, {}, {}]: \
                 the camera's roll is undefined",
                forward.x, forward.y, forward.z
            ),
        ));
    }
    Ok(())
}

/// The field that sizes a mesh, for an error about its size: `segments` (or `rings`) of a
/// sphere, `subdivisions` of a plane, as written; else (a cube, or a mesh of the default
/// size) its `shape`.
fn sizing_field(m: &Spanned<RawMesh>, f: &str) -> (Range<usize>, String) {
    let r = m.get_ref();
    let written = [
        ("segments", &r.segments),
        ("rings", &r.rings),
        ("subdivisions", &r.subdivisions),
    ];
    match written
        .into_iter()
        .find_map(|(k, v)| Some((k, v.as_ref()?)))
    {
        Some((key, v)) => (v.span(), format!("{f}.{key}")),
        None => (r.shape.span(), format!("{f}.shape")),
    }
}

fn mesh(check: &Checker<'_>, m: &RawMesh, f: &str) -> SceneResult<Mesh> {
    let name = m.shape.get_ref().as_str();
    let only_for = |v: &Option<Spanned<u32>>, key: &str, shape: &str| -> SceneResult<()> {
        match v {
            Some(v) if name != shape => Err(check.invalid(
                v.span(),
                &format!("{f}.{key}"),
                format!("`{key}` only applies to shape = \"{shape}\" (this mesh is a \"{name}\")"),
            )),
            _ => Ok(()),
        }
    };
    let shape = match name {
        "cube" => Shape::Cube,
        "sphere" => Shape::Sphere {
            segments: check.count(
                &m.segments,
                &format!("{f}.segments"),
                DEFAULT_SEGMENTS,
                SEGMENTS_RANGE,
            )?,
            rings: check.count(&m.rings, &format!("{f}.rings"), DEFAULT_RINGS, RINGS_RANGE)?,
        },
        "plane" => Shape::Plane {
            subdivisions: check.count(
                &m.subdivisions,
                &format!("{f}.subdivisions"),
                DEFAULT_SUBDIVISIONS,
                SUBDIVISIONS_RANGE,
            )?,
        },
        other => {
            return Err(check.invalid(
                m.shape.span(),
                &format!("{f}.shape"),
                format!("unknown shape \"{other}\": expected \"cube\", \"sphere\" or \"plane\""),
            ));
        }
    };
    only_for(&m.segments, "segments", "sphere")?;
    only_for(&m.rings, "rings", "sphere")?;
    only_for(&m.subdivisions, "subdivisions", "plane")?;

    let translate = check.point_or(&m.translate, &format!("{f}.translate"), DVec3::ZERO)?;
    let rotate = check.vec3_or(&m.rotate, &format!("{f}.rotate"), DVec3::ZERO)?;
    let scale_field = format!("{f}.scale");
    let scale = check.point_or(&m.scale, &scale_field, DVec3::ONE)?;
    if let Some(s) = &m.scale
        && scale.min_element() <= 0.0
    {
        return Err(check.invalid(
            s.span(),
            &scale_field,
            "every scale factor must be > 0 (a zero scale has no normal matrix, a negative \
                 one turns the mesh inside out)",
        ));
    }
    if let Some(s) = &m.scale
        && let Some(why) = f32_limits::scale(scale.to_array())
    {
        return Err(check.invalid(s.span(), &scale_field, why));
    }

    let mat = m.material.get_ref();
    let material_field = format!("{f}.material");
    let shininess_field = format!("{material_field}.shininess");
    let shininess = check.number_or(&mat.shininess, &shininess_field, defaults::SHININESS)?;
    let material = Material {
        ka: check.vec3_or(&mat.ka, &format!("{material_field}.ka"), DVec3::ZERO)?,
        kd: check.vec3(&mat.kd, &format!("{material_field}.kd"))?,
        ks: check.vec3_or(&mat.ks, &format!("{material_field}.ks"), DVec3::ZERO)?,
        shininess,
    };
    if let Some(s) = &mat.shininess
        && shininess < 0.0
    {
        return Err(check.invalid(s.span(), &shininess_field, "the shininess n must be ≥ 0"));
    }
    Ok(Mesh {
        shape,
        translate,
        rotate,
        scale,
        material,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_scene_keys_are_the_tables() {
        let keys: Vec<(&str, LightKind)> = RAW_LIGHT_KEYS.to_vec();
        let table: Vec<(&str, LightKind)> = luz_model::KINDS
            .iter()
            .map(|k| (k.scene_key, k.kind))
            .collect();
        assert_eq!(
            keys, table,
            "lights::light_tables! and luz-model's KINDS disagree"
        );
    }
}
