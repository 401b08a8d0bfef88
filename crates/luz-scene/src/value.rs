//! A value of the scene file as written, with its span, and the rules every value follows
//! whatever its table: a vector is exactly 3 numbers, a number finite and within f32's range, a
//! point within f32's distances, a direction non-zero, an attenuation positive. [`Checker`]
//! applies them and makes the error at the value's span.

use std::ops::Range;
use std::path::Path;

use glam::DVec3;
use serde::Deserialize;
use toml::Spanned;

use crate::defaults;
use crate::error::{SceneError, SceneErrorKind};
use crate::f32_limits;

/// A vector as the file writes it, with its span.
pub(crate) type RawVector = Spanned<Triple>;

/// Three numbers, as every vector of the format is: a shorter or a longer array is refused (a
/// `[f64; 3]` alone would drop the elements after the third unread).
pub(crate) struct Triple(pub [Spanned<f64>; 3]);

impl<'de> Deserialize<'de> for Triple {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Triple, D::Error> {
        struct ThreeNumbers;
        impl<'de> serde::de::Visitor<'de> for ThreeNumbers {
            type Value = Triple;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("an array of 3 numbers")
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> Result<Triple, A::Error> {
                use serde::de::{Error, IgnoredAny};
                let mut next = |i: usize| -> Result<Spanned<f64>, A::Error> {
                    seq.next_element()?
                        .ok_or_else(|| Error::invalid_length(i, &self))
                };
                let numbers = [next(0)?, next(1)?, next(2)?];
                let mut length = 3;
                while seq.next_element::<IgnoredAny>()?.is_some() {
                    length += 1;
                }
                if length > 3 {
                    return Err(Error::invalid_length(length, &self));
                }
                Ok(Triple(numbers))
            }
        }
        d.deserialize_seq(ThreeNumbers)
    }
}

/// The explanation shared by every attenuation rule.
const ATTENUATION_WHY: &str =
    "(the denominator k0 + k1·d + k2·d² must stay positive for every d ≥ 0)";

/// The scene file being checked: its path and text, for the errors its checks make.
pub(crate) struct Checker<'a> {
    /// The scene file, as given to [`crate::parse_scene`].
    pub(crate) path: &'a Path,
    /// Its text, which every span is into.
    pub(crate) src: &'a str,
}

/// A value checked, or the error that refuses it.
pub(crate) type SceneResult<T> = Result<T, SceneError>;

impl Checker<'_> {
    fn text(&self, span: &Range<usize>) -> String {
        self.src.get(span.clone()).unwrap_or("").to_string()
    }

    pub(crate) fn invalid(
        &self,
        span: Range<usize>,
        field: &str,
        message: impl Into<String>,
    ) -> SceneError {
        let value = self.text(&span);
        SceneError::at(
            SceneErrorKind::Invalid,
            self.path,
            self.src,
            span,
            field,
            value,
            message,
        )
    }

    /// A number: finite, and within f32's range (the GPU gets it as an f32).
    pub(crate) fn number(&self, v: &Spanned<f64>, field: &str) -> SceneResult<f64> {
        let x = *v.get_ref();
        if !x.is_finite() {
            return Err(self.invalid(
                v.span(),
                field,
                "not a finite number (TOML's inf and nan are not allowed in a scene)",
            ));
        }
        if x.abs() > f64::from(f32::MAX) {
            return Err(self.invalid(
                v.span(),
                field,
                "beyond the range of f32 (±3.4028235e38): the GPU would see an infinity",
            ));
        }
        Ok(x)
    }

    pub(crate) fn vec3(&self, v: &RawVector, field: &str) -> SceneResult<DVec3> {
        let components = &v.get_ref().0;
        Ok(DVec3::new(
            self.number(&components[0], &format!("{field}[0]"))?,
            self.number(&components[1], &format!("{field}[1]"))?,
            self.number(&components[2], &format!("{field}[2]"))?,
        ))
    }

    /// A point (or a scale): within [`f32_limits::MAX_COORDINATE`] in every component.
    pub(crate) fn point(&self, v: &RawVector, field: &str) -> SceneResult<DVec3> {
        let p = self.vec3(v, field)?;
        match f32_limits::coordinate(p.to_array()) {
            Some(why) => Err(self.invalid(v.span(), field, why)),
            None => Ok(p),
        }
    }

    /// A light's position: as [`Checker::point`], except that a light beyond
    /// [`f32_limits::MAX_COORDINATE`] is taken when its attenuation leaves nothing of it there
    /// (the GPU's d = inf gives fatt = 0, and the f64 contribution is below 0.25/255 too).
    pub(crate) fn light_position(
        &self,
        v: &RawVector,
        field: &str,
        intensity: DVec3,
        attenuation: DVec3,
    ) -> SceneResult<DVec3> {
        let p = self.vec3(v, field)?;
        let far = f32_limits::MAX_COORDINATE;
        let k = attenuation;
        let left = intensity.max_element() / (k.x + k.y * far + k.z * far * far);
        match f32_limits::coordinate(p.to_array()) {
            Some(why) if left >= f32_limits::NEGLIGIBLE => Err(self.invalid(
                v.span(),
                field,
                format!("{why}; this light's attenuation still leaves {left:e} of it there"),
            )),
            _ => Ok(p),
        }
    }

    pub(crate) fn point_or(
        &self,
        v: &Option<RawVector>,
        field: &str,
        default: DVec3,
    ) -> SceneResult<DVec3> {
        match v {
            Some(v) => self.point(v, field),
            None => Ok(default),
        }
    }

    pub(crate) fn vec3_or(
        &self,
        v: &Option<RawVector>,
        field: &str,
        default: DVec3,
    ) -> SceneResult<DVec3> {
        match v {
            Some(v) => self.vec3(v, field),
            None => Ok(default),
        }
    }

    pub(crate) fn number_or(
        &self,
        v: &Option<Spanned<f64>>,
        field: &str,
        default: f64,
    ) -> SceneResult<f64> {
        match v {
            Some(v) => self.number(v, field),
            None => Ok(default),
        }
    }

    /// A direction: non-zero length (after normalization it must be a unit vector).
    pub(crate) fn direction(&self, v: &RawVector, field: &str) -> SceneResult<DVec3> {
        let unit = self.vec3(v, field)?.normalize_or_zero();
        if unit == DVec3::ZERO {
            return Err(self.invalid(v.span(), field, "a direction must have a non-zero length"));
        }
        Ok(unit)
    }

    pub(crate) fn attenuation(&self, v: &Option<RawVector>, field: &str) -> SceneResult<DVec3> {
        let Some(raw) = v else {
            return Ok(defaults::ATTENUATION);
        };
        let k = self.vec3(raw, field)?;
        if k.x <= 0.0 {
            return Err(self.invalid(
                raw.span(),
                field,
                format!("k0 must be > 0 {ATTENUATION_WHY}"),
            ));
        }
        if k.y < 0.0 {
            return Err(self.invalid(
                raw.span(),
                field,
                format!("k1 must be ≥ 0 {ATTENUATION_WHY}"),
            ));
        }
        if k.z < 0.0 {
            return Err(self.invalid(
                raw.span(),
                field,
                format!("k2 must be ≥ 0 {ATTENUATION_WHY}"),
            ));
        }
        Ok(k)
    }

    pub(crate) fn dimension(
        &self,
        v: &Option<Spanned<u32>>,
        field: &str,
        default: u32,
    ) -> SceneResult<u32> {
        match v {
            None => Ok(default),
            Some(v) if *v.get_ref() == 0 => Err(self.invalid(
                v.span(),
                field,
                "the image must be at least 1 pixel wide and high",
            )),
            Some(v) => Ok(*v.get_ref()),
        }
    }

    pub(crate) fn count(
        &self,
        v: &Option<Spanned<u32>>,
        field: &str,
        default: u32,
        range: (u32, u32),
    ) -> SceneResult<u32> {
        match v {
            None => Ok(default),
            Some(v) => {
                let n = *v.get_ref();
                if n < range.0 || n > range.1 {
                    Err(self.invalid(
                        v.span(),
                        field,
                        format!("must be within [{}, {}]", range.0, range.1),
                    ))
                } else {
                    Ok(n)
                }
            }
        }
    }
}
