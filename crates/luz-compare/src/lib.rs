//! luz-compare: the image-comparison harness of luz's tests and measuring commands.
//!
//! - [`compare_rgba8`]: pixel statistics of one image against another over a mask;
//! - [`write_comparison`]: `-actual`, `-expected` and `-difference` pictures of a failed
//!   comparison, in [`test_output_dir`];
//! - [`flip`]: NVIDIA's FLIP, and [`check_golden`]: an image held against a golden PNG with it.
//!
//! It takes plain RGBA8 pixels and masks, so it depends on neither the GPU nor the reference.
//! FLIP is C++ (`nv-flip` builds it with the system's C++ compiler): this crate is what needs
//! g++, and only the tests and the measuring commands depend on it, never the render library.

use std::fmt;
use std::path::{Path, PathBuf};

use luz_io::write_atomic;

/// What comparing two RGBA8 images over a mask found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PixelStats {
    /// Width of both images.
    pub width: u32,
    /// Height of both images.
    pub height: u32,
    /// Pixels compared (those the mask selects).
    pub compared: usize,
    /// Pixels equal in all four channels.
    pub identical: usize,
    /// Pixels whose channels differ by at most 1 (identical ones included).
    pub within_one: usize,
    /// The largest difference of any channel of a compared pixel.
    pub max_difference: u8,
    /// The first pixel (x, y) with that difference, if any differs.
    pub worst: Option<(u32, u32)>,
}

impl PixelStats {
    /// `identical / compared` (1 when nothing is compared).
    pub fn identical_fraction(&self) -> f64 {
        if self.compared == 0 {
            1.0
        } else {
            self.identical as f64 / self.compared as f64
        }
    }

    /// `within_one / compared` (1 when nothing is compared).
    pub fn within_one_fraction(&self) -> f64 {
        if self.compared == 0 {
            1.0
        } else {
            self.within_one as f64 / self.compared as f64
        }
    }

    /// At least `min_identical` of the compared pixels identical, and none differing by more
    /// than `max_difference`.
    pub fn meets(&self, min_identical: f64, max_difference: u8) -> bool {
        self.identical_fraction() >= min_identical && self.max_difference <= max_difference
    }
}

impl fmt::Display for PixelStats {
    /// `307200 pixels of 640×480 compared: 306954 identical (99.920%), 307200 within 1 LSB (100.000%), max difference 1 (at 311, 200)`
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} pixels of {}×{} compared: {} identical ({:.3}%), {} within 1 LSB ({:.3}%), max difference {}",
            self.compared,
            self.width,
            self.height,
            self.identical,
            100.0 * self.identical_fraction(),
            self.within_one,
            100.0 * self.within_one_fraction(),
            self.max_difference
        )?;
        if let Some((x, y)) = self.worst {
            write!(f, " (at {x}, {y})")?;
        }
        Ok(())
    }
}

fn check_sizes(actual: &[u8], expected: &[u8], mask: Option<&[bool]>, width: u32, height: u32) {
    let n = width as usize * height as usize;
    assert_eq!(
        actual.len(),
        4 * n,
        "actual image is not {width}×{height} RGBA8"
    );
    assert_eq!(
        expected.len(),
        4 * n,
        "expected image is not {width}×{height} RGBA8"
    );
    if let Some(m) = mask {
        assert_eq!(m.len(), n, "mask is not {width}×{height}");
    }
}

/// Compares two RGBA8 images (tightly packed, top row first) over the pixels where `mask` is
/// true (every pixel when it is `None`). Panics if the sizes do not agree.
pub fn compare_rgba8(
    actual: &[u8],
    expected: &[u8],
    mask: Option<&[bool]>,
    width: u32,
    height: u32,
) -> PixelStats {
    check_sizes(actual, expected, mask, width, height);
    let mut stats = PixelStats {
        width,
        height,
        compared: 0,
        identical: 0,
        within_one: 0,
        max_difference: 0,
        worst: None,
    };
    let pixels = actual.chunks_exact(4).zip(expected.chunks_exact(4));
    for (i, (a, e)) in pixels.enumerate() {
        if mask.is_some_and(|m| !m[i]) {
            continue;
        }
        stats.compared += 1;
        let d = a
            .iter()
            .zip(e)
            .map(|(a, e)| a.abs_diff(*e))
            .max()
            .unwrap_or(0);
        if d == 0 {
            stats.identical += 1;
        }
        if d <= 1 {
            stats.within_one += 1;
        }
        if d > stats.max_difference {
            stats.max_difference = d;
            stats.worst = Some((i as u32 % width, i as u32 / width));
        }
    }
    stats
}

/// How far an RGBA8 image is from the reference colours it approximates, over the pixels
/// where a mask is true: the error measures of `cargo xtask tradeoff`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ErrorStats {
    /// Pixels compared.
    pub compared: usize,
    /// Mean absolute difference over the R, G and B channels, in 8-bit LSB (1/255).
    pub mean_abs_lsb: f64,
    /// Largest absolute difference of any channel, in LSB.
    pub max_abs_lsb: f64,
    /// Peak signal-to-noise ratio over R, G and B, in dB (infinite for identical images).
    pub psnr_db: f64,
}

impl fmt::Display for ErrorStats {
    /// `mean 0.012 LSB, max 1 LSB, PSNR 67.1 dB over 307200 pixels`
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "mean {:.3} LSB, max {} LSB, PSNR {:.1} dB over {} pixels",
            self.mean_abs_lsb, self.max_abs_lsb, self.psnr_db, self.compared
        )
    }
}

/// The [`ErrorStats`] of `actual` (RGBA8) against `expected` (RGBA8, the reference quantized
/// the same way) over `mask` (every pixel when `None`). Alpha is not compared. Panics if the
/// sizes do not agree.
pub fn error_stats(
    actual: &[u8],
    expected: &[u8],
    mask: Option<&[bool]>,
    width: u32,
    height: u32,
) -> ErrorStats {
    check_sizes(actual, expected, mask, width, height);
    let (mut compared, mut sum, mut squares, mut max) = (0usize, 0u64, 0u64, 0u8);
    let pixels = actual.chunks_exact(4).zip(expected.chunks_exact(4));
    for (i, (a, e)) in pixels.enumerate() {
        if mask.is_some_and(|m| !m[i]) {
            continue;
        }
        compared += 1;
        for c in 0..3 {
            let d = a[c].abs_diff(e[c]);
            sum += u64::from(d);
            squares += u64::from(d) * u64::from(d);
            max = max.max(d);
        }
    }
    let channels = (3 * compared).max(1) as f64;
    let mse = squares as f64 / channels;
    ErrorStats {
        compared,
        mean_abs_lsb: sum as f64 / channels,
        max_abs_lsb: f64::from(max),
        psnr_db: if mse == 0.0 {
            f64::INFINITY
        } else {
            10.0 * (255.0f64 * 255.0 / mse).log10()
        },
    }
}

/// The absolute difference of two RGBA8 images, per channel, times `gain` (saturating), opaque;
/// pixels outside `mask` are drawn dark blue so that the compared region shows.
pub fn difference_image(
    actual: &[u8],
    expected: &[u8],
    mask: Option<&[bool]>,
    width: u32,
    height: u32,
    gain: u8,
) -> Vec<u8> {
    check_sizes(actual, expected, mask, width, height);
    let mut out = Vec::with_capacity(actual.len());
    let pixels = actual.chunks_exact(4).zip(expected.chunks_exact(4));
    for (i, (a, e)) in pixels.enumerate() {
        if mask.is_some_and(|m| !m[i]) {
            out.extend_from_slice(&[0, 0, 48, 255]);
        } else {
            for c in 0..3 {
                out.push(a[c].abs_diff(e[c]).saturating_mul(gain));
            }
            out.push(255);
        }
    }
    out
}

/// The folder for pictures of failed comparisons: `$CARGO_TARGET_DIR/test-output`, or the
/// workspace's `target/test-output`.
pub fn test_output_dir() -> PathBuf {
    match std::env::var_os("CARGO_TARGET_DIR") {
        Some(dir) => PathBuf::from(dir).join("test-output"),
        None => Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/test-output"),
    }
}

/// An RGBA8 PNG in memory.
pub fn encode_png(width: u32, height: u32, rgba: &[u8]) -> Result<Vec<u8>, String> {
    luz_io::image::encode_png(width, height, luz_io::image::Channels::Rgba, rgba)
        .map_err(|e| format!("cannot encode PNG: {e}"))
}

fn write_png(path: &Path, width: u32, height: u32, rgba: Vec<u8>) -> Result<PathBuf, String> {
    let bytes = encode_png(width, height, &rgba)?;
    write_atomic(path, &bytes).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    Ok(path.to_path_buf())
}

/// Writes `<name>-actual.png`, `<name>-expected.png` and `<name>-difference.png` (the
/// difference amplified 64 times, outside the mask dark blue) into `dir`, creating it.
/// Returns the three paths.
pub fn write_comparison(
    dir: &Path,
    name: &str,
    actual: &[u8],
    expected: &[u8],
    mask: Option<&[bool]>,
    width: u32,
    height: u32,
) -> Result<[PathBuf; 3], String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let diff = difference_image(actual, expected, mask, width, height, 64);
    Ok([
        write_png(
            &dir.join(format!("{name}-actual.png")),
            width,
            height,
            actual.to_vec(),
        )?,
        write_png(
            &dir.join(format!("{name}-expected.png")),
            width,
            height,
            expected.to_vec(),
        )?,
        write_png(
            &dir.join(format!("{name}-difference.png")),
            width,
            height,
            diff,
        )?,
    ])
}

/// FLIP error statistics of a test image against a reference (errors in [0, 1]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlipStats {
    /// Mean error over all pixels.
    pub mean: f32,
    /// 99.9th percentile of the per-pixel error.
    pub p999: f32,
    /// Largest per-pixel error.
    pub max: f32,
}

impl fmt::Display for FlipStats {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "FLIP mean {:.5}, 99.9th percentile {:.4}, max {:.4}",
            self.mean, self.p999, self.max
        )
    }
}

/// Upper bounds on [`FlipStats`]: a mean alone lets a dimmed highlight through, the
/// percentile and the maximum do not.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlipTolerance {
    /// Largest allowed mean.
    pub mean: f32,
    /// Largest allowed 99.9th percentile.
    pub p999: f32,
    /// Largest allowed maximum.
    pub max: f32,
}

impl FlipStats {
    /// Whether every figure is within `t`.
    pub fn within(&self, t: &FlipTolerance) -> bool {
        self.mean <= t.mean && self.p999 <= t.p999 && self.max <= t.max
    }
}

fn rgb(rgba: &[u8]) -> Vec<u8> {
    rgba.chunks_exact(4)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect()
}

/// FLIP (NVIDIA's perceptual difference, at the default 67 pixels per degree) of `test`
/// against `reference`, both RGBA8 (alpha ignored; the values are taken as sRGB, as a viewer
/// shows them). Returns the statistics and the per-pixel error map.
pub fn flip(reference: &[u8], test: &[u8], width: u32, height: u32) -> (FlipStats, Vec<f32>) {
    check_sizes(reference, test, None, width, height);
    let r = nv_flip::FlipImageRgb8::with_data(width, height, &rgb(reference));
    let t = nv_flip::FlipImageRgb8::with_data(width, height, &rgb(test));
    let map = nv_flip::flip(r, t, nv_flip::DEFAULT_PIXELS_PER_DEGREE).to_vec();
    let mut sorted = map.clone();
    sorted.sort_by(f32::total_cmp);
    let n = sorted.len();
    let stats = if n == 0 {
        FlipStats {
            mean: 0.0,
            p999: 0.0,
            max: 0.0,
        }
    } else {
        let at = ((0.999 * n as f64).ceil() as usize).clamp(1, n) - 1;
        FlipStats {
            mean: (map.iter().map(|&e| f64::from(e)).sum::<f64>() / n as f64) as f32,
            p999: sorted[at],
            max: sorted[n - 1],
        }
    };
    (stats, map)
}

/// Two images compared over every pixel, as `cargo xtask render --backend all` reports the
/// images of two backends: pixel statistics and FLIP of `b` against `a`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Comparison {
    /// Every pixel compared.
    pub pixels: PixelStats,
    /// FLIP of `b` against `a`.
    pub flip: FlipStats,
}

impl Comparison {
    /// Pixels that differ in any channel.
    pub fn differing(&self) -> usize {
        self.pixels.compared - self.pixels.identical
    }

    /// One JSON object: `width`, `height`, `pixels`, `differing_pixels`, `max_difference`
    /// (LSB), `flip_mean`, `flip_max`.
    pub fn to_json(&self) -> String {
        format!(
            "{{\"width\":{},\"height\":{},\"pixels\":{},\"differing_pixels\":{},\"max_difference\":{},\"flip_mean\":{},\"flip_max\":{}}}",
            self.pixels.width,
            self.pixels.height,
            self.pixels.compared,
            self.differing(),
            self.pixels.max_difference,
            self.flip.mean,
            self.flip.max
        )
    }
}

/// [`Comparison`] of two RGBA8 images of the same size.
pub fn compare_images(a: &[u8], b: &[u8], width: u32, height: u32) -> Comparison {
    Comparison {
        pixels: compare_rgba8(b, a, None, width, height),
        flip: flip(a, b, width, height).0,
    }
}

/// [`Comparison`] of two image files (PNG), which must have the same size.
pub fn compare_files(a: &Path, b: &Path) -> Result<Comparison, String> {
    let read = |p: &Path| {
        luz_io::image::read_png(p).map_err(|e| format!("cannot read {}: {e}", p.display()))
    };
    let (x, y) = (read(a)?, read(b)?);
    if (x.width, x.height) != (y.width, y.height) {
        return Err(format!(
            "{} is {}×{} and {} is {}×{}: only images of one size compare",
            a.display(),
            x.width,
            x.height,
            b.display(),
            y.width,
            y.height
        ));
    }
    Ok(compare_images(&x.pixels, &y.pixels, x.width, x.height))
}

/// The FLIP error map as an RGBA8 picture with FLIP's magma colour map.
pub fn flip_picture(map: &[f32], width: u32, height: u32) -> Vec<u8> {
    let lut = nv_flip::magma_lut().to_vec();
    map.iter()
        .flat_map(|&e| {
            let i = ((e.clamp(0.0, 1.0) * 255.0).round() as usize).min(255) * 3;
            [lut[i], lut[i + 1], lut[i + 2], 255]
        })
        .take(4 * width as usize * height as usize)
        .collect()
}

/// The environment variable that asks the golden tests to write missing or different golden
/// images (`LUZ_BLESS=1`).
pub const BLESS_VAR: &str = "LUZ_BLESS";

/// Whether `LUZ_BLESS=1` is set.
pub fn bless_requested() -> bool {
    std::env::var(BLESS_VAR).is_ok_and(|v| v == "1")
}

/// What [`check_golden`] did.
#[derive(Debug, Clone, PartialEq)]
pub enum GoldenOutcome {
    /// The image is within the tolerance of the golden image.
    Matched(FlipStats),
    /// `LUZ_BLESS=1`: the golden image was written from this render.
    Blessed(PathBuf),
}

/// Holds the RGBA8 `actual` image (`width` × `height`) against the golden PNG at `golden`
/// with FLIP. On failure the message gives the figures and the bounds, and the actual image,
/// the golden one and the FLIP error map are written to `out_dir` as `<name>-actual.png`,
/// `<name>-expected.png` and `<name>-difference.png`.
///
/// A missing golden image is a failure that says how to create it; it is written only when
/// `bless` is true (pass [`bless_requested`]), which also overwrites a golden image that
/// differs.
#[allow(clippy::too_many_arguments)]
pub fn check_golden(
    name: &str,
    golden: &Path,
    actual: &[u8],
    width: u32,
    height: u32,
    tolerance: &FlipTolerance,
    out_dir: &Path,
    bless: bool,
) -> Result<GoldenOutcome, String> {
    let write_golden = || -> Result<GoldenOutcome, String> {
        if let Some(dir) = golden.parent() {
            std::fs::create_dir_all(dir)
                .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        }
        write_png(golden, width, height, actual.to_vec())?;
        Ok(GoldenOutcome::Blessed(golden.to_path_buf()))
    };
    if !golden.exists() {
        if bless {
            return write_golden();
        }
        return Err(format!(
            "the golden image {} is missing. To create it from this render, run the test with \
             {BLESS_VAR}=1 (e.g. `{BLESS_VAR}=1 cargo test -p luz-render --test it golden::`), look at \
             the image, and commit it",
            golden.display()
        ));
    }
    let expected = luz_io::image::read_png(golden)
        .map_err(|e| format!("cannot read the golden image {}: {e}", golden.display()))?;
    if (expected.width, expected.height) != (width, height) {
        if bless {
            return write_golden();
        }
        return Err(format!(
            "the golden image {} is {}×{} but the render is {width}×{height}",
            golden.display(),
            expected.width,
            expected.height
        ));
    }
    let (stats, map) = flip(&expected.pixels, actual, width, height);
    if stats.within(tolerance) {
        return Ok(GoldenOutcome::Matched(stats));
    }
    if bless {
        return write_golden();
    }
    let written = write_failure_images(name, out_dir, (width, height), actual, &expected, &map)?;
    Err(format!(
        "{name}: {stats} against {}, beyond the bounds (mean {}, 99.9th percentile {}, max {}); \
         wrote {}",
        golden.display(),
        tolerance.mean,
        tolerance.p999,
        tolerance.max,
        written
            .iter()
            .map(|p| p.display().to_string())
            .collect::<Vec<_>>()
            .join(", ")
    ))
}

/// The `-actual`, `-expected` and `-difference` PNGs of a failed comparison, in `out_dir`.
fn write_failure_images(
    name: &str,
    out_dir: &Path,
    (width, height): (u32, u32),
    actual: &[u8],
    expected: &luz_io::image::Rgba8,
    map: &[f32],
) -> Result<[PathBuf; 3], String> {
    std::fs::create_dir_all(out_dir)
        .map_err(|e| format!("cannot create {}: {e}", out_dir.display()))?;
    Ok([
        write_png(
            &out_dir.join(format!("{name}-actual.png")),
            width,
            height,
            actual.to_vec(),
        )?,
        write_png(
            &out_dir.join(format!("{name}-expected.png")),
            width,
            height,
            expected.pixels.clone(),
        )?,
        write_png(
            &out_dir.join(format!("{name}-difference.png")),
            width,
            height,
            flip_picture(map, width, height),
        )?,
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn image(w: u32, h: u32, f: impl Fn(u32, u32) -> [u8; 4]) -> Vec<u8> {
        let mut out = Vec::new();
        for y in 0..h {
            for x in 0..w {
                out.extend_from_slice(&f(x, y));
            }
        }
        out
    }

    #[test]
    fn error_statistics_average_the_colour_channels_over_the_mask() {
        let a = image(2, 1, |_, _| [100, 100, 100, 255]);
        let mut e = a.clone();
        e[0] += 3; // pixel 0, red off by 3
        e[3] = 0; // alpha is not compared
        e[4 + 1] += 50; // pixel 1, masked out
        let s = error_stats(&a, &e, Some(&[true, false]), 2, 1);
        assert_eq!(s.compared, 1);
        assert_eq!(s.mean_abs_lsb, 1.0);
        assert_eq!(s.max_abs_lsb, 3.0);
        // MSE = 9 / 3 = 3.
        assert!((s.psnr_db - 10.0 * (65025.0f64 / 3.0).log10()).abs() < 1e-12);
        assert_eq!(error_stats(&a, &a, None, 2, 1).psnr_db, f64::INFINITY);
    }

    #[test]
    fn statistics_count_over_the_mask() {
        let a = image(4, 2, |x, _| [10 + x as u8, 20, 30, 255]);
        let mut e = a.clone();
        e[4] += 1; // pixel (1, 0) off by 1
        e[4 * 2 + 1] += 5; // pixel (2, 0) off by 5
        e[4 * 7 + 2] += 9; // pixel (3, 1) off by 9, masked out
        let mask: Vec<bool> = (0..8).map(|i| i != 7).collect();
        let s = compare_rgba8(&a, &e, Some(&mask), 4, 2);
        assert_eq!((s.compared, s.identical, s.within_one), (7, 5, 6));
        assert_eq!((s.max_difference, s.worst), (5, Some((2, 0))));
        assert!(!s.meets(0.5, 1));
        let text = s.to_string();
        assert!(text.contains("5 identical (71.429%)"), "{text}");
        let all = compare_rgba8(&a, &e, None, 4, 2);
        assert_eq!(
            (all.compared, all.max_difference, all.worst),
            (8, 9, Some((3, 1)))
        );
        let d = difference_image(&a, &e, Some(&mask), 4, 2, 10);
        assert_eq!(&d[4..8], &[10, 0, 0, 255]);
        assert_eq!(&d[28..32], &[0, 0, 48, 255]);
    }

    #[test]
    fn two_files_compare_over_every_pixel_and_print_as_json() {
        let dir = tempfile::tempdir().unwrap();
        let a = image(8, 4, |x, y| [x as u8 * 20, y as u8 * 40, 90, 255]);
        let mut b = a.clone();
        b[4 * 5] += 3; // pixel (5, 0), red off by 3
        b[4 * 9 + 2] += 1; // pixel (1, 1), blue off by 1
        let (pa, pb) = (dir.path().join("a.png"), dir.path().join("b.png"));
        for (p, px) in [(&pa, &a), (&pb, &b)] {
            std::fs::write(p, encode_png(8, 4, px).unwrap()).unwrap();
        }
        let c = compare_files(&pa, &pb).unwrap();
        assert_eq!((c.pixels.compared, c.differing()), (32, 2));
        assert_eq!(c.pixels.max_difference, 3);
        assert!(c.flip.max > 0.0 && c.flip.mean > 0.0, "{}", c.flip);
        assert_eq!(compare_files(&pa, &pa).unwrap().flip.max, 0.0);
        let json = c.to_json();
        assert!(
            json.starts_with(
                r#"{"width":8,"height":4,"pixels":32,"differing_pixels":2,"max_difference":3,"flip_mean":"#
            ),
            "{json}"
        );
        std::fs::write(&pb, encode_png(4, 4, &a[..64]).unwrap()).unwrap();
        let err = compare_files(&pa, &pb).unwrap_err();
        assert!(err.contains("only images of one size compare"), "{err}");
    }

    #[test]
    fn flip_is_zero_for_equal_images_and_sees_a_dimmed_spot() {
        let a = image(64, 64, |x, y| {
            let lit = (x as i32 - 32).pow(2) + (y as i32 - 32).pow(2) < 64;
            if lit {
                [250, 250, 250, 255]
            } else {
                [60, 30, 15, 255]
            }
        });
        let (same, _) = flip(&a, &a, 64, 64);
        assert_eq!((same.mean, same.max), (0.0, 0.0));
        let b: Vec<u8> = a
            .chunks_exact(4)
            .flat_map(|p| {
                if p[0] == 250 {
                    [200, 200, 200, 255]
                } else {
                    [p[0], p[1], p[2], 255]
                }
            })
            .collect();
        let (dimmed, map) = flip(&a, &b, 64, 64);
        assert!(dimmed.max > 0.1 && dimmed.p999 > 0.1, "{dimmed}");
        assert_eq!(map.len(), 64 * 64);
        assert_eq!(flip_picture(&map, 64, 64).len(), 64 * 64 * 4);
    }

    #[test]
    fn a_missing_golden_fails_and_says_how_to_create_it() {
        let dir = tempfile::tempdir().unwrap();
        let golden = dir.path().join("none.png");
        let tol = FlipTolerance {
            mean: 0.01,
            p999: 0.1,
            max: 0.5,
        };
        let err =
            check_golden("none", &golden, &[0; 4], 1, 1, &tol, dir.path(), false).unwrap_err();
        assert!(
            err.contains("LUZ_BLESS=1") && err.contains("missing"),
            "{err}"
        );
        assert!(!golden.exists());
        let blessed = check_golden("none", &golden, &[0; 4], 1, 1, &tol, dir.path(), true);
        assert_eq!(blessed, Ok(GoldenOutcome::Blessed(golden.clone())));
        assert!(golden.exists());
        let again = check_golden("none", &golden, &[0; 4], 1, 1, &tol, dir.path(), false);
        assert!(matches!(again, Ok(GoldenOutcome::Matched(_))), "{again:?}");
    }
}
