//! A sample's result against its f64 value and bound, and the figures of a case.

use luz_reference::precision::{self as bound, Bounded};
use luz_render::probe::functions::{FunctionInput, ProbeFunction, ProbeStage};

use crate::expected::range;
use crate::region::Region;
use crate::sampling::ulp_distance;

/// What a sample's comparison found.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok,
    /// The specification gives no bound here.
    Unbounded,
    /// Beyond the bound, at a discontinuity where f32 and f64 may branch apart.
    Discontinuity,
    Broken,
}

/// One sample's worst channel.
#[derive(Clone, Debug)]
pub struct Outcome {
    pub status: Status,
    pub ulp: f64,
    pub abs: f64,
    pub bound_ulp: f64,
    pub gpu: Vec<f32>,
    pub f64: Vec<f64>,
    pub non_finite: bool,
    pub out_of_range: bool,
}

/// Compares one sample's adapter result with its f64 value and bound.
pub(crate) fn compare(f: ProbeFunction, got: &[f32; 4], want: &[(f64, Bounded)]) -> Outcome {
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
pub struct CaseReport {
    pub case: String,
    pub function: ProbeFunction,
    pub stage: ProbeStage,
    pub samples: usize,
    pub max_ulp: f64,
    pub max_abs: f64,
    /// The bound at the worst sample (in ULP of the f64 value there): the sample with the
    /// largest error among those a bound holds for, unless a sample failed.
    pub bound_ulp: f64,
    pub non_finite: usize,
    pub out_of_range: usize,
    pub broken: usize,
    pub discontinuities: usize,
    pub unbounded: usize,
    pub worst: Option<(FunctionInput, Outcome)>,
}

impl CaseReport {
    pub(crate) fn new(region: &Region, stage: ProbeStage) -> CaseReport {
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

    pub(crate) fn add(&mut self, x: &FunctionInput, o: Outcome) {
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

    /// Whether a sample broke its bound, or gave an output not finite or out of range.
    pub fn failed(&self) -> bool {
        self.broken + self.non_finite + self.out_of_range > 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
