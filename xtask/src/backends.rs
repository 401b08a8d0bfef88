//! `cargo xtask render --backend all`: the scene on every backend the machine has, one image
//! each (`NAME.vulkan.png`, `NAME.gl.png` for `--out NAME.png`), and each later image compared
//! with the first: the largest difference, the pixels that differ, FLIP's mean and maximum.
//! FLIP is C++ (luz-compare, nv-flip), which xtask must build without: the comparison runs
//! luz-compare's binary through cargo, as `cargo xtask tradeoff` runs luz-tradeoff's.

use std::path::Path;
use std::process::Command;
use std::time::Instant;

use luz_render::{Backend, GpuTier, OutputKind, RenderError, Tier};
use luz_scene::Scene;
use serde_json::{Value, json};

use crate::format::Format;
use crate::render::{
    self, Args, BackendChoice, Done, Problem, backend_path, render_gpu, shown, summary,
};
use crate::{Failure, workspace_root};

/// `cargo xtask backends`: `render --backend all`.
pub fn run(mut args: Args) -> Result<(), Failure> {
    match args.backend {
        None | Some(BackendChoice::All) => {
            args.backend = Some(BackendChoice::All);
            render::run(&args, render_all)
        }
        Some(_) => Err(Failure::usage(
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
        return Err(Failure::usage(format!(
            "--out {}: --backend all compares the backends' 8-bit images; give a .png",
            out.display()
        ))
        .into());
    }
    let human = args.format == Format::Human;
    let say = |line: &str| {
        if human {
            println!("{line}");
        }
    };
    let mut json = Vec::new();
    let mut rendered = Vec::new();
    let mut reasons = Vec::new();
    let mut unmatched = 0;
    for backend in Backend::ALL {
        let path = backend_path(out, backend);
        match render_gpu(args, scene, gpu_tier, &path, default_out, Some(backend)) {
            Ok(written) => {
                let (line, object) = summary(args, scene, tier, &written, started);
                say(&line);
                json.push(object);
                rendered.push((backend, written.path));
            }
            Err(Problem::Render(e)) if lacking(&e) => {
                say(&format!("skipped {backend}: {e}"));
                json.push(json!({
                    "kind": "skipped",
                    "backend": backend.name(),
                    "message": e.to_string(),
                }));
                unmatched += usize::from(matches!(e, RenderError::AdapterNotFound { .. }));
                reasons.push(format!("{backend}: {e}"));
            }
            Err(e) => return Err(e),
        }
    }
    let Some((first, first_path)) = rendered.first().cloned() else {
        // Backends whose adapters the name filter left out have adapters all the same.
        let lead = match (unmatched, &args.adapter) {
            (0, _) => "no backend has an adapter on this machine".to_string(),
            (n, Some(name)) if n == reasons.len() => {
                format!("no backend has an adapter whose name matches `{name}`")
            }
            _ => "no backend has an adapter that luz may use".to_string(),
        };
        return Err(
            Failure::usage(format!("--backend all: {lead} ({})", reasons.join("; "))).into(),
        );
    };
    let root = workspace_root();
    let mut line = String::new();
    for (backend, path) in &rendered[1..] {
        // The images are written: their `render` objects are printed before the failure.
        let c = match compare(&first_path, path) {
            Ok(c) => c,
            Err(f) => {
                return Ok(Done {
                    line: String::new(),
                    json,
                    failure: Some(f),
                });
            }
        };
        line = format!(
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
            "reference_out": shown(&first_path, &root),
            "out": shown(path, &root),
        });
        if let (Some(o), Some(c)) = (object.as_object_mut(), c.as_object()) {
            o.extend(c.clone());
        }
        json.push(object);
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

/// Runs `luz-compare A B` (it needs g++ for FLIP, which xtask does not), built by cargo, and
/// returns its JSON object.
///
/// Built with `cargo build --workspace --bin luz-compare`, not `cargo run --package
/// luz-compare`: cargo unifies the dependencies' features over the packages it is given, so
/// luz-compare built alone would resolve image and its dependencies differently from the
/// workspace and build them (and FLIP) a second time; over the workspace it reuses its build.
fn compare(a: &Path, b: &Path) -> Result<Value, Failure> {
    let from_env = std::env::var_os("CARGO");
    let cargo = from_env.clone().unwrap_or_else(|| "cargo".into());
    let failed = |why: String| {
        Failure::usage(format!(
            "the images are written, but comparing {} with {} failed: {why}",
            b.display(),
            a.display()
        ))
    };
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
            failed(format!(
                "cannot run {} (luz-compare is built by it): {e}{hint}",
                cargo.to_string_lossy()
            ))
        })?;
    let status_of = |status: std::process::ExitStatus| match status.code() {
        Some(code) => format!("exited with code {code}"),
        None => format!("ended ({status})"),
    };
    let said_of = |stderr: &str| {
        if stderr.is_empty() {
            "printed nothing".to_string()
        } else {
            format!("said: {stderr}")
        }
    };
    let build_stderr = String::from_utf8_lossy(&build.stderr);
    let build_stderr = build_stderr.trim();
    let executable = String::from_utf8_lossy(&build.stdout)
        .lines()
        .filter_map(|l| serde_json::from_str::<Value>(l).ok())
        .filter(|m| m["reason"] == "compiler-artifact" && m["target"]["name"] == "luz-compare")
        .find_map(|m| m["executable"].as_str().map(std::path::PathBuf::from));
    let executable = match (build.status.success(), executable) {
        (true, Some(e)) => e,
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
            return Err(failed(format!(
                "`{} build --workspace --bin luz-compare` {what}{hint}",
                cargo.to_string_lossy()
            )));
        }
    };
    let output = Command::new(&executable)
        .arg(a)
        .arg(b)
        .output()
        .map_err(|e| failed(format!("cannot run {}: {e}", executable.display())))?;
    let stderr = String::from_utf8_lossy(&output.stderr);
    let stderr = stderr.trim();
    if !output.status.success() {
        return Err(failed(format!(
            "{} {} and {}",
            executable.display(),
            status_of(output.status),
            said_of(stderr)
        )));
    }
    serde_json::from_slice(&output.stdout).map_err(|e| {
        failed(format!(
            "luz-compare printed no JSON object ({e}): {}",
            String::from_utf8_lossy(&output.stdout)
        ))
    })
}
