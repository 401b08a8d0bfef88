//! A `[[mesh]]` table: its shape and size, its placement, and its `material`.

use std::ops::Range;

use glam::DVec3;
use toml::Spanned;

use crate::mesh::{
    DEFAULT_RINGS, DEFAULT_SEGMENTS, DEFAULT_SUBDIVISIONS, RINGS_RANGE, SEGMENTS_RANGE,
    SUBDIVISIONS_RANGE, Shape,
};
use crate::raw::RawMesh;
use crate::scene::{Material, Mesh};
use crate::value::{Checker, SceneResult};
use crate::{defaults, f32_limits};

/// The field that sizes a mesh, for an error about its size: `segments` (or `rings`) of a
/// sphere, `subdivisions` of a plane, as written; else (a cube, or a mesh of the default
/// size) its `shape`.
pub(super) fn sizing_field(m: &Spanned<RawMesh>, f: &str) -> (Range<usize>, String) {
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

pub(super) fn mesh(check: &Checker<'_>, m: &RawMesh, f: &str) -> SceneResult<Mesh> {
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
