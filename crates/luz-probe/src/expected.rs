//! What a sample should give: the same formula in f64 (luz-reference) on the sample's f32
//! inputs, and the bound the Vulkan specification allows its f32 computation
//! (`luz_reference::precision`).

use std::ops::Neg;

use glam::DVec3;
use luz_reference::lights as reference;
use luz_reference::precision::{
    self as bound, Bounded, Bounded3, BoundedKind, BoundedLight, BoundedMaterial,
};
use luz_render::probe::functions::{
    AttenuationInput, ConeInput, FogInput, FunctionInput, LightInput, ProbeFunction, ProbeLights,
    SpecularInput, SurfaceInput,
};
use luz_scene::{Fog, Material, ViewDirectionalLight, ViewLight, ViewPointLight, ViewSpotLight};

use crate::sampling::d3;

/// The f64 value and the bound of each channel of a sample's result (up to three).
pub(crate) type Expected = Vec<(f64, Bounded)>;

fn b3(v: [f32; 3]) -> Bounded3 {
    Bounded3::input(d3(v))
}

fn b1(v: f32) -> Bounded {
    Bounded::input(f64::from(v))
}

fn one(v: f64, b: Bounded) -> Expected {
    vec![(v, b)]
}

fn three(v: DVec3, b: Bounded3) -> Expected {
    (0..3).map(|i| (v[i], b.0[i])).collect()
}

/// The f64 value (luz-reference) and the bound (luz_reference::precision) of one sample, with
/// `lights` the run's (`shadeFragment`'s).
pub(crate) fn expected(x: &FunctionInput, lights: &ProbeLights) -> Expected {
    match x {
        FunctionInput::Attenuation(x) => attenuation(x),
        FunctionInput::Specular(x) => specular(x),
        FunctionInput::Cone(x) => cone(x),
        FunctionInput::Fog(x) => fog(x),
        FunctionInput::Light(l) => {
            let (v, b) = light_term(l);
            three(v, b)
        }
        FunctionInput::Shade(x) => shade(x, lights),
    }
}

fn attenuation(x: &AttenuationInput) -> Expected {
    let (k, d) = (d3(x.k), f64::from(x.d));
    one(
        reference::attenuation(k, d),
        bound::attenuation(b3(x.k), b1(x.d)),
    )
}

fn specular(x: &SpecularInput) -> Expected {
    let (n, l, v) = (d3(x.n), d3(x.l), d3(x.v));
    let s = f64::from(x.shininess);
    let (bn, bl) = (b3(x.n), b3(x.l));
    let b = bound::specular_factor(bn, bl, b3(x.v), bn.dot(bl), b1(x.shininess));
    one(reference::specular_factor(n, l, v, n.dot(l), s), b)
}

fn cone(x: &ConeInput) -> Expected {
    let (l, _) = reference::to_light(d3(x.light_position), d3(x.p), d3(x.n));
    let inside = reference::inside_cone(l, d3(x.direction), f64::from(x.cos_cutoff));
    let (bl, _) = bound::to_light(b3(x.light_position), b3(x.p), b3(x.n));
    let (_, edge) = bound::inside_cone(bl, b3(x.direction), b1(x.cos_cutoff));
    let v = if inside { 1.0 } else { 0.0 };
    let mut b = Bounded::exact(v);
    b.edge = edge;
    one(v, b)
}

fn fog(x: &FogInput) -> Expected {
    let fog = Fog {
        color: d3(x.colour),
        density: f64::from(x.density),
    };
    let v = luz_reference::apply_fog(d3(x.c), &fog, d3(x.p));
    three(
        v,
        bound::apply_fog(b3(x.colour), b1(x.density), b3(x.c), b3(x.p)),
    )
}

fn material_of(x: &SurfaceInput) -> Material {
    Material {
        ka: d3(x.ka),
        shininess: f64::from(x.shininess),
        kd: d3(x.kd),
        ks: d3(x.ks),
    }
}

fn shade(x: &SurfaceInput, lights: &ProbeLights) -> Expected {
    let (m, p, n) = (material_of(x), d3(x.p), d3(x.n));
    let v = luz_reference::shade(
        &m,
        lights.ambient,
        &lights.lights,
        lights.fog.as_ref(),
        p,
        n,
    );
    let kinds: Vec<BoundedKind> = lights.lights.iter().map(bounded_kind).collect();
    let fog = lights.fog.as_ref().map(bound::fog_inputs);
    let bm = BoundedMaterial::input(&m);
    let b = bound::shade(
        &bm,
        Bounded3::input(lights.ambient),
        &kinds,
        fog,
        b3(x.p),
        b3(x.n),
    );
    three(v, b)
}

/// A light's inputs for the bound.
fn bounded_kind(l: &ViewLight) -> BoundedKind {
    let bl = |position, intensity, attenuation, direction, cos: f64| BoundedLight {
        position: Bounded3::input(position),
        intensity: Bounded3::input(intensity),
        attenuation: Bounded3::input(attenuation),
        direction: Bounded3::input(direction),
        cos_cutoff: Bounded::input(cos),
    };
    match l {
        ViewLight::Point(p) => {
            BoundedKind::Point(bl(p.position, p.intensity, p.attenuation, DVec3::ZERO, 0.0))
        }
        ViewLight::Directional(d) => BoundedKind::Directional {
            direction: Bounded3::input(d.direction),
            intensity: Bounded3::input(d.intensity),
        },
        ViewLight::Spot(s) => BoundedKind::Spot(bl(
            s.position,
            s.intensity,
            s.attenuation,
            s.direction,
            s.cos_cutoff,
        )),
    }
}

/// The light of a light-term sample, in view space.
fn light_of(l: &LightInput) -> ViewLight {
    match l {
        LightInput::Point(x) => ViewLight::Point(ViewPointLight {
            position: d3(x.position),
            intensity: d3(x.intensity),
            attenuation: d3(x.attenuation),
        }),
        LightInput::Directional(x) => ViewLight::Directional(ViewDirectionalLight {
            direction: d3(x.direction),
            intensity: d3(x.intensity),
        }),
        LightInput::Spot(x) => ViewLight::Spot(ViewSpotLight {
            position: d3(x.position),
            intensity: d3(x.intensity),
            attenuation: d3(x.attenuation),
            direction: d3(x.direction),
            cos_cutoff: f64::from(x.cos_cutoff),
        }),
    }
}

/// A light's term (`shadePLight`, `shadeDLight`, `shadeSLight`) of a sample: f64 and bound.
fn light_term(l: &LightInput) -> (DVec3, Bounded3) {
    let s = l.surface();
    let (m, p, n) = (material_of(s), d3(s.p), d3(s.n));
    let v = (-p).normalize();
    let light = light_of(l);
    let value = reference::contribution(&m, &light, p, n, v);
    let bm = BoundedMaterial::input(&m);
    let (bp, bn) = (b3(s.p), b3(s.n));
    let bv = bp.neg().normalize();
    let b = match bounded_kind(&light) {
        BoundedKind::Point(l) => bound::point(&bm, &l, bp, bn, bv),
        BoundedKind::Directional {
            direction,
            intensity,
        } => bound::directional(&bm, direction, intensity, bn, bv),
        BoundedKind::Spot(l) => bound::spot(&bm, &l, bp, bn, bv),
    };
    (value, b)
}

/// The range every output of a function must be in.
pub(crate) fn range(f: ProbeFunction) -> (f64, f64) {
    match f {
        ProbeFunction::Attenuation => (0.0, f64::from(f32::MAX)),
        // two terms, each clamped to [0, 1]
        ProbeFunction::Light(_) => (0.0, 2.0),
        ProbeFunction::Specular
        | ProbeFunction::Cone
        | ProbeFunction::Fog
        | ProbeFunction::Shade => (0.0, 1.0),
    }
}
