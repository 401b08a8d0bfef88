//! The `[render]` table.

use crate::defaults;
use crate::raw::RawRender;
use crate::scene::RenderSettings;
use crate::value::{Checker, SceneResult};

/// The `[render]` table: the quality tier and the reference's supersampling.
pub(super) fn render_settings(check: &Checker<'_>, r: &RawRender) -> SceneResult<RenderSettings> {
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
