//! The command line and a whole run: scenes read, every tier measured at every size, the
//! Pareto fronts marked, the files written; the report, or why the run failed, for the binary
//! to print.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
use indicatif::{ProgressBar, ProgressStyle};
use luz_compare::error_stats;
use luz_render::{
    Approximation, CULL_EPSILON, FrameTimer, Gpu, RenderError, Shading, Tier, UBER_MAX,
};
use luz_scene::{SceneError, SceneErrorKind};

use crate::chart;
use crate::errors::{References, errors_of};
use crate::html;
use crate::measure::{self, Frames, Measured, ShaderChoice, Timing};
use crate::pareto;
use crate::plan::{Plan, PlannedScene, Size, scene_name, scenes_in};
use crate::report::{Report, Row, RowKey, Unavailable};
use crate::scaling::{self, LIGHT_STEPS, LIGHTS_SCENE, PIXEL_STEPS};
use crate::sequence::{self, Crossover, SequenceError, SequenceRow};

/// How long the timed frames of one measurement may take before it stops (after at least
/// [`measure::MIN_FRAMES`]).
pub const FRAME_BUDGET: std::time::Duration = std::time::Duration::from_millis(1500);

/// The scene of the pixels study when the run has it (else the run's first scene).
pub const PIXELS_SCENE: &str = "practica2";

/// Where scenes are found when no `--scene` is given (relative to the workspace root).
pub const DEFAULT_SCENES: &str = "scenes";
/// Where the files go when no `--out` is given (relative to the workspace root).
pub const DEFAULT_OUT: &str = "target/luz/tradeoff";

/// `luz tradeoff`: every quality tier of every scene, timed on the adapter and held against
/// the f64 reference.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// A scene file (repeat for more) [default: every scenes/*.toml of the project, else the
    /// built-in scenes].
    #[arg(long, value_name = "FILE")]
    pub scene: Vec<PathBuf>,
    /// The tiers to measure, comma-separated [default: vertex,fragment,msaa4,reference].
    #[arg(long, value_name = "TIERS", value_delimiter = ',', value_parser = parse_tier)]
    pub tiers: Vec<Tier>,
    /// An image size WxH (repeat for more) [default: each scene's own].
    #[arg(long, value_name = "WxH")]
    pub size: Vec<Size>,
    /// Frames timed after the warm-up, at most (a measurement stops after 1.5 s of frames,
    /// with at least 3); the median is reported.
    #[arg(long, value_name = "N", default_value_t = 30, value_parser = clap::value_parser!(u32).range(1..=10_000))]
    pub frames: u32,
    /// The output on stdout.
    #[arg(long = "format", value_name = "FORMAT", action = clap::ArgAction::Set, default_value = "human", value_parser = json_or_human())]
    pub json: bool,
    /// The folder for tradeoff.json, tradeoff.md, the charts and the images [default:
    /// target/luz/tradeoff in the project].
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Leave out the scaling studies (frame time against 1 to 256 point lights and against
    /// 320x240 to 1920x1080 pixels, specialized, uber and override).
    #[arg(long)]
    pub no_scaling: bool,
    /// Leave out the sequence study (each scene drawn under a sequence of light
    /// configurations: a permutation each, the override-specialized shader, the uber-shader).
    #[arg(long, conflicts_with = "sequence_length")]
    pub no_sequence: bool,
    /// How many configurations the sequence study draws: the first N of its 64 (0 to 3 lights
    /// of each kind).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=64))]
    pub sequence_length: Option<u32>,
    /// The adapter: a case-insensitive part of its name (else WGPU_ADAPTER_NAME).
    #[arg(long, value_name = "NAME")]
    pub adapter: Option<String>,
}

/// The parser of `--format`: `human` (a table for a person) or `json` (whether the output is
/// `tradeoff.json`'s object).
fn json_or_human() -> impl TypedValueParser<Value = bool> {
    let values = [
        PossibleValue::new("human").help("A table for a person"),
        PossibleValue::new("json").help("`tradeoff.json`'s object on stdout"),
    ];
    PossibleValuesParser::new(values).map(|name| name == "json")
}

fn parse_tier(s: &str) -> Result<Tier, String> {
    s.parse()
        .map_err(|e: luz_render::UnknownTier| e.to_string())
}

/// Why a run failed, kept as a value until it is printed: [`TradeoffError::exit_code`] and
/// [`TradeoffError::message`].
#[derive(Debug)]
pub enum TradeoffError {
    /// The adapter, a shader, a scene beyond the device's limits, the GPU.
    Render(RenderError),
    /// A scene file that cannot be read or is rejected.
    Scene(Box<SceneError>),
    /// A `--size` larger than [`MAX_PIXELS`].
    TooLarge(Size),
    /// A file or folder that cannot be read or written, and why.
    Io { path: PathBuf, reason: String },
    /// A chart that cannot be drawn or written.
    Chart(String),
    /// Variants of a tier that nothing measures (a bug in luz-tradeoff).
    Unmeasured(String),
    /// The sequence study's strategies drew a configuration differently.
    Disagree(String),
    /// Two `--scene` files with one name (file stem).
    SameName {
        name: String,
        first: PathBuf,
        second: PathBuf,
    },
}

impl TradeoffError {
    /// 1: a scene or shader is invalid, or two shaders disagree; 2: usage, I/O, no adapter.
    pub fn exit_code(&self) -> u8 {
        match self {
            TradeoffError::Render(e) => e.exit_code(),
            TradeoffError::Scene(e) if e.kind == SceneErrorKind::Io => 2,
            TradeoffError::Scene(_) | TradeoffError::Disagree(_) => 1,
            TradeoffError::TooLarge(_)
            | TradeoffError::SameName { .. }
            | TradeoffError::Io { .. }
            | TradeoffError::Chart(_)
            | TradeoffError::Unmeasured(_) => 2,
        }
    }

    /// The message; a scene error drawn with its source line, in colour if `colour`.
    pub fn message(&self, colour: bool) -> String {
        match self {
            TradeoffError::Render(e) => e.to_string(),
            TradeoffError::Scene(e) => e.draw(colour),
            TradeoffError::TooLarge(big) => format!(
                "--size {big}: tradeoff renders the f64 reference at every size, and measures \
                 at most 3840x2160 ({MAX_PIXELS} pixels)"
            ),
            TradeoffError::Io { path, reason } => format!("{}: {reason}", path.display()),
            TradeoffError::SameName {
                name,
                first,
                second,
            } => format!(
                "--scene {} and --scene {}: both are named `{name}` (a scene's rows and files \
                 are named by its file's stem): give each scene once, under a name of its own",
                first.display(),
                second.display()
            ),
            TradeoffError::Chart(m) | TradeoffError::Disagree(m) => m.clone(),
            TradeoffError::Unmeasured(variants) => {
                format!("internal error: nothing measures {variants}")
            }
        }
    }
}

impl std::fmt::Display for TradeoffError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message(false))
    }
}

impl std::error::Error for TradeoffError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            TradeoffError::Render(e) => Some(e),
            TradeoffError::Scene(e) => Some(e.as_ref()),
            _ => None,
        }
    }
}

impl From<RenderError> for TradeoffError {
    fn from(e: RenderError) -> TradeoffError {
        TradeoffError::Render(e)
    }
}

impl From<SceneError> for TradeoffError {
    fn from(e: SceneError) -> TradeoffError {
        TradeoffError::Scene(Box::new(e))
    }
}

fn io_failure(path: &Path, e: impl std::fmt::Display) -> TradeoffError {
    TradeoffError::Io {
        path: path.to_path_buf(),
        reason: e.to_string(),
    }
}

/// The largest image `tradeoff` measures: every size is also rendered by the f64 reference,
/// supersampled.
pub const MAX_PIXELS: u64 = 3840 * 2160;

/// The scene files at `paths`, read and checked. Two with one name (their file stem, which
/// names their rows and files) are refused: their results would be mixed.
fn loaded(paths: &[PathBuf]) -> Result<Vec<PlannedScene>, TradeoffError> {
    let mut scenes = Vec::with_capacity(paths.len());
    for (i, path) in paths.iter().enumerate() {
        if let Some(first) = paths[..i]
            .iter()
            .find(|p| scene_name(p) == scene_name(path))
        {
            return Err(TradeoffError::SameName {
                name: scene_name(path),
                first: first.clone(),
                second: path.clone(),
            });
        }
        scenes.push(PlannedScene {
            name: scene_name(path),
            scene: luz_scene::load_scene(path)?,
        });
    }
    Ok(scenes)
}

/// The plan of `args` in the project at `root`: the scenes (`--scene`, else the project's
/// `scenes/*.toml`, else the built-in scenes) read and checked, the tiers, the sizes.
pub fn plan(args: &Args, root: &Path) -> Result<Plan, TradeoffError> {
    if let Some(big) = args.size.iter().find(|s| s.pixels() > MAX_PIXELS) {
        return Err(TradeoffError::TooLarge(*big));
    }
    let scenes = if !args.scene.is_empty() {
        loaded(&args.scene)?
    } else if root.join(DEFAULT_SCENES).is_dir() {
        let dir = root.join(DEFAULT_SCENES);
        loaded(&scenes_in(&dir).map_err(|e| io_failure(&dir, e))?)?
    } else {
        let mut scenes = Vec::new();
        for (name, _) in luz_scene::builtin::SCENES {
            let scene = luz_scene::builtin::load(name).expect("a built-in scene's name")?;
            scenes.push(PlannedScene {
                name: name.to_string(),
                scene,
            });
        }
        scenes
    };
    let mut tiers = if args.tiers.is_empty() {
        Tier::ALL.to_vec()
    } else {
        args.tiers.clone()
    };
    tiers.dedup();
    Ok(Plan {
        scenes,
        tiers,
        sizes: args.size.clone(),
        frames: args.frames as usize,
        warm_up: 3,
        scaling: !args.no_scaling,
        sequence: (!args.no_sequence)
            .then(|| args.sequence_length.map_or(usize::MAX, |n| n as usize)),
    })
}

/// A progress bar on a terminal (never in CI or when piped).
fn progress(len: u64) -> ProgressBar {
    if !std::io::stderr().is_terminal() || std::env::var_os("CI").is_some() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(len);
    if let Ok(style) = ProgressStyle::with_template("{msg:32} [{bar:40}] {pos}/{len} {elapsed}") {
        bar.set_style(style.progress_chars("=> "));
    }
    bar
}

/// The run's context: the device, the timer, the output folder.
pub struct Session {
    pub gpu: Gpu,
    pub timer: Option<FrameTimer>,
    pub out: PathBuf,
    pub frames: Frames,
}

/// One thing to measure on a scene: a tier, drawn by the specialized shaders, the uber-shader
/// or the override-specialized shader (`None` for the reference, which runs no shader), with an
/// approximation or not.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Variant {
    pub tier: Tier,
    pub shader: Option<ShaderChoice>,
    pub approximation: Option<Approximation>,
}

impl Variant {
    /// The variants of `tier`, measured together (frame by frame interleaved): specialized;
    /// for the per-pixel tiers the uber-shader and the override-specialized shader too; for the fragment tier each approximation
    /// (those the device cannot draw are filtered out by the caller, [`unavailable`]). The
    /// reference alone.
    pub fn of(tier: Tier) -> Vec<Variant> {
        let plain = |shader| Variant {
            tier,
            shader,
            approximation: None,
        };
        let Some(g) = tier.gpu() else {
            return vec![plain(None)];
        };
        let mut out = vec![plain(Some(ShaderChoice::Specialized))];
        if g.shading == Shading::Fragment {
            out.push(plain(Some(ShaderChoice::Uber)));
            out.push(plain(Some(ShaderChoice::Override)));
        }
        if tier == Tier::Fragment {
            for a in Approximation::ALL {
                out.push(Variant {
                    approximation: Some(a),
                    ..plain(Some(ShaderChoice::Specialized))
                });
            }
        }
        out
    }

    /// The stem of the variant's image file: `fragment`, `fragment-uber`, `fragment-override`,
    /// `fragment-cull`.
    fn stem(self) -> String {
        let mut s = self.tier.name().to_string();
        match self.shader {
            Some(c @ (ShaderChoice::Uber | ShaderChoice::Override)) => {
                s = format!("{s}-{}", c.name());
            }
            Some(ShaderChoice::Specialized) | None => {}
        }
        if let Some(a) = self.approximation {
            s = format!("{s}-{a}");
        }
        s
    }
}

/// Whether the uber-shader and the override-specialized shader (compiled at [`UBER_MAX`]) can
/// draw `scene`.
pub fn fits_uber(scene: &luz_scene::Scene) -> bool {
    scene.light_config().within(UBER_MAX)
}

/// The approximations the device cannot draw, and why: reported rather than left out.
pub fn unavailable(gpu: &Gpu) -> Vec<Unavailable> {
    Approximation::ALL
        .into_iter()
        .filter(|&a| !gpu.can_draw(a))
        .map(|a| Unavailable {
            approximation: a.name(),
            reason: format!(
                "the adapter has no {} (f16 arithmetic in shaders)",
                a.required_feature().unwrap_or("feature it needs")
            ),
        })
        .collect()
}

impl Session {
    /// How GPU frames are timed here.
    pub fn timing(&self) -> Timing {
        if self.timer.is_some() {
            Timing::Timestamps
        } else {
            Timing::SubmitToDone
        }
    }

    /// Measures the variants of one tier on `scene` (already at its size), the GPU ones
    /// interleaved; the reference tier from `refs`.
    fn measure(
        &self,
        scene: &luz_scene::Scene,
        variants: &[Variant],
        refs: &References,
    ) -> Result<Vec<Measured>, TradeoffError> {
        let mut prepared = Vec::with_capacity(variants.len());
        for v in variants {
            match (v.tier.gpu(), v.shader, &refs.truth) {
                (Some(t), Some(choice), _) => prepared.push(measure::prepare(
                    &self.gpu,
                    scene,
                    (t.with(v.approximation), choice),
                )?),
                (None, _, Some(truth)) if variants.len() == 1 => {
                    return Ok(vec![measure::reference_tier(&truth.image, truth.time)]);
                }
                _ => return Err(TradeoffError::Unmeasured(format!("{variants:?}"))),
            }
        }
        let timer = self.timer.as_ref();
        Ok(measure::interleaved(
            &self.gpu,
            &mut prepared,
            self.frames,
            timer,
        )?)
    }

    /// Measures `variants` (of one tier) on `scene` and makes their rows.
    fn rows(
        &self,
        study: &'static str,
        name: &str,
        scene: &luz_scene::Scene,
        variants: Vec<Variant>,
        refs: &References,
    ) -> Result<Vec<(Variant, Row, Measured)>, TradeoffError> {
        let Some(tier) = variants.first().map(|v| v.tier) else {
            return Ok(Vec::new());
        };
        let measured = self.measure(scene, &variants, refs)?;
        let exact = measured
            .first()
            .map(|m| m.image.clone())
            .unwrap_or_default();
        let mut out = Vec::with_capacity(variants.len());
        for (variant, m) in variants.into_iter().zip(measured) {
            let e = errors_of(&m.image, refs);
            let key = RowKey {
                study,
                scene: name.to_string(),
                tier: tier.name().into(),
                approximation: variant.approximation.map(|a| a.name().to_string()),
                shader: variant.shader.map(ShaderChoice::name),
                width: scene.width,
                height: scene.height,
                lights: scene.lights.len(),
            };
            let mut row = Row::new(key, &m, &e);
            if let Some(a) = variant.approximation {
                let against = error_stats(&m.image, &exact, None, scene.width, scene.height);
                row.against_exact_max_lsb = Some(against.max_abs_lsb);
                row.bound_lsb = bound_lsb(a, scene);
            }
            out.push((variant, row, m));
        }
        Ok(out)
    }
}

/// The rows of one scene's tiers at one size; the images written with `images` (the scene's
/// first size).
fn scene_rows(
    session: &Session,
    planned: &PlannedScene,
    (size, images): (Size, bool),
    tiers: &[Tier],
    bar: &ProgressBar,
) -> Result<Vec<Row>, TradeoffError> {
    let scene = planned.at(size);
    // The device's limits first: the f64 references of a size it refuses are not rendered.
    luz_render::check_scene(&session.gpu, &scene)?;
    bar.set_message(format!("{} {size}: references", planned.name));
    let refs = References::of(&scene, Some(scene.render.supersample));
    let mut rows = Vec::new();
    for &tier in tiers {
        bar.set_message(format!("{} {size}: {tier}", planned.name));
        let variants = Variant::of(tier)
            .into_iter()
            .filter(|v| {
                v.shader.is_none_or(|c| c == ShaderChoice::Specialized) || fits_uber(&scene)
            })
            .filter(|v| v.approximation.is_none_or(|a| session.gpu.can_draw(a)))
            .collect();
        for (variant, mut row, m) in
            session.rows("tiers", &planned.name, &scene, variants, &refs)?
        {
            if images {
                let stem = format!("{}-{}", planned.name, variant.stem());
                let name = format!("{stem}.png");
                write_png(&session.out.join(&name), size, &m.image)?;
                row.image = Some(name);
                // The reference's difference from itself shows nothing.
                if let (Some(truth), Some(_)) = (&refs.truth, variant.shader) {
                    let diff = luz_compare::difference_image(
                        &m.image,
                        &truth.rgba,
                        None,
                        size.width,
                        size.height,
                        html::DIFFERENCE_GAIN,
                    );
                    let name = format!("{stem}-difference.png");
                    write_png(&session.out.join(&name), size, &diff)?;
                    row.difference_image = Some(name);
                }
            }
            rows.push(row);
        }
        bar.inc(1);
    }
    Ok(rows)
}

/// The scaling studies: the fragment tier, specialized and uber, over [`LIGHT_STEPS`] point
/// lights (640 × 480) and over [`PIXEL_STEPS`] sizes of `pixels_scene`.
fn scaling_rows(
    session: &Session,
    pixels_scene: &PlannedScene,
    bar: &ProgressBar,
) -> Result<Vec<Row>, TradeoffError> {
    let mut rows = Vec::new();
    let mut study = |study: &'static str, name: &str, scene: luz_scene::Scene| {
        bar.set_message(format!("{study}: {name} {}x{}", scene.width, scene.height));
        let refs = References::of(&scene, None);
        let variants = Variant::of(Tier::Fragment)
            .into_iter()
            .filter(|v| v.approximation.is_none())
            .collect();
        let measured = session.rows(study, name, &scene, variants, &refs)?;
        rows.extend(measured.into_iter().map(|(_, row, _)| row));
        bar.inc(1);
        Ok::<(), TradeoffError>(())
    };
    for n in LIGHT_STEPS {
        study("lights", LIGHTS_SCENE, scaling::lights_scene(n))?;
    }
    for size in PIXEL_STEPS {
        study("pixels", &pixels_scene.name, pixels_scene.at(size))?;
    }
    Ok(rows)
}

/// The stated bound of `a` on `scene`, in LSB of the 8-bit image against the exact shader's:
/// for culling, each culled point or spot light changes a channel by less than ε = 0.25/255
/// before quantization, and rounding adds at most 1 LSB.
fn bound_lsb(a: Approximation, scene: &luz_scene::Scene) -> Option<f64> {
    match a {
        Approximation::Cull => {
            // The lights with a distance attenuation: those culling can leave out.
            let cullable = scene
                .lights_in_view_space()
                .iter()
                .filter(|l| l.position_and_attenuation().is_some())
                .count();
            Some((cullable as f64 * CULL_EPSILON * 255.0).floor() + 1.0)
        }
        Approximation::BlinnPhong | Approximation::Half => None,
    }
}

fn write_png(path: &Path, size: Size, rgba: &[u8]) -> Result<(), TradeoffError> {
    let png =
        luz_compare::encode_png(size.width, size.height, rgba).map_err(|e| io_failure(path, e))?;
    luz_io::write_atomic(path, &png).map_err(|e| io_failure(path, e))
}

/// Marks the Pareto front (frame time, image error) of each scene and size of the tiers study
/// among `rows`; the scaling studies have no front.
pub fn mark_fronts(rows: &mut [Row]) {
    let mut groups: Vec<(String, u32, u32)> = rows
        .iter()
        .filter(|r| r.key.study == "tiers")
        .map(|r| (r.key.scene.clone(), r.key.width, r.key.height))
        .collect();
    groups.dedup();
    for g in groups {
        let members: Vec<usize> = (0..rows.len())
            .filter(|&i| {
                let r = &rows[i];
                r.key.study == "tiers"
                    && (&r.key.scene, r.key.width, r.key.height) == (&g.0, g.1, g.2)
            })
            .collect();
        let points: Vec<(f64, f64)> = members
            .iter()
            .map(|&i| {
                (
                    rows[i].frame_ms,
                    rows[i].image_mean_abs_lsb.unwrap_or(f64::INFINITY),
                )
            })
            .collect();
        for (&i, on) in members.iter().zip(pareto::front(&points)) {
            rows[i].pareto = on;
        }
    }
}

/// Measures the whole plan, and the scaling studies when `plan.scaling` (on the first scene).
pub fn measure_all(session: &Session, plan: &Plan) -> Result<Vec<Row>, TradeoffError> {
    let mut steps: usize = plan
        .scenes
        .iter()
        .map(|s| plan.sizes_of(s).len() * plan.tiers.len())
        .sum();
    let pixels_scene = plan
        .scenes
        .iter()
        .find(|s| s.name == PIXELS_SCENE)
        .or(plan.scenes.first())
        .filter(|_| plan.scaling);
    if pixels_scene.is_some() {
        steps += LIGHT_STEPS.len() + PIXEL_STEPS.len();
    }
    let bar = progress(steps as u64);
    let mut rows = Vec::new();
    for planned in &plan.scenes {
        for size in plan.sizes_of(planned) {
            let images = size == plan.sizes_of(planned)[0];
            rows.extend(scene_rows(
                session,
                planned,
                (size, images),
                &plan.tiers,
                &bar,
            )?);
        }
    }
    if let Some(p) = pixels_scene {
        rows.extend(scaling_rows(session, p, &bar)?);
    }
    bar.finish_and_clear();
    mark_fronts(&mut rows);
    Ok(rows)
}

/// The sequence study's rows, crossovers and the names of the scenes it leaves out.
type Studied = (Vec<SequenceRow>, Vec<Crossover>, Vec<String>);

/// The sequence study, its first `length` configurations, on every scene of the plan at its
/// first size that the uber-shader can draw; the others are left out, by name.
fn sequence_all(session: &Session, plan: &Plan, length: usize) -> Result<Studied, TradeoffError> {
    let (fit, beyond): (Vec<&PlannedScene>, Vec<&PlannedScene>) =
        plan.scenes.iter().partition(|s| fits_uber(&s.scene));
    let skipped = beyond.iter().map(|s| s.name.clone()).collect();
    let sized: Vec<(&str, luz_scene::Scene)> = fit
        .iter()
        .map(|s| (s.name.as_str(), s.at(plan.sizes_of(s)[0])))
        .collect();
    let scenes: Vec<(&str, &luz_scene::Scene)> = sized.iter().map(|(n, s)| (*n, s)).collect();
    let mut configs = sequence::configurations();
    configs.truncate(length);
    let passes = scenes.len() + usize::from(!scenes.is_empty());
    let bar = progress((passes * sequence::STRATEGIES.len()) as u64);
    let studied = sequence::study(&session.gpu, &scenes, &configs, &|step| {
        bar.set_message(step.to_string());
        bar.inc(1);
    });
    bar.finish_and_clear();
    let (rows, crossovers) = studied.map_err(|e| match e {
        SequenceError::Render(e) => TradeoffError::Render(e),
        differs => TradeoffError::Disagree(differs.to_string()),
    })?;
    Ok((rows, crossovers, skipped))
}

/// Writes tradeoff.json, tradeoff.md, each scene's charts (at its first size) and
/// tradeoff.html, which shows them.
pub fn write_files(
    report: &Report,
    plan: &Plan,
    out: &Path,
) -> Result<Vec<PathBuf>, TradeoffError> {
    let mut written = Vec::new();
    let put = |name: &str, bytes: &[u8]| -> Result<PathBuf, TradeoffError> {
        let path = out.join(name);
        luz_io::write_atomic(&path, bytes).map_err(|e| io_failure(&path, e))?;
        Ok(path)
    };
    written.push(put("tradeoff.json", report.json().as_bytes())?);
    written.push(put("tradeoff.md", report.markdown().as_bytes())?);
    written.extend(write_charts(report, plan, out)?);
    let charts: Vec<String> = written
        .iter()
        .filter_map(|p| p.file_name()?.to_str().map(str::to_string))
        .collect();
    let scenes: Vec<String> = plan.scenes.iter().map(|s| s.name.clone()).collect();
    written.push(put(
        "tradeoff.html",
        html::page(report, &scenes, &charts).as_bytes(),
    )?);
    Ok(written)
}

/// Writes each scene's chart, the scaling charts and each scene's sequence chart.
fn write_charts(report: &Report, plan: &Plan, out: &Path) -> Result<Vec<PathBuf>, TradeoffError> {
    let mut written = Vec::new();
    for planned in &plan.scenes {
        let size = plan.sizes_of(planned)[0];
        let rows: Vec<&Row> = report
            .rows
            .iter()
            .filter(|r| r.key.study == "tiers" && r.key.scene == planned.name)
            .filter(|r| (r.key.width, r.key.height) == (size.width, size.height))
            .collect();
        let c = chart::scene_chart(&planned.name, &rows);
        let paths = chart::write(out, &format!("{}-chart", planned.name), &c)
            .map_err(TradeoffError::Chart)?;
        written.extend(paths);
    }
    let study =
        |name: &str| -> Vec<&Row> { report.rows.iter().filter(|r| r.key.study == name).collect() };
    let (lights, pixels) = (study("lights"), study("pixels"));
    let charts = [
        (
            "scaling-lights",
            chart::scaling_chart(
                "frame time against point lights (640x480, fragment tier)",
                "point lights (log scale)",
                &lights,
                |r| r.key.lights as f64,
            ),
            lights.is_empty(),
        ),
        (
            "scaling-pixels",
            chart::scaling_chart(
                "frame time against pixels (fragment tier)",
                "megapixels (log scale)",
                &pixels,
                |r| f64::from(r.key.width) * f64::from(r.key.height) / 1e6,
            ),
            pixels.is_empty(),
        ),
    ];
    for (stem, c, empty) in charts {
        if !empty {
            let paths = chart::write(out, stem, &c).map_err(TradeoffError::Chart)?;
            written.extend(paths);
        }
    }
    for planned in &plan.scenes {
        let name = &planned.name;
        let rows: Vec<&SequenceRow> = report
            .sequence
            .iter()
            .filter(|r| &r.scene == name)
            .collect();
        if rows.is_empty() {
            continue;
        }
        let crossings: Vec<&Crossover> = report
            .crossovers
            .iter()
            .filter(|c| &c.scene == name)
            .collect();
        let c = chart::sequence_chart(name, &rows, &crossings);
        let paths =
            chart::write(out, &format!("{name}-sequence"), &c).map_err(TradeoffError::Chart)?;
        written.extend(paths);
    }
    Ok(written)
}

/// A whole run in the project at `root`: the report, with every file written.
pub fn run(args: &Args, root: &Path) -> Result<Report, TradeoffError> {
    let plan = plan(args, root)?;
    let out = args.out.clone().unwrap_or_else(|| root.join(DEFAULT_OUT));
    std::fs::create_dir_all(&out).map_err(|e| io_failure(&out, e))?;
    let gpu = Gpu::new(args.adapter.as_deref())?;
    let session = Session {
        timer: FrameTimer::new(&gpu),
        frames: Frames {
            warm_up: plan.warm_up,
            frames: plan.frames,
            budget: FRAME_BUDGET,
        },
        out: out.clone(),
        gpu,
    };
    // The sequence first: its first pass is the run's first draw of its configurations.
    let (sequence, crossovers, sequence_skipped) = match plan.sequence {
        Some(length) => sequence_all(&session, &plan, length)?,
        None => Default::default(),
    };
    let rows = measure_all(&session, &plan)?;
    let adapter = session.gpu.adapter();
    let report = Report {
        adapter: adapter.name.clone(),
        backend: adapter.backend.to_string(),
        timing: session.timing().name(),
        shader_f16: session.gpu.has_shader_f16(),
        rows,
        sequence,
        crossovers,
        sequence_skipped,
        unavailable: unavailable(&session.gpu),
    };
    write_files(&report, &plan, &out)?;
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failed_run_keeps_the_exit_code_and_the_message_of_its_cause() {
        let scene = |kind| {
            let e = SceneError::at(kind, Path::new("s.toml"), "x = 1\n", 0..1, "x", "1", "bad");
            TradeoffError::from(e)
        };
        assert_eq!(scene(SceneErrorKind::Io).exit_code(), 2);
        assert_eq!(scene(SceneErrorKind::Invalid).exit_code(), 1);
        assert!(
            scene(SceneErrorKind::Invalid)
                .message(false)
                .contains("s.toml")
        );

        let big = Size {
            width: 4000,
            height: 4000,
        };
        let too_large = TradeoffError::TooLarge(big);
        assert_eq!(too_large.exit_code(), 2);
        assert!(too_large.to_string().starts_with("--size 4000x4000: "));

        let render = || RenderError::NotAGpuTier(Tier::Reference);
        let e = TradeoffError::from(render());
        assert_eq!(e.exit_code(), render().exit_code());
        assert_eq!(e.to_string(), render().to_string());
        assert!(std::error::Error::source(&e).is_some());
    }
}
