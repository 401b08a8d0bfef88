//! Charts drawn with plotters, each as PNG and SVG: per scene, frame time against image error
//! with the Pareto front; and the scaling studies, frame time against the lights or the pixels.
//!
//! Both need a TrueType font (plotters' ab_glyph backend lays out no text without one):
//! DejaVu Sans from Debian's `fonts-dejavu-core`, or the file `LUZ_CHART_FONT` names.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use image::ImageEncoder;
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::report::Row;

/// Where the font is looked for when `LUZ_CHART_FONT` is not set.
pub const DEFAULT_FONT: &str = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

/// Chart size, pixels.
const SIZE: (u32, u32) = (960, 600);

/// A series of points to draw: its name and (x, y, label) points.
pub struct Series {
    pub name: String,
    pub points: Vec<(f64, f64, String)>,
    /// Joined by a line (a front or a scaling curve), or points only.
    pub line: bool,
}

/// What a chart shows.
pub struct Chart {
    pub title: String,
    pub x_desc: String,
    pub y_desc: String,
    /// A logarithmic x axis.
    pub log_x: bool,
    pub log_y: bool,
    pub series: Vec<Series>,
}

/// Registers the font for the bitmap backend once; the error says what to install.
fn font() -> Result<(), String> {
    static FONT: OnceLock<Result<(), String>> = OnceLock::new();
    FONT.get_or_init(|| {
        let path = std::env::var_os("LUZ_CHART_FONT")
            .map(PathBuf::from)
            .unwrap_or_else(|| PathBuf::from(DEFAULT_FONT));
        let bytes = std::fs::read(&path).map_err(|e| {
            format!(
                "cannot read the chart font {}: {e} (install Debian's fonts-dejavu-core, or set \
                 LUZ_CHART_FONT to a .ttf file)",
                path.display()
            )
        })?;
        let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
        plotters::style::register_font("sans-serif", FontStyle::Normal, bytes)
            .map_err(|_| format!("{} is not a TrueType font", path.display()))
    })
    .clone()
}

const COLOURS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

fn range(values: impl Iterator<Item = f64> + Clone, log: bool) -> (f64, f64) {
    let lo = values.clone().fold(f64::INFINITY, f64::min);
    let hi = values.fold(f64::NEG_INFINITY, f64::max);
    if !lo.is_finite() || !hi.is_finite() {
        return if log { (0.1, 10.0) } else { (0.0, 1.0) };
    }
    if log {
        let lo = lo.max(1e-6);
        (lo / 2.0, (hi.max(lo) * 2.0).max(lo * 4.0))
    } else {
        let pad = ((hi - lo) * 0.1).max(hi.abs() * 0.1).max(1e-3);
        ((lo - pad).min(0.0), hi + pad)
    }
}

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, chart: &Chart) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(e)?;
    let points = || chart.series.iter().flat_map(|s| s.points.iter());
    let xs = range(points().map(|p| p.0), chart.log_x);
    let ys = range(points().map(|p| p.1), chart.log_y);
    let mut builder = ChartBuilder::on(&root);
    builder
        .caption(&chart.title, ("sans-serif", 22))
        .margin(16)
        .x_label_area_size(44)
        .y_label_area_size(64);
    macro_rules! plot {
        ($coords:expr) => {{
            let mut c = builder
                .build_cartesian_2d($coords.0, $coords.1)
                .map_err(e)?;
            c.configure_mesh()
                .x_desc(chart.x_desc.as_str())
                .y_desc(chart.y_desc.as_str())
                .draw()
                .map_err(e)?;
            for (i, s) in chart.series.iter().enumerate() {
                let colour = COLOURS[i % COLOURS.len()];
                let pts: Vec<(f64, f64)> = s.points.iter().map(|p| (p.0, p.1)).collect();
                if s.line {
                    c.draw_series(LineSeries::new(pts, colour.stroke_width(2)))
                        .map_err(e)?
                        .label(s.name.as_str())
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                        });
                }
                // Each point a dot with its label beside it, up and to the right.
                let dots = c
                    .draw_series(s.points.iter().map(|p| {
                        EmptyElement::at((p.0, p.1))
                            + Circle::new((0, 0), 5, colour.filled())
                            + Text::new(p.2.clone(), (8, -18), ("sans-serif", 14).into_font())
                    }))
                    .map_err(e)?;
                if !s.line {
                    dots.label(s.name.as_str())
                        .legend(move |(x, y)| Circle::new((x + 10, y), 5, colour.filled()));
                }
            }
            c.configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .position(SeriesLabelPosition::UpperRight)
                .draw()
                .map_err(e)?;
        }};
    }
    match (chart.log_x, chart.log_y) {
        (true, true) => plot!(((xs.0..xs.1).log_scale(), (ys.0..ys.1).log_scale())),
        (true, false) => plot!(((xs.0..xs.1).log_scale(), ys.0..ys.1)),
        (false, true) => plot!((xs.0..xs.1, (ys.0..ys.1).log_scale())),
        (false, false) => plot!((xs.0..xs.1, ys.0..ys.1)),
    }
    root.present().map_err(e)
}

/// The chart as SVG text.
pub fn svg(chart: &Chart) -> Result<String, String> {
    // The SVG backend measures text with the same font.
    font()?;
    let mut out = String::new();
    draw(
        SVGBackend::with_string(&mut out, SIZE).into_drawing_area(),
        chart,
    )?;
    Ok(out)
}

/// The chart as an RGB bitmap, encoded as PNG.
pub fn png(chart: &Chart) -> Result<Vec<u8>, String> {
    font()?;
    let mut rgb = vec![0u8; (SIZE.0 * SIZE.1 * 3) as usize];
    draw(
        BitMapBackend::with_buffer(&mut rgb, SIZE).into_drawing_area(),
        chart,
    )?;
    let mut bytes = Vec::new();
    image::codecs::png::PngEncoder::new(&mut bytes)
        .write_image(&rgb, SIZE.0, SIZE.1, image::ExtendedColorType::Rgb8)
        .map_err(|e| format!("encoding the chart: {e}"))?;
    Ok(bytes)
}

/// Writes `<stem>.png` and `<stem>.svg` into `dir`, atomically; returns their paths.
pub fn write(dir: &Path, stem: &str, chart: &Chart) -> Result<[PathBuf; 2], String> {
    let png_path = dir.join(format!("{stem}.png"));
    let svg_path = dir.join(format!("{stem}.svg"));
    let write = |path: &Path, bytes: &[u8]| {
        luz_io::write_atomic(path, bytes).map_err(|e| format!("{}: {e}", path.display()))
    };
    write(&png_path, &png(chart)?)?;
    write(&svg_path, svg(chart)?.as_bytes())?;
    Ok([png_path, svg_path])
}

/// A scene's chart: frame time against image error, every row a labelled point, the Pareto
/// front joined.
pub fn scene_chart(scene: &str, rows: &[&Row]) -> Chart {
    let point = |r: &Row, label: bool| {
        let name = if label { r.label() } else { String::new() };
        (
            r.frame_ms.max(1e-6),
            r.image_mean_abs_lsb.unwrap_or(0.0),
            name,
        )
    };
    let measured = || rows.iter().filter(|r| r.image_mean_abs_lsb.is_some());
    let mut front: Vec<_> = measured()
        .filter(|r| r.pareto)
        .map(|r| point(r, false))
        .collect();
    front.sort_by(|a, b| a.0.total_cmp(&b.0));
    Chart {
        title: format!("{scene}: frame time against image error"),
        x_desc: "frame time (ms, log scale)".into(),
        y_desc: "image error, mean |Δ| (LSB)".into(),
        log_x: true,
        log_y: false,
        series: vec![
            Series {
                name: "tiers".into(),
                points: measured().map(|r| point(r, true)).collect(),
                line: false,
            },
            Series {
                name: "Pareto front".into(),
                points: front,
                line: true,
            },
        ],
    }
}

/// A scaling study's chart: frame time against `x` (lights, or megapixels), one line per
/// shader (specialized, uber), both axes logarithmic.
pub fn scaling_chart(title: &str, x_desc: &str, rows: &[&Row], x: fn(&Row) -> f64) -> Chart {
    let series = ["specialized", "uber"]
        .into_iter()
        .map(|shader| Series {
            name: shader.to_string(),
            points: rows
                .iter()
                .filter(|r| r.key.shader == Some(shader))
                .map(|r| (x(r), r.frame_ms.max(1e-6), String::new()))
                .collect(),
            line: true,
        })
        .collect();
    Chart {
        title: title.to_string(),
        x_desc: x_desc.to_string(),
        y_desc: "frame time (ms, log scale)".into(),
        log_x: true,
        log_y: true,
        series,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn chart() -> Chart {
        Chart {
            title: "t".into(),
            x_desc: "x".into(),
            y_desc: "y".into(),
            log_x: true,
            log_y: false,
            series: vec![Series {
                name: "s".into(),
                points: vec![(1.0, 2.0, "a".into()), (10.0, 0.0, "b".into())],
                line: true,
            }],
        }
    }

    #[test]
    fn a_chart_draws_as_svg_with_its_labels() {
        let s = svg(&chart()).unwrap();
        assert!(s.starts_with("<svg"), "{}", &s[..40.min(s.len())]);
        // plotters writes each text element's content on a line of its own.
        let has = |label: &str| s.lines().any(|l| l.trim() == label);
        assert!(has("a") && has("b") && has("s"), "labels missing:\n{s}");
    }

    #[test]
    fn a_chart_draws_as_png() {
        let bytes = png(&chart()).unwrap_or_else(|e| panic!("{e}"));
        let img = image::load_from_memory(&bytes).unwrap();
        assert_eq!((img.width(), img.height()), SIZE);
    }
}
