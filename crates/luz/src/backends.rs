//! `luz render --backend all`: the scene on every backend the machine has, one image
//! each (`NAME.vulkan.png`, `NAME.gl.png` for `--out NAME.png`), and each later image compared
//! with the first: the largest difference, the pixels that differ, FLIP's mean and maximum.
//! FLIP is C++ (luz-compare, nv-flip): the comparison is the `flip` feature's.

use std::path::{Path, PathBuf};
use std::time::Instant;

use luz_render::{Backend, GpuTier, OutputKind, RenderError, Tier};
use luz_scene::Scene;
use serde_json::{Value, json};

use crate::error::CommandError;
use crate::output::Format;
use crate::project::root as workspace_root;
use crate::render::{
    self, Args, BackendChoice, Done, Problem, backend_path, render_gpu, shown, summary,
};

/// `luz backends`: `render --backend all`.
pub fn run(mut args: Args) -> Result<(), CommandError> {
    match args.backend {
        None | Some(BackendChoice::All) => {
            args.backend = Some(BackendChoice::All);
            render::run(&args, render_all)
        }
        Some(_) => Err(CommandError::usage(
            "`backends` renders on every backend; for one, use `render --backend vulkan|gl`",
        )),
    }
}

/// Whether a backend's failure means that the machine lacks it (skipped under `all`), rather
/// than a failure of the render.
fn lacking(e: &RenderError) -> bool {
    matches!(
        e,
        RenderError::NoAdapter { .. } | RenderError::AdapterNotFound { .. }
    )
}

/// `--backend all`: the scene on each backend the machine has, then each later image compared
/// with the first.
pub(crate) fn render_all(
    args: &Args,
    scene: &Scene,
    tier: Tier,
    gpu_tier: GpuTier,
    out: &Path,
    default_out: bool,
    started: Instant,
) -> Result<Done, Problem> {
    if OutputKind::from_path(out)? != OutputKind::Png {
        return Err(CommandError::usage(format!(
            "--out {}: --backend all compares the backends' 8-bit images; give a .png",
            out.display()
        ))
        .into());
    }
    let Each {
        mut json,
        rendered,
        reasons,
        unmatched,
    } = render_each(args, scene, tier, gpu_tier, out, default_out, started)?;
    let Some((first, first_path)) = rendered.first().cloned() else {
        return Err(none_rendered(unmatched, &reasons, args.adapter.as_deref()).into());
    };
    let mut line = String::new();
    for (backend, path) in &rendered[1..] {
        // The images are written: their `render` objects are printed before the failure.
        match compared_with_first((first, &first_path), (*backend, path)) {
            Ok((l, object)) => {
                line = l;
                json.push(object);
            }
            Err(f) => {
                return Ok(Done {
                    line: String::new(),
                    json,
                    failure: Some(f),
                });
            }
        }
    }
    if rendered.len() == 1 {
        line = format!("only {first} rendered: nothing to compare it with");
    }
    Ok(Done {
        line,
        json,
        failure: None,
    })
}

/// What rendering on every backend came to: the JSON objects (`render` and `skipped`), the
/// backends that rendered with their images, why the others were skipped, and how many of
/// those had adapters that the name filter left out.
struct Each {
    json: Vec<Value>,
    rendered: Vec<(Backend, PathBuf)>,
    reasons: Vec<String>,
    unmatched: usize,
}

/// The scene on each backend in turn, to `backend_path(out, backend)`: a backend the machine
/// lacks is skipped (a line and a `skipped` object), any other failure ends the run.
fn render_each(
    args: &Args,
    scene: &Scene,
    tier: Tier,
    gpu_tier: GpuTier,
    out: &Path,
    default_out: bool,
    started: Instant,
) -> Result<Each, Problem> {
    let human = args.format == Format::Human;
    let say = |line: &str| {
        if human {
            println!("{line}");
        }
    };
    let mut each = Each {
        json: Vec::new(),
        rendered: Vec::new(),
        reasons: Vec::new(),
        unmatched: 0,
    };
    for backend in Backend::ALL {
        let path = backend_path(out, backend);
        match render_gpu(args, scene, gpu_tier, &path, default_out, Some(backend)) {
            Ok(written) => {
                let (line, object) = summary(args, scene, tier, &written, started);
                say(&line);
                each.json.push(object);
                each.rendered.push((backend, written.path));
            }
            Err(Problem::Render(e)) if lacking(&e) => {
                say(&format!("skipped {backend}: {e}"));
                each.json.push(json!({
                    "kind": "skipped",
                    "backend": backend.name(),
                    "message": e.to_string(),
                }));
                each.unmatched += usize::from(matches!(e, RenderError::AdapterNotFound { .. }));
                each.reasons.push(format!("{backend}: {e}"));
            }
            Err(e) => return Err(e),
        }
    }
    Ok(each)
}

/// The failure when no backend rendered: why each was skipped, led by what they had in common.
fn none_rendered(unmatched: usize, reasons: &[String], adapter: Option<&str>) -> CommandError {
    // Backends whose adapters the name filter left out have adapters all the same.
    let lead = match (unmatched, adapter) {
        (0, _) => "no backend has an adapter on this machine".to_string(),
        (n, Some(name)) if n == reasons.len() => {
            format!("no backend has an adapter whose name matches `{name}`")
        }
        _ => "no backend has an adapter that luz may use".to_string(),
    };
    CommandError::usage(format!("--backend all: {lead} ({})", reasons.join("; ")))
}

/// One backend's image compared with the first backend's: the human line and the
/// `comparison` object.
fn compared_with_first(
    (first, first_path): (Backend, &Path),
    (backend, path): (Backend, &Path),
) -> Result<(String, Value), CommandError> {
    let root = workspace_root();
    let c = compare(first_path, path)?;
    let line = format!(
        "{backend} against {first}: {} of {} pixels differ, largest difference {} LSB, FLIP mean {:.6}, max {:.4}",
        c["differing_pixels"],
        c["pixels"],
        c["max_difference"],
        c["flip_mean"].as_f64().unwrap_or(f64::NAN),
        c["flip_max"].as_f64().unwrap_or(f64::NAN),
    );
    let mut object = json!({
        "kind": "comparison",
        "reference": first.name(),
        "backend": backend.name(),
        "reference_out": shown(first_path, &root),
        "out": shown(path, &root),
    });
    if let (Some(o), Some(c)) = (object.as_object_mut(), c.as_object()) {
        o.extend(c.clone());
    }
    Ok((line, object))
}

/// The images compared in process (luz-compare: pixel statistics and FLIP), as the
/// `comparison` object's fields.
#[cfg(feature = "flip")]
fn compare(a: &Path, b: &Path) -> Result<Value, CommandError> {
    let failed = |why: String| {
        CommandError::usage(format!(
            "the images are written, but comparing {} with {} failed: {why}",
            b.display(),
            a.display()
        ))
    };
    let c = luz_compare::compare_files(a, b).map_err(failed)?;
    serde_json::from_str(&c.to_json()).map_err(|e| failed(e.to_string()))
}

/// Without the `flip` feature there is no comparison: the images are written, and this says
/// how to get a luz that compares them.
#[cfg(not(feature = "flip"))]
fn compare(a: &Path, b: &Path) -> Result<Value, CommandError> {
    Err(CommandError::usage(format!(
        "the images are written, but comparing {} with {} needs FLIP: this luz was built \
         without the `flip` feature (install it with the default features; FLIP is C++, built with g++)",
        b.display(),
        a.display()
    )))
}
