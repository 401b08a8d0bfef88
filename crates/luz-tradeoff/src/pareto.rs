//! The time–error front: a row is on it when no other row of its group is at least as fast
//! and at least as accurate, and strictly better in one of the two.

/// Which of `points` (time, error) are on the Pareto front (both minimized). Ties are kept:
/// two identical points are both on the front.
pub fn front(points: &[(f64, f64)]) -> Vec<bool> {
    points
        .iter()
        .map(|&(t, e)| {
            !points
                .iter()
                .any(|&(t2, e2)| t2 <= t && e2 <= e && (t2 < t || e2 < e))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dominated_points_are_off_the_front() {
        // fast and rough, slow and exact, slow and rough (dominated), a tie with the first.
        let p = [(1.0, 5.0), (10.0, 0.0), (10.0, 5.0), (1.0, 5.0)];
        assert_eq!(front(&p), [true, true, false, true]);
        assert_eq!(front(&[]), Vec::<bool>::new());
    }
}
