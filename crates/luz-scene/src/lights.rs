//! **The scene definition of each light kind**: its TOML table (`[[point_light]]` …), the rules
//! its values must follow, the world-space light, and its view-space form (luz-model's table
//! has the kind's define, key, view-space struct and GPU layout).
//!
//! A new kind adds here, and nowhere else in this crate: its raw struct and `RawLight` impl,
//! its line in `light_tables!` (which `RawScene` is built from), its world-space struct and
//! [`SceneLight`] impl, and its arm in [`Light`].

use std::ops::Range;

use glam::{DMat4, DVec3, DVec4};
use luz_model::{LightKind, ViewDirectionalLight, ViewLight, ViewPointLight, ViewSpotLight};
use serde::Deserialize;
use toml::Spanned;

use crate::defaults;
use crate::value::{Checker, RawVector, SceneResult};

/// A point light (world space).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointLight {
    /// Position Pl.
    pub position: DVec3,
    /// Intensity Il (RGB).
    pub intensity: DVec3,
    /// (k0, k1, k2): fatt = 1 / (k0 + k1·d + k2·d²); k0 > 0, k1, k2 ≥ 0.
    pub attenuation: DVec3,
}

/// A directional light (world space).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DirectionalLight {
    /// The way the light travels, normalized.
    pub direction: DVec3,
    /// Intensity Il (RGB).
    pub intensity: DVec3,
}

/// A spot light (world space).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpotLight {
    /// Position Pl.
    pub position: DVec3,
    /// Where it points, normalized.
    pub direction: DVec3,
    /// Cone half-angle α, degrees, in [0, 180].
    pub half_angle: f64,
    /// Intensity Il (RGB).
    pub intensity: DVec3,
    /// (k0, k1, k2), as for [`PointLight`].
    pub attenuation: DVec3,
}

/// A light of any kind (world space).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Light {
    Point(PointLight),
    Directional(DirectionalLight),
    Spot(SpotLight),
}

/// The world-space light of one kind.
pub trait SceneLight: Sized {
    /// Its kind.
    const KIND: LightKind;
    /// `light` if it is of this kind.
    fn from_light(light: &Light) -> Option<&Self>;
    /// Into view space: positions by the view matrix, directions as directions, normalized.
    fn to_view(&self, view: &ViewTransform) -> ViewLight;
}

/// The view matrix, applied to points and to directions.
pub struct ViewTransform(pub DMat4);

impl ViewTransform {
    /// A point.
    pub fn point(&self, p: DVec3) -> DVec3 {
        (self.0 * DVec4::from((p, 1.0))).truncate()
    }
    /// A direction, normalized.
    pub fn direction(&self, d: DVec3) -> DVec3 {
        self.0.transform_vector3(d).normalize()
    }
}

impl Light {
    /// Its kind.
    pub fn kind(&self) -> LightKind {
        match self {
            Light::Point(_) => PointLight::KIND,
            Light::Directional(_) => DirectionalLight::KIND,
            Light::Spot(_) => SpotLight::KIND,
        }
    }

    /// In view space.
    pub fn to_view(&self, view: &ViewTransform) -> ViewLight {
        match self {
            Light::Point(l) => l.to_view(view),
            Light::Directional(l) => l.to_view(view),
            Light::Spot(l) => l.to_view(view),
        }
    }
}

impl SceneLight for PointLight {
    const KIND: LightKind = LightKind::Point;
    fn from_light(light: &Light) -> Option<&Self> {
        match light {
            Light::Point(l) => Some(l),
            _ => None,
        }
    }
    fn to_view(&self, view: &ViewTransform) -> ViewLight {
        ViewLight::Point(ViewPointLight {
            position: view.point(self.position),
            intensity: self.intensity,
            attenuation: self.attenuation,
        })
    }
}

impl SceneLight for DirectionalLight {
    const KIND: LightKind = LightKind::Directional;
    fn from_light(light: &Light) -> Option<&Self> {
        match light {
            Light::Directional(l) => Some(l),
            _ => None,
        }
    }
    fn to_view(&self, view: &ViewTransform) -> ViewLight {
        ViewLight::Directional(ViewDirectionalLight {
            direction: view.direction(self.direction),
            intensity: self.intensity,
        })
    }
}

impl SceneLight for SpotLight {
    const KIND: LightKind = LightKind::Spot;
    fn from_light(light: &Light) -> Option<&Self> {
        match light {
            Light::Spot(l) => Some(l),
            _ => None,
        }
    }
    fn to_view(&self, view: &ViewTransform) -> ViewLight {
        ViewLight::Spot(ViewSpotLight {
            position: view.point(self.position),
            direction: view.direction(self.direction),
            cos_cutoff: self.half_angle.to_radians().cos(),
            intensity: self.intensity,
            attenuation: self.attenuation,
        })
    }
}

/// The light kinds' tables in a scene file, in the order of luz-model's table: each kind's
/// TOML key (luz-model's `scene_key`; a test holds them equal), its raw type and its kind.
/// `raw.rs` builds `RawScene`'s fields and the conversion of the lights from this list.
macro_rules! light_tables {
    ($then:ident) => {
        $then! {
            point_light: crate::lights::RawPointLight => LightKind::Point,
            directional_light: crate::lights::RawDirectionalLight => LightKind::Directional,
            spot_light: crate::lights::RawSpotLight => LightKind::Spot,
        }
    };
}
pub(crate) use light_tables;

/// A light's table as the scene file writes it, with spans.
pub(crate) trait RawLight {
    /// Checks the values; `table` is the field path of the table (`point_light[1]`).
    fn convert(&self, check: &Checker<'_>, table: &str) -> SceneResult<Light>;
}

/// Converts the `[[key]]` tables of one kind, appending each light and its table's span.
pub(crate) fn convert_all<T: RawLight>(
    check: &Checker<'_>,
    kind: LightKind,
    raw: &[Spanned<T>],
    out: &mut Vec<(Light, Range<usize>)>,
) -> SceneResult<()> {
    for (i, written) in raw.iter().enumerate() {
        let light = written
            .get_ref()
            .convert(check, &format!("{}[{i}]", kind.info().scene_key))?;
        debug_assert_eq!(light.kind(), kind);
        out.push((light, written.span()));
    }
    Ok(())
}

/// The fields a point and a spot light share, in the table at field path `table`: `position`
/// (checked against f32's distances with the light's reach), `intensity` (default
/// [`defaults::INTENSITY`]) and `attenuation`.
fn emitter(
    check: &Checker<'_>,
    table: &str,
    position: &RawVector,
    intensity: &Option<RawVector>,
    attenuation: &Option<RawVector>,
) -> SceneResult<(DVec3, DVec3, DVec3)> {
    let intensity = check.vec3_or(
        intensity,
        &format!("{table}.intensity"),
        defaults::INTENSITY,
    )?;
    let attenuation = check.attenuation(attenuation, &format!("{table}.attenuation"))?;
    let field = format!("{table}.position");
    let position = check.light_position(position, &field, intensity, attenuation)?;
    Ok((position, intensity, attenuation))
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawPointLight {
    position: RawVector,
    intensity: Option<RawVector>,
    attenuation: Option<RawVector>,
}

impl RawLight for RawPointLight {
    fn convert(&self, check: &Checker<'_>, table: &str) -> SceneResult<Light> {
        let (position, intensity, attenuation) = emitter(
            check,
            table,
            &self.position,
            &self.intensity,
            &self.attenuation,
        )?;
        Ok(Light::Point(PointLight {
            position,
            intensity,
            attenuation,
        }))
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawDirectionalLight {
    direction: RawVector,
    intensity: Option<RawVector>,
}

impl RawLight for RawDirectionalLight {
    fn convert(&self, check: &Checker<'_>, table: &str) -> SceneResult<Light> {
        Ok(Light::Directional(DirectionalLight {
            direction: check.direction(&self.direction, &format!("{table}.direction"))?,
            intensity: check.vec3_or(
                &self.intensity,
                &format!("{table}.intensity"),
                defaults::INTENSITY,
            )?,
        }))
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawSpotLight {
    position: RawVector,
    direction: RawVector,
    half_angle: Spanned<f64>,
    intensity: Option<RawVector>,
    attenuation: Option<RawVector>,
}

impl RawLight for RawSpotLight {
    fn convert(&self, check: &Checker<'_>, table: &str) -> SceneResult<Light> {
        let (position, intensity, attenuation) = emitter(
            check,
            table,
            &self.position,
            &self.intensity,
            &self.attenuation,
        )?;
        let direction = check.direction(&self.direction, &format!("{table}.direction"))?;
        let half_angle_field = format!("{table}.half_angle");
        let half_angle = check.number(&self.half_angle, &half_angle_field)?;
        if !(0.0..=180.0).contains(&half_angle) {
            return Err(check.invalid(
                self.half_angle.span(),
                &half_angle_field,
                "the cone half-angle α must be within [0, 180] degrees",
            ));
        }
        Ok(Light::Spot(SpotLight {
            position,
            direction,
            half_angle,
            intensity,
            attenuation,
        }))
    }
}
