//! The regions of each function's inputs: a typical one, and one per named point (d = 0,
//! shininess 0, the cone's exact edge, ...) or range of extremes, the other inputs drawn
//! around them. docs/precision.md lists them.

use glam::{DVec3, dvec3};
use luz_model::LightKind;
use luz_render::probe::functions::{
    AttenuationInput, ConeInput, FogInput, FunctionInput, ProbeFunction, SpecularInput,
};

use crate::lights::{
    LARGE, at_cone_edge, has_position, light_regions, light_sample, moved, shade_regions,
};
use crate::region::{Draw, Region, at_angle, scaled_normal};
use crate::sampling::{Rng, f3};

/// Every region of every function, in the order of the report: the functions the light terms
/// call, the terms of the lights with a position, those of the others, `shadeFragment`.
pub fn regions() -> Vec<Region> {
    let mut all = attenuation_regions();
    all.extend(specular_regions());
    all.extend(cone_regions());
    all.extend(fog_regions());
    let mut kinds = LightKind::ALL;
    kinds.sort_by_key(|k| !has_position(*k));
    for kind in kinds {
        all.extend(light_regions(kind));
    }
    all.extend(shade_regions());
    all
}

fn attenuation(k: DVec3, d: f32) -> FunctionInput {
    FunctionInput::Attenuation(AttenuationInput { k: f3(k), d })
}

fn typical_k(r: &mut Rng) -> DVec3 {
    dvec3(
        r.uniform(0.5, 1.5),
        r.uniform(0.0, 0.5),
        r.uniform(0.0, 0.5),
    )
}

fn attenuation_regions() -> Vec<Region> {
    let region = |name, draw: fn(&mut Rng) -> FunctionInput| {
        Region::new(ProbeFunction::Attenuation, name, Box::new(draw))
    };
    vec![
        region("typical (d 1e-3 to 1e3)", |r| {
            let k = typical_k(r);
            attenuation(k, r.bits(1e-3, 1e3))
        }),
        region("d = 0", |r| attenuation(typical_k(r), 0.0)),
        region("d -> 0 (1e-45 to 1e-3)", |r| {
            let k = typical_k(r);
            attenuation(k, r.bits(1e-45, 1e-3))
        }),
        region("far (d 1e3 to 1e19)", |r| {
            let k = typical_k(r);
            attenuation(k, r.bits(1e3, 1e19))
        }),
        region("far (d 1e19 to 1e30, d^2 overflows)", |r| {
            let k = typical_k(r);
            attenuation(k, r.bits(1e19, 1e30))
        }),
        region("k0 -> 0 alone", |r| {
            let k = dvec3(f64::from(r.bits(1e-45, 1e-3)), 0.0, 0.0);
            attenuation(k, r.bits(1e-3, 1e3))
        }),
        region("k1 alone", |r| {
            let k = dvec3(0.0, f64::from(r.bits(1e-3, 10.0)), 0.0);
            attenuation(k, r.bits(1e-3, 1e3))
        }),
        region("k2 alone", |r| {
            let k = dvec3(0.0, 0.0, f64::from(r.bits(1e-3, 10.0)));
            attenuation(k, r.bits(1e-3, 1e3))
        }),
        region("denormal inputs", |r| {
            let k = dvec3(
                f64::from(r.bits(1e-45, 1e-38)),
                f64::from(r.bits(1e-45, 1e-38)),
                f64::from(r.bits(1e-45, 1e-38)),
            );
            attenuation(k, r.bits(1e-45, 1e3))
        }),
    ]
}

/// Specular samples: N, L with N·L = `ndotl`, V near R, shininess `s`.
fn specular_sample(r: &mut Rng, ndotl: f64, s: f32) -> SpecularInput {
    let n = r.unit();
    let l = at_angle(r, n, ndotl.clamp(-1.0, 1.0).acos());
    let refl = 2.0 * n.dot(l) * n - l;
    let v = {
        let t = r.uniform(0.0, 0.5);
        at_angle(r, refl, t)
    };
    SpecularInput {
        n: f3(n),
        l: f3(l),
        v: f3(v),
        shininess: s,
    }
}

/// A specular sample with N·L in [0.05, 1) and shininess from `shininess`.
fn specular_with(r: &mut Rng, shininess: fn(&mut Rng) -> f32) -> SpecularInput {
    let c = r.uniform(0.05, 1.0);
    let s = shininess(r);
    specular_sample(r, c, s)
}

fn specular_regions() -> Vec<Region> {
    let region = |name, draw: fn(&mut Rng) -> SpecularInput| {
        let draw: Draw = Box::new(move |r| FunctionInput::Specular(draw(r)));
        Region::new(ProbeFunction::Specular, name, draw)
    };
    vec![
        region("typical (shininess 1 to 128)", |r| {
            specular_with(r, |r| r.bits(1.0, 128.0))
        }),
        region("shininess 0", |r| specular_with(r, |_| 0.0)),
        region("shininess 1e-3", |r| specular_with(r, |_| 1e-3)),
        region("shininess 1e4", |r| specular_with(r, |_| 1e4)),
        region("shininess 1e6", |r| specular_with(r, |_| 1e6)),
        region("NdotL = 0", |r| {
            let b = r.bits(1.0, 128.0);
            specular_sample(r, 0.0, b)
        }),
        region("NdotL either side of 0 (+-1e-45 to 1e-3)", |r| {
            let c = f64::from(r.signed_bits(1e-45, 1e-3));
            let b = r.bits(1.0, 128.0);
            specular_sample(r, c, b)
        }),
        region("normal not unit length (1e-3 to 1e3)", |r| {
            let mut x = specular_with(r, |r| r.bits(1.0, 128.0));
            x.n = scaled_normal(r, x.n);
            x
        }),
        region("denormal shininess", |r| {
            specular_with(r, |r| r.bits(1e-45, 1e-38))
        }),
    ]
}

/// What a cone sample changes in a spot light's sample.
#[derive(Clone, Copy)]
struct ConeCase {
    /// The direction exactly at the cone's edge.
    edge: bool,
    cos: Option<f32>,
    offset: DVec3,
    /// The light on the surface point.
    on_surface: bool,
}

const CONE: ConeCase = ConeCase {
    edge: false,
    cos: None,
    offset: DVec3::ZERO,
    on_surface: false,
};

/// A cone sample from a spot light's sample: light position, P, D, cos α, N.
fn cone_sample(r: &mut Rng, case: ConeCase) -> FunctionInput {
    let mut s = light_sample(r);
    if let Some(c) = case.cos {
        s.cos_cutoff = c;
    }
    if case.edge {
        at_cone_edge(r, &mut s);
    }
    moved(&mut s, case.offset);
    if case.on_surface {
        s.position = s.surface.p;
    }
    FunctionInput::Cone(ConeInput {
        light_position: s.position,
        p: s.surface.p,
        direction: s.direction,
        cos_cutoff: s.cos_cutoff,
        n: s.surface.n,
    })
}

fn cone_regions() -> Vec<Region> {
    let region = |name, case: ConeCase| {
        let draw: Draw = Box::new(move |r| cone_sample(r, case));
        Region::new(ProbeFunction::Cone, name, draw)
    };
    vec![
        region("typical (a 5 to 60)", CONE),
        region("exactly at cos a", ConeCase { edge: true, ..CONE }),
        region(
            "a = 0",
            ConeCase {
                cos: Some(1.0),
                ..CONE
            },
        ),
        region(
            "a = 180",
            ConeCase {
                cos: Some(-1.0),
                ..CONE
            },
        ),
        region(
            "large coordinates (1e6)",
            ConeCase {
                offset: LARGE,
                ..CONE
            },
        ),
        region(
            "light on the surface (d = 0)",
            ConeCase {
                on_surface: true,
                ..CONE
            },
        ),
    ]
}

/// Fog samples: colour, density, c, P with depth z.
fn fog_sample(r: &mut Rng, density: f32, z: f32) -> FunctionInput {
    let colour = f3(r.colour());
    let c = f3(r.colour());
    let p = dvec3(r.uniform(-5.0, 5.0), r.uniform(-5.0, 5.0), -f64::from(z));
    FunctionInput::Fog(FogInput {
        colour,
        density,
        c,
        p: f3(p),
    })
}

fn fog_regions() -> Vec<Region> {
    let region = |name, draw: fn(&mut Rng) -> FunctionInput| {
        Region::new(ProbeFunction::Fog, name, Box::new(draw))
    };
    vec![
        region("typical (density 1e-3 to 1, z 0.1 to 100)", |r| {
            let d = r.bits(1e-3, 1.0);
            let z = r.bits(0.1, 100.0);
            fog_sample(r, d, z)
        }),
        region("density 0", |r| {
            let z = r.bits(0.1, 100.0);
            fog_sample(r, 0.0, z)
        }),
        region("density 1e6", |r| {
            let z = r.bits(0.1, 100.0);
            fog_sample(r, 1e6, z)
        }),
        region("depth to the far plane (z 100 to 1e6)", |r| {
            let d = r.bits(1e-3, 1.0);
            let z = r.bits(100.0, 1e6);
            fog_sample(r, d, z)
        }),
        region("denormal density", |r| {
            let d = r.bits(1e-45, 1e-38);
            let z = r.bits(0.1, 100.0);
            fog_sample(r, d, z)
        }),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_function_has_regions_that_draw_its_inputs() {
        let regions = regions();
        let mut r = Rng(1);
        for region in &regions {
            for _ in 0..10 {
                assert_eq!((region.draw)(&mut r).function(), region.function);
            }
        }
        for f in ProbeFunction::ALL {
            assert!(
                regions.iter().any(|g| g.function == f),
                "{f:?} has no region"
            );
        }
    }
}
