//! The reach of a light under the `cull` approximation: the distance beyond which its whole
//! contribution Il·(kd + ks)·fatt falls below [`CULL_EPSILON`] in every channel. The shader
//! (`culled` in lighting.glsl) makes the same test at each fragment; the render crate makes it
//! for each mesh's bounding sphere, and leaves the lights that reach no point of a mesh out of
//! that mesh's permutation.

use glam::DVec3;

use crate::kinds::ViewLight;
use crate::tier::CULL_EPSILON;

/// Where a light's whole contribution on a material can be at least [`CULL_EPSILON`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Reach {
    /// Nowhere: below ε at every distance (a black light, or k0 alone attenuates it enough).
    Nowhere,
    /// Up to this distance from the light (≥ 0); below ε beyond it.
    Within(f64),
    /// At every distance: no distance attenuation (a directional light, k1 = k2 = 0).
    Everywhere,
}

impl Reach {
    /// Whether the light is below ε at every point at least `distance` away from it, by more
    /// than rounding: `distance` must exceed the reach by a relative margin, so that what the
    /// GPU computes in f32 (positions, distances) cannot bring a point back within it.
    pub fn culls_beyond(self, distance: f64) -> bool {
        const MARGIN: f64 = 1e-4;
        match self {
            Reach::Nowhere => true,
            Reach::Within(r) => distance > r * (1.0 + MARGIN),
            Reach::Everywhere => false,
        }
    }
}

/// The reach of a light whose strongest channel of Il·(kd + ks) is `strongest`, attenuated by
/// 1 / (k0 + k1·d + k2·d²) with `k` = (k0, k1, k2) (the model's rules: k0 > 0, k1, k2 ≥ 0).
/// The contribution is below ε where the denominator exceeds T = strongest / ε; for d > 0 that is
/// beyond the positive root of k2·d² + k1·d + (k0 − T), written 2(T − k0) / (k1 + √(k1² +
/// 4·k2·(T − k0))) so that it holds for k2 = 0 too and does not cancel.
pub fn reach(strongest: f64, k: DVec3) -> Reach {
    if strongest <= 0.0 || strongest.is_nan() {
        return Reach::Nowhere;
    }
    let t = strongest / CULL_EPSILON;
    if !t.is_finite() {
        return Reach::Everywhere;
    }
    let excess = t - k.x;
    if excess < 0.0 {
        return Reach::Nowhere;
    }
    if k.y == 0.0 && k.z == 0.0 {
        return Reach::Everywhere;
    }
    let r = 2.0 * excess / (k.y + (k.y * k.y + 4.0 * k.z * excess).sqrt());
    if r.is_finite() {
        Reach::Within(r)
    } else {
        Reach::Everywhere
    }
}

/// The strongest channel of Il·(kd + ks).
pub fn strongest(intensity: DVec3, kd: DVec3, ks: DVec3) -> f64 {
    (intensity * (kd + ks)).max_element()
}

impl ViewLight {
    /// Its intensity Il.
    pub fn intensity(&self) -> DVec3 {
        match self {
            ViewLight::Point(l) => l.intensity,
            ViewLight::Directional(l) => l.intensity,
            ViewLight::Spot(l) => l.intensity,
        }
    }

    /// Its position and distance attenuation (k0, k1, k2), for a light that has them: what
    /// culling by distance reads. A light without (directional) reaches everywhere.
    pub fn position_and_attenuation(&self) -> Option<(DVec3, DVec3)> {
        match self {
            ViewLight::Point(l) => Some((l.position, l.attenuation)),
            ViewLight::Directional(_) => None,
            ViewLight::Spot(l) => Some((l.position, l.attenuation)),
        }
    }

    /// Its reach on a material with reflectances `kd` and `ks`.
    pub fn reach(&self, kd: DVec3, ks: DVec3) -> Reach {
        let s = strongest(self.intensity(), kd, ks);
        match self.position_and_attenuation() {
            Some((_, k)) => reach(s, k),
            None if s > 0.0 => Reach::Everywhere,
            None => Reach::Nowhere,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::dvec3;

    fn contribution(strongest: f64, k: DVec3, d: f64) -> f64 {
        strongest / (k.x + k.y * d + k.z * d * d)
    }

    #[test]
    fn at_the_reach_the_contribution_is_epsilon_and_below_it_beyond() {
        for (s, k) in [
            (2.0, dvec3(1.0, 0.0, 0.2)),
            (1.0, dvec3(1.0, 0.5, 0.0)),
            (0.7, dvec3(0.01, 1e-3, 1e-6)),
            (1e6, dvec3(1.0, 0.0, 1e-9)),
        ] {
            let Reach::Within(r) = reach(s, k) else {
                panic!("{s} {k}: {:?}", reach(s, k));
            };
            let at = contribution(s, k, r);
            assert!(
                (at - CULL_EPSILON).abs() <= 1e-12 * CULL_EPSILON.max(at),
                "{at}"
            );
            assert!(contribution(s, k, r * (1.0 + 1e-4)) < CULL_EPSILON);
            assert!(contribution(s, k, r * (1.0 - 1e-4)) > CULL_EPSILON);
        }
    }

    #[test]
    fn the_practicals_light_reaches_where_its_attenuation_meets_epsilon() {
        // Il = 1, kd + ks = 1.5 at most, fatt = 1 / (1 + 0.2 d²): 0.2 d² = 1.5·1020 − 1.
        let Reach::Within(r) = reach(1.5, dvec3(1.0, 0.0, 0.2)) else {
            panic!()
        };
        assert!(
            (r - ((1.5 * 1020.0 - 1.0) / 0.2f64).sqrt()).abs() < 1e-9,
            "{r}"
        );
    }

    #[test]
    fn black_lights_and_strong_constant_attenuation_reach_nowhere_and_none_reaches_everywhere() {
        assert_eq!(reach(0.0, dvec3(1.0, 0.0, 1.0)), Reach::Nowhere);
        assert_eq!(reach(1e-4, dvec3(1.0, 0.0, 1.0)), Reach::Nowhere);
        assert_eq!(reach(1.0, dvec3(1.0, 0.0, 0.0)), Reach::Everywhere);
        assert_eq!(reach(f64::MAX, dvec3(1e-300, 0.0, 1.0)), Reach::Everywhere);
        assert!(Reach::Nowhere.culls_beyond(0.0));
        assert!(!Reach::Everywhere.culls_beyond(f64::MAX));
        assert!(!Reach::Within(10.0).culls_beyond(10.0005));
        assert!(Reach::Within(10.0).culls_beyond(10.002));
    }
}
