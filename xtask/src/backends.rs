//! `cargo xtask render --backend all`: the scene on every backend the machine has, one image
//! each (`NAME.vulkan.png`, `NAME.gl.png` for `--out NAME.png`), and each later image compared
//! with the first: the largest difference, the pixels that differ, FLIP's mean and maximum.
//! FLIP is C++ (luz-compare, nv-flip), which xtask must build without: the comparison runs
//! luz-compare's binary through cargo, as `cargo xtask tradeoff` runs luz-tradeoff's.

use std::path::{Path, PathBuf};
use std::process::{Command, ExitStatus};
use std::time::Instant;

use luz_render::{Backend, GpuTier, OutputKind, RenderError, Tier};
use luz_scene::Scene;
use serde_json::{Value, json};

use crate::output::Format;
use crate::render::{
    self, Args, BackendChoice, Done, Problem, backend_path, render_gpu, shown, summary,
};
use crate::{CommandError, workspace_root};

/// `cargo xtask backends`: `render --backend all`.
pub fn run(mut args: Args) -> Result<(), CommandError> {
    match args.backend {
        None | Some(BackendChoice::All) => {
            args.backend = Some(BackendChoice::All);
            render::run(&args, render_all)
        }
        Some(_) => Err(CommandError::usage(
            "`backends` renders on every backend; for one, use `cargo xtask render --backend vulkan|gl`",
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

/// Runs `luz-compare A B` (it needs g++ for FLIP, which xtask does not), built by cargo, and
/// returns its JSON object.
///
/// Built with `cargo build --workspace --bin luz-compare`, not `cargo run --package
/// luz-compare`: cargo unifies the dependencies' features over the packages it is given, so
/// luz-compare built alone would resolve image and its dependencies differently from the
/// workspace and build them (and FLIP) a second time; over the workspace it reuses its build.
fn compare(a: &Path, b: &Path) -> Result<Value, CommandError> {
    let failed = |why: String| {
        CommandError::usage(format!(
            "the images are written, but comparing {} with {} failed: {why}",
            b.display(),
            a.display()
        ))
    };
    let executable = build_luz_compare().map_err(failed)?;
    run_luz_compare(&executable, a, b).map_err(failed)
}

/// Builds luz-compare with cargo (`$CARGO`, else `cargo` on PATH) and returns its executable,
/// or why there is none.
fn build_luz_compare() -> Result<PathBuf, String> {
    let from_env = std::env::var_os("CARGO");
    let cargo = from_env.clone().unwrap_or_else(|| "cargo".into());
    let build = Command::new(&cargo)
        .current_dir(workspace_root())
        .args([
            "build",
            "--quiet",
            "--workspace",
            "--bin",
            "luz-compare",
            "--message-format",
            "json-render-diagnostics",
        ])
        .output()
        .map_err(|e| {
            let hint = match (&from_env, e.kind()) {
                (None, std::io::ErrorKind::NotFound) => {
                    "; cargo is not on PATH: install the Rust toolchain (https://rustup.rs), or \
                     run luz as `cargo xtask`, which tells it where cargo is"
                }
                _ => "",
            };
            format!(
                "cannot run {} (luz-compare is built by it): {e}{hint}",
                cargo.to_string_lossy()
            )
        })?;
    let build_stderr = String::from_utf8_lossy(&build.stderr);
    let build_stderr = build_stderr.trim();
    match (
        build.status.success(),
        luz_compare_executable(&build.stdout),
    ) {
        (true, Some(e)) => Ok(e),
        (ok, _) => {
            // luz-compare builds FLIP, which is C++, with g++: blame it only when the build did.
            let cxx = ["g++", "c++", "nv-flip"];
            let hint = if cxx.iter().any(|w| build_stderr.contains(w)) {
                " (luz-compare builds FLIP, which is C++, with g++: `apt-get install -y g++`)"
            } else {
                ""
            };
            let what = if ok {
                "named no luz-compare executable".to_string()
            } else {
                format!("{} and {}", status_of(build.status), said_of(build_stderr))
            };
            Err(format!(
                "`{} build --workspace --bin luz-compare` {what}{hint}",
                cargo.to_string_lossy()
            ))
        }
    }
}

/// The luz-compare executable that cargo's JSON messages (`--message-format json`) name.
fn luz_compare_executable(messages: &[u8]) -> Option<PathBuf> {
    String::from_utf8_lossy(messages)
        .lines()
        .filter_map(|l| serde_json::from_str::<Value>(l).ok())
        .filter(|m| m["reason"] == "compiler-artifact" && m["target"]["name"] == "luz-compare")
        .find_map(|m| m["executable"].as_str().map(PathBuf::from))
}

/// Runs the luz-compare `executable` on A and B and returns the JSON object it prints, or why
/// it printed none.
fn run_luz_compare(executable: &Path, a: &Path, b: &Path) -> Result<Value, String> {
    let output = Command::new(executable)
        .arg(a)
        .arg(b)
        .output()
        .map_err(|e| format!("cannot run {}: {e}", executable.display()))?;
    let stderr = String::from_utf8_lossy(&output.stderr);
    let stderr = stderr.trim();
    if !output.status.success() {
        return Err(format!(
            "{} {} and {}",
            executable.display(),
            status_of(output.status),
            said_of(stderr)
        ));
    }
    serde_json::from_slice(&output.stdout).map_err(|e| {
        format!(
            "luz-compare printed no JSON object ({e}): {}",
            String::from_utf8_lossy(&output.stdout)
        )
    })
}

/// How a process ended, for a message: its exit code, or the signal that ended it.
fn status_of(status: ExitStatus) -> String {
    match status.code() {
        Some(code) => format!("exited with code {code}"),
        None => format!("ended ({status})"),
    }
}

/// What a process printed on stderr, for a message.
fn said_of(stderr: &str) -> String {
    if stderr.is_empty() {
        "printed nothing".to_string()
    } else {
        format!("said: {stderr}")
    }
}
