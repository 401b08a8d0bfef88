//! The `[render]` table.

use crate::defaults;
use crate::raw::RawRender;
use crate::scene::RenderSettings;
use crate::value::{Checker, SceneResult};

/// The `[render]` table: the quality tier and the reference's supersampling.
pub(super) fn render_settings(check: &Checker<'_>, raw: &RawRender) -> SceneResult<RenderSettings> {
    let default = RenderSettings::default();
    let tier = match &raw.tier {
        None => default.tier,
        Some(tier) => tier
            .get_ref()
            .parse()
            .map_err(|e: luz_model::UnknownTier| {
                check.invalid(tier.span(), "render.tier", e.to_string())
            })?,
    };
    let supersample = match &raw.supersample {
        None => default.supersample,
        Some(written) => {
            let n = *written.get_ref();
            if !defaults::SUPERSAMPLE_RANGE.contains(&n) {
                return Err(check.invalid(
                    written.span(),
                    "render.supersample",
                    format!(
                        "must be between {} and {} (samples a side of each pixel of the reference tier)",
                        defaults::SUPERSAMPLE_RANGE.start(),
                        defaults::SUPERSAMPLE_RANGE.end()
                    ),
                ));
            }
            n
        }
    };
    let approximation = match &raw.approximation {
        None => None,
        Some(written) => Some(
            written
                .get_ref()
                .parse()
                .map_err(|e: String| check.invalid(written.span(), "render.approximation", e))?,
        ),
    };
    Ok(RenderSettings {
        tier,
        approximation,
        supersample,
    })
}
