//! Drawing inputs over f32 bit patterns (as Herbie samples), and distances in f32 ULP.

use glam::{DVec3, dvec3};

/// SplitMix64: deterministic, so that a seed reproduces its inputs.
pub(crate) struct Rng(pub(crate) u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in [lo, hi).
    pub(crate) fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// An f32 drawn uniformly among the bit patterns from `lo` to `hi` (Herbie's sampling:
    /// every binade is as likely as any other, so the extremes are hit).
    pub(crate) fn bits(&mut self, lo: f32, hi: f32) -> f32 {
        let (a, b) = (ordered(lo), ordered(hi));
        let span = (b - a) as u64 + 1;
        unordered(a + (self.next() % span) as i64)
    }

    /// ±bits(lo, hi).
    pub(crate) fn signed_bits(&mut self, lo: f32, hi: f32) -> f32 {
        let x = self.bits(lo, hi);
        if self.next() & 1 == 0 { x } else { -x }
    }

    pub(crate) fn unit(&mut self) -> DVec3 {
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

    pub(crate) fn colour(&mut self) -> DVec3 {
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
pub(crate) fn ulp_distance(g: f32, r: f64) -> f64 {
    if g.is_nan() || r.is_nan() {
        return f64::INFINITY;
    }
    (ordered(g) - ordered(r as f32)).unsigned_abs() as f64
}

/// An f64 vector rounded to f32, as a sample holds it.
pub(crate) fn f3(v: DVec3) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}

/// A sample's vec3, exactly, in f64.
pub(crate) fn d3(v: [f32; 3]) -> DVec3 {
    dvec3(f64::from(v[0]), f64::from(v[1]), f64::from(v[2]))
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
}
