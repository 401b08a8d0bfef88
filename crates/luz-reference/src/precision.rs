//! **How far the shaders' f32 results may be from the exact ones**, by the Vulkan
//! specification's precision requirements ("Precision and Operation of SPIR-V Instructions",
//! in the appendix "Vulkan Environment for SPIR-V"), composed through each formula of
//! docs/lighting-model.md as the shaders write it.
//!
//! A [`Bounded`] is a value computed in f64 with a bound on the absolute error of the same
//! expression evaluated by a conforming implementation in f32 on the same (f32) inputs. The
//! bound grows through each operation by first-order propagation of the operands' errors, plus
//! the operation's own error from the table:
//!
//! | operation | error allowed |
//! | --- | --- |
//! | `+`, `−`, `×` | correctly rounded: ½ ULP |
//! | `x / y`, `1 / y` | 2.5 ULP for \|y\| in [2⁻¹²⁶, 2¹²⁶]; unbounded outside |
//! | `exp(x)`, `exp2(x)` | 3 + 2·\|x\| ULP |
//! | `log2(x)` | 3 ULP outside [0.5, 2]; absolute 2⁻²¹ inside |
//! | `pow(x, y)` | inherited from `exp2(y · log2(x))` |
//! | `inversesqrt(x)` | 2 ULP |
//! | `sqrt(x)` | inherited from `1 / inversesqrt(x)` |
//! | `dot`, `length`, `normalize`, `reflect` | inherited from their definitions in × and + |
//! | `min`, `max`, `clamp` | exact |
//! | any result or operand below 2⁻¹²⁶ | may be flushed to zero |
//!
//! An error that cannot be bounded (an operation outside its range, an overflow of f32, a
//! division by a quantity whose own bound reaches zero) makes the bound infinite: the
//! specification says nothing there, and the probe reports the sample as unbounded.
//! A comparison (`NdotL <= 0`, the cone test, `d > 0`) whose operands are within their errors
//! of each other marks the value as at an *edge*: f32 and f64 may take different branches there.

use std::ops::{Add, Div, Mul, Neg, Sub};

use glam::DVec3;
use luz_scene::{Fog, Material};

/// The smallest normal f32, 2⁻¹²⁶.
pub const MIN_NORMAL: f64 = 1.175_494_350_822_287_5e-38;
/// The largest finite f32.
pub const MAX_FINITE: f64 = f32::MAX as f64;

/// One ULP of f32 at `x`: the gap between the two f32 values around it (2⁻¹⁴⁹ below 2⁻¹²⁶;
/// infinite beyond f32's range).
pub fn ulp(x: f64) -> f64 {
    let a = x.abs();
    if !a.is_finite() || a > MAX_FINITE {
        return f64::INFINITY;
    }
    if a < MIN_NORMAL {
        return 2f64.powi(-149);
    }
    let e = a.log2().floor() as i32;
    // log2 may round up just below a power of two
    let e = if 2f64.powi(e) > a { e - 1 } else { e };
    2f64.powi(e - 23)
}

/// A value and the bound on the error of its f32 computation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounded {
    pub value: f64,
    pub error: f64,
    /// A branch on the way was taken within its operands' errors.
    pub edge: bool,
}

/// The error a flush to zero of `x` may add.
fn flush(x: f64) -> f64 {
    if x != 0.0 && x.abs() < MIN_NORMAL {
        x.abs()
    } else {
        0.0
    }
}

impl Bounded {
    /// An input, exact in f32; a denormal may be flushed where it is used.
    pub fn input(x: f64) -> Bounded {
        Bounded {
            value: x,
            error: flush(x),
            edge: false,
        }
    }

    /// A constant of the shader (exact).
    pub fn exact(x: f64) -> Bounded {
        Bounded {
            value: x,
            error: 0.0,
            edge: false,
        }
    }

    /// The result of an operation: its value, the operands' errors carried through
    /// (`carried`), and its own error of `ulps` ULP (and a possible flush).
    fn result(value: f64, carried: f64, ulps: f64, edge: bool) -> Bounded {
        let error = if !value.is_finite() || value.abs() > MAX_FINITE || carried.is_nan() {
            f64::INFINITY
        } else {
            carried + ulps * ulp(value) + flush(value)
        };
        Bounded { value, error, edge }
    }

    fn unbounded(value: f64, edge: bool) -> Bounded {
        Bounded {
            value,
            error: f64::INFINITY,
            edge,
        }
    }

    pub fn inversesqrt(self) -> Bounded {
        let value = 1.0 / self.value.sqrt();
        if self.value <= 0.0 || self.error >= self.value {
            return Bounded::unbounded(value, self.edge);
        }
        let carried = 1.0 / (self.value - self.error).sqrt() - value;
        Bounded::result(value, carried, 2.0, self.edge)
    }

    /// Inherited from `1 / inversesqrt(x)`.
    pub fn sqrt(self) -> Bounded {
        let mut s = Bounded::exact(1.0).div(self.inversesqrt());
        s.value = self.value.sqrt();
        s
    }

    pub fn exp(self) -> Bounded {
        let value = self.value.exp();
        let carried = value * (self.error.exp() - 1.0);
        Bounded::result(value, carried, 3.0 + 2.0 * self.value.abs(), self.edge)
    }

    pub fn exp2(self) -> Bounded {
        let value = self.value.exp2();
        let carried = value * (self.error.exp2() - 1.0);
        Bounded::result(value, carried, 3.0 + 2.0 * self.value.abs(), self.edge)
    }

    pub fn log2(self) -> Bounded {
        let value = self.value.log2();
        if self.value <= 0.0 || self.error >= self.value {
            return Bounded::unbounded(value, self.edge);
        }
        let carried = value - (self.value - self.error).log2();
        if (0.5..=2.0).contains(&self.value) {
            let mut b = Bounded::result(value, carried, 0.0, self.edge);
            b.error += 2f64.powi(-21);
            b
        } else {
            Bounded::result(value, carried, 3.0, self.edge)
        }
    }

    /// Inherited from `exp2(y · log2(x))`. For x ≥ 0 whose error reaches 0 and y > 0, the
    /// result lies between 0 and the bound at x + e_x (x^y increases with x); x = 0 exactly
    /// gives 0 (GLSL defines pow(0, y) for y > 0).
    pub fn pow(self, y: Bounded) -> Bounded {
        let value = self.value.powf(y.value);
        let touches_zero = self.value >= 0.0 && self.value - self.error <= 0.0;
        if touches_zero && y.value > 0.0 && y.error < y.value {
            let top = self.value + self.error;
            if top == 0.0 {
                return Bounded::exact(0.0).at_edge(self.edge || y.edge);
            }
            let high = Bounded::exact(top).pow(y);
            let error = high.value + high.error;
            return Bounded {
                value,
                error,
                edge: self.edge || y.edge,
            };
        }
        let mut p = y.mul(self.log2()).exp2();
        p.value = value;
        p
    }

    /// `max`, `min` and `clamp` are exact: the f32 operand lies in [v − e, v + e], so the
    /// result lies in that interval clamped.
    pub fn clamp(self, lo: f64, hi: f64) -> Bounded {
        let value = self.value.clamp(lo, hi);
        let up = (self.value + self.error).clamp(lo, hi) - value;
        let down = value - (self.value - self.error).clamp(lo, hi);
        // An unbounded operand stays unbounded: it may be NaN, which clamp does not mend.
        let error = if self.error.is_finite() {
            up.max(down)
        } else {
            f64::INFINITY
        };
        Bounded {
            value,
            error,
            ..self
        }
    }

    pub fn max(self, lo: f64) -> Bounded {
        self.clamp(lo, f64::INFINITY)
    }

    pub fn min(self, hi: f64) -> Bounded {
        self.clamp(f64::NEG_INFINITY, hi)
    }

    /// True when `self > than` could be decided either way in f32.
    fn near(self, than: Bounded) -> bool {
        (self.value - than.value).abs() <= self.error + than.error
    }

    fn at_edge(self, edge: bool) -> Bounded {
        Bounded {
            edge: self.edge || edge,
            ..self
        }
    }
}

/// Three [`Bounded`]s, as a vec3.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounded3(pub [Bounded; 3]);

impl Bounded3 {
    pub fn input(v: DVec3) -> Bounded3 {
        Bounded3(v.to_array().map(Bounded::input))
    }

    pub fn exact(v: DVec3) -> Bounded3 {
        Bounded3(v.to_array().map(Bounded::exact))
    }

    pub fn value(&self) -> DVec3 {
        DVec3::from_array(self.0.map(|b| b.value))
    }

    fn zip(self, b: Bounded3, f: impl Fn(Bounded, Bounded) -> Bounded) -> Bounded3 {
        Bounded3([0, 1, 2].map(|i| f(self.0[i], b.0[i])))
    }

    fn map(self, f: impl Fn(Bounded) -> Bounded) -> Bounded3 {
        Bounded3(self.0.map(f))
    }

    pub fn scale(self, s: Bounded) -> Bounded3 {
        self.map(|c| c.mul(s))
    }

    pub fn clamp(self, lo: f64, hi: f64) -> Bounded3 {
        self.map(|c| c.clamp(lo, hi))
    }

    /// Inherited from x·x′ + y·y′ + z·z′.
    pub fn dot(self, b: Bounded3) -> Bounded {
        let [x, y, z] = self.mul(b).0;
        x.add(y).add(z)
    }

    /// Inherited from `sqrt(dot(v, v))`.
    pub fn length(self) -> Bounded {
        self.dot(self).sqrt()
    }

    /// Inherited from `v · inversesqrt(dot(v, v))`.
    pub fn normalize(self) -> Bounded3 {
        self.scale(self.dot(self).inversesqrt())
    }

    /// Inherited from I − 2·dot(N, I)·N.
    pub fn reflect(self, n: Bounded3) -> Bounded3 {
        let k = Bounded::exact(2.0).mul(n.dot(self));
        self.sub(n.scale(k))
    }

    fn at_edge(self, edge: bool) -> Bounded3 {
        self.map(|c| c.at_edge(edge))
    }

    /// A component is at an edge.
    pub fn edge(&self) -> bool {
        self.0.iter().any(|c| c.edge)
    }
}

// The operations of the table, on values and their bounds.
impl Add for Bounded {
    type Output = Bounded;

    fn add(self, b: Bounded) -> Bounded {
        Bounded::result(
            self.value + b.value,
            self.error + b.error,
            0.5,
            self.edge || b.edge,
        )
    }
}

impl Sub for Bounded {
    type Output = Bounded;

    fn sub(self, b: Bounded) -> Bounded {
        self.add(b.neg())
    }
}

impl Neg for Bounded {
    type Output = Bounded;

    fn neg(self) -> Bounded {
        Bounded {
            value: -self.value,
            ..self
        }
    }
}

impl Mul for Bounded {
    type Output = Bounded;

    fn mul(self, b: Bounded) -> Bounded {
        let carried =
            self.value.abs() * b.error + b.value.abs() * self.error + self.error * b.error;
        Bounded::result(self.value * b.value, carried, 0.5, self.edge || b.edge)
    }
}

impl Div for Bounded {
    type Output = Bounded;

    fn div(self, b: Bounded) -> Bounded {
        let value = self.value / b.value;
        let y = b.value.abs();
        let edge = self.edge || b.edge;
        if !(MIN_NORMAL..=2f64.powi(126)).contains(&y) || b.error >= y {
            return Bounded::unbounded(value, edge);
        }
        let carried = self.error / y + self.value.abs() * b.error / (y * (y - b.error));
        Bounded::result(value, carried, 2.5, edge)
    }
}

impl Add for Bounded3 {
    type Output = Bounded3;

    fn add(self, b: Bounded3) -> Bounded3 {
        self.zip(b, Bounded::add)
    }
}

impl Sub for Bounded3 {
    type Output = Bounded3;

    fn sub(self, b: Bounded3) -> Bounded3 {
        self.zip(b, Bounded::sub)
    }
}

impl Mul for Bounded3 {
    type Output = Bounded3;

    fn mul(self, b: Bounded3) -> Bounded3 {
        self.zip(b, Bounded::mul)
    }
}

impl Neg for Bounded3 {
    type Output = Bounded3;

    fn neg(self) -> Bounded3 {
        self.map(Bounded::neg)
    }
}

/// `distanceAttenuation`: min(1/(k0 + k1·d + k2·d·d), MAX_FINITE).
pub fn attenuation(k: Bounded3, d: Bounded) -> Bounded {
    let [k0, k1, k2] = k.0;
    let denominator = k0.add(k1.mul(d)).add(k2.mul(d).mul(d));
    Bounded::exact(1.0).div(denominator).min(MAX_FINITE)
}

/// `specularFactor(N, L, V, NdotL, n)`: pow(clamp(dot(reflect(−L, N), V), 0, 1), n).
pub fn specular_factor(
    n: Bounded3,
    l: Bounded3,
    v: Bounded3,
    ndotl: Bounded,
    shininess: Bounded,
) -> Bounded {
    let zero = Bounded::exact(0.0);
    let edge = ndotl.near(zero) || (shininess.value != 0.0 && shininess.near(zero));
    let value = if ndotl.value <= 0.0 {
        zero
    } else if shininess.value == 0.0 {
        Bounded::exact(1.0)
    } else {
        let r = l.neg().reflect(n);
        r.dot(v).clamp(0.0, 1.0).pow(shininess)
    };
    value.at_edge(edge)
}

/// `directionToLight` and the distance: (Pl − P)/d, or N where d is not > 0.
pub fn to_light(pl: Bounded3, p: Bounded3, n: Bounded3) -> (Bounded3, Bounded) {
    let to = pl.sub(p);
    let d = to.length();
    let edge = d.near(Bounded::exact(0.0));
    let l = if d.value > 0.0 {
        to.map(|c| c.div(d))
    } else {
        n
    };
    (l.at_edge(edge), d)
}

/// `insideCone(L, D, cos α)`: the test's outcome, and whether it is at the edge.
pub fn inside_cone(l: Bounded3, d: Bounded3, cos_cutoff: Bounded) -> (bool, bool) {
    let t = l.neg().dot(d);
    (t.value > cos_cutoff.value, t.near(cos_cutoff) || t.edge)
}

/// `applyFog(fog, c, P)`.
pub fn apply_fog(color: Bounded3, density: Bounded, c: Bounded3, p: Bounded3) -> Bounded3 {
    let dz = density.mul(p.0[2].neg());
    let f = dz.mul(dz).neg().exp().clamp(0.0, 1.0);
    let one_minus = Bounded::exact(1.0).sub(f);
    c.scale(f).add(color.scale(one_minus))
}

/// A material's inputs.
#[derive(Clone, Copy, Debug)]
pub struct BoundedMaterial {
    pub ka: Bounded3,
    pub kd: Bounded3,
    pub ks: Bounded3,
    pub shininess: Bounded,
}

impl BoundedMaterial {
    pub fn input(m: &Material) -> BoundedMaterial {
        BoundedMaterial {
            ka: Bounded3::input(m.ka),
            kd: Bounded3::input(m.kd),
            ks: Bounded3::input(m.ks),
            shininess: Bounded::input(m.shininess),
        }
    }
}

/// `phongTerm`: clamp(Il·Kd·diff·fatt, 0, 1) + clamp(Il·Ks·spec·fatt, 0, 1).
pub fn phong_term(
    m: &BoundedMaterial,
    n: Bounded3,
    l: Bounded3,
    v: Bounded3,
    il: Bounded3,
    fatt: Bounded,
) -> Bounded3 {
    let ndotl = n.dot(l);
    let diff = ndotl.max(0.0);
    let spec = specular_factor(n, l, v, ndotl, m.shininess);
    let diffuse = il.mul(m.kd).scale(diff).scale(fatt).clamp(0.0, 1.0);
    let specular = il.mul(m.ks).scale(spec).scale(fatt).clamp(0.0, 1.0);
    diffuse.add(specular)
}

/// A point or spot light's inputs (`direction` and `cos_cutoff` only for a spot).
#[derive(Clone, Copy, Debug)]
pub struct BoundedLight {
    pub position: Bounded3,
    pub intensity: Bounded3,
    pub attenuation: Bounded3,
    pub direction: Bounded3,
    pub cos_cutoff: Bounded,
}

/// `shadePLight`.
pub fn point(
    m: &BoundedMaterial,
    l: &BoundedLight,
    p: Bounded3,
    n: Bounded3,
    v: Bounded3,
) -> Bounded3 {
    let (dir, d) = to_light(l.position, p, n);
    phong_term(m, n, dir, v, l.intensity, attenuation(l.attenuation, d))
}

/// `shadeDLight`.
pub fn directional(
    m: &BoundedMaterial,
    direction: Bounded3,
    intensity: Bounded3,
    n: Bounded3,
    v: Bounded3,
) -> Bounded3 {
    phong_term(m, n, direction.neg(), v, intensity, Bounded::exact(1.0))
}

/// `shadeSLight`: where the cone test is at its edge, both outcomes are allowed, so the bound
/// is the lit term's and the value at the edge.
pub fn spot(
    m: &BoundedMaterial,
    l: &BoundedLight,
    p: Bounded3,
    n: Bounded3,
    v: Bounded3,
) -> Bounded3 {
    let (dir, d) = to_light(l.position, p, n);
    let (inside, edge) = inside_cone(dir, l.direction, l.cos_cutoff);
    let lit = phong_term(m, n, dir, v, l.intensity, attenuation(l.attenuation, d));
    if inside {
        lit.at_edge(edge)
    } else {
        Bounded3::exact(DVec3::ZERO).at_edge(edge)
    }
}

/// The fog's inputs as a [`Bounded3`] and a [`Bounded`].
pub fn fog_inputs(f: &Fog) -> (Bounded3, Bounded) {
    (Bounded3::input(f.color), Bounded::input(f.density))
}

/// One light of `shadeFragment`'s loop.
#[derive(Clone, Copy, Debug)]
pub enum BoundedKind {
    Point(BoundedLight),
    Directional {
        direction: Bounded3,
        intensity: Bounded3,
    },
    Spot(BoundedLight),
}

/// `shadeFragment`: V = normalize(−P), ambient, every light, the clamp, the fog.
pub fn shade(
    m: &BoundedMaterial,
    ambient: Bounded3,
    lights: &[BoundedKind],
    fog: Option<(Bounded3, Bounded)>,
    p: Bounded3,
    n: Bounded3,
) -> Bounded3 {
    let v = p.neg().normalize();
    let mut c = ambient.mul(m.ka);
    for light in lights {
        let term = match light {
            BoundedKind::Point(l) => point(m, l, p, n, v),
            BoundedKind::Directional {
                direction,
                intensity,
            } => directional(m, *direction, *intensity, n, v),
            BoundedKind::Spot(l) => spot(m, l, p, n, v),
        };
        c = c.add(term);
    }
    let c = c.clamp(0.0, 1.0);
    match fog {
        Some((color, density)) => apply_fog(color, density, c, p),
        None => c,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_ulp_of_f32() {
        assert_eq!(ulp(1.0), 2f64.powi(-23));
        assert_eq!(ulp(1.5), 2f64.powi(-23));
        assert_eq!(ulp(0.999), 2f64.powi(-24));
        assert_eq!(ulp(0.0), 2f64.powi(-149));
        assert_eq!(ulp(1e39), f64::INFINITY);
    }

    #[test]
    fn a_sum_of_exact_inputs_may_be_half_an_ulp_off() {
        let s = Bounded::input(1.0).add(Bounded::input(2f64.powi(-30)));
        assert_eq!(s.error, 0.5 * 2f64.powi(-23));
    }

    #[test]
    fn division_outside_its_range_is_unbounded() {
        let one = Bounded::exact(1.0);
        assert!(one.div(Bounded::input(1e-40)).error.is_infinite());
        assert!(one.div(Bounded::input(1e38)).error.is_infinite());
        assert!(one.div(Bounded::input(3.0)).error.is_finite());
    }

    #[test]
    fn exp_allows_three_plus_two_x_ulp() {
        let e = Bounded::exact(2.0).exp();
        assert_eq!(e.error, 7.0 * ulp(2f64.exp()));
    }

    #[test]
    fn a_cone_test_within_its_error_is_at_the_edge() {
        let d = Bounded3::input(DVec3::NEG_Z);
        let l = Bounded3::input(DVec3::Z);
        let (inside, edge) = inside_cone(l, d, Bounded::input(1.0));
        assert!(!inside && edge);
        let (inside, edge) = inside_cone(l, d, Bounded::input(0.5));
        assert!(inside && !edge);
    }
}
