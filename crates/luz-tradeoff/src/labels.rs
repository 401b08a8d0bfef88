//! Where a chart's point labels go: each beside its point, moved outward until it overlaps no
//! other label, no point and nothing else on the chart (the legend), inside the plotting area.
//! Pixels, y down.

/// A rectangle of pixels, `x0..x1` × `y0..y1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Rect {
    pub x0: i32,
    pub y0: i32,
    pub x1: i32,
    pub y1: i32,
}

impl Rect {
    /// The rectangle at `(x, y)` (top left) of `size`.
    pub fn at((x, y): (i32, i32), (w, h): (u32, u32)) -> Rect {
        Rect {
            x0: x,
            y0: y,
            x1: x + w as i32,
            y1: y + h as i32,
        }
    }

    /// The square of half-side `r` around `(x, y)`.
    pub fn around((x, y): (i32, i32), r: i32) -> Rect {
        Rect {
            x0: x - r,
            y0: y - r,
            x1: x + r,
            y1: y + r,
        }
    }

    /// Whether the two share a pixel.
    pub fn overlaps(&self, o: &Rect) -> bool {
        self.x0 < o.x1 && o.x0 < self.x1 && self.y0 < o.y1 && o.y0 < self.y1
    }

    /// Whether `self` lies within `outer`.
    pub fn inside(&self, outer: &Rect) -> bool {
        self.x0 >= outer.x0 && self.y0 >= outer.y0 && self.x1 <= outer.x1 && self.y1 <= outer.y1
    }

    fn grown(&self, by: i32) -> Rect {
        Rect {
            x0: self.x0 - by,
            y0: self.y0 - by,
            x1: self.x1 + by,
            y1: self.y1 + by,
        }
    }
}

/// A label to place: its point, and its text's size.
pub type Label = ((i32, i32), (u32, u32));

/// The radius of a drawn point, pixels.
pub const DOT_RADIUS: i32 = 5;
/// The gap kept between a label and anything else, pixels.
const GAP: i32 = 2;
/// How far from its point a label may be moved, in steps.
const DISTANCES: [i32; 12] = [8, 14, 22, 32, 44, 58, 74, 92, 112, 136, 164, 196];

/// A label's rectangle for each of `labels` (its point, its text's size), in order: the first
/// place, nearest its point, that is inside `bounds` and overlaps no label placed before, no
/// point of `dots` and no rectangle of `keep_out`. Where there is none (a chart too full),
/// the candidate that overlaps the fewest.
pub fn place(labels: &[Label], dots: &[(i32, i32)], keep_out: &[Rect], bounds: Rect) -> Vec<Rect> {
    let mut obstacles: Vec<Rect> = dots
        .iter()
        .map(|&d| Rect::around(d, DOT_RADIUS))
        .chain(keep_out.iter().copied())
        .collect();
    let mut placed = Vec::with_capacity(labels.len());
    for &(anchor, size) in labels {
        let clashes = |r: &Rect| {
            let grown = r.grown(GAP);
            obstacles.iter().filter(|o| o.overlaps(&grown)).count()
                + usize::from(!r.inside(&bounds))
        };
        let mut best: Option<(usize, Rect)> = None;
        for r in candidates(anchor, size) {
            let n = clashes(&r);
            if best.is_none_or(|(m, _)| n < m) {
                best = Some((n, r));
            }
            if n == 0 {
                break;
            }
        }
        let (_, rect) = best.expect("there is always a candidate");
        obstacles.push(rect);
        placed.push(rect);
    }
    placed
}

/// The places a label of `size` may take around `anchor`, nearest first: up and to the right
/// (where a reader looks first), then the other sides, at growing distances.
fn candidates(anchor: (i32, i32), size: (u32, u32)) -> impl Iterator<Item = Rect> {
    let (ax, ay) = anchor;
    let (w, h) = (size.0 as i32, size.1 as i32);
    DISTANCES.into_iter().flat_map(move |d| {
        [
            (ax + d, ay - d - h),
            (ax + d, ay - h / 2),
            (ax + d, ay + d),
            (ax - w / 2, ay - d - h),
            (ax - w / 2, ay + d),
            (ax - d - w, ay - d - h),
            (ax - d - w, ay - h / 2),
            (ax - d - w, ay + d),
        ]
        .map(|top_left| Rect::at(top_left, size))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const BOUNDS: Rect = Rect {
        x0: 0,
        y0: 0,
        x1: 900,
        y1: 500,
    };

    #[test]
    fn labels_of_points_on_top_of_each_other_are_spread_apart() {
        // Six variants at nearly the same frame time and error, as near zero error.
        let dots: Vec<(i32, i32)> = (0..6).map(|i| (400 + i, 450 - i)).collect();
        let labels: Vec<_> = dots.iter().map(|&d| (d, (120, 16))).collect();
        let legend = Rect {
            x0: 700,
            y0: 0,
            x1: 900,
            y1: 120,
        };
        let rects = place(&labels, &dots, &[legend], BOUNDS);
        for (i, a) in rects.iter().enumerate() {
            assert!(a.inside(&BOUNDS), "{a:?}");
            assert!(!a.overlaps(&legend), "{a:?}");
            for d in &dots {
                assert!(!a.overlaps(&Rect::around(*d, DOT_RADIUS)), "{a:?} on {d:?}");
            }
            for b in &rects[i + 1..] {
                assert!(!a.overlaps(b), "{a:?} and {b:?}");
            }
        }
        // Each stays near its point.
        for (r, d) in rects.iter().zip(&dots) {
            let dx = (r.x0 - d.0).abs().min((r.x1 - d.0).abs());
            let dy = (r.y0 - d.1).abs().min((r.y1 - d.1).abs());
            assert!(dx.max(dy) <= 200 + 16, "{r:?} from {d:?}");
        }
        // A lone point's label takes the usual place, up and to the right.
        let lone = place(&[((100, 100), (50, 10))], &[(100, 100)], &[], BOUNDS);
        assert_eq!(lone[0], Rect::at((108, 82), (50, 10)));
    }

    #[test]
    fn a_label_at_the_edge_goes_inside() {
        let dot = (895, 5);
        let rects = place(&[(dot, (100, 16))], &[dot], &[], BOUNDS);
        assert!(rects[0].inside(&BOUNDS), "{:?}", rects[0]);
    }
}
