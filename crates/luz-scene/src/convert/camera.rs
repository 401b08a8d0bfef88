//! The `[camera]` table: each value, and the camera as a whole (its frustum, its orientation,
//! what f32 resolves of its depth range and pixel size).

use glam::DVec3;

use crate::raw::{RawCamera, RawScene};
use crate::scene::Camera;
use crate::value::{Checker, RawVector, SceneResult};
use crate::{defaults, f32_limits};

/// The `[camera]` table: each value, then the camera as a whole.
pub(super) fn camera(check: &Checker<'_>, raw: &RawCamera) -> SceneResult<Camera> {
    let default = Camera::default();
    let eye = check.point_or(&raw.eye, "camera.eye", default.eye)?;
    let target = check.point_or(&raw.target, "camera.target", default.target)?;
    let up = check.vec3_or(&raw.up, "camera.up", default.up)?;
    let fov = check.number_or(&raw.fov, "camera.fov", default.fov)?;
    let near = check.number_or(&raw.near, "camera.near", default.near)?;
    let far = check.number_or(&raw.far, "camera.far", default.far)?;
    check_frustum(check, raw, fov, near, far)?;
    check_orientation(check, raw, eye, target, up)?;
    check_depth_precision(check, raw, near, far)?;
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
    raw: &RawCamera,
    fov: f64,
    near: f64,
    far: f64,
) -> SceneResult<()> {
    if let Some(written) = &raw.fov
        && !(fov > 0.0 && fov < 180.0)
    {
        return Err(check.invalid(
            written.span(),
            "camera.fov",
            "the vertical field of view must be within (0, 180) degrees",
        ));
    }
    if let Some(written) = &raw.near
        && near <= 0.0
    {
        return Err(check.invalid(written.span(), "camera.near", "must be > 0"));
    }
    if far <= near {
        // Name the field that is written in the file (the other may be its default).
        return Err(match (&raw.far, &raw.near) {
            (Some(far_written), _) => check.invalid(
                far_written.span(),
                "camera.far",
                format!("far must be greater than near ({near})"),
            ),
            (None, Some(near_written)) => check.invalid(
                near_written.span(),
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
    raw: &RawCamera,
    near: f64,
    far: f64,
) -> SceneResult<()> {
    let Some(why) = f32_limits::depth_range(near, far) else {
        return Ok(());
    };
    // When both are written, the one farther from its default (in orders of magnitude).
    let orders_off = |x: f64, default: f64| (x / default).log10().abs();
    let (span, field) = match (&raw.near, &raw.far) {
        (Some(_), Some(far_written))
            if orders_off(far, defaults::FAR) > orders_off(near, defaults::NEAR) =>
        {
            (far_written.span(), "camera.far")
        }
        (Some(near_written), _) => (near_written.span(), "camera.near"),
        (None, Some(far_written)) => (far_written.span(), "camera.far"),
        (None, None) => (0..0, "camera.near"),
    };
    Err(check.invalid(span, field, why))
}

/// The field of view against the image's height ([`f32_limits::pixel_size`]), at `camera.fov`
/// (or `image.height` when the field of view is the default).
pub(super) fn check_pixel_size(
    check: &Checker<'_>,
    raw: &RawScene,
    fov: f64,
    height: u32,
) -> SceneResult<()> {
    let Some(why) = f32_limits::pixel_size(fov, height) else {
        return Ok(());
    };
    let fov_span = raw
        .camera
        .as_ref()
        .and_then(|camera| camera.get_ref().fov.as_ref().map(|fov| fov.span()));
    let height_span = raw
        .image
        .as_ref()
        .and_then(|image| image.get_ref().height.as_ref().map(|h| h.span()));
    Err(match (fov_span, height_span) {
        (Some(span), _) => check.invalid(span, "camera.fov", why),
        (None, span) => check.invalid(span.unwrap_or(0..0), "image.height", why),
    })
}

/// A non-zero up vector and view direction, not parallel to each other.
fn check_orientation(
    check: &Checker<'_>,
    raw: &RawCamera,
    eye: DVec3,
    target: DVec3,
    up: DVec3,
) -> SceneResult<()> {
    // A field's span, or none when it was left at its default.
    let span_of = |field: &Option<RawVector>| field.as_ref().map(|written| written.span());
    if up.normalize_or_zero() == DVec3::ZERO {
        return Err(check.invalid(
            span_of(&raw.up).unwrap_or(0..0),
            "camera.up",
            "the up vector must have a non-zero length",
        ));
    }
    let forward = target - eye;
    if forward.normalize_or_zero() == DVec3::ZERO {
        let why = "(the view direction target − eye has zero length)";
        return Err(match (span_of(&raw.target), span_of(&raw.eye)) {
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
        let span = span_of(&raw.up)
            .or(span_of(&raw.target))
            .or(span_of(&raw.eye))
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
