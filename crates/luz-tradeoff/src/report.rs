//! The results: one [`Row`] per scene × tier × size (and per scaling step), printed as a table
//! and written as `tradeoff.json` and `tradeoff.md`.

use serde::Serialize;

use crate::errors::Errors;
use crate::measure::Measured;
use crate::sequence::{self, Crossover, SequenceRow};

/// One measurement.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Row {
    /// What was measured (its fields stand at the row's top level in the JSON).
    #[serde(flatten)]
    pub key: RowKey,
    /// Median frame time, ms.
    pub frame_ms: f64,
    /// Frames timed.
    pub frames: usize,
    /// Shader modules and pipeline created, ms.
    pub pipeline_ms: f64,
    /// Permutation compiled by the shader crate, ms.
    pub compile_ms: f64,
    /// Readback beyond the frame, ms.
    pub readback_ms: f64,
    /// The first frame after the pipeline was made (drawn and read back), ms.
    pub first_frame_ms: f64,
    /// The time to a first frame: `compile_ms` + `pipeline_ms` + `first_frame_ms`.
    pub to_first_frame_ms: f64,
    /// Shading error: mean absolute, LSB, interior pixels, against the reference at the pixel
    /// centres.
    pub mean_abs_lsb: f64,
    /// Shading error: largest, LSB.
    pub max_abs_lsb: f64,
    /// Image error: mean absolute, LSB, every pixel, against the supersampled reference
    /// (`null` in the scaling studies, which do not measure it).
    pub image_mean_abs_lsb: Option<f64>,
    /// Image error: largest, LSB.
    pub image_max_abs_lsb: Option<f64>,
    /// PSNR of the image, dB (`null` when identical to the reference, or not measured).
    pub psnr_db: Option<f64>,
    /// FLIP of the image: mean.
    pub flip_mean: Option<f64>,
    /// FLIP of the image: largest.
    pub flip_max: Option<f64>,
    /// On its scene's time–error (image error) front.
    pub pareto: bool,
    /// For an approximation: the largest difference from the exact shader's image (the same
    /// tier without it), LSB.
    pub against_exact_max_lsb: Option<f64>,
    /// For an approximation with a stated bound (culling): the bound on that difference, LSB.
    pub bound_lsb: Option<f64>,
    /// The rendered image's file in the output folder, if written.
    pub image: Option<String>,
    /// Its difference from the supersampled reference (each channel × 8), if written.
    pub difference_image: Option<String>,
}

/// What identifies a row besides its figures.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RowKey {
    /// What the row belongs to: `tiers` (a scene's tiers), `lights` or `pixels` (scaling).
    pub study: &'static str,
    /// The scene's name (its file stem).
    pub scene: String,
    /// The tier's name.
    pub tier: String,
    /// The approximation on top of the tier, if any.
    pub approximation: Option<String>,
    /// `specialized` (the permutation the scene needs), `uber` or `override`; `null` for the
    /// CPU reference, which runs no shader.
    pub shader: Option<&'static str>,
    pub width: u32,
    pub height: u32,
    /// The scene's lights, every kind.
    pub lights: usize,
}

impl Row {
    /// A row from its key, what was measured and its errors (`pareto` false, no image yet).
    pub fn new(key: RowKey, m: &Measured, e: &Errors) -> Row {
        Row {
            key,
            frame_ms: m.frame_ms,
            frames: m.frames,
            pipeline_ms: m.pipeline_ms,
            compile_ms: m.compile_ms,
            readback_ms: m.readback_ms,
            first_frame_ms: m.first_frame_ms,
            to_first_frame_ms: m.to_first_frame_ms(),
            mean_abs_lsb: e.shading.mean_abs_lsb,
            max_abs_lsb: e.shading.max_abs_lsb,
            image_mean_abs_lsb: e.image.map(|i| i.stats.mean_abs_lsb),
            image_max_abs_lsb: e.image.map(|i| i.stats.max_abs_lsb),
            psnr_db: e.image.map(|i| i.stats.psnr_db).filter(|p| p.is_finite()),
            flip_mean: e.image.map(|i| f64::from(i.flip.mean)),
            flip_max: e.image.map(|i| f64::from(i.flip.max)),
            pareto: false,
            against_exact_max_lsb: None,
            bound_lsb: None,
            image: None,
            difference_image: None,
        }
    }

    /// `tier`, or `tier + approximation`, with `(uber)` for the uber-shader and `(override)`
    /// for the override-specialized shader.
    pub fn label(&self) -> String {
        let k = &self.key;
        let mut s = k.tier.clone();
        if let Some(a) = &k.approximation {
            s = format!("{s} + {a}");
        }
        if let Some(shader @ ("uber" | "override")) = k.shader {
            s = format!("{s} ({shader})");
        }
        s
    }
}

/// A whole run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Report {
    /// The adapter's name.
    pub adapter: String,
    /// Its backend (`vulkan`, `gl`).
    pub backend: String,
    /// How GPU frame times were taken: `gpu-timestamps` or `submit-to-done`.
    pub timing: &'static str,
    /// Whether the adapter has f16 arithmetic in shaders.
    pub shader_f16: bool,
    /// Every row.
    pub rows: Vec<Row>,
    /// The sequence study: each strategy's sequence on each scene (empty with `--no-sequence`).
    pub sequence: Vec<SequenceRow>,
    /// Where the strategies' totals cross, per scene.
    pub crossovers: Vec<Crossover>,
    /// The scenes the sequence study leaves out: more lights of a kind than the uber-shader's
    /// maxima, which the uber and override strategies cannot draw.
    pub sequence_skipped: Vec<String>,
    /// The approximations that could not be measured, and why.
    pub unavailable: Vec<Unavailable>,
}

/// An approximation without a row, and the reason.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Unavailable {
    pub approximation: &'static str,
    pub reason: String,
}

/// Why a scene has no sequence study.
pub const SKIPPED: &str = "no sequence study: it has more lights of a kind than the uber-shader's \
                           maxima (luz-render's UBER_MAX)";

/// A Markdown table of `rows` under `header`; a `|` in a cell (a scene's name) is escaped, as
/// it would end the cell.
fn markdown_table(header: &[&str], rows: impl IntoIterator<Item = Vec<String>>) -> String {
    let mut out = format!(
        "| {} |\n|{}\n",
        header.join(" | "),
        " --- |".repeat(header.len())
    );
    for cells in rows {
        let cells: Vec<String> = cells.iter().map(|c| c.replace('|', "\\|")).collect();
        out.push_str(&format!("| {} |\n", cells.join(" | ")));
    }
    out
}

const HEADER: [&str; 14] = [
    "scene",
    "tier",
    "shader",
    "size",
    "lights",
    "frame ms",
    "pipeline ms",
    "to 1st frame ms",
    "shading mean/max LSB",
    "image mean/max LSB",
    "PSNR dB",
    "FLIP mean/max",
    "vs exact / bound LSB",
    "pareto",
];

fn cells(r: &Row) -> [String; 14] {
    [
        r.key.scene.clone(),
        r.label(),
        r.key.shader.unwrap_or("-").to_string(),
        format!("{}x{}", r.key.width, r.key.height),
        r.key.lights.to_string(),
        format!("{:.3}", r.frame_ms),
        format!("{:.1}", r.pipeline_ms),
        format!("{:.1}", r.to_first_frame_ms),
        format!("{:.3} / {}", r.mean_abs_lsb, r.max_abs_lsb),
        match (r.image_mean_abs_lsb, r.image_max_abs_lsb) {
            (Some(mean), Some(max)) => format!("{mean:.3} / {max}"),
            _ => "-".into(),
        },
        match (r.psnr_db, r.image_mean_abs_lsb) {
            (Some(p), _) => format!("{p:.1}"),
            (None, Some(_)) => "∞".into(),
            (None, None) => "-".into(),
        },
        match (r.flip_mean, r.flip_max) {
            (Some(mean), Some(max)) => format!("{mean:.4} / {max:.3}"),
            _ => "-".into(),
        },
        match (r.against_exact_max_lsb, r.bound_lsb) {
            (Some(d), Some(b)) => format!("{d} / {b}"),
            (Some(d), None) => format!("{d} / -"),
            _ => String::new(),
        },
        if r.pareto { "yes" } else { "" }.to_string(),
    ]
}

impl Report {
    /// The opening line: adapter, backend and how frames were timed.
    pub fn heading(&self) -> String {
        format!(
            "adapter: {} ({}); frame times: {}; f16 in shaders: {}",
            self.adapter,
            self.backend,
            self.timing,
            if self.shader_f16 { "yes" } else { "no" }
        )
    }

    /// The rows as a Markdown table, with the heading above it.
    pub fn markdown(&self) -> String {
        let mut out = format!("# cargo xtask tradeoff\n\n{}\n\n", self.heading());
        out.push_str(&markdown_table(
            &HEADER,
            self.rows.iter().map(|r| cells(r).to_vec()),
        ));
        out.push_str(&self.unavailable_lines());
        if !self.sequence.is_empty() || !self.sequence_skipped.is_empty() {
            out.push_str("\n## The sequence study\n\n");
            out.push_str(&self.sequence_table());
        }
        out
    }

    /// The sequence study as text: a line per scene and strategy (its parts, then its totals
    /// in seconds at each frame count), then where the strategies cross.
    pub fn sequence_table(&self) -> String {
        let header = sequence::header();
        let header: Vec<&str> = header.iter().map(String::as_str).collect();
        let mut out = markdown_table(&header, self.sequence.iter().map(SequenceRow::cells));
        for c in &self.crossovers {
            out.push_str(&format!("\n- {}", c.sentence()));
        }
        for name in &self.sequence_skipped {
            out.push_str(&format!("\n- {name}: {SKIPPED}"));
        }
        out.push('\n');
        out
    }

    /// A line per approximation that could not be measured.
    pub fn unavailable_lines(&self) -> String {
        self.unavailable
            .iter()
            .map(|u| format!("\nnot measured: {}: {}\n", u.approximation, u.reason))
            .collect()
    }

    /// The rows as an aligned text table for a terminal.
    pub fn table(&self) -> String {
        let rows: Vec<[String; 14]> = self.rows.iter().map(cells).collect();
        let width = |i: usize| {
            rows.iter()
                .map(|r| r[i].chars().count())
                .chain([HEADER[i].chars().count()])
                .max()
                .unwrap_or(0)
        };
        let widths: Vec<usize> = (0..HEADER.len()).map(width).collect();
        let line = |c: &[String]| {
            c.iter()
                .zip(&widths)
                .map(|(s, w)| format!("{s:<w$}"))
                .collect::<Vec<_>>()
                .join("  ")
                .trim_end()
                .to_string()
        };
        let mut out = line(&HEADER.map(String::from));
        for r in &rows {
            out.push('\n');
            out.push_str(&line(r));
        }
        out
    }

    /// `tradeoff.json`.
    pub fn json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a report serializes")
    }
}
