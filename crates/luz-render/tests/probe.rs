//! The lighting functions on the adapter (`probe.comp` runs `shadeFragment`, the fragment
//! shader's own function) against the f64 reference, at inputs chosen to sit on the model's
//! edges: a light exactly on the surface, shininess 0 where R·V ≤ 0 (GLSL's undefined
//! `pow(0, 0)`, which lavapipe makes 0), just inside and just outside a cone, a tiny k0, fog of
//! density 0 and 10⁶, a light far beyond f32's d².

use crate::common;

use glam::{DVec3, dvec3};
use luz_reference::shade;
use luz_render::probe::{ProbeCase, run_probe};
use luz_scene::{
    Fog, Material, ViewDirectionalLight, ViewLight, ViewLights, ViewPointLight, ViewSpotLight,
};

/// The largest difference allowed between the f32 probe and f64, per channel: a few f32 ULP
/// of the terms, and lavapipe's `pow` (about 250 ULP off).
const TOLERANCE: f64 = 1e-4;

fn material(shininess: f64) -> Material {
    Material {
        ka: dvec3(0.8, 0.4, 0.2),
        kd: dvec3(0.8, 0.4, 0.2),
        ks: dvec3(0.5, 0.5, 0.5),
        shininess,
    }
}

fn case(position: DVec3, normal: DVec3, shininess: f64) -> ProbeCase {
    ProbeCase {
        position,
        normal: normal.normalize(),
        material: material(shininess),
    }
}

/// Runs the cases on the adapter and compares each with `luz_reference::shade`; returns the
/// probe's colours.
fn probe(name: &str, lights: &ViewLights, fog: Option<&Fog>, cases: &[ProbeCase]) -> Vec<DVec3> {
    let ambient = dvec3(0.1, 0.1, 0.1);
    let gpu =
        run_probe(common::gpu(), ambient, lights, fog, cases).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(gpu.len(), cases.len());
    let mut out = Vec::new();
    for (i, (c, g)) in cases.iter().zip(&gpu).enumerate() {
        let g = dvec3(f64::from(g[0]), f64::from(g[1]), f64::from(g[2]));
        let want = shade(&c.material, ambient, lights, fog, c.position, c.normal);
        assert!(g.is_finite(), "{name} case {i}: the adapter gives {g}");
        let error = (g - want).abs().max_element();
        eprintln!("{name} case {i}: adapter {g:.6}, f64 {want:.6}, error {error:.1e}");
        assert!(
            error <= TOLERANCE,
            "{name} case {i}: adapter {g}, f64 {want}, error {error:e}"
        );
        out.push(g);
    }
    out
}

fn point(position: DVec3, attenuation: DVec3) -> ViewLights {
    ViewLights::new([ViewLight::Point(ViewPointLight {
        position,
        intensity: DVec3::ONE,
        attenuation,
    })])
}

#[test]
fn a_light_exactly_on_the_surface_shines_along_the_normal() {
    let p = dvec3(0.25, -0.5, -5.0);
    let lights = point(p, dvec3(1.0, 0.0, 0.2));
    let got = probe("on-surface", &lights, None, &[case(p, DVec3::Z, 32.0)]);
    // L = N, fatt = 1: ambient + clamp(Kd) + clamp(Ks · (R·V)^32); in red 0.08 + 0.8 + 0.5·…
    assert!(got[0].x > 0.8, "{}", got[0]);
}

#[test]
fn shininess_zero_gives_a_full_highlight_where_r_dot_v_is_not_positive() {
    // V = normalize(−P) = (−1, 0, 1)/√2 at P = (5, 0, −5) with N = +Z; a light from
    // L ∝ (−1.01, 0, 1) gives N·L > 0 and R·V slightly below 0: max(R·V, 0)^0 = 1 by the spec.
    let p = dvec3(5.0, 0.0, -5.0);
    let l = dvec3(-1.01, 0.0, 1.0).normalize();
    let lights = ViewLights::new([ViewLight::Directional(ViewDirectionalLight {
        direction: -l,
        intensity: DVec3::ONE,
    })]);
    let n = DVec3::Z;
    let v = (-p).normalize();
    let r = 2.0 * n.dot(l) * n - l;
    assert!(n.dot(l) > 0.0 && r.dot(v) < 0.0);
    let got = probe(
        "shininess-0",
        &lights,
        None,
        &[case(p, n, 0.0), case(p, n, 32.0)],
    );
    // With n = 0 the specular term is Ks = 0.5 in blue (Kd·diff adds 0.2·N·L, ambient 0.02).
    assert!(
        got[0].z - got[1].z > 0.49,
        "n = 0: {}, n = 32: {}",
        got[0],
        got[1]
    );
}

#[test]
fn just_inside_and_just_outside_a_cone() {
    let half_angle = 20f64.to_radians();
    let lights = ViewLights::new([ViewLight::Spot(ViewSpotLight {
        position: dvec3(0.0, 0.0, 0.0),
        direction: dvec3(0.0, 0.0, -1.0),
        cos_cutoff: half_angle.cos(),
        intensity: DVec3::ONE,
        attenuation: dvec3(1.0, 0.0, 0.0),
    })]);
    // Points on the plane z = −5 at 1e-3 rad inside and outside the cone's edge.
    let at = |angle: f64| dvec3(5.0 * angle.tan(), 0.0, -5.0);
    let cases = [
        case(at(half_angle - 1e-3), DVec3::Z, 8.0),
        case(at(half_angle + 1e-3), DVec3::Z, 8.0),
    ];
    let got = probe("cone-edge", &lights, None, &cases);
    assert!(got[0].x > 0.5 && (got[1].x - 0.08).abs() < 1e-6, "{got:?}");
}

#[test]
fn a_tiny_k0_and_a_light_beyond_f32s_distance_squared_stay_finite() {
    let p = dvec3(0.0, 0.0, -5.0);
    let tiny = point(dvec3(0.0, 0.0, -4.0), dvec3(1e-45, 0.0, 0.0));
    probe(
        "tiny-k0",
        &tiny,
        None,
        &[case(p, DVec3::Z, 32.0), case(p, DVec3::NEG_Z, 32.0)],
    );
    let far = point(dvec3(0.0, 0.0, 1e20), dvec3(1.0, 0.0, 0.2));
    probe("far", &far, None, &[case(p, DVec3::Z, 32.0)]);
}

#[test]
fn fog_of_density_zero_and_a_million() {
    let lights = point(dvec3(0.0, 0.0, 1.0), dvec3(1.0, 0.0, 0.2));
    let cases = [
        case(dvec3(0.0, 0.0, -5.0), DVec3::Z, 32.0),
        case(dvec3(0.0, 0.0, -1e4), DVec3::Z, 32.0),
    ];
    let color = dvec3(0.2, 0.25, 0.4);
    let none = probe(
        "fog-0",
        &lights,
        Some(&Fog {
            density: 0.0,
            color,
        }),
        &cases,
    );
    let clear = probe("no-fog", &lights, None, &cases);
    assert_eq!(none, clear, "density 0 is no fog");
    let thick = probe(
        "fog-1e6",
        &lights,
        Some(&Fog {
            density: 1e6,
            color,
        }),
        &cases,
    );
    assert!(
        thick
            .iter()
            .all(|c| (*c - color).abs().max_element() < 1e-6),
        "{thick:?}"
    );
}

mod functions {
    //! The function probe (`probe.glsl`, both stages) at points whose results are known.

    use super::*;
    use luz_render::probe::functions::{
        AttenuationInput, ConeInput, FogInput, FunctionInput, ProbeLights, ProbeStage,
        SpecularInput, SurfaceInput, run_functions,
    };

    fn all_kinds() -> ProbeLights {
        ProbeLights {
            ambient: dvec3(0.1, 0.1, 0.1),
            lights: ViewLights::new([
                ViewLight::Point(ViewPointLight {
                    position: dvec3(1.0, 1.0, 0.0),
                    intensity: DVec3::ONE,
                    attenuation: dvec3(1.0, 0.0, 0.2),
                }),
                ViewLight::Directional(ViewDirectionalLight {
                    direction: DVec3::NEG_Z,
                    intensity: dvec3(0.5, 0.5, 0.5),
                }),
                ViewLight::Spot(ViewSpotLight {
                    position: DVec3::ZERO,
                    direction: DVec3::NEG_Z,
                    cos_cutoff: 0.9,
                    intensity: DVec3::ONE,
                    attenuation: dvec3(1.0, 0.0, 0.0),
                }),
            ]),
            fog: Some(Fog {
                density: 0.1,
                color: dvec3(0.2, 0.25, 0.4),
            }),
        }
    }

    fn attenuation(k: [f32; 3], d: f32) -> FunctionInput {
        FunctionInput::Attenuation(AttenuationInput { k, d })
    }

    fn specular(n: [f32; 3], l: [f32; 3], v: [f32; 3], shininess: f32) -> FunctionInput {
        FunctionInput::Specular(SpecularInput { n, l, v, shininess })
    }

    fn f3(v: DVec3) -> [f32; 3] {
        v.as_vec3().to_array()
    }

    fn run(stage: ProbeStage, samples: &[FunctionInput]) -> Vec<[f32; 4]> {
        run_functions(common::gpu(), stage, &all_kinds(), samples).unwrap_or_else(|e| panic!("{e}"))
    }

    #[test]
    fn known_values_in_both_stages() {
        let cone = |p: [f32; 3]| {
            FunctionInput::Cone(ConeInput {
                light_position: [0.0, 0.0, 0.0],
                p,
                direction: [0.0, 0.0, -1.0],
                cos_cutoff: 0.9,
                n: [0.0, 0.0, 1.0],
            })
        };
        let samples = [
            attenuation([1.0, 0.0, 0.2], 0.0),
            attenuation([0.0, 0.0, 0.5], 2.0),
            // n = 0 with N·L > 0: 1, without calling pow(0, 0)
            specular([0.0, 0.0, 1.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0], 0.0),
            // N·L < 0: 0
            specular([0.0, 0.0, 1.0], [0.0, 0.0, -1.0], [0.0, 0.0, 1.0], 8.0),
            // a light at the origin pointing down −Z, the point straight below: inside
            cone([0.0, 0.0, -5.0]),
            // the point beside it: outside
            cone([5.0, 0.0, -5.0]),
            // fog of density 0 leaves the colour as it is
            FunctionInput::Fog(FogInput {
                colour: [0.2, 0.25, 0.4],
                density: 0.0,
                c: [0.3, 0.6, 0.9],
                p: [0.0, 0.0, -7.0],
            }),
        ];
        for stage in ProbeStage::ALL {
            let got = run(stage, &samples);
            let name = stage.name();
            assert_eq!(got[0][0], 1.0, "{name}");
            assert_eq!(got[1][0], 0.5, "{name}");
            assert_eq!(got[2][0], 1.0, "{name}");
            assert_eq!(got[3][0], 0.0, "{name}");
            assert_eq!(got[4][0], 1.0, "{name}");
            assert_eq!(got[5][0], 0.0, "{name}");
            assert_eq!(&got[6][..3], &[0.3, 0.6, 0.9], "{name}");
        }
    }

    /// A normal twice unit length makes R·V = 7 where L = V = N/|N|: 7^100 was +inf before
    /// specularFactor clamped R·V to [0, 1].
    #[test]
    fn a_normal_that_is_not_unit_length_keeps_the_specular_factor_in_0_1() {
        let samples = [
            specular([0.0, 0.0, 2.0], [0.0, 0.0, 1.0], [0.0, 0.0, 1.0], 100.0),
            specular([0.0, 0.0, 1.0001], [0.0, 0.0, 1.0], [0.0, 0.0, 1.0], 1e6),
        ];
        for stage in ProbeStage::ALL {
            for got in run(stage, &samples) {
                assert!(
                    (0.0..=1.0).contains(&got[0]),
                    "{}: {}",
                    stage.name(),
                    got[0]
                );
            }
        }
    }

    #[test]
    fn shade_fragment_is_the_same_as_the_compute_probes() {
        let lights = all_kinds();
        let cases = [
            case(dvec3(0.3, -0.2, -4.0), dvec3(0.1, 0.2, 1.0), 32.0),
            case(dvec3(-1.0, 0.5, -9.0), dvec3(-0.3, 0.1, 1.0), 0.0),
        ];
        let old = run_probe(
            common::gpu(),
            lights.ambient,
            &lights.lights,
            lights.fog.as_ref(),
            &cases,
        )
        .unwrap_or_else(|e| panic!("{e}"));
        let samples: Vec<FunctionInput> = cases
            .iter()
            .map(|c| {
                let m = &c.material;
                FunctionInput::Shade(SurfaceInput {
                    ka: f3(m.ka),
                    shininess: m.shininess as f32,
                    kd: f3(m.kd),
                    ks: f3(m.ks),
                    p: f3(c.position),
                    n: f3(c.normal),
                })
            })
            .collect();
        let new = run(ProbeStage::Compute, &samples);
        for (o, n) in old.iter().zip(&new) {
            assert_eq!(o, &n[..3]);
        }
    }
}
