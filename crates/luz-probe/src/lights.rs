//! The regions of the light terms (`shadePLight`, `shadeDLight`, `shadeSLight`) and of
//! `shadeFragment`, and the lights of the runs.

use glam::{DVec3, dvec3};
use luz_model::LightKind;
use luz_render::probe::functions::{
    DirectionalInput, FunctionInput, LightInput, PointInput, ProbeFunction, ProbeLights, SpotInput,
};
use luz_scene::{Fog, ViewDirectionalLight, ViewLight, ViewLights, ViewPointLight, ViewSpotLight};

use crate::region::{Draw, Region, at_angle, material_and_surface, scaled_normal};
use crate::sampling::{Rng, d3, f3};

/// Coordinates of 10⁶, where Pl − P cancels.
pub(crate) const LARGE: DVec3 = DVec3::new(1e6, -1e6, -1e6);

/// Whether a kind's lights have a position (and attenuation): their terms are probed over
/// the regions of distance, and first in the report.
pub(crate) fn has_position(kind: LightKind) -> bool {
    match kind {
        LightKind::Point | LightKind::Spot => true,
        LightKind::Directional => false,
    }
}

/// The regions of a kind's light term.
pub(crate) fn light_regions(kind: LightKind) -> Vec<Region> {
    match kind {
        LightKind::Point => positional_regions(kind, |s| {
            LightInput::Point(PointInput {
                surface: s.surface,
                position: s.position,
                intensity: s.intensity,
                attenuation: s.attenuation,
            })
        }),
        LightKind::Spot => {
            let mut out = positional_regions(kind, LightInput::Spot);
            out.extend(spot_regions());
            out
        }
        LightKind::Directional => directional_regions(),
    }
}

/// A sample of a light with a position and a direction: a point light 0.5–10 away from the
/// surface point, pointing near it with a cone of 5°–60° that the point is inside or outside
/// of. A point light's sample is its first part.
pub(crate) fn light_sample(r: &mut Rng) -> SpotInput {
    let surface = material_and_surface(r);
    let (p, n) = (d3(surface.p), d3(surface.n));
    let to_light = {
        let t = r.uniform(0.0, 1.5);
        at_angle(r, n, t)
    };
    let position = f3(p + to_light * r.uniform(0.5, 10.0));
    let intensity = f3(r.colour());
    let attenuation = dvec3(
        r.uniform(0.5, 1.5),
        r.uniform(0.0, 0.5),
        r.uniform(0.0, 0.5),
    );
    let alpha = r.uniform(5.0, 60.0).to_radians();
    let direction = {
        let t = r.uniform(0.0, 1.5 * alpha);
        at_angle(r, -to_light, t)
    };
    SpotInput {
        surface,
        position,
        intensity,
        attenuation: f3(attenuation),
        direction: f3(direction),
        cos_cutoff: alpha.cos() as f32,
    }
}

/// The light at `d` from the surface point, along the same direction.
fn light_at_distance(x: &mut SpotInput, d: f64) {
    let (p, pl) = (d3(x.surface.p), d3(x.position));
    x.position = f3(p + (pl - p).normalize() * d);
}

/// The surface point and the light moved by `offset` (large coordinates).
pub(crate) fn moved(x: &mut SpotInput, offset: DVec3) {
    let (p, pl) = (d3(x.surface.p), d3(x.position));
    x.surface.p = f3(p + offset);
    x.position = f3(pl + offset);
}

/// The spot's direction exactly at its cone's edge from the surface point (in f64).
pub(crate) fn at_cone_edge(r: &mut Rng, x: &mut SpotInput) {
    let (p, pl) = (d3(x.surface.p), d3(x.position));
    let alpha = f64::from(x.cos_cutoff).acos();
    x.direction = f3(at_angle(r, (p - pl).normalize(), alpha));
}

/// How a light sample changes for a region.
type Change = fn(&mut Rng, &mut SpotInput);

/// A region of a light term: `change` applied to a light sample, cut to the kind's input.
fn light_region(
    kind: LightKind,
    cut: fn(SpotInput) -> LightInput,
    name: &'static str,
    change: Change,
) -> Region {
    let draw: Draw = Box::new(move |r| {
        let mut x = light_sample(r);
        change(r, &mut x);
        FunctionInput::Light(cut(x))
    });
    Region::new(ProbeFunction::Light(kind), name, draw)
}

/// The regions of a light with a position: distance, attenuation, shininess, normals and
/// denormals.
fn positional_regions(kind: LightKind, cut: fn(SpotInput) -> LightInput) -> Vec<Region> {
    let changes: [(&'static str, Change); 13] = [
        ("typical", |_, _| {}),
        ("light on the surface (d = 0)", |_, x| {
            x.position = x.surface.p
        }),
        ("d -> 0 (1e-45 to 1e-3)", |r, x| {
            light_at_distance(x, f64::from(r.bits(1e-45, 1e-3)))
        }),
        ("far (d 1e3 to 1e19)", |r, x| {
            light_at_distance(x, f64::from(r.bits(1e3, 1e19)))
        }),
        ("far (d 1e19 to 1e30, d^2 overflows)", |r, x| {
            light_at_distance(x, f64::from(r.bits(1e19, 1e30)))
        }),
        ("large coordinates (1e6)", |_, x| moved(x, LARGE)),
        ("k0 -> 0 alone", |r, x| {
            x.attenuation = f3(dvec3(f64::from(r.bits(1e-45, 1e-3)), 0.0, 0.0))
        }),
        ("k1 alone", |r, x| {
            x.attenuation = f3(dvec3(0.0, f64::from(r.bits(1e-3, 10.0)), 0.0))
        }),
        ("k2 alone", |r, x| {
            x.attenuation = f3(dvec3(0.0, 0.0, f64::from(r.bits(1e-3, 10.0))))
        }),
        ("shininess 0", |_, x| x.surface.shininess = 0.0),
        ("shininess 1e6", |_, x| x.surface.shininess = 1e6),
        ("normal not unit length (1e-3 to 1e3)", |r, x| {
            x.surface.n = scaled_normal(r, x.surface.n)
        }),
        ("denormal inputs", |r, x| {
            let s = &mut x.surface;
            for v in [&mut s.ka[0], &mut s.shininess, &mut s.kd[0], &mut s.ks[0]] {
                *v = r.bits(1e-45, 1e-38);
            }
            for v in &mut x.intensity {
                *v = r.bits(1e-45, 1e-38);
            }
        }),
    ];
    changes
        .into_iter()
        .map(|(name, change)| light_region(kind, cut, name, change))
        .collect()
}

fn spot_regions() -> Vec<Region> {
    let region = |name, change| light_region(LightKind::Spot, LightInput::Spot, name, change);
    vec![
        region("cone edge (exactly at cos a)", at_cone_edge),
        region("cone a = 0", |_, x| x.cos_cutoff = 1.0),
        region("cone a = 180", |_, x| x.cos_cutoff = -1.0),
    ]
}

/// A directional light sample, its direction (the way the light travels) at an angle from N
/// whose cosine is `ndotl`, else drawn.
fn directional_sample(r: &mut Rng, ndotl: Option<f64>) -> DirectionalInput {
    let s = light_sample(r);
    let n = d3(s.surface.n);
    // The draw is made whether it is used or not, so that the samples stay as they are.
    let drawn = r.uniform(0.0, 1.5);
    let theta = ndotl.map_or(drawn, |c| c.acos());
    DirectionalInput {
        surface: s.surface,
        direction: f3(-at_angle(r, n.normalize(), theta)),
        intensity: s.intensity,
    }
}

fn directional_regions() -> Vec<Region> {
    let region = |name, draw: fn(&mut Rng) -> DirectionalInput| {
        let draw: Draw = Box::new(move |r| FunctionInput::Light(LightInput::Directional(draw(r))));
        Region::new(ProbeFunction::Light(LightKind::Directional), name, draw)
    };
    vec![
        region("typical", |r| directional_sample(r, None)),
        region("NdotL = 0", |r| directional_sample(r, Some(0.0))),
        region("NdotL either side of 0 (+-1e-45 to 1e-3)", |r| {
            let c = f64::from(r.signed_bits(1e-45, 1e-3));
            directional_sample(r, Some(c))
        }),
        region("shininess 0", |r| {
            let mut x = directional_sample(r, None);
            x.surface.shininess = 0.0;
            x
        }),
        region("shininess 1e6", |r| {
            let mut x = directional_sample(r, None);
            x.surface.shininess = 1e6;
            x
        }),
        region("normal not unit length (1e-3 to 1e3)", |r| {
            let mut x = directional_sample(r, None);
            x.surface.n = scaled_normal(r, x.surface.n);
            x
        }),
    ]
}

/// The lights of a scene like the practical's: a point, a directional and a spot light, fog.
pub(crate) fn scene_lights(point_at: DVec3, attenuation: DVec3, density: f64) -> ProbeLights {
    ProbeLights {
        ambient: dvec3(0.1, 0.1, 0.1),
        lights: ViewLights::new([
            ViewLight::Point(ViewPointLight {
                position: point_at,
                intensity: dvec3(0.9, 0.9, 0.8),
                attenuation,
            }),
            ViewLight::Directional(ViewDirectionalLight {
                direction: dvec3(-1.0, -1.0, -1.0).normalize(),
                intensity: dvec3(0.3, 0.3, 0.3),
            }),
            ViewLight::Spot(ViewSpotLight {
                position: DVec3::ZERO,
                direction: DVec3::NEG_Z,
                cos_cutoff: 20f64.to_radians().cos(),
                intensity: DVec3::ONE,
                attenuation: dvec3(1.0, 0.0, 0.01),
            }),
        ]),
        fog: Some(Fog {
            color: dvec3(0.2, 0.25, 0.4),
            density,
        }),
    }
}

/// The lights the single functions' runs are compiled with: one of each kind, and fog.
pub(crate) fn all_kinds() -> ProbeLights {
    scene_lights(dvec3(2.0, 2.0, 0.0), dvec3(1.0, 0.0, 0.2), 0.05)
}

/// The light on the surface of `shadeFragment`'s "light on the surface" region.
const ON_SURFACE: DVec3 = DVec3::new(0.5, -0.25, -4.0);

pub(crate) fn shade_regions() -> Vec<Region> {
    let typical = dvec3(1.0, 0.0, 0.2);
    let region = |name, lights, draw: fn(&mut Rng) -> FunctionInput| {
        Region::new(ProbeFunction::Shade, name, Box::new(draw)).with_lights(lights)
    };
    let plain = |r: &mut Rng| FunctionInput::Shade(material_and_surface(r));
    vec![
        region(
            "scene (point, directional, spot, fog)",
            scene_lights(dvec3(2.0, 2.0, 0.0), typical, 0.05),
            plain,
        ),
        region(
            "light on the surface (d = 0)",
            scene_lights(ON_SURFACE, typical, 0.05),
            |r| {
                let mut x = material_and_surface(r);
                x.p = f3(ON_SURFACE);
                FunctionInput::Shade(x)
            },
        ),
        region(
            "far light (d 1e30)",
            scene_lights(dvec3(0.0, 0.0, 1e30), typical, 0.05),
            plain,
        ),
        region(
            "k0 -> 0 (1e-45)",
            scene_lights(dvec3(2.0, 2.0, 0.0), dvec3(1e-45, 0.0, 0.0), 0.05),
            plain,
        ),
        region(
            "fog density 1e6",
            scene_lights(dvec3(2.0, 2.0, 0.0), typical, 1e6),
            plain,
        ),
        region(
            "normal not unit length (1e-3 to 1e3)",
            scene_lights(dvec3(2.0, 2.0, 0.0), typical, 0.05),
            |r| {
                let mut x = material_and_surface(r);
                x.n = scaled_normal(r, x.n);
                FunctionInput::Shade(x)
            },
        ),
    ]
}
