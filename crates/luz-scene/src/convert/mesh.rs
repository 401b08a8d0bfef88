//! A `[[mesh]]` table: its shape and size, its placement, and its `material`.

use std::ops::Range;

use glam::DVec3;
use toml::Spanned;

use crate::mesh::{
    DEFAULT_RINGS, DEFAULT_SEGMENTS, DEFAULT_SUBDIVISIONS, RINGS_RANGE, SEGMENTS_RANGE,
    SUBDIVISIONS_RANGE, Shape,
};
use crate::raw::{RawMaterial, RawMesh};
use crate::scene::{Material, Mesh};
use crate::value::{Checker, RawVector, SceneResult};
use crate::{defaults, f32_limits};

/// The field that sizes a mesh, for an error about its size: `segments` (or `rings`) of a
/// sphere, `subdivisions` of a plane, as written; else (a cube, or a mesh of the default
/// size) its `shape`. `table` is the mesh's field path (`mesh[2]`).
pub(super) fn sizing_field(mesh: &Spanned<RawMesh>, table: &str) -> (Range<usize>, String) {
    let raw = mesh.get_ref();
    let written = [
        ("segments", &raw.segments),
        ("rings", &raw.rings),
        ("subdivisions", &raw.subdivisions),
    ];
    match written
        .into_iter()
        .find_map(|(key, value)| Some((key, value.as_ref()?)))
    {
        Some((key, value)) => (value.span(), format!("{table}.{key}")),
        None => (raw.shape.span(), format!("{table}.shape")),
    }
}

/// A mesh, table `table` (`mesh[2]`): its shape, its placement and its material.
pub(super) fn mesh(check: &Checker<'_>, raw: &RawMesh, table: &str) -> SceneResult<Mesh> {
    let shape = shape(check, raw, table)?;
    let translate = check.point_or(&raw.translate, &format!("{table}.translate"), DVec3::ZERO)?;
    let rotate = check.vec3_or(&raw.rotate, &format!("{table}.rotate"), DVec3::ZERO)?;
    let scale = scale(check, &raw.scale, &format!("{table}.scale"))?;
    let material = material(check, raw.material.get_ref(), &format!("{table}.material"))?;
    Ok(Mesh {
        shape,
        translate,
        rotate,
        scale,
        material,
    })
}

/// The shape and its size: `segments` and `rings` for a sphere, `subdivisions` for a plane,
/// each refused on another shape.
fn shape(check: &Checker<'_>, raw: &RawMesh, table: &str) -> SceneResult<Shape> {
    let name = raw.shape.get_ref().as_str();
    let only_for = |value: &Option<Spanned<u32>>, key: &str, shape: &str| -> SceneResult<()> {
        match value {
            Some(value) if name != shape => Err(check.invalid(
                value.span(),
                &format!("{table}.{key}"),
                format!("`{key}` only applies to shape = \"{shape}\" (this mesh is a \"{name}\")"),
            )),
            _ => Ok(()),
        }
    };
    let shape = match name {
        "cube" => Shape::Cube,
        "sphere" => Shape::Sphere {
            segments: check.count(
                &raw.segments,
                &format!("{table}.segments"),
                DEFAULT_SEGMENTS,
                SEGMENTS_RANGE,
            )?,
            rings: check.count(
                &raw.rings,
                &format!("{table}.rings"),
                DEFAULT_RINGS,
                RINGS_RANGE,
            )?,
        },
        "plane" => Shape::Plane {
            subdivisions: check.count(
                &raw.subdivisions,
                &format!("{table}.subdivisions"),
                DEFAULT_SUBDIVISIONS,
                SUBDIVISIONS_RANGE,
            )?,
        },
        other => {
            return Err(check.invalid(
                raw.shape.span(),
                &format!("{table}.shape"),
                format!("unknown shape \"{other}\": expected \"cube\", \"sphere\" or \"plane\""),
            ));
        }
    };
    only_for(&raw.segments, "segments", "sphere")?;
    only_for(&raw.rings, "rings", "sphere")?;
    only_for(&raw.subdivisions, "subdivisions", "plane")?;
    Ok(shape)
}

/// The scale factors, field `field`: a point's bounds, every factor > 0, and within what f32
/// resolves ([`f32_limits::scale`]).
fn scale(check: &Checker<'_>, raw: &Option<RawVector>, field: &str) -> SceneResult<DVec3> {
    let scale = check.point_or(raw, field, DVec3::ONE)?;
    if let Some(written) = raw
        && scale.min_element() <= 0.0
    {
        return Err(check.invalid(
            written.span(),
            field,
            "every scale factor must be > 0 (a zero scale has no normal matrix, a negative \
                 one turns the mesh inside out)",
        ));
    }
    if let Some(written) = raw
        && let Some(why) = f32_limits::scale(scale.to_array())
    {
        return Err(check.invalid(written.span(), field, why));
    }
    Ok(scale)
}

/// The material, table `table` (`mesh[2].material`).
fn material(check: &Checker<'_>, raw: &RawMaterial, table: &str) -> SceneResult<Material> {
    let shininess_field = format!("{table}.shininess");
    let shininess = check.number_or(&raw.shininess, &shininess_field, defaults::SHININESS)?;
    let material = Material {
        ka: check.vec3_or(&raw.ka, &format!("{table}.ka"), DVec3::ZERO)?,
        kd: check.vec3(&raw.kd, &format!("{table}.kd"))?,
        ks: check.vec3_or(&raw.ks, &format!("{table}.ks"), DVec3::ZERO)?,
        shininess,
    };
    if let Some(written) = &raw.shininess
        && shininess < 0.0
    {
        return Err(check.invalid(
            written.span(),
            &shininess_field,
            "the shininess n must be ≥ 0",
        ));
    }
    Ok(material)
}
