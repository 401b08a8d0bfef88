//! A `RawScene` to a [`Scene`]: every value checked (by [`Checker`]), table by table
//! (`camera`, `mesh`, `render` for theirs; the lights by [`crate::lights`]), each error at its
//! field and span.

mod camera;
mod mesh;
mod render;

use std::path::Path;

use glam::DVec3;
use toml::Spanned;

use crate::error::{SceneError, SceneErrorKind};
use crate::raw::{RawFog, RawImage, RawMesh, RawScene};
use crate::scene::{Camera, Fog, Mesh, RenderSettings, Scene, Spans};
use crate::toml_error::toml_error;
use crate::value::{Checker, SceneResult};
use crate::{defaults, mesh_budget};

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
    let mut spans = Spans::default();
    let (width, height) = image(check, &raw.image, &mut spans)?;
    let camera = match &raw.camera {
        None => Camera::default(),
        Some(table) => camera::camera(check, table.get_ref())?,
    };
    camera::check_pixel_size(check, &raw, camera.fov, height)?;
    let meshes = meshes(check, &raw.mesh)?;
    // Lights, kind by kind (the order of the table of kinds).
    let (lights, light_spans) = raw.lights(check)?.into_iter().unzip();
    spans.lights = light_spans;
    let fog = match &raw.fog {
        None => None,
        Some(table) => Some(fog(check, table.get_ref())?),
    };
    let render = match &raw.render {
        None => RenderSettings::default(),
        Some(table) => render::render_settings(check, table.get_ref())?,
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

/// The `[image]` table: width and height, with their spans (a field left at its default has
/// its table's span).
fn image(
    check: &Checker<'_>,
    image: &Option<Spanned<RawImage>>,
    spans: &mut Spans,
) -> SceneResult<(u32, u32)> {
    let Some(table) = image else {
        return Ok((defaults::WIDTH, defaults::HEIGHT));
    };
    let size = table.get_ref();
    spans.width = size.width.as_ref().map_or(table.span(), |w| w.span());
    spans.height = size.height.as_ref().map_or(table.span(), |h| h.span());
    Ok((
        check.dimension(&size.width, "image.width", defaults::WIDTH)?,
        check.dimension(&size.height, "image.height", defaults::HEIGHT)?,
    ))
}

/// The `[[mesh]]` tables, within the budget of `mesh_budget` (how many, and their triangles
/// together).
fn meshes(check: &Checker<'_>, tables: &[Spanned<RawMesh>]) -> SceneResult<Vec<Mesh>> {
    let mut meshes = Vec::with_capacity(tables.len().min(mesh_budget::MAX_MESHES));
    let mut triangles = 0;
    for (i, table) in tables.iter().enumerate() {
        let field = format!("mesh[{i}]");
        if let Some(why) = mesh_budget::too_many(i) {
            return Err(check.invalid(table.span(), &field, why));
        }
        let mesh = mesh::mesh(check, table.get_ref(), &field)?;
        if let Some(why) = mesh_budget::over_budget(i, mesh.shape, triangles) {
            let (span, sizing) = mesh::sizing_field(table, &field);
            return Err(check.invalid(span, &sizing, why));
        }
        triangles += mesh.shape.triangle_count();
        meshes.push(mesh);
    }
    Ok(meshes)
}

/// The `[fog]` table: a density ≥ 0 and a colour.
fn fog(check: &Checker<'_>, fog: &RawFog) -> SceneResult<Fog> {
    let density = check.number(&fog.density, "fog.density")?;
    if density < 0.0 {
        return Err(check.invalid(fog.density.span(), "fog.density", "must be ≥ 0"));
    }
    Ok(Fog {
        density,
        color: check.vec3_or(&fog.color, "fog.color", DVec3::ZERO)?,
    })
}
