//! `cargo xtask render --backend vulkan|gl|all` as a user runs it: the flag wins over
//! `WGPU_BACKEND`, and `all` writes an image per backend and compares them (in process, FLIP
//! included). Under CI both backends must be there; elsewhere a
//! backend the machine lacks is reported as skipped.

#[allow(dead_code)] // Its `xtask` is unused here: these tests set WGPU_BACKEND themselves.
use crate::common;

use crate::common::json_lines;

use std::process::{Command, Output};

use serde_json::Value;

fn text(out: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    )
}

/// `xtask ARGS` with `WGPU_BACKEND` set to `env` (or unset).
fn xtask_with_backend_env(env: Option<&str>, args: &[&str]) -> Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_xtask"));
    command
        .args(args)
        .current_dir(common::root())
        .env_remove("CI");
    match env {
        Some(v) => command.env("WGPU_BACKEND", v),
        None => command.env_remove("WGPU_BACKEND"),
    };
    command.output().expect("xtask runs")
}

fn ci() -> bool {
    std::env::var("CI").is_ok_and(|v| v == "true")
}

#[test]
fn the_backend_flag_wins_over_wgpu_backend() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("x.png");
    for (flag, env) in [("vulkan", "gl"), ("gl", "vulkan")] {
        let out = xtask_with_backend_env(
            Some(env),
            &[
                "render",
                "--backend",
                flag,
                "--width",
                "64",
                "--height",
                "48",
                "--format",
                "json",
                "--out",
                png.to_str().unwrap(),
            ],
        );
        let lines = json_lines(&out);
        let missing = lines
            .iter()
            .any(|v| v["kind"] == "error" && v["message"].as_str().unwrap().contains("--backend"));
        if out.status.code() == Some(2) && missing && !ci() {
            eprintln!(
                "skipped: this machine has no {flag} adapter: {}",
                text(&out)
            );
            continue;
        }
        assert_eq!(out.status.code(), Some(0), "{}", text(&out));
        assert_eq!(lines.len(), 1, "{}", text(&out));
        assert_eq!(lines[0]["adapter"]["backend"], flag, "{}", text(&out));
    }
    // Without the flag the environment chooses.
    let out = xtask_with_backend_env(
        Some("vulkan"),
        &[
            "render",
            "--width",
            "64",
            "--height",
            "48",
            "--format",
            "json",
            "--out",
            png.to_str().unwrap(),
        ],
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out));
    assert_eq!(json_lines(&out)[0]["adapter"]["backend"], "vulkan");
}

#[test]
fn a_backend_the_flag_names_must_exist_and_an_unknown_one_is_a_usage_error() {
    let out = xtask_with_backend_env(None, &["render", "--backend", "metal"]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    assert!(
        text(&out).contains("the backends are vulkan, gl and all"),
        "{}",
        text(&out)
    );
    let out = xtask_with_backend_env(None, &["render", "--backend", "gl", "--reference"]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    let out = xtask_with_backend_env(None, &["render", "--backend", "all", "--tier", "reference"]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    assert!(
        text(&out).contains("--backend is for the GPU tiers"),
        "{}",
        text(&out)
    );
}

#[test]
fn all_writes_an_image_per_backend_and_compares_them() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("scene.png");
    let out = xtask_with_backend_env(
        Some("dx12"),
        &[
            "render",
            "--backend",
            "all",
            "--width",
            "160",
            "--height",
            "120",
            "--format",
            "json",
            "--out",
            png.to_str().unwrap(),
        ],
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out));
    let lines = json_lines(&out);
    let renders: Vec<&Value> = lines.iter().filter(|v| v["kind"] == "render").collect();
    let skipped: Vec<&Value> = lines.iter().filter(|v| v["kind"] == "skipped").collect();
    assert_eq!(renders.len() + skipped.len(), 2, "{}", text(&out));
    if ci() {
        assert!(skipped.is_empty(), "CI has both backends: {}", text(&out));
    }
    for (r, backend) in renders.iter().zip(["vulkan", "gl"]) {
        assert_eq!(r["adapter"]["backend"], backend, "{}", text(&out));
        let file = dir.path().join(format!("scene.{backend}.png"));
        assert!(
            r["out"]
                .as_str()
                .unwrap()
                .ends_with(&format!("scene.{backend}.png"))
        );
        assert_eq!(
            luz_io::image::read_png(&file).unwrap().dimensions(),
            (160, 120)
        );
    }
    assert!(!png.exists(), "no file without the backend's name");
    let comparisons: Vec<&Value> = lines.iter().filter(|v| v["kind"] == "comparison").collect();
    if renders.len() < 2 {
        assert!(comparisons.is_empty());
        return;
    }
    let [c] = comparisons.as_slice() else {
        panic!("one comparison: {}", text(&out))
    };
    assert_eq!(
        (&c["reference"], &c["backend"]),
        (&"vulkan".into(), &"gl".into())
    );
    assert_eq!(c["pixels"], 160 * 120);
    let differing = c["differing_pixels"].as_u64().unwrap();
    let max = c["max_difference"].as_u64().unwrap();
    let (mean, flip_max) = (
        c["flip_mean"].as_f64().unwrap(),
        c["flip_max"].as_f64().unwrap(),
    );
    // Zero differing pixels, zero difference and zero FLIP go together.
    assert_eq!(differing == 0, max == 0, "{c}");
    assert_eq!(max == 0, flip_max == 0.0, "{c}");
    assert!(mean <= flip_max && (0.0..=1.0).contains(&flip_max), "{c}");
    // The two drivers are one rasterizer (llvmpipe): the images agree within 1 LSB.
    assert!(max <= 1, "{c}");

    // The human form says the same in words; `cargo xtask backends` is `render --backend all`.
    let out = xtask_with_backend_env(
        None,
        &[
            "backends",
            "--width",
            "160",
            "--height",
            "120",
            "--out",
            png.to_str().unwrap(),
        ],
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out));
    let t = text(&out);
    assert!(
        t.contains("scene.vulkan.png") && t.contains("scene.gl.png"),
        "{t}"
    );
    assert!(
        t.contains(&format!(
            "gl against vulkan: {differing} of 19200 pixels differ, largest difference {max} LSB, FLIP mean"
        )),
        "{t}"
    );
}

#[test]
fn all_refuses_an_exr_output() {
    let out = xtask_with_backend_env(None, &["render", "--backend", "all", "--out", "x.exr"]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    assert!(text(&out).contains("give a .png"), "{}", text(&out));
}

/// `xtask ARGS` with `WGPU_BACKEND` unset and `env` set (`None`: removed).
fn xtask_with_env(env: &[(&str, Option<&str>)], args: &[&str]) -> Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_xtask"));
    command
        .args(args)
        .current_dir(common::root())
        .env_remove("CI")
        .env_remove("WGPU_BACKEND");
    for (name, value) in env {
        match value {
            Some(v) => command.env(name, v),
            None => command.env_remove(name),
        };
    }
    command.output().expect("xtask runs")
}

/// `all` writes NAME.vulkan.png and NAME.gl.png, not `--out`; a scene file
/// named like one of them (or linked to by one) is refused before anything is written.
#[test]
fn all_refuses_to_write_an_image_over_the_scene() {
    let dir = tempfile::tempdir().unwrap();
    let scene = common::root().join("scenes/practica2.toml");
    let source = std::fs::read(&scene).unwrap();
    let copied = dir.path().join("x.gl.png");
    std::fs::write(&copied, &source).unwrap();
    let original = dir.path().join("s.toml");
    std::fs::write(&original, &source).unwrap();
    std::os::unix::fs::symlink(&original, dir.path().join("y.vulkan.png")).unwrap();
    for (scene, out) in [(copied.clone(), "x.png"), (original.clone(), "y.png")] {
        let out = dir.path().join(out);
        let result = xtask_with_env(
            &[],
            &[
                "render",
                "--backend",
                "all",
                "--scene",
                scene.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
            ],
        );
        assert_eq!(result.status.code(), Some(2), "{}", text(&result));
        assert!(
            text(&result).contains("which is the scene file"),
            "{}",
            text(&result)
        );
        assert_eq!(
            std::fs::read(&scene).unwrap(),
            source,
            "the scene is intact"
        );
    }
    let mut left: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    left.sort();
    assert_eq!(
        left,
        ["s.toml", "x.gl.png", "y.vulkan.png"],
        "nothing written"
    );
}

/// wgpu's GL backend on llvmpipe cannot render to Rgba32Float (its format
/// features say so): an .exr on it is a usage error, before any pipeline is made.
#[test]
fn gl_refuses_an_exr_output_its_adapter_cannot_render() {
    let dir = tempfile::tempdir().unwrap();
    let exr = dir.path().join("g.exr");
    let out = xtask_with_env(
        &[],
        &[
            "render",
            "--backend",
            "gl",
            "--width",
            "16",
            "--height",
            "16",
            "--out",
            exr.to_str().unwrap(),
        ],
    );
    if out.status.code() == Some(2) && text(&out).contains("no adapter") && !ci() {
        eprintln!("skipped: this machine has no GL adapter: {}", text(&out));
        return;
    }
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    assert!(
        text(&out).contains("cannot render to Rgba32Float, the f32 format of an .exr"),
        "{}",
        text(&out)
    );
    assert!(!exr.exists());
}

/// The comparison runs in process: no cargo is run, so a cargo that fails, or none on PATH,
/// changes nothing.
#[test]
fn the_comparison_needs_no_cargo() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("c.png");
    let args = [
        "render",
        "--backend",
        "all",
        "--width",
        "16",
        "--height",
        "16",
        "--format",
        "json",
        "--out",
        png.to_str().unwrap(),
    ];
    for env in [
        &[("CARGO", Some("/bin/false"))][..],
        &[("CARGO", None), ("PATH", Some("/usr/bin:/bin"))],
    ] {
        let out = xtask_with_env(env, &args);
        let lines = json_lines(&out);
        if lines.iter().any(|v| v["kind"] == "skipped") && !ci() {
            eprintln!("skipped: this machine lacks a backend: {}", text(&out));
            return;
        }
        assert_eq!(out.status.code(), Some(0), "{env:?}: {}", text(&out));
        let kinds: Vec<&str> = lines.iter().map(|v| v["kind"].as_str().unwrap()).collect();
        assert_eq!(kinds, ["render", "render", "comparison"], "{}", text(&out));
    }
}

/// `--adapter` matching no adapter of either backend says so, per backend,
/// rather than that the machine has no adapter.
#[test]
fn all_with_an_adapter_name_that_matches_none_says_so() {
    let out = xtask_with_env(
        &[],
        &[
            "render",
            "--backend",
            "all",
            "--adapter",
            "nosuch",
            "--out",
            "x.png",
        ],
    );
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    let t = text(&out);
    if !ci() && t.matches("no adapter matches --adapter `nosuch`").count() < 2 {
        eprintln!("skipped: this machine lacks a backend: {t}");
        return;
    }
    assert!(
        t.contains("--backend all: no backend has an adapter whose name matches `nosuch`")
            && t.contains("vulkan: ")
            && t.contains("; gl: "),
        "{t}"
    );
    assert!(!t.contains("on this machine"), "{t}");
}
