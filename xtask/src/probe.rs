//! `cargo xtask probe`: every function of `shaders/lighting.glsl` (and `shadeFragment`) run on
//! the adapter, in a compute and in a fragment shader, over regions of its inputs sampled as
//! f32 bit patterns, and held sample by sample against the same formula in f64
//! (luz-reference) within the bound the Vulkan specification's precision table allows
//! (`luz_reference::precision`). docs/precision.md explains the bounds and the figures.
//!
//! Exit codes: 0 every sample within its bound, finite and in range; 1 a bound broken, or an
//! output not finite or out of range; 2 usage, or no adapter.

use std::ops::Neg;

use clap::ValueEnum;
use glam::{DVec3, dvec3};
use luz_reference::lights as reference;
use luz_reference::precision::{
    self as bound, Bounded, Bounded3, BoundedKind, BoundedLight, BoundedMaterial,
};
use luz_render::Gpu;
use luz_render::probe::functions::{
    FunctionSample, PROBE_ARGS, ProbeFunction, ProbeLights, ProbeStage, run_functions,
};
use luz_scene::{
    Fog, Material, ViewDirectionalLight, ViewLight, ViewLights, ViewPointLight, ViewSpotLight,
};
use serde_json::{Value, json};

use crate::Failure;

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// A table for a person, and the worst input of every case that fails.
    Human,
    /// One JSON object per case a line, then a summary object.
    Json,
}

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Samples per case (function × region × stage).
    #[arg(long, value_name = "N", default_value_t = 1000, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    pub samples: u32,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Human)]
    pub format: Format,
    /// The adapter whose name contains NAME (default: WGPU_ADAPTER_NAME, else the first).
    #[arg(long, value_name = "NAME")]
    pub adapter: Option<String>,
    /// The seed of the sampling (the same seed gives the same inputs).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

type Args32 = [f32; PROBE_ARGS];

/// SplitMix64: deterministic, so that a seed reproduces its inputs.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in [lo, hi).
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// An f32 drawn uniformly among the bit patterns from `lo` to `hi` (Herbie's sampling:
    /// every binade is as likely as any other, so the extremes are hit).
    fn bits(&mut self, lo: f32, hi: f32) -> f32 {
        let (a, b) = (ordered(lo), ordered(hi));
        let span = (b - a) as u64 + 1;
        unordered(a + (self.next() % span) as i64)
    }

    /// ±bits(lo, hi).
    fn signed_bits(&mut self, lo: f32, hi: f32) -> f32 {
        let x = self.bits(lo, hi);
        if self.next() & 1 == 0 { x } else { -x }
    }

    fn unit(&mut self) -> DVec3 {
        loop {
            let v = dvec3(
                self.uniform(-1.0, 1.0),
                self.uniform(-1.0, 1.0),
                self.uniform(-1.0, 1.0),
            );
            let l = v.length();
            if l > 0.1 && l <= 1.0 {
                return v / l;
            }
        }
    }

    fn colour(&mut self) -> DVec3 {
        dvec3(
            self.uniform(0.0, 1.0),
            self.uniform(0.0, 1.0),
            self.uniform(0.0, 1.0),
        )
    }
}

/// f32 bit patterns as integers in the order of the values (−0 and +0 the same).
fn ordered(x: f32) -> i64 {
    let b = x.to_bits();
    if b >> 31 == 1 {
        -i64::from(b & 0x7fff_ffff)
    } else {
        i64::from(b)
    }
}

fn unordered(k: i64) -> f32 {
    if k < 0 {
        f32::from_bits((-k) as u32 | 0x8000_0000)
    } else {
        f32::from_bits(k as u32)
    }
}

/// The distance in f32 ULP between `g` and `r` rounded to f32.
fn ulp_distance(g: f32, r: f64) -> f64 {
    if g.is_nan() || r.is_nan() {
        return f64::INFINITY;
    }
    (ordered(g) - ordered(r as f32)).unsigned_abs() as f64
}

/// What a sample's floats mean, per function (`ProbeFunction`'s layout).
fn arg_names(f: ProbeFunction) -> Vec<String> {
    let v3 = |n: &str| {
        [0, 1, 2]
            .map(|i| format!("{n}.{}", ["x", "y", "z"][i]))
            .to_vec()
    };
    let material = || {
        let mut m = v3("ka");
        m.push("shininess".into());
        m.extend(v3("kd"));
        m.extend(v3("ks"));
        m.extend(v3("P"));
        m.extend(v3("N"));
        m
    };
    let names: Vec<String> = match f {
        ProbeFunction::Attenuation => [v3("k"), vec!["d".into()]].concat(),
        ProbeFunction::Specular => [v3("N"), v3("L"), v3("V"), vec!["shininess".into()]].concat(),
        ProbeFunction::Cone => [v3("Pl"), v3("P"), v3("D"), vec!["cos".into()], v3("N")].concat(),
        ProbeFunction::Fog => [v3("colour"), vec!["density".into()], v3("c"), v3("P")].concat(),
        ProbeFunction::Point => [material(), v3("Pl"), v3("Il"), v3("k")].concat(),
        ProbeFunction::Directional => [material(), v3("D"), v3("Il")].concat(),
        ProbeFunction::Spot => [
            material(),
            v3("Pl"),
            v3("Il"),
            v3("k"),
            v3("D"),
            vec!["cos".into()],
        ]
        .concat(),
        ProbeFunction::Shade => material(),
    };
    names
}

fn put3(x: &mut Args32, at: usize, v: DVec3) {
    x[at] = v.x as f32;
    x[at + 1] = v.y as f32;
    x[at + 2] = v.z as f32;
}

fn get3(x: &Args32, at: usize) -> DVec3 {
    dvec3(f64::from(x[at]), f64::from(x[at + 1]), f64::from(x[at + 2]))
}

fn b3(x: &Args32, at: usize) -> Bounded3 {
    Bounded3::input(get3(x, at))
}

fn b1(x: &Args32, at: usize) -> Bounded {
    Bounded::input(f64::from(x[at]))
}

fn material_of(x: &Args32) -> Material {
    Material {
        ka: get3(x, 0),
        shininess: f64::from(x[3]),
        kd: get3(x, 4),
        ks: get3(x, 7),
    }
}

/// The f64 value (luz-reference) and the bound (luz_reference::precision) of one sample: up to
/// three channels.
fn expected(f: ProbeFunction, x: &Args32, lights: &ProbeLights) -> Vec<(f64, Bounded)> {
    let one = |v: f64, b: Bounded| vec![(v, b)];
    let three = |v: DVec3, b: Bounded3| (0..3).map(|i| (v[i], b.0[i])).collect();
    match f {
        ProbeFunction::Attenuation => {
            let (k, d) = (get3(x, 0), f64::from(x[3]));
            one(
                reference::attenuation(k, d),
                bound::attenuation(b3(x, 0), b1(x, 3)),
            )
        }
        ProbeFunction::Specular => {
            let (n, l, v) = (get3(x, 0), get3(x, 3), get3(x, 6));
            let s = f64::from(x[9]);
            let (bn, bl) = (b3(x, 0), b3(x, 3));
            let b = bound::specular_factor(bn, bl, b3(x, 6), bn.dot(bl), b1(x, 9));
            one(reference::specular_factor(n, l, v, n.dot(l), s), b)
        }
        ProbeFunction::Cone => {
            let (l, _) = reference::to_light(get3(x, 0), get3(x, 3), get3(x, 10));
            let inside = reference::inside_cone(l, get3(x, 6), f64::from(x[9]));
            let (bl, _) = bound::to_light(b3(x, 0), b3(x, 3), b3(x, 10));
            let (_, edge) = bound::inside_cone(bl, b3(x, 6), b1(x, 9));
            let v = if inside { 1.0 } else { 0.0 };
            let mut b = Bounded::exact(v);
            b.edge = edge;
            one(v, b)
        }
        ProbeFunction::Fog => {
            let fog = Fog {
                color: get3(x, 0),
                density: f64::from(x[3]),
            };
            let v = luz_reference::apply_fog(get3(x, 4), &fog, get3(x, 7));
            three(v, bound::apply_fog(b3(x, 0), b1(x, 3), b3(x, 4), b3(x, 7)))
        }
        ProbeFunction::Shade => {
            let (m, p, n) = (material_of(x), get3(x, 10), get3(x, 13));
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
                b3(x, 10),
                b3(x, 13),
            );
            three(v, b)
        }
        _ => {
            let (v, b) = light_term(f, x);
            three(v, b)
        }
    }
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

/// The light of a light-term sample (x[16..]).
fn light_of(f: ProbeFunction, x: &Args32) -> ViewLight {
    match f {
        ProbeFunction::Point => ViewLight::Point(ViewPointLight {
            position: get3(x, 16),
            intensity: get3(x, 19),
            attenuation: get3(x, 22),
        }),
        ProbeFunction::Directional => ViewLight::Directional(ViewDirectionalLight {
            direction: get3(x, 16),
            intensity: get3(x, 19),
        }),
        _ => ViewLight::Spot(ViewSpotLight {
            position: get3(x, 16),
            intensity: get3(x, 19),
            attenuation: get3(x, 22),
            direction: get3(x, 25),
            cos_cutoff: f64::from(x[28]),
        }),
    }
}

/// `shadePLight`, `shadeDLight` or `shadeSLight` of a sample: f64 and bound.
fn light_term(f: ProbeFunction, x: &Args32) -> (DVec3, Bounded3) {
    let (m, p, n) = (material_of(x), get3(x, 10), get3(x, 13));
    let v = (-p).normalize();
    let light = light_of(f, x);
    let value = reference::contribution(&m, &light, p, n, v);
    let bm = BoundedMaterial::input(&m);
    let (bp, bn) = (b3(x, 10), b3(x, 13));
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
fn range(f: ProbeFunction) -> (f64, f64) {
    match f {
        ProbeFunction::Attenuation => (0.0, f64::from(f32::MAX)),
        // two terms, each clamped to [0, 1]
        ProbeFunction::Point | ProbeFunction::Directional | ProbeFunction::Spot => (0.0, 2.0),
        _ => (0.0, 1.0),
    }
}

/// A region of a function's inputs: its name, the lights of a `shadeFragment` region, and how
/// a sample is drawn.
struct Region {
    function: ProbeFunction,
    name: &'static str,
    lights: Option<ProbeLights>,
    draw: fn(&mut Rng) -> Args32,
}

/// A direction at angle `theta` from the unit vector `a`.
fn at_angle(r: &mut Rng, a: DVec3, theta: f64) -> DVec3 {
    let w = r.unit();
    let u = (w - w.dot(a) * a).normalize_or(a.any_orthonormal_vector());
    theta.cos() * a + theta.sin() * u
}

/// A surface point in front of the camera and its normal, facing it.
fn surface(r: &mut Rng) -> (DVec3, DVec3) {
    let p = dvec3(
        r.uniform(-5.0, 5.0),
        r.uniform(-5.0, 5.0),
        r.uniform(-20.0, -1.0),
    );
    let n = r.unit();
    (p, if n.dot(-p) < 0.0 { -n } else { n })
}

/// A material (x[0..10]), P and N (x[10..16]), with shininess in [1, 128].
fn material_and_surface(r: &mut Rng) -> Args32 {
    let mut x = [0.0; PROBE_ARGS];
    put3(&mut x, 0, r.colour());
    x[3] = r.bits(1.0, 128.0);
    put3(&mut x, 4, r.colour());
    put3(&mut x, 7, r.colour());
    let (p, n) = surface(r);
    put3(&mut x, 10, p);
    put3(&mut x, 13, n);
    x
}

/// A point light 0.5–10 away from the surface point (or a spot pointing near it, with a cone
/// of 5°–60° that the point is inside or outside of).
fn light_sample(r: &mut Rng) -> Args32 {
    let mut x = material_and_surface(r);
    let (p, n) = (get3(&x, 10), get3(&x, 13));
    let to_light = {
        let t = r.uniform(0.0, 1.5);
        at_angle(r, n, t)
    };
    put3(&mut x, 16, p + to_light * r.uniform(0.5, 10.0));
    put3(&mut x, 19, r.colour());
    put3(
        &mut x,
        22,
        dvec3(
            r.uniform(0.5, 1.5),
            r.uniform(0.0, 0.5),
            r.uniform(0.0, 0.5),
        ),
    );
    let alpha = r.uniform(5.0, 60.0).to_radians();
    put3(&mut x, 25, {
        let t = r.uniform(0.0, 1.5 * alpha);
        at_angle(r, -to_light, t)
    });
    x[28] = alpha.cos() as f32;
    x
}

/// The light at `d` from the surface point, along the same direction.
fn light_at_distance(x: &mut Args32, d: f64) {
    let (p, pl) = (get3(x, 10), get3(x, 16));
    put3(x, 16, p + (pl - p).normalize() * d);
}

/// The surface point and the light moved by `offset` (large coordinates).
fn moved(x: &mut Args32, offset: DVec3) {
    let (p, pl) = (get3(x, 10), get3(x, 16));
    put3(x, 10, p + offset);
    put3(x, 16, pl + offset);
}

/// The spot's direction exactly at its cone's edge from the surface point (in f64).
fn at_cone_edge(r: &mut Rng, x: &mut Args32) {
    let (p, pl) = (get3(x, 10), get3(x, 16));
    let alpha = f64::from(x[28]).acos();
    put3(x, 25, at_angle(r, (p - pl).normalize(), alpha));
}

const LARGE: DVec3 = DVec3::new(1e6, -1e6, -1e6);

fn light_regions(f: ProbeFunction) -> Vec<Region> {
    let region = |name, draw| Region {
        function: f,
        name,
        lights: None,
        draw,
    };
    let mut out = vec![
        region("typical", light_sample),
        region("light on the surface (d = 0)", |r| {
            let mut x = light_sample(r);
            x.copy_within(10..13, 16);
            x
        }),
        region("d -> 0 (1e-45 to 1e-3)", |r| {
            let mut x = light_sample(r);
            light_at_distance(&mut x, f64::from(r.bits(1e-45, 1e-3)));
            x
        }),
        region("far (d 1e3 to 1e19)", |r| {
            let mut x = light_sample(r);
            light_at_distance(&mut x, f64::from(r.bits(1e3, 1e19)));
            x
        }),
        region("far (d 1e19 to 1e30, d^2 overflows)", |r| {
            let mut x = light_sample(r);
            light_at_distance(&mut x, f64::from(r.bits(1e19, 1e30)));
            x
        }),
        region("large coordinates (1e6)", |r| {
            let mut x = light_sample(r);
            moved(&mut x, LARGE);
            x
        }),
        region("k0 -> 0 alone", |r| {
            let mut x = light_sample(r);
            put3(&mut x, 22, dvec3(f64::from(r.bits(1e-45, 1e-3)), 0.0, 0.0));
            x
        }),
        region("k1 alone", |r| {
            let mut x = light_sample(r);
            put3(&mut x, 22, dvec3(0.0, f64::from(r.bits(1e-3, 10.0)), 0.0));
            x
        }),
        region("k2 alone", |r| {
            let mut x = light_sample(r);
            put3(&mut x, 22, dvec3(0.0, 0.0, f64::from(r.bits(1e-3, 10.0))));
            x
        }),
    ];
    out.extend(common_regions(f));
    if f == ProbeFunction::Spot {
        out.extend(spot_regions());
    }
    out
}

/// Regions of every light term: shininess, normals, denormals.
fn common_regions(f: ProbeFunction) -> Vec<Region> {
    let region = |name, draw| Region {
        function: f,
        name,
        lights: None,
        draw,
    };
    vec![
        region("shininess 0", |r| {
            let mut x = light_sample(r);
            x[3] = 0.0;
            x
        }),
        region("shininess 1e6", |r| {
            let mut x = light_sample(r);
            x[3] = 1e6;
            x
        }),
        region("normal not unit length (1e-3 to 1e3)", |r| {
            let mut x = light_sample(r);
            let n = get3(&x, 13) * f64::from(r.bits(1e-3, 1e3));
            put3(&mut x, 13, n);
            x
        }),
        region("denormal inputs", |r| {
            let mut x = light_sample(r);
            for i in [0, 3, 4, 7, 19, 20, 21] {
                x[i] = r.bits(1e-45, 1e-38);
            }
            x
        }),
    ]
}

fn spot_regions() -> Vec<Region> {
    let region = |name, draw| Region {
        function: ProbeFunction::Spot,
        name,
        lights: None,
        draw,
    };
    vec![
        region("cone edge (exactly at cos a)", |r| {
            let mut x = light_sample(r);
            at_cone_edge(r, &mut x);
            x
        }),
        region("cone a = 0", |r| {
            let mut x = light_sample(r);
            x[28] = 1.0;
            x
        }),
        region("cone a = 180", |r| {
            let mut x = light_sample(r);
            x[28] = -1.0;
            x
        }),
    ]
}

/// Attenuation samples: k (x[0..3]) and d (x[3]).
fn attenuation_sample(k: DVec3, d: f32) -> Args32 {
    let mut x = [0.0; PROBE_ARGS];
    put3(&mut x, 0, k);
    x[3] = d;
    x
}

fn typical_k(r: &mut Rng) -> DVec3 {
    dvec3(
        r.uniform(0.5, 1.5),
        r.uniform(0.0, 0.5),
        r.uniform(0.0, 0.5),
    )
}

fn attenuation_regions() -> Vec<Region> {
    let region = |name, draw| Region {
        function: ProbeFunction::Attenuation,
        name,
        lights: None,
        draw,
    };
    vec![
        region("typical (d 1e-3 to 1e3)", |r| {
            let k = typical_k(r);
            attenuation_sample(k, r.bits(1e-3, 1e3))
        }),
        region("d = 0", |r| {
            let k = typical_k(r);
            attenuation_sample(k, 0.0)
        }),
        region("d -> 0 (1e-45 to 1e-3)", |r| {
            let k = typical_k(r);
            attenuation_sample(k, r.bits(1e-45, 1e-3))
        }),
        region("far (d 1e3 to 1e19)", |r| {
            let k = typical_k(r);
            attenuation_sample(k, r.bits(1e3, 1e19))
        }),
        region("far (d 1e19 to 1e30, d^2 overflows)", |r| {
            let k = typical_k(r);
            attenuation_sample(k, r.bits(1e19, 1e30))
        }),
        region("k0 -> 0 alone", |r| {
            let k = dvec3(f64::from(r.bits(1e-45, 1e-3)), 0.0, 0.0);
            attenuation_sample(k, r.bits(1e-3, 1e3))
        }),
        region("k1 alone", |r| {
            let k = dvec3(0.0, f64::from(r.bits(1e-3, 10.0)), 0.0);
            attenuation_sample(k, r.bits(1e-3, 1e3))
        }),
        region("k2 alone", |r| {
            let k = dvec3(0.0, 0.0, f64::from(r.bits(1e-3, 10.0)));
            attenuation_sample(k, r.bits(1e-3, 1e3))
        }),
        region("denormal inputs", |r| {
            let k = dvec3(
                f64::from(r.bits(1e-45, 1e-38)),
                f64::from(r.bits(1e-45, 1e-38)),
                f64::from(r.bits(1e-45, 1e-38)),
            );
            attenuation_sample(k, r.bits(1e-45, 1e3))
        }),
    ]
}

/// Specular samples: N, L with N·L = cos(theta), V near R, shininess `s`.
fn specular_sample(r: &mut Rng, ndotl: f64, s: f32) -> Args32 {
    let mut x = [0.0; PROBE_ARGS];
    let n = r.unit();
    let l = at_angle(r, n, ndotl.clamp(-1.0, 1.0).acos());
    let refl = 2.0 * n.dot(l) * n - l;
    let v = {
        let t = r.uniform(0.0, 0.5);
        at_angle(r, refl, t)
    };
    put3(&mut x, 0, n);
    put3(&mut x, 3, l);
    put3(&mut x, 6, v);
    x[9] = s;
    x
}

fn specular_regions() -> Vec<Region> {
    let region = |name, draw| Region {
        function: ProbeFunction::Specular,
        name,
        lights: None,
        draw,
    };
    vec![
        region("typical (shininess 1 to 128)", |r| {
            let c = r.uniform(0.05, 1.0);
            {
                let b = r.bits(1.0, 128.0);
                specular_sample(r, c, b)
            }
        }),
        region("shininess 0", |r| {
            let c = r.uniform(0.05, 1.0);
            specular_sample(r, c, 0.0)
        }),
        region("shininess 1e-3", |r| {
            let c = r.uniform(0.05, 1.0);
            specular_sample(r, c, 1e-3)
        }),
        region("shininess 1e4", |r| {
            let c = r.uniform(0.05, 1.0);
            specular_sample(r, c, 1e4)
        }),
        region("shininess 1e6", |r| {
            let c = r.uniform(0.05, 1.0);
            specular_sample(r, c, 1e6)
        }),
        region("NdotL = 0", |r| {
            let b = r.bits(1.0, 128.0);
            specular_sample(r, 0.0, b)
        }),
        region("NdotL either side of 0 (+-1e-45 to 1e-3)", |r| {
            let c = f64::from(r.signed_bits(1e-45, 1e-3));
            {
                let b = r.bits(1.0, 128.0);
                specular_sample(r, c, b)
            }
        }),
        region("normal not unit length (1e-3 to 1e3)", |r| {
            let c = r.uniform(0.05, 1.0);
            let mut x = {
                let b = r.bits(1.0, 128.0);
                specular_sample(r, c, b)
            };
            let n = get3(&x, 0) * f64::from(r.bits(1e-3, 1e3));
            put3(&mut x, 0, n);
            x
        }),
        region("denormal shininess", |r| {
            let c = r.uniform(0.05, 1.0);
            {
                let b = r.bits(1e-45, 1e-38);
                specular_sample(r, c, b)
            }
        }),
    ]
}

/// Cone samples from a spot light sample: light position, P, D, cos α, N.
fn cone_sample(
    r: &mut Rng,
    edge: bool,
    cos: Option<f32>,
    offset: DVec3,
    on_surface: bool,
) -> Args32 {
    let mut s = light_sample(r);
    if let Some(c) = cos {
        s[28] = c;
    }
    if edge {
        at_cone_edge(r, &mut s);
    }
    moved(&mut s, offset);
    if on_surface {
        s.copy_within(10..13, 16);
    }
    let mut x = [0.0; PROBE_ARGS];
    x[0..3].copy_from_slice(&s[16..19]);
    x[3..6].copy_from_slice(&s[10..13]);
    x[6..9].copy_from_slice(&s[25..28]);
    x[9] = s[28];
    x[10..13].copy_from_slice(&s[13..16]);
    x
}

fn cone_regions() -> Vec<Region> {
    let region = |name, draw| Region {
        function: ProbeFunction::Cone,
        name,
        lights: None,
        draw,
    };
    vec![
        region("typical (a 5 to 60)", |r| {
            cone_sample(r, false, None, DVec3::ZERO, false)
        }),
        region("exactly at cos a", |r| {
            cone_sample(r, true, None, DVec3::ZERO, false)
        }),
        region("a = 0", |r| {
            cone_sample(r, false, Some(1.0), DVec3::ZERO, false)
        }),
        region("a = 180", |r| {
            cone_sample(r, false, Some(-1.0), DVec3::ZERO, false)
        }),
        region("large coordinates (1e6)", |r| {
            cone_sample(r, false, None, LARGE, false)
        }),
        region("light on the surface (d = 0)", |r| {
            cone_sample(r, false, None, DVec3::ZERO, true)
        }),
    ]
}

/// Fog samples: colour, density, c, P with depth z.
fn fog_sample(r: &mut Rng, density: f32, z: f32) -> Args32 {
    let mut x = [0.0; PROBE_ARGS];
    put3(&mut x, 0, r.colour());
    x[3] = density;
    put3(&mut x, 4, r.colour());
    put3(
        &mut x,
        7,
        dvec3(r.uniform(-5.0, 5.0), r.uniform(-5.0, 5.0), -f64::from(z)),
    );
    x
}

fn fog_regions() -> Vec<Region> {
    let region = |name, draw| Region {
        function: ProbeFunction::Fog,
        name,
        lights: None,
        draw,
    };
    vec![
        region("typical (density 1e-3 to 1, z 0.1 to 100)", |r| {
            let d = r.bits(1e-3, 1.0);
            {
                let b = r.bits(0.1, 100.0);
                fog_sample(r, d, b)
            }
        }),
        region("density 0", |r| {
            let b = r.bits(0.1, 100.0);
            fog_sample(r, 0.0, b)
        }),
        region("density 1e6", |r| {
            let b = r.bits(0.1, 100.0);
            fog_sample(r, 1e6, b)
        }),
        region("depth to the far plane (z 100 to 1e6)", |r| {
            let d = r.bits(1e-3, 1.0);
            {
                let b = r.bits(100.0, 1e6);
                fog_sample(r, d, b)
            }
        }),
        region("denormal density", |r| {
            let d = r.bits(1e-45, 1e-38);
            {
                let b = r.bits(0.1, 100.0);
                fog_sample(r, d, b)
            }
        }),
    ]
}

/// A directional light sample: x[16..19] the way the light travels.
fn directional_sample(r: &mut Rng, ndotl: Option<f64>) -> Args32 {
    let mut x = light_sample(r);
    let n = get3(&x, 13);
    let theta = ndotl.map_or(r.uniform(0.0, 1.5), |c| c.acos());
    put3(&mut x, 16, -at_angle(r, n.normalize(), theta));
    x
}

fn directional_regions() -> Vec<Region> {
    let region = |name, draw| Region {
        function: ProbeFunction::Directional,
        name,
        lights: None,
        draw,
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
            x[3] = 0.0;
            x
        }),
        region("shininess 1e6", |r| {
            let mut x = directional_sample(r, None);
            x[3] = 1e6;
            x
        }),
        region("normal not unit length (1e-3 to 1e3)", |r| {
            let mut x = directional_sample(r, None);
            let n = get3(&x, 13) * f64::from(r.bits(1e-3, 1e3));
            put3(&mut x, 13, n);
            x
        }),
    ]
}

/// The lights of a scene like the practical's: a point, a directional and a spot light, fog.
fn scene_lights(point_at: DVec3, attenuation: DVec3, density: f64) -> ProbeLights {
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

/// The light on the surface of `shadeFragment`'s "light on the surface" region.
const ON_SURFACE: DVec3 = DVec3::new(0.5, -0.25, -4.0);

fn shade_regions() -> Vec<Region> {
    let typical = dvec3(1.0, 0.0, 0.2);
    let region = |name, lights, draw| Region {
        function: ProbeFunction::Shade,
        name,
        lights: Some(lights),
        draw,
    };
    vec![
        region(
            "scene (point, directional, spot, fog)",
            scene_lights(dvec3(2.0, 2.0, 0.0), typical, 0.05),
            material_and_surface,
        ),
        region(
            "light on the surface (d = 0)",
            scene_lights(ON_SURFACE, typical, 0.05),
            |r| {
                let mut x = material_and_surface(r);
                put3(&mut x, 10, ON_SURFACE);
                x
            },
        ),
        region(
            "far light (d 1e30)",
            scene_lights(dvec3(0.0, 0.0, 1e30), typical, 0.05),
            material_and_surface,
        ),
        region(
            "k0 -> 0 (1e-45)",
            scene_lights(dvec3(2.0, 2.0, 0.0), dvec3(1e-45, 0.0, 0.0), 0.05),
            material_and_surface,
        ),
        region(
            "fog density 1e6",
            scene_lights(dvec3(2.0, 2.0, 0.0), typical, 1e6),
            material_and_surface,
        ),
        region(
            "normal not unit length (1e-3 to 1e3)",
            scene_lights(dvec3(2.0, 2.0, 0.0), typical, 0.05),
            |r| {
                let mut x = material_and_surface(r);
                let n = get3(&x, 13) * f64::from(r.bits(1e-3, 1e3));
                put3(&mut x, 13, n);
                x
            },
        ),
    ]
}

/// Every region of every function.
fn regions() -> Vec<Region> {
    let mut all = attenuation_regions();
    all.extend(specular_regions());
    all.extend(cone_regions());
    all.extend(fog_regions());
    for f in [ProbeFunction::Point, ProbeFunction::Spot] {
        all.extend(light_regions(f));
    }
    all.extend(directional_regions());
    all.extend(shade_regions());
    all
}

/// What a sample's comparison found.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Status {
    Ok,
    /// The specification gives no bound here.
    Unbounded,
    /// Beyond the bound, at a discontinuity where f32 and f64 may branch apart.
    Discontinuity,
    Broken,
}

/// One sample's worst channel.
#[derive(Clone, Debug)]
struct Outcome {
    status: Status,
    ulp: f64,
    abs: f64,
    bound_ulp: f64,
    gpu: Vec<f32>,
    f64: Vec<f64>,
    non_finite: bool,
    out_of_range: bool,
}

/// Compares one sample's adapter result with its f64 value and bound.
fn compare(f: ProbeFunction, got: &[f32; 4], want: &[(f64, Bounded)]) -> Outcome {
    let (lo, hi) = range(f);
    let mut o = Outcome {
        status: Status::Ok,
        ulp: 0.0,
        abs: 0.0,
        bound_ulp: 0.0,
        gpu: got[..want.len()].to_vec(),
        f64: want.iter().map(|w| w.0).collect(),
        non_finite: false,
        out_of_range: false,
    };
    for (g, (r, b)) in got.iter().zip(want) {
        let gd = f64::from(*g);
        o.non_finite |= !g.is_finite();
        o.out_of_range |= !(lo..=hi).contains(&gd);
        let allowed = b.error + 0.5 * bound::ulp(*r) + r.abs() * 2f64.powi(-40);
        let abs = (gd - r).abs();
        let status = if !b.error.is_finite() {
            Status::Unbounded
        } else if abs <= allowed {
            Status::Ok
        } else if b.edge {
            Status::Discontinuity
        } else {
            Status::Broken
        };
        let ulp = ulp_distance(*g, *r);
        o.status = o.status.max(status);
        if ulp >= o.ulp {
            o.ulp = ulp;
            o.bound_ulp = allowed / bound::ulp(*r);
        }
        o.abs = o.abs.max(if abs.is_nan() { f64::INFINITY } else { abs });
    }
    o
}

/// The figures of one case (function × region × stage).
#[derive(Debug)]
struct CaseReport {
    case: String,
    function: ProbeFunction,
    stage: ProbeStage,
    samples: usize,
    max_ulp: f64,
    max_abs: f64,
    /// The bound at the worst sample (in ULP of the f64 value there): the sample with the
    /// largest error among those a bound holds for, unless a sample failed.
    bound_ulp: f64,
    non_finite: usize,
    out_of_range: usize,
    broken: usize,
    discontinuities: usize,
    unbounded: usize,
    worst: Option<(Args32, Outcome)>,
}

impl CaseReport {
    fn new(region: &Region, stage: ProbeStage) -> CaseReport {
        CaseReport {
            case: region.name.to_string(),
            function: region.function,
            stage,
            samples: 0,
            max_ulp: 0.0,
            max_abs: 0.0,
            bound_ulp: 0.0,
            non_finite: 0,
            out_of_range: 0,
            broken: 0,
            discontinuities: 0,
            unbounded: 0,
            worst: None,
        }
    }

    fn add(&mut self, x: &Args32, o: Outcome) {
        self.samples += 1;
        self.non_finite += usize::from(o.non_finite);
        self.out_of_range += usize::from(o.out_of_range);
        self.broken += usize::from(o.status == Status::Broken);
        self.discontinuities += usize::from(o.status == Status::Discontinuity);
        self.unbounded += usize::from(o.status == Status::Unbounded);
        self.max_abs = self.max_abs.max(o.abs);
        self.max_ulp = self.max_ulp.max(o.ulp);
        // The worst sample: a failure first, then the largest error where a bound holds (away
        // from edges), then the largest error.
        let key = |o: &Outcome| {
            let failed = o.status == Status::Broken || o.non_finite || o.out_of_range;
            (failed, o.status == Status::Ok, o.ulp)
        };
        if self.worst.as_ref().is_none_or(|(_, w)| key(&o) > key(w)) {
            self.bound_ulp = o.bound_ulp;
            self.worst = Some((*x, o));
        }
    }

    fn failed(&self) -> bool {
        self.broken + self.non_finite + self.out_of_range > 0
    }
}

/// The samples of every region, drawn from `seed` (each region its own stream).
fn draw(regions: &[Region], n: usize, seed: u64) -> Vec<Vec<Args32>> {
    regions
        .iter()
        .enumerate()
        .map(|(i, region)| {
            let mut r = Rng(seed.wrapping_mul(0x1000_0000_01b3) ^ ((i as u64 + 1) << 32));
            (0..n).map(|_| (region.draw)(&mut r)).collect()
        })
        .collect()
}

/// Runs every region in `stage`: the regions of the single functions in one pass (compiled
/// with one light of each kind and fog), each `shadeFragment` region in a pass with its lights.
fn run_stage(
    gpu: &Gpu,
    stage: ProbeStage,
    regions: &[Region],
    inputs: &[Vec<Args32>],
) -> Result<Vec<CaseReport>, Failure> {
    let all_kinds = scene_lights(dvec3(2.0, 2.0, 0.0), dvec3(1.0, 0.0, 0.2), 0.05);
    let mut passes: Vec<(&ProbeLights, Vec<usize>)> = vec![(&all_kinds, Vec::new())];
    for (i, region) in regions.iter().enumerate() {
        match &region.lights {
            Some(l) => passes.push((l, vec![i])),
            None => passes[0].1.push(i),
        }
    }
    let mut reports = Vec::new();
    for (lights, members) in passes {
        let samples: Vec<FunctionSample> = members
            .iter()
            .flat_map(|&i| {
                inputs[i].iter().map(move |x| FunctionSample {
                    function: regions[i].function,
                    x: *x,
                })
            })
            .collect();
        let got = run_functions(gpu, stage, lights, &samples)
            .map_err(|e| Failure::usage(format!("probe: {e}")))?;
        let mut at = 0;
        for &i in &members {
            let mut report = CaseReport::new(&regions[i], stage);
            for x in &inputs[i] {
                let want = expected(regions[i].function, x, lights);
                report.add(x, compare(regions[i].function, &got[at], &want));
                at += 1;
            }
            reports.push(report);
        }
    }
    Ok(reports)
}

/// A figure for JSON: an infinite one is `null` (no bound).
fn finite_or_null(x: f64) -> Value {
    if x.is_finite() { json!(x) } else { Value::Null }
}

fn case_json(r: &CaseReport) -> Value {
    let worst = r.worst.as_ref().map(|(x, o)| {
        let names = arg_names(r.function);
        let input: serde_json::Map<String, Value> = names
            .iter()
            .zip(x.iter())
            .map(|(n, v)| (n.clone(), json!(format!("{v:e}"))))
            .collect();
        json!({
            "input": input,
            "gpu": o.gpu.iter().map(|g| format!("{g:e}")).collect::<Vec<_>>(),
            "f64": o.f64,
            "ulp": finite_or_null(o.ulp),
            "bound_ulp": finite_or_null(o.bound_ulp),
            "status": format!("{:?}", o.status).to_lowercase(),
        })
    });
    json!({
        "kind": "case",
        "case": r.case,
        "function": r.function.glsl_name(),
        "stage": r.stage.name(),
        "samples": r.samples,
        "max_ulp": finite_or_null(r.max_ulp),
        "max_abs": finite_or_null(r.max_abs),
        "bound_ulp": finite_or_null(r.bound_ulp),
        "non_finite": r.non_finite,
        "out_of_range": r.out_of_range,
        "broken": r.broken,
        "discontinuities": r.discontinuities,
        "unbounded": r.unbounded,
        "worst": worst,
    })
}

fn summary_json(reports: &[CaseReport], adapter: &str, samples: u32, seed: u64) -> Value {
    let sum = |f: fn(&CaseReport) -> usize| reports.iter().map(f).sum::<usize>();
    json!({
        "kind": "summary",
        "adapter": adapter,
        "cases": reports.len(),
        "samples_per_case": samples,
        "seed": seed,
        "failed_cases": reports.iter().filter(|r| r.failed()).count(),
        "broken": sum(|r| r.broken),
        "non_finite": sum(|r| r.non_finite),
        "out_of_range": sum(|r| r.out_of_range),
        "discontinuities": sum(|r| r.discontinuities),
        "unbounded": sum(|r| r.unbounded),
    })
}

/// A figure for a person: "-" for no bound.
fn figure(x: f64) -> String {
    if !x.is_finite() {
        "-".into()
    } else if x >= 1e6 {
        format!("{x:.2e}")
    } else {
        format!("{x:.1}")
    }
}

fn human(reports: &[CaseReport], summary: &Value) -> String {
    use std::fmt::Write as _;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{:<8} {:<20} {:<42} {:>9} {:>9} {:>9} {:>9} {:>7} {:>4} {:>5} {:>6} {:>5} {:>5}",
        "stage",
        "function",
        "case",
        "max_ulp",
        "worst",
        "bound",
        "max_abs",
        "samples",
        "nonf",
        "range",
        "broken",
        "edge",
        "unbnd"
    );
    for r in reports {
        let worst = r.worst.as_ref().map_or(0.0, |(_, o)| o.ulp);
        let _ = writeln!(
            out,
            "{:<8} {:<20} {:<42} {:>9} {:>9} {:>9} {:>9.2e} {:>7} {:>4} {:>5} {:>6} {:>5} {:>5}",
            r.stage.name(),
            r.function.glsl_name(),
            r.case,
            figure(r.max_ulp),
            figure(worst),
            figure(r.bound_ulp),
            r.max_abs,
            r.samples,
            r.non_finite,
            r.out_of_range,
            r.broken,
            r.discontinuities,
            r.unbounded,
        );
    }
    for r in reports.iter().filter(|r| r.failed()) {
        let _ = writeln!(
            out,
            "FAILED {} {} [{}]: worst {}",
            r.stage.name(),
            r.function.glsl_name(),
            r.case,
            case_json(r)["worst"]
        );
    }
    let _ = writeln!(out, "{summary}");
    out
}

/// Writes `text` to stdout; a reader that went away (`probe | head`) is not an error.
fn write_stdout(text: &str) -> Result<(), Failure> {
    use std::io::Write as _;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(Failure::usage(format!("probe: writing the report: {e}")))
        }
        _ => Ok(()),
    }
}

pub fn run(args: &Args) -> Result<(), Failure> {
    let gpu =
        Gpu::new(args.adapter.as_deref()).map_err(|e| Failure::usage(format!("probe: {e}")))?;
    let adapter = gpu.adapter().to_string();
    if args.format == Format::Human {
        println!("adapter: {adapter}");
    }
    let regions = regions();
    let inputs = draw(&regions, args.samples as usize, args.seed);
    let mut reports = Vec::new();
    for stage in ProbeStage::ALL {
        reports.extend(run_stage(&gpu, stage, &regions, &inputs)?);
    }
    let summary = summary_json(&reports, &adapter, args.samples, args.seed);
    let text = match args.format {
        Format::Json => {
            let mut lines: Vec<String> = reports.iter().map(|r| case_json(r).to_string()).collect();
            lines.push(summary.to_string());
            lines.join("\n") + "\n"
        }
        Format::Human => human(&reports, &summary),
    };
    write_stdout(&text)?;
    if reports.iter().any(CaseReport::failed) {
        return Err(Failure::invalid(format!(
            "probe: {} of {} cases broke a bound or gave an output that is not finite or not in range",
            reports.iter().filter(|r| r.failed()).count(),
            reports.len()
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bit_patterns_are_drawn_between_their_ends_and_reach_the_extremes() {
        let mut r = Rng(7);
        let xs: Vec<f32> = (0..2000).map(|_| r.bits(1e-45, 1e30)).collect();
        assert!(xs.iter().all(|x| (1e-45..=1e30).contains(x)));
        assert!(xs.iter().any(|x| *x < 1e-38), "no denormal drawn");
        assert!(xs.iter().any(|x| *x > 1e20));
        let ys: Vec<f32> = (0..200).map(|_| r.bits(-1.0, 1.0)).collect();
        assert!(ys.iter().any(|y| *y < 0.0) && ys.iter().any(|y| *y > 0.0));
    }

    #[test]
    fn ulps_are_counted_between_neighbouring_f32_values() {
        let next = f32::from_bits(1f32.to_bits() + 3);
        assert_eq!(ulp_distance(next, 1.0), 3.0);
        assert_eq!(ulp_distance(-0.0, 0.0), 0.0);
        assert_eq!(ulp_distance(-1e-45, 1e-45), 2.0);
        assert!(ulp_distance(f32::NAN, 0.5).is_infinite());
    }

    #[test]
    fn a_result_beyond_its_bound_breaks_it_unless_at_an_edge() {
        let want = [(0.5, Bounded::exact(0.5))];
        let off = 0.5 + 1e-3;
        let got = [off as f32, 0.0, 0.0, 0.0];
        let o = compare(ProbeFunction::Specular, &got, &want);
        assert_eq!(o.status, Status::Broken);
        let mut edge = want;
        edge[0].1.edge = true;
        let o = compare(ProbeFunction::Specular, &got, &edge);
        assert_eq!(o.status, Status::Discontinuity);
        let o = compare(ProbeFunction::Specular, &[0.5, 0.0, 0.0, 0.0], &want);
        assert_eq!(o.status, Status::Ok);
        let o = compare(ProbeFunction::Specular, &[1.5, 0.0, 0.0, 0.0], &want);
        assert!(o.out_of_range);
    }
}
