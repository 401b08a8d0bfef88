//! A region of a function's inputs, and the pieces every region draws its samples from.

use glam::{DVec3, dvec3};
use luz_render::probe::functions::{FunctionInput, ProbeFunction, ProbeLights, SurfaceInput};

use crate::sampling::{Rng, d3, f3};

/// How a region draws a sample.
pub(crate) type Draw = Box<dyn Fn(&mut Rng) -> FunctionInput>;

/// A region of a function's inputs: its name, the lights of a `shadeFragment` region, and how
/// a sample is drawn.
pub struct Region {
    pub function: ProbeFunction,
    pub name: &'static str,
    /// The lights of the run (`shadeFragment`'s regions); the others run with one light of
    /// each kind and fog.
    pub lights: Option<ProbeLights>,
    pub(crate) draw: Draw,
}

impl Region {
    pub(crate) fn new(function: ProbeFunction, name: &'static str, draw: Draw) -> Region {
        Region {
            function,
            name,
            lights: None,
            draw,
        }
    }

    pub(crate) fn with_lights(mut self, lights: ProbeLights) -> Region {
        self.lights = Some(lights);
        self
    }

    /// A sample of the region.
    pub(crate) fn draw(&self, r: &mut Rng) -> FunctionInput {
        let x = (self.draw)(r);
        debug_assert_eq!(x.function(), self.function, "{}", self.name);
        x
    }
}

/// A direction at angle `theta` from the unit vector `a`.
pub(crate) fn at_angle(r: &mut Rng, a: DVec3, theta: f64) -> DVec3 {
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

/// A material, P and N, with shininess in [1, 128].
pub(crate) fn material_and_surface(r: &mut Rng) -> SurfaceInput {
    let ka = f3(r.colour());
    let shininess = r.bits(1.0, 128.0);
    let kd = f3(r.colour());
    let ks = f3(r.colour());
    let (p, n) = surface(r);
    SurfaceInput {
        ka,
        shininess,
        kd,
        ks,
        p: f3(p),
        n: f3(n),
    }
}

/// `n` scaled by a length from 10⁻³ to 10³.
pub(crate) fn scaled_normal(r: &mut Rng, n: [f32; 3]) -> [f32; 3] {
    f3(d3(n) * f64::from(r.bits(1e-3, 1e3)))
}
