//! `cargo xtask render --backend all`: the scene on every backend the machine has, one image
//! each (`NAME.vulkan.png`, `NAME.gl.png` for `--out NAME.png`), and each later image compared
//! with the first: the largest difference, the pixels that differ, FLIP's mean and maximum.
//! FLIP is C++ (luz-compare, nv-flip), which xtask must build without: the comparison runs
//! luz-compare's binary through cargo, as `cargo xtask tradeoff` runs luz-tradeoff's.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use luz_render::{Backend, GpuTier, OutputKind, RenderError, Tier};
use luz_scene::Scene;
use serde_json::{Value, json};

use crate::render::{Args, Done, Format, Problem, render_gpu, shown, summary};
use crate::{Failure, workspace_root};

/// `out` with the backend's name before its extension: `a/b.png` → `a/b.gl.png`.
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
                reasons.push(format!("{backend}: {e}"));
            }
            Err(e) => return Err(e),
        }
    }
    let Some((first, first_path)) = rendered.first().cloned() else {
        return Err(Failure::usage(format!(
            "--backend all: no backend has an adapter on this machine ({})",
            reasons.join("; ")
        ))
        .into());
    };
    let root = workspace_root();
    let mut line = String::new();
    for (backend, path) in &rendered[1..] {
        let c = compare(&first_path, path)?;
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
    Ok(Done { line, json })
}

/// Runs `luz-compare A B` through cargo (it needs g++ for FLIP, which xtask does not) and
/// returns its JSON object.
fn compare(a: &Path, b: &Path) -> Result<Value, Failure> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let output = Command::new(cargo)
        .current_dir(workspace_root())
        .args([
            "run",
            "--quiet",
            "--package",
            "luz-compare",
            "--bin",
            "luz-compare",
            "--",
        ])
        .arg(a)
        .arg(b)
        .output()
        .map_err(|e| Failure::usage(format!("cannot run cargo for luz-compare: {e}")))?;
    let stderr = String::from_utf8_lossy(&output.stderr);
    if !output.status.success() {
        return Err(Failure::usage(format!(
            "comparing {} with {} failed: luz-compare (FLIP is C++: it builds with g++, \
             `apt-get install -y g++`) said: {}",
            b.display(),
            a.display(),
            stderr.trim()
        )));
    }
    serde_json::from_slice(&output.stdout).map_err(|e| {
        Failure::usage(format!(
            "luz-compare printed no JSON object ({e}): {}",
            String::from_utf8_lossy(&output.stdout)
        ))
    })
}

#[cfg(test)]
mod tests {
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
}
