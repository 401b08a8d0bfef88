//! **The reference function of each light kind**: its contribution at a fragment, in f64,
//! written from docs/lighting-model.md (not from the shaders). A new kind adds its arm to
//! [`contribution`] and its function here.

use glam::DVec3;
use luz_model::{ViewDirectionalLight, ViewLight, ViewPointLight, ViewSpotLight};
use luz_scene::Material;

/// The contribution of `light` at view-space `p` with unit normal `n`, V = `v`: its diffuse and
/// specular terms, each clamped, times its cone factor.
pub fn contribution(m: &Material, light: &ViewLight, p: DVec3, n: DVec3, v: DVec3) -> DVec3 {
    match light {
        ViewLight::Point(l) => point(m, l, p, n, v),
        ViewLight::Directional(l) => directional(m, l, n, v),
        ViewLight::Spot(l) => spot(m, l, p, n, v),
    }
}

/// Point light: L = normalize(Pl − p), fatt = 1/(k0 + k1·d + k2·d²).
pub fn point(m: &Material, l: &ViewPointLight, p: DVec3, n: DVec3, v: DVec3) -> DVec3 {
    let (dir, d) = to_light(l.position, p, n);
    light_terms(m, n, v, dir, l.intensity, attenuation(l.attenuation, d))
}

/// Directional light: L = −D, fatt = 1.
pub fn directional(m: &Material, l: &ViewDirectionalLight, n: DVec3, v: DVec3) -> DVec3 {
    light_terms(m, n, v, -l.direction, l.intensity, 1.0)
}

/// Spot light: as a point light inside the cone −L·D > cos α, nothing outside.
pub fn spot(m: &Material, l: &ViewSpotLight, p: DVec3, n: DVec3, v: DVec3) -> DVec3 {
    let (dir, d) = to_light(l.position, p, n);
    if inside_cone(dir, l.direction, l.cos_cutoff) {
        light_terms(m, n, v, dir, l.intensity, attenuation(l.attenuation, d))
    } else {
        DVec3::ZERO
    }
}

/// The cone test: −L inside the cone of half-angle α around `d` (`cos_cutoff` = cos α); the
/// edge itself is outside.
pub fn inside_cone(l: DVec3, d: DVec3, cos_cutoff: f64) -> bool {
    (-l).dot(d) > cos_cutoff
}

/// Direction to a light at `pl` from `p` and the distance; along `n` when they coincide.
pub fn to_light(pl: DVec3, p: DVec3, n: DVec3) -> (DVec3, f64) {
    let to = pl - p;
    let d = to.length();
    if d > 0.0 { (to / d, d) } else { (n, 0.0) }
}

/// The distance attenuation fatt = 1/(k0 + k1·d + k2·d²).
pub fn attenuation(k: DVec3, d: f64) -> f64 {
    // Kept finite when the denominator is tiny (a tiny k0 > 0 is allowed), as the shader does.
    (1.0 / (k.x + k.y * d + k.z * d * d)).min(f64::MAX)
}

/// The diffuse and specular terms of one light, each clamped (without the cone factor).
fn light_terms(m: &Material, n: DVec3, v: DVec3, l: DVec3, il: DVec3, fatt: f64) -> DVec3 {
    let ndotl = n.dot(l);
    let diff = ndotl.max(0.0);
    let spec = specular_factor(n, l, v, ndotl, m.shininess);
    let unit = |x: DVec3| x.clamp(DVec3::ZERO, DVec3::ONE);
    unit(il * m.kd * diff * fatt) + unit(il * m.ks * spec * fatt)
}

/// The specular factor max(R·V, 0)^shininess with R = 2·NdotL·N − L; 0 where NdotL ≤ 0, and
/// 1 for shininess 0 (x⁰ = 1, also for x = 0). R·V is also held at most 1, which it is for unit
/// vectors: a normal that is not unit length cannot raise the factor above 1.
pub fn specular_factor(n: DVec3, l: DVec3, v: DVec3, ndotl: f64, shininess: f64) -> f64 {
    if ndotl <= 0.0 {
        0.0
    } else if shininess == 0.0 {
        1.0
    } else {
        let r = 2.0 * ndotl * n - l;
        r.dot(v).clamp(0.0, 1.0).powf(shininess)
    }
}
