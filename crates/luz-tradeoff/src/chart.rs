//! Charts drawn with plotters, each as PNG and SVG: per scene, frame time against image error
//! with the Pareto front; the scaling studies, frame time against the lights or the pixels; and
//! the sequence study, a sequence's time against the frames a configuration.
//!
//! Both need a TrueType font (plotters' ab_glyph backend lays out no text without one):
//! DejaVu Sans from Debian's `fonts-dejavu-core`, or the file `LUZ_CHART_FONT` names.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::labels::{self, DOT_RADIUS, Rect};
use crate::report::Row;
use crate::sequence::{Crossover, FRAMES_PER_CONFIGURATION, SequenceRow};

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
    /// A dot at each point (a line's measured points; a line drawn through samples has none).
    pub dots: bool,
    /// Its colour, else the next of the chart's.
    pub colour: Option<RGBColor>,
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
    /// The legend in the upper left corner (where rising lines leave room), else upper right.
    pub legend_left: bool,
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

const COLOURS: [RGBColor; 7] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
    RGBColor(40, 40, 40),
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

/// Draws each series: its line, its dots, its legend entry.
fn plot_series<DB: DrawingBackend, X, Y>(
    c: &mut ChartContext<'_, DB, Cartesian2d<X, Y>>,
    chart: &Chart,
) -> Result<(), String>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    for (i, s) in chart.series.iter().enumerate() {
        let colour = s.colour.unwrap_or(COLOURS[i % COLOURS.len()]);
        let pts: Vec<(f64, f64)> = s.points.iter().map(|p| (p.0, p.1)).collect();
        if s.line {
            c.draw_series(LineSeries::new(pts.clone(), colour.stroke_width(2)))
                .map_err(e)?
                .label(s.name.as_str())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                });
        }
        let dotted = pts.iter().filter(|_| s.dots);
        let dots = c
            .draw_series(dotted.map(|&p| Circle::new(p, DOT_RADIUS, colour.filled())))
            .map_err(e)?;
        if !s.line {
            dots.label(s.name.as_str())
                .legend(move |(x, y)| Circle::new((x + 10, y), 5, colour.filled()));
        }
    }
    Ok(())
}

/// About how many numbers an axis carries.
const TICKS: usize = 8;

/// An axis number: three significant digits at most, no float noise (`0.3`, not
/// `0.30000000000000004`), no trailing zeros.
pub fn tick(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let digits = (2 - v.abs().log10().floor() as i32).max(0) as usize;
    let text = format!("{v:.digits$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

/// Where a drawn chart put its points and their labels, in pixels: what the label test reads.
#[derive(Debug, Clone, Default)]
pub struct Layout {
    /// Every point of every series.
    pub dots: Vec<(i32, i32)>,
    /// Each label's text and rectangle.
    pub labels: Vec<(String, Rect)>,
    /// The plotting area.
    pub bounds: Rect,
    /// What labels keep out of besides the points (the legend).
    pub keep_out: Vec<Rect>,
}

/// The font of the points' labels.
fn label_font() -> FontDesc<'static> {
    ("sans-serif", 14).into_font()
}

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, chart: &Chart) -> Result<Layout, String> {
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
    let mut layout = Layout::default();
    macro_rules! plot {
        ($coords:expr) => {{
            let mut c = builder
                .build_cartesian_2d($coords.0, $coords.1)
                .map_err(e)?;
            c.configure_mesh()
                .x_desc(chart.x_desc.as_str())
                .y_desc(chart.y_desc.as_str())
                .x_labels(TICKS)
                .y_labels(TICKS)
                .x_label_formatter(&|v| tick(*v))
                .y_label_formatter(&|v| tick(*v))
                .max_light_lines(4)
                .draw()
                .map_err(e)?;
            plot_series(&mut c, chart)?;
            c.configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .position(if chart.legend_left {
                    SeriesLabelPosition::UpperLeft
                } else {
                    SeriesLabelPosition::UpperRight
                })
                .draw()
                .map_err(e)?;
            layout.bounds = rect_of(c.plotting_area().get_pixel_range());
            layout.dots = chart
                .series
                .iter()
                .filter(|s| s.dots)
                .flat_map(|s| s.points.iter())
                .map(|p| c.backend_coord(&(p.0, p.1)))
                .collect();
            let mut labels = Vec::new();
            for (i, s) in chart.series.iter().enumerate() {
                for p in s.points.iter().filter(|p| !p.2.is_empty()) {
                    let colour = s.colour.unwrap_or(COLOURS[i % COLOURS.len()]);
                    labels.push((colour, p.2.clone(), c.backend_coord(&(p.0, p.1))));
                }
            }
            labels
        }};
    }
    let labels = match (chart.log_x, chart.log_y) {
        (true, true) => plot!(((xs.0..xs.1).log_scale(), (ys.0..ys.1).log_scale())),
        (true, false) => plot!(((xs.0..xs.1).log_scale(), ys.0..ys.1)),
        (false, true) => plot!((xs.0..xs.1, (ys.0..ys.1).log_scale())),
        (false, false) => plot!((xs.0..xs.1, ys.0..ys.1)),
    };
    layout.keep_out = vec![legend_area(chart, layout.bounds)?];
    draw_labels(&root, labels, &mut layout)?;
    root.present().map_err(e)?;
    Ok(layout)
}

/// The rectangle of a drawing area's pixel ranges.
fn rect_of((x, y): (std::ops::Range<i32>, std::ops::Range<i32>)) -> Rect {
    Rect {
        x0: x.start,
        y0: y.start,
        x1: x.end,
        y1: y.end,
    }
}

/// Places the labels (`labels::place`) and draws them, each with a line to its point when it
/// had to move away from it; records them in `layout`.
fn draw_labels<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    labels: Vec<(RGBColor, String, (i32, i32))>,
    layout: &mut Layout,
) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let font = label_font();
    let mut sized = Vec::with_capacity(labels.len());
    for (_, text, anchor) in &labels {
        let size = font
            .box_size(text)
            .map_err(|e| format!("laying out {text:?}: {e}"))?;
        sized.push((*anchor, size));
    }
    let rects = labels::place(&sized, &layout.dots, &layout.keep_out, layout.bounds);
    for ((colour, text, anchor), rect) in labels.into_iter().zip(rects) {
        let near = (
            anchor.0.clamp(rect.x0, rect.x1),
            anchor.1.clamp(rect.y0, rect.y1),
        );
        let far = (near.0 - anchor.0).abs().max((near.1 - anchor.1).abs()) > 3 * DOT_RADIUS;
        if far {
            let leader = PathElement::new(vec![anchor, near], colour.mix(0.6).stroke_width(1));
            root.draw(&leader).map_err(e)?;
        }
        root.draw(&Text::new(text.clone(), (rect.x0, rect.y0), font.clone()))
            .map_err(e)?;
        layout.labels.push((text, rect));
    }
    Ok(())
}

/// Where plotters draws the legend (an upper corner of the plotting area): an estimate from its
/// entries' text, a little larger than the box it draws.
fn legend_area(chart: &Chart, bounds: Rect) -> Result<Rect, String> {
    let font: FontDesc<'_> = ("sans-serif", 12).into_font();
    let mut width = 0;
    for s in &chart.series {
        width = width.max(font.box_size(&s.name).map_err(|e| e.to_string())?.0 as i32);
    }
    let (w, h) = (width + 60, chart.series.len() as i32 * 22 + 16);
    let x0 = if chart.legend_left {
        bounds.x0
    } else {
        bounds.x1 - w
    };
    Ok(Rect {
        x0,
        y0: bounds.y0,
        x1: x0 + w,
        y1: bounds.y0 + h,
    })
}

/// Where the chart's points and labels go, as drawing it lays them out.
pub fn layout(chart: &Chart) -> Result<Layout, String> {
    svg_with_layout(chart).map(|(_, layout)| layout)
}

/// The chart as SVG text.
pub fn svg(chart: &Chart) -> Result<String, String> {
    svg_with_layout(chart).map(|(text, _)| text)
}

fn svg_with_layout(chart: &Chart) -> Result<(String, Layout), String> {
    // The SVG backend measures text with the same font.
    font()?;
    let mut out = String::new();
    let layout = draw(
        SVGBackend::with_string(&mut out, SIZE).into_drawing_area(),
        chart,
    )?;
    Ok((out, layout))
}

/// The chart as an RGB bitmap, encoded as PNG.
pub fn png(chart: &Chart) -> Result<Vec<u8>, String> {
    font()?;
    let mut rgb = vec![0u8; (SIZE.0 * SIZE.1 * 3) as usize];
    draw(
        BitMapBackend::with_buffer(&mut rgb, SIZE).into_drawing_area(),
        chart,
    )?;
    luz_io::image::encode_png(SIZE.0, SIZE.1, luz_io::image::Channels::Rgb, &rgb)
        .map_err(|e| format!("encoding the chart: {e}"))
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
/// front joined; both axes logarithmic, so that the variants near zero error are told apart. A
/// row without error (the reference) is drawn at the error axis's floor, a third of the
/// smallest error there is, and its label says `(0)`.
pub fn scene_chart(scene: &str, rows: &[&Row]) -> Chart {
    let measured = || rows.iter().filter(|r| r.image_mean_abs_lsb.is_some());
    let smallest = measured()
        .filter_map(|r| r.image_mean_abs_lsb)
        .filter(|&e| e > 0.0)
        .fold(f64::INFINITY, f64::min);
    let floor = if smallest.is_finite() {
        smallest / 3.0
    } else {
        1e-3
    };
    let point = |r: &Row, label: bool| {
        let error = r.image_mean_abs_lsb.unwrap_or(0.0);
        let name = match (label, error > 0.0) {
            (false, _) => String::new(),
            (true, true) => r.label(),
            (true, false) => format!("{} (0)", r.label()),
        };
        (r.frame_ms.max(1e-6), error.max(floor), name)
    };
    let mut front: Vec<_> = measured()
        .filter(|r| r.pareto)
        .map(|r| point(r, false))
        .collect();
    front.sort_by(|a, b| a.0.total_cmp(&b.0));
    Chart {
        title: format!("{scene}: frame time against image error"),
        legend_left: false,
        x_desc: "frame time (ms, log scale)".into(),
        y_desc: "image error, mean |Δ| (LSB, log scale)".into(),
        log_x: true,
        log_y: true,
        series: vec![
            Series {
                name: "tiers".into(),
                points: measured().map(|r| point(r, true)).collect(),
                line: false,
                dots: true,
                colour: None,
            },
            Series {
                name: "Pareto front".into(),
                points: front,
                line: true,
                dots: true,
                colour: None,
            },
        ],
    }
}

/// A scaling study's chart: frame time against `x` (lights, or megapixels), one line per
/// shader (specialized, uber, override), both axes logarithmic.
pub fn scaling_chart(title: &str, x_desc: &str, rows: &[&Row], x: fn(&Row) -> f64) -> Chart {
    let series = ["specialized", "uber", "override"]
        .into_iter()
        .map(|shader| Series {
            name: shader.to_string(),
            points: rows
                .iter()
                .filter(|r| r.key.shader == Some(shader))
                .map(|r| (x(r), r.frame_ms.max(1e-6), String::new()))
                .collect(),
            line: true,
            dots: true,
            colour: None,
        })
        .collect();
    Chart {
        title: title.to_string(),
        legend_left: true,
        x_desc: x_desc.to_string(),
        y_desc: "frame time (ms, log scale)".into(),
        log_x: true,
        log_y: true,
        series,
    }
}

/// Frames a configuration from 1 to the largest of [`FRAMES_PER_CONFIGURATION`], 8 a decade.
fn samples() -> impl Iterator<Item = f64> {
    let top = f64::from(FRAMES_PER_CONFIGURATION[FRAMES_PER_CONFIGURATION.len() - 1]);
    let n = (top.log10() * 8.0).round() as i32;
    (0..=n).map(move |i| 10f64.powf(f64::from(i) / 8.0).min(top))
}

/// How a series or label of the first-time sequence is marked.
fn first_time(repeat: bool) -> &'static str {
    if repeat { "" } else { " (first time)" }
}

/// A scene's sequence study: the whole sequence's time against the frames a configuration,
/// one line per strategy, both axes logarithmic, each crossover marked with its frame count.
pub fn sequence_chart(scene: &str, rows: &[&SequenceRow], crossings: &[&Crossover]) -> Chart {
    let mut series: Vec<Series> = rows
        .iter()
        .map(|r| Series {
            name: format!("{}{}", r.shader, first_time(r.repeat)),
            // The total is linear in the frames: sampled finely, its curve on the log axes
            // passes through the crossovers.
            points: samples()
                .map(|f| (f, r.total_ms(f) / 1e3, String::new()))
                .collect(),
            line: true,
            dots: false,
            colour: None,
        })
        .collect();
    let total = |c: &Crossover, f: f64| {
        rows.iter()
            .find(|r| (r.shader, r.repeat) == (c.faster, c.repeat))
            .map_or(f64::NAN, |r| r.total_ms(f) / 1e3)
    };
    series.push(Series {
        name: "crossover".into(),
        points: crossings
            .iter()
            .filter_map(|c| {
                let f = c.frames?;
                let label = format!(
                    "{} overtakes {} at {}{}",
                    c.faster,
                    c.slower,
                    f.ceil(),
                    first_time(c.repeat)
                );
                Some((f, total(c, f), label))
            })
            .collect(),
        line: false,
        dots: true,
        colour: Some(RGBColor(0, 0, 0)),
    });
    let configurations = rows.first().map_or(0, |r| r.configurations);
    Chart {
        title: format!("{scene}: a sequence of {configurations} light configurations"),
        legend_left: true,
        x_desc: "frames a configuration (log scale)".into(),
        y_desc: "whole sequence (s, log scale)".into(),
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
            legend_left: false,
            x_desc: "x".into(),
            y_desc: "y".into(),
            log_x: true,
            log_y: false,
            series: vec![Series {
                name: "s".into(),
                points: vec![(1.0, 2.0, "a".into()), (10.0, 0.0, "b".into())],
                line: true,
                dots: true,
                colour: None,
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

    /// No label on the chart lies on another, on a point or on the legend, and all lie inside
    /// the plotting area: checked on the layout the drawing made, for variants whose points
    /// nearly coincide (as the per-pixel variants near zero error on `many-lights` do).
    #[test]
    fn no_label_overlaps_another_or_a_point() {
        let names = [
            "fragment",
            "fragment (uber)",
            "fragment (override)",
            "msaa4",
            "msaa4 (uber)",
            "msaa4 (override)",
            "fragment + cull",
            "fragment + blinn-phong",
        ];
        let points = names
            .iter()
            .enumerate()
            .map(|(i, n)| (80.0 + i as f64, 0.028 + 0.0005 * i as f64, n.to_string()))
            .chain([(1000.0, 0.001, "reference (0)".to_string())])
            .collect();
        let c = Chart {
            log_x: true,
            log_y: true,
            series: vec![Series {
                name: "tiers".into(),
                points,
                line: false,
                dots: true,
                colour: None,
            }],
            ..chart()
        };
        let layout = layout(&c).unwrap();
        assert_eq!(layout.labels.len(), 9);
        let dots: Vec<Rect> = layout
            .dots
            .iter()
            .map(|&d| Rect::around(d, DOT_RADIUS))
            .collect();
        for (i, (text, a)) in layout.labels.iter().enumerate() {
            assert!(a.inside(&layout.bounds), "{text}: {a:?}");
            for o in dots.iter().chain(&layout.keep_out) {
                assert!(!a.overlaps(o), "{text}: {a:?} on {o:?}");
            }
            for (other, b) in &layout.labels[i + 1..] {
                assert!(!a.overlaps(b), "{text} on {other}");
            }
        }
    }

    #[test]
    fn axis_numbers_have_no_float_noise() {
        assert_eq!(tick(0.30000000000000004), "0.3");
        assert_eq!(tick(0.7000000000000001), "0.7");
        assert_eq!(tick(1.0), "1");
        assert_eq!(tick(1000.0), "1000");
        assert_eq!(tick(0.00123456), "0.00123");
        assert_eq!(tick(12.5), "12.5");
        assert_eq!(tick(0.0), "0");
    }

    #[test]
    fn a_chart_draws_as_png() {
        let bytes = png(&chart()).unwrap_or_else(|e| panic!("{e}"));
        let img = luz_io::image::decode_png(&bytes).unwrap();
        assert_eq!((img.width, img.height), SIZE);
    }
}
