//! The spec's per-fragment lighting in f64: what every pixel of the reference is.

use glam::DVec3;
use luz_scene::{Fog, Material, ViewLights};

use crate::lights;

/// The spec's per-fragment shading, in view space, in f64.
///
/// `p` is the view-space position of the fragment, `n` its unit normal (normalize it after
/// interpolation; `shade` uses it as given). V = normalize(−p).
///
/// ```text
/// c = Ia·Ka
/// for every light: NdotL = N·L, diff = max(NdotL, 0), R = 2·NdotL·N − L,
///     spec = NdotL > 0 ? (n == 0 ? 1 : max(R·V, 0)^n) : 0
///     c += s · (clamp(Il·Kd·diff·fatt, 0, 1) + clamp(Il·Ks·spec·fatt, 0, 1))
/// c = clamp(c, 0, 1), then fog: z = −p.z, f = clamp(exp(−(density·z)²), 0, 1),
///     c = f·c + (1 − f)·fog_colour
/// ```
///
/// Point and spot lights: d = ‖Pl − p‖, L = d > 0 ? (Pl − p)/d : N (a light exactly on the
/// surface shines along the normal), fatt = 1/(k0 + k1·d + k2·d²). Directional lights:
/// L = −D, fatt = 1. Spot factor s = 1 if −L·D > cos α, else 0 (D normalized). Each kind's
/// term is in [`lights`].
pub fn shade(
    material: &Material,
    ambient: DVec3,
    lights: &ViewLights,
    fog: Option<&Fog>,
    p: DVec3,
    n: DVec3,
) -> DVec3 {
    let v = (-p).normalize_or_zero();
    let mut c = ambient * material.ka;
    for light in lights {
        c += lights::contribution(material, light, p, n, v);
    }
    let c = c.clamp(DVec3::ZERO, DVec3::ONE);
    match fog {
        Some(f) => apply_fog(c, f, p),
        None => c,
    }
}

/// Exponential-squared fog on the clamped colour `c` of a fragment at view-space `p`.
pub fn apply_fog(c: DVec3, fog: &Fog, p: DVec3) -> DVec3 {
    let z = -p.z;
    let dz = fog.density * z;
    let f = (-(dz * dz)).exp().clamp(0.0, 1.0);
    f * c + (1.0 - f) * fog.color
}
