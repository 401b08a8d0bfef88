//! `luz render`: a scene rendered headless on wgpu (or with the f64 reference) to a PNG
//! or an EXR, written atomically. Our lines go to stdout; Mesa's start-up noise stays on stderr.
//! With `--format json`, stdout is JSON objects, one a line (docs/render.md).

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use luz_reference::{ReferenceOptions, render as reference_render};
use luz_render::{
    AdapterSummary, Approximation, Backend, Gpu, GpuOptions, GpuTier, Image, OutputKind,
    RenderError, Shaders, Tier, Timings, check_scene, format_for, render_to_file_with, save,
};
use luz_scene::{Scene, SceneError, SceneErrorKind};
use serde_json::{Value, json};

use crate::error::{CommandError, error_json};
use crate::output::{self, Format};
use crate::progress;
use crate::project::root as workspace_root;

/// `--tier`'s parser: a tier's name, or the list of names.
pub fn parse_tier(s: &str) -> Result<Tier, String> {
    s.parse()
        .map_err(|e: luz_render::UnknownTier| e.to_string())
}

/// `--backend`: one backend, or every one (`all`, which the `backends` module renders).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BackendChoice {
    One(Backend),
    All,
}

/// `--backend`'s parser: `vulkan`, `gl` or `all`.
pub fn parse_backend(s: &str) -> Result<BackendChoice, String> {
    match s {
        "all" => Ok(BackendChoice::All),
        _ => s
            .parse()
            .map(BackendChoice::One)
            .map_err(|_| format!("unknown backend `{s}`: the backends are vulkan, gl and all")),
    }
}

/// `--approximation`'s parser.
pub fn parse_approximation(s: &str) -> Result<Approximation, String> {
    s.parse()
}

/// Where outputs go when `--out` is not given (relative to the project root).
pub const DEFAULT_OUT_DIR: &str = "target/luz";

#[derive(clap::Args, Debug)]
#[command(group(clap::ArgGroup::new("chosen_renderer").args(["reference", "tier"])))]
pub struct Args {
    /// The scene file [default: the built-in scene practica2, scenes/practica2.toml in luz's
    /// repository].
    #[arg(long, value_name = "FILE")]
    pub scene: Option<PathBuf>,
    /// The output: FILE.png (8-bit, the spec's quantization) or FILE.exr (the shader's f32
    /// output) [default: target/luz/<scene>.png in the project].
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Image width in pixels, instead of the scene's.
    #[arg(long, value_name = "W", value_parser = clap::value_parser!(u32).range(1..))]
    pub width: Option<u32>,
    /// Image height in pixels, instead of the scene's.
    #[arg(long, value_name = "H", value_parser = clap::value_parser!(u32).range(1..))]
    pub height: Option<u32>,
    /// The quality tier, instead of the scene's `render.tier`: vertex (Gouraud), fragment
    /// (per-pixel Phong), msaa4 (4x multisampled), reference (the f64 CPU reference,
    /// `render.supersample` samples a side).
    #[arg(long, value_name = "TIER", value_parser = parse_tier, conflicts_with = "reference")]
    pub tier: Option<Tier>,
    /// An approximation on top of a per-pixel tier, instead of the scene's
    /// `render.approximation`: cull (skip lights whose contribution is below 0.25/255),
    /// blinn-phong, half (the lighting in f16; needs SHADER_F16 and glslangValidator).
    #[arg(long, value_name = "NAME", value_parser = parse_approximation)]
    pub approximation: Option<Approximation>,
    /// Render with the f64 CPU reference instead of the GPU, one sample a pixel (the pixel
    /// centre, as the GPU samples) unless --supersample says otherwise.
    #[arg(long)]
    pub reference: bool,
    /// The adapter to use: a case-insensitive part of its name (else WGPU_ADAPTER_NAME, else
    /// the first that works). WGPU_BACKEND restricts the backends.
    #[arg(long, value_name = "NAME", conflicts_with = "reference")]
    pub adapter: Option<String>,
    /// The backend: vulkan, gl, or all (the scene on each backend the machine has, an image
    /// each, `<out>.<backend>.png`, compared: largest difference, differing pixels, FLIP).
    /// Wins over WGPU_BACKEND.
    #[arg(long, value_name = "BACKEND", value_parser = parse_backend, conflicts_with = "reference")]
    pub backend: Option<BackendChoice>,
    /// With --reference or --tier reference: N × N samples a pixel, averaged (anti-aliased
    /// ground truth).
    #[arg(long, value_name = "N", requires = "chosen_renderer", value_parser = clap::value_parser!(u32).range(1..=16))]
    pub supersample: Option<u32>,
    /// The output: human text (errors drawn with their source line on stderr), or JSON objects
    /// on stdout, one a line: a `render` object, or the errors (see docs/render.md).
    #[arg(long, default_value_t = Format::Human, value_parser = output::human_or_json())]
    pub format: Format,
}

/// Why a render failed, kept structured until it is printed as text or as JSON.
pub(crate) enum Problem {
    /// A failure without a place in a file (usage, I/O, a size on the command line).
    Plain(CommandError),
    /// The scene file was rejected.
    Scene(Box<SceneError>),
    /// The renderer failed (a scene beyond the device's limits, a shader, the GPU, ...).
    Render(RenderError),
}

impl From<CommandError> for Problem {
    fn from(f: CommandError) -> Problem {
        Problem::Plain(f)
    }
}

impl From<RenderError> for Problem {
    fn from(e: RenderError) -> Problem {
        match e {
            RenderError::Scene(e) => Problem::Scene(e),
            e => Problem::Render(e),
        }
    }
}

impl From<Problem> for CommandError {
    /// The exit code, and the text for stderr (a scene error drawn in colour on a terminal).
    fn from(problem: Problem) -> CommandError {
        CommandError {
            code: problem.exit_code(),
            message: problem.human(colour_on_stderr()),
        }
    }
}

impl Problem {
    fn exit_code(&self) -> u8 {
        match self {
            Problem::Plain(f) => f.code,
            Problem::Scene(e) if e.kind == SceneErrorKind::Io => 2,
            Problem::Scene(_) => 1,
            Problem::Render(e) => e.exit_code(),
        }
    }

    /// The text for stderr; scene errors drawn by codespan-reporting, in colour if `colour`.
    fn human(&self, colour: bool) -> String {
        match self {
            Problem::Plain(f) => f.message.clone(),
            Problem::Scene(e) => e.draw(colour),
            Problem::Render(e) => e.to_string(),
        }
    }

    /// The JSON objects: `diagnostic` objects for a scene or a shader (the same schema as
    /// `validate`'s), else one `error` object.
    fn json(&self) -> Vec<Value> {
        match self {
            Problem::Scene(e) => vec![scene_diagnostic_json(e)],
            Problem::Render(e) => {
                let diagnostics = e
                    .shader_report()
                    .map(|report| report.diagnostics_json())
                    .unwrap_or_default();
                if diagnostics.is_empty() {
                    vec![error_json(&e.to_string(), self.exit_code())]
                } else {
                    diagnostics
                }
            }
            Problem::Plain(f) => vec![error_json(&f.message, f.code)],
        }
    }
}

/// A scene error as a `diagnostic` object, with the scene's `field` and `value`.
fn scene_diagnostic_json(e: &SceneError) -> Value {
    let placed = e.line > 0;
    let non_empty = |s: &str| (!s.is_empty()).then(|| s.to_string());
    json!({
        "kind": "diagnostic",
        "severity": "error",
        "code": e.code(),
        "message": e.message,
        "file": e.path.display().to_string(),
        "line": placed.then_some(e.line),
        "column": placed.then_some(e.column),
        "source_line": e.source_line(),
        "shader": Value::Null,
        "permutation": Value::Null,
        "defines": {},
        "notes": [],
        "labels": [],
        "field": non_empty(&e.field),
        "value": non_empty(&e.value),
    })
}

/// Whether stderr takes colours: a terminal, and `NO_COLOR` unset.
fn colour_on_stderr() -> bool {
    std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none()
}

/// `out` with the backend's name before its extension: `a/b.png` → `a/b.gl.png`, what
/// `--backend all` writes.
pub fn backend_path(out: &Path, backend: Backend) -> PathBuf {
    let stem = out
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let ext = out
        .extension()
        .map(|e| e.to_string_lossy().into_owned())
        .unwrap_or_default();
    out.with_file_name(format!("{stem}.{}.{ext}", backend.name()))
}

/// What `--backend all` runs once the scene is read and checked and its tier chosen: the
/// scene on every backend, compared (`backends::render_all`). The caller passes it in, so that
/// this module does not depend on the one that builds on it.
pub(crate) type RenderAll =
    fn(&Args, &Scene, Tier, GpuTier, &Path, bool, Instant) -> Result<Done, Problem>;

pub fn run(args: &Args, render_all: RenderAll) -> Result<(), CommandError> {
    match render(args, render_all) {
        Ok(mut done) => {
            let failure = done.failure.take();
            if args.format == Format::Json {
                for v in &done.json {
                    println!("{v}");
                }
            } else if !done.line.is_empty() {
                println!("{}", done.line);
            }
            // A step after the files were written failed (the comparison of `--backend all`).
            match failure {
                Some(f) => {
                    if args.format == Format::Json {
                        println!("{}", error_json(&f.message, f.code));
                    }
                    Err(f)
                }
                None => Ok(()),
            }
        }
        Err(problem) => {
            if args.format == Format::Json {
                for v in problem.json() {
                    println!("{v}");
                }
            }
            // The text goes to stderr in both formats (as `validate` does).
            Err(problem.into())
        }
    }
}

/// A finished render: the human summary line (lines printed as they came are not in it) and
/// the JSON objects (a `render` object; under `--backend all`, one per backend, then the
/// `skipped` and `comparison` objects), and a step that failed after the files were written
/// (the comparison), printed after them.
pub(crate) struct Done {
    pub line: String,
    pub json: Vec<Value>,
    pub failure: Option<CommandError>,
}

/// What a renderer reports: the file and its size, the adapter (GPU only), the timings.
pub(crate) struct Written {
    pub path: PathBuf,
    bytes: u64,
    adapter: Option<AdapterSummary>,
    timings: Value,
}

/// Reads and checks the scene, chooses its tier, and renders it with the renderer that tier
/// and the options name.
fn render(args: &Args, render_all: RenderAll) -> Result<Done, Problem> {
    let started = Instant::now();
    let human = args.format == Format::Human;
    let root = workspace_root();
    let scene_path = args
        .scene
        .clone()
        .unwrap_or_else(|| luz_scene::builtin::path_of(luz_scene::builtin::DEFAULT));
    let (out, default_out) = out_path(args, &root, &scene_path);
    check_out(&out, default_out)?;
    refuse_overwriting_the_scene(&scene_path, &out)?;
    if args.backend == Some(BackendChoice::All) {
        refuse_writing_all_over_the_scene(&scene_path, &out)?;
    }
    let loaded = match &args.scene {
        Some(path) => luz_scene::load_scene(path),
        None => luz_scene::builtin::load(luz_scene::builtin::DEFAULT).expect("the default scene"),
    };
    let mut scene = loaded.map_err(|e| Problem::Scene(Box::new(e)))?;
    scene.width = args.width.unwrap_or(scene.width);
    scene.height = args.height.unwrap_or(scene.height);

    let tier = chosen_tier(args, &scene)?;
    let written = match tier.gpu() {
        None => render_reference_tier(args, &scene, &out, default_out, human)?,
        Some(_) if args.supersample.is_some() => {
            return Err(CommandError::usage(format!(
                "--supersample is for the reference tier; this render is the {tier} tier"
            ))
            .into());
        }
        Some(gpu_tier) => {
            let approximation = args.approximation.or(scene.render.approximation);
            let gpu_tier = gpu_tier.with(approximation);
            let backend = match args.backend {
                Some(BackendChoice::All) => {
                    return render_all(args, &scene, tier, gpu_tier, &out, default_out, started);
                }
                Some(BackendChoice::One(b)) => Some(b),
                None => None,
            };
            render_gpu(args, &scene, gpu_tier, &out, default_out, backend)?
        }
    };
    let (line, json) = summary(args, &scene, tier, &written, started);
    Ok(Done {
        line,
        json: vec![json],
        failure: None,
    })
}

/// The output file (`--out`, else `target/luz/<scene>.png` in the workspace) and whether it is
/// that default.
fn out_path(args: &Args, root: &Path, scene_path: &Path) -> (PathBuf, bool) {
    match &args.out {
        Some(out) => (out.clone(), false),
        None => {
            let stem = scene_path
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "scene".into());
            (root.join(DEFAULT_OUT_DIR).join(format!("{stem}.png")), true)
        }
    }
}

/// The output's extension names a format, and a folder given for it exists.
fn check_out(out: &Path, default_out: bool) -> Result<(), Problem> {
    OutputKind::from_path(out)?;
    // A folder that is not there fails now, not after the render.
    if let Some(dir) = out
        .parent()
        .filter(|d| !default_out && !d.as_os_str().is_empty())
        && !dir.is_dir()
    {
        return Err(CommandError::usage(format!(
            "--out {}: the folder {} does not exist",
            out.display(),
            dir.display()
        ))
        .into());
    }
    Ok(())
}

/// `--backend all` writes one file per backend, not `--out` itself: none of them may be the
/// scene.
fn refuse_writing_all_over_the_scene(scene_path: &Path, out: &Path) -> Result<(), CommandError> {
    for backend in Backend::ALL {
        let written = backend_path(out, backend);
        if same_file(scene_path, &written) {
            return Err(CommandError::usage(format!(
                "--out {}: --backend all writes {}, which is the scene file {}; the image \
                 would replace it. Choose another output file",
                out.display(),
                written.display(),
                scene_path.display()
            )));
        }
    }
    Ok(())
}

/// The tier to render (`--reference`, else `--tier`, else the scene's), refused with
/// `--backend` when it is the reference.
fn chosen_tier(args: &Args, scene: &Scene) -> Result<Tier, CommandError> {
    let tier = match (args.reference, args.tier) {
        (true, _) => Tier::Reference,
        (false, Some(t)) => t,
        (false, None) => scene.render.tier,
    };
    if args.backend.is_some() && tier == Tier::Reference {
        return Err(CommandError::usage(
            "--backend is for the GPU tiers (vertex, fragment, msaa4); this render is the \
             reference tier",
        ));
    }
    Ok(tier)
}

/// The reference tier: the options that are for the GPU refused, the scene held to the
/// reference's limits, and rendered with `--supersample` (else one sample a pixel under
/// `--reference`, the scene's under `--tier reference`).
fn render_reference_tier(
    args: &Args,
    scene: &Scene,
    out: &Path,
    default_out: bool,
    human: bool,
) -> Result<Written, Problem> {
    if args.approximation.is_some() {
        return Err(CommandError::usage(
            "--approximation is for the per-pixel tiers (fragment, msaa4); this render is the \
             reference tier",
        )
        .into());
    }
    let default = if args.reference {
        1
    } else {
        scene.render.supersample
    };
    let supersample = args.supersample.unwrap_or(default);
    check_reference_limits(args, scene)?;
    render_reference(scene, supersample, out, default_out, human)
}

/// The human line and the `render` object of a file written.
pub(crate) fn summary(
    args: &Args,
    scene: &Scene,
    tier: Tier,
    written: &Written,
    started: Instant,
) -> (String, Value) {
    let root = workspace_root();
    let kind = OutputKind::from_path(&written.path).unwrap_or(OutputKind::Png);
    let path = shown(&written.path, &root);
    let elapsed = ms(started.elapsed());
    let line = format!(
        "wrote {path} ({}×{} {}, {} bytes) in {elapsed:.1} ms",
        scene.width,
        scene.height,
        kind.name(),
        written.bytes,
    );
    let renderer = if tier == Tier::Reference {
        "reference"
    } else {
        "gpu"
    };
    let json = json!({
        "kind": "render",
        "out": path,
        "format": kind.name(),
        "width": scene.width,
        "height": scene.height,
        "bytes": written.bytes,
        "renderer": renderer,
        "tier": tier.name(),
        "approximation": tier
            .gpu()
            .and(args.approximation.or(scene.render.approximation))
            .map(|a| a.name()),
        "adapter": written.adapter.as_ref().map(|a| json!({
            "name": a.name,
            "backend": a.backend.to_string(),
            "device_type": a.device_type_name(),
        })),
        "timings_ms": written.timings,
        "total_ms": elapsed,
    });
    (line, json)
}

/// The scene on the GPU to `out`, on `backend` when one is given (else as `WGPU_BACKEND` and
/// luz's default order choose).
pub(crate) fn render_gpu(
    args: &Args,
    scene: &Scene,
    tier: GpuTier,
    out: &Path,
    default_out: bool,
    backend: Option<Backend>,
) -> Result<Written, Problem> {
    let human = args.format == Format::Human;
    // naga compiles the scene's permutation while the driver starts.
    let shaders = Shaders::spawn(scene.light_config(), tier);
    let options = GpuOptions::from_env(args.adapter.as_deref()).with_backend(backend);
    let gpu = Gpu::with_options(&options)?;
    let adapter = gpu.adapter();
    if human {
        println!(
            "adapter: {} ({}, {})",
            adapter.name,
            adapter.backend,
            adapter.device_type_name()
        );
    }
    let format = format_for(out)?;
    if !gpu.can_render_to(format) {
        return Err(CommandError::usage(format!(
            "--out {}: the adapter {} ({}) cannot render to {format:?}, the f32 format of an \
             .exr; give a .png, or another backend (--backend)",
            out.display(),
            adapter.name,
            adapter.backend,
        ))
        .into());
    }
    check_size_options(
        args,
        gpu.scene_limits().max_dimension,
        "the device's textures",
    )?;
    let scene = check_scene(&gpu, scene)?;
    prepare_out_dir(out, default_out)?;
    let shaders = shaders.wait()?;
    let mut timings = render_to_file_with(&gpu, &scene, out, shaders)?;
    timings.compile_overlapped = true;
    if human {
        println!("time: {timings}");
    }
    Ok(Written {
        path: out.to_path_buf(),
        bytes: file_size(out),
        adapter: Some(adapter.clone()),
        timings: gpu_timings_json(&timings),
    })
}

/// A size given on the command line is checked apart, so that the message names the option
/// (the scene's own check would point at the file's line).
fn check_size_options(args: &Args, max: u32, what: &str) -> Result<(), CommandError> {
    for (option, value) in [("--width", args.width), ("--height", args.height)] {
        if let Some(v) = value.filter(|&v| v > max) {
            return Err(CommandError::invalid(format!(
                "{option} {v}: {what} can be at most {max} pixels wide and high"
            )));
        }
    }
    Ok(())
}

/// The limits the reference holds a scene to: those of the GPU path on a device with WebGPU's
/// default limits, which every adapter wgpu opens meets (8192 pixels a side, 64 KiB of
/// uniform data for the lights). So a reference image can always be held against a GPU
/// render, and a size or a number of lights that no device holds is refused before any
/// memory is taken or any time spent, as the GPU path refuses it.
fn reference_limits() -> (luz_scene::SceneLimits, u64) {
    let limits = wgpu::Limits::default();
    (
        luz_render::gpu::scene_limits(&limits),
        limits.max_uniform_buffer_binding_size,
    )
}

/// `--reference`: the command line's size, then the scene's size and lights, against
/// [`reference_limits`].
fn check_reference_limits(args: &Args, scene: &Scene) -> Result<(), Problem> {
    let (limits, max_bytes) = reference_limits();
    let what = "the reference (held to the limits every GPU device has)";
    check_size_options(args, limits.max_dimension, what)?;
    scene
        .check_limits(&limits)
        .map_err(|e| Problem::Scene(Box::new(e)))?;
    let config = scene.light_config();
    let bytes = luz_render::uniforms::lights_size(config) as u64;
    if bytes > max_bytes {
        let span = scene.spans.lights.first().cloned().unwrap_or(0..0);
        return Err(Problem::Scene(Box::new(SceneError::at(
            SceneErrorKind::Limit,
            &scene.path,
            &scene.source,
            span,
            "lights",
            format!("{} lights", scene.lights.len()),
            format!(
                "the lights take {bytes} bytes of uniform data together, but the GPU path's \
                 uniform blocks hold at most {max_bytes} bytes on every device, and the \
                 reference is held to the same limit"
            ),
        ))));
    }
    Ok(())
}

/// Refuses `--out` naming the scene file itself (the same file by any path: a link, `./`,
/// another spelling), which the render would replace by the image.
fn refuse_overwriting_the_scene(scene: &Path, out: &Path) -> Result<(), CommandError> {
    if same_file(scene, out) {
        return Err(CommandError::usage(format!(
            "--out {}: that is the scene file {}; the image would replace it. Choose another \
             output file",
            out.display(),
            scene.display()
        )));
    }
    Ok(())
}

/// Whether `a` and `b` are the same existing file: the same canonical path, or (on Unix) the
/// same device and inode (hard links).
fn same_file(a: &Path, b: &Path) -> bool {
    if let (Ok(x), Ok(y)) = (a.canonicalize(), b.canonicalize())
        && x == y
    {
        return true;
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        if let (Ok(x), Ok(y)) = (std::fs::metadata(a), std::fs::metadata(b)) {
            return x.dev() == y.dev() && x.ino() == y.ino();
        }
    }
    false
}

/// The GPU's timings in milliseconds (`null` for a part that did not run).
fn gpu_timings_json(t: &Timings) -> Value {
    json!({
        "adapter": t.adapter.map(ms),
        "compile": ms(t.compile),
        "compile_overlapped": t.compile_overlapped,
        "pipeline": ms(t.pipeline),
        "upload": ms(t.upload),
        "frame": ms(t.frame),
        "encode": t.encode.map(ms),
        "write": t.write.map(ms),
        "total": ms(t.total()),
    })
}

fn render_reference(
    scene: &Scene,
    supersample: u32,
    out: &Path,
    default_out: bool,
    human: bool,
) -> Result<Written, Problem> {
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    if human {
        println!(
            "renderer: the f64 reference on {threads} threads, {supersample}×{supersample} samples a pixel"
        );
    }
    let bar = progress::bar(u64::from(scene.height), "reference");
    let start = Instant::now();
    let image = reference_render(
        scene,
        &ReferenceOptions {
            supersample,
            ..Default::default()
        },
        &|_| bar.inc(1),
    );
    let render_time = start.elapsed();
    bar.finish_and_clear();
    let picture = match OutputKind::from_path(out)? {
        OutputKind::Png => Image::rgba8(image.width, image.height, image.to_rgba8()),
        OutputKind::Exr => Image::rgba32f(
            image.width,
            image.height,
            image
                .color
                .iter()
                .flat_map(|c| [c.x as f32, c.y as f32, c.z as f32, 1.0])
                .collect(),
        ),
    };
    prepare_out_dir(out, default_out)?;
    let saved = save(&picture, out)?;
    if human {
        println!(
            "time: render {:.1} ms, encoding {:.1} ms, write {:.1} ms",
            ms(render_time),
            ms(saved.encode),
            ms(saved.write)
        );
    }
    Ok(Written {
        path: saved.path,
        bytes: saved.bytes as u64,
        adapter: None,
        timings: json!({
            "render": ms(render_time),
            "encode": ms(saved.encode),
            "write": ms(saved.write),
            "threads": threads,
            "supersample": supersample,
        }),
    })
}

/// Creates the default output folder (`target/luz`), only once the scene has been accepted.
pub(crate) fn prepare_out_dir(out: &Path, default_out: bool) -> Result<(), CommandError> {
    if let (true, Some(dir)) = (default_out, out.parent()) {
        std::fs::create_dir_all(dir)
            .map_err(|e| CommandError::usage(format!("cannot create {}: {e}", dir.display())))?;
    }
    Ok(())
}

fn file_size(path: &Path) -> u64 {
    std::fs::metadata(path).map_or(0, |m| m.len())
}

/// `path` relative to the workspace root when it is inside it.
pub(crate) fn shown(path: &Path, root: &Path) -> String {
    let root = root.canonicalize().unwrap_or_else(|_| root.to_path_buf());
    let full = path.canonicalize().unwrap_or_else(|_| path.to_path_buf());
    full.strip_prefix(&root)
        .map(|p| p.display().to_string())
        .unwrap_or_else(|_| path.display().to_string())
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

#[cfg(test)]
mod tests {
    use luz_shader::{LightConfig, LightKind, ShaderSet};

    use super::*;

    #[test]
    fn each_backend_writes_beside_the_output_with_its_name() {
        assert_eq!(
            backend_path(Path::new("out/x.png"), Backend::Gl),
            Path::new("out/x.gl.png")
        );
        assert_eq!(
            backend_path(Path::new("x.y.png"), Backend::Vulkan),
            Path::new("x.y.vulkan.png")
        );
    }

    #[test]
    fn a_shader_failure_prints_the_shader_crates_diagnostic_objects() {
        let set = ShaderSet::from_files(
            "shaders",
            [(
                "phong.frag",
                "#version 450\nvoid main() {\n    undefined_call();\n}\n",
            )],
        );
        let config = LightConfig::none().with(LightKind::Point, 1);
        let report = luz_shader::compile_for(&set, "phong.frag", config).unwrap_err();
        let expected: Vec<Value> = report
            .to_json_lines(false)
            .lines()
            .map(|l| serde_json::from_str::<Value>(l).unwrap())
            .filter(|v| v["kind"] == "diagnostic")
            .collect();
        assert!(!expected.is_empty());
        let problem = Problem::from(RenderError::Shader {
            permutation: "phong.frag [p1-d0-s0-nofog]".into(),
            report: Box::new(report),
        });
        assert_eq!(problem.exit_code(), 1);
        let printed = problem.json();
        assert_eq!(printed, expected);
        assert_eq!(printed[0]["file"], "shaders/phong.frag");
        assert_eq!(printed[0]["line"], 3);
        assert!(
            problem.human(false).contains("does not compile:\nerror["),
            "{}",
            problem.human(false)
        );
    }

    #[test]
    fn an_error_of_the_renderer_without_a_place_is_an_error_object() {
        let problem = Problem::from(RenderError::CompileThreadPanicked);
        assert_eq!(
            problem.json(),
            vec![json!({
                "kind": "error",
                "message": "internal error: the thread compiling the shaders panicked",
                "exit_code": 1,
            })]
        );
    }
}
