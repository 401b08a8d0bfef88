//! `cargo xtask render --tier` and `--approximation` as a user runs them.

use crate::common;

use crate::common::xtask;
use serde_json::Value;

fn render_json(args: &[&str]) -> (Option<i32>, Value) {
    let out = xtask(&[&["render", "--format", "json"], args].concat());
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    let json = serde_json::from_str(text.lines().last().unwrap_or("null"))
        .unwrap_or_else(|e| panic!("{e}: {text}"));
    (out.status.code(), json)
}

#[test]
fn each_tier_renders_and_says_which_it_was() {
    let dir = tempfile::tempdir().unwrap();
    for (tier, renderer) in [
        ("vertex", "gpu"),
        ("fragment", "gpu"),
        ("msaa4", "gpu"),
        ("reference", "reference"),
    ] {
        let png = dir.path().join(format!("{tier}.png"));
        let (code, json) = render_json(&[
            "--tier",
            tier,
            "--width",
            "64",
            "--height",
            "48",
            "--out",
            png.to_str().unwrap(),
        ]);
        assert_eq!(code, Some(0), "{tier}: {json}");
        assert_eq!(json["tier"], tier, "{json}");
        assert_eq!(json["renderer"], renderer, "{json}");
        assert_eq!(luz_io::image::read_png(&png).unwrap().width, 64);
    }
}

#[test]
fn approximations_render_on_per_pixel_tiers_and_are_refused_elsewhere() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("cull.png");
    let small = ["--width", "64", "--height", "48"];
    let (code, json) = render_json(
        &[
            &["--approximation", "cull", "--out", png.to_str().unwrap()][..],
            &small,
        ]
        .concat(),
    );
    assert_eq!(code, Some(0), "{json}");
    assert_eq!(json["approximation"], "cull", "{json}");
    // Half precision: lavapipe has f16 arithmetic; on GL (no SHADER_F16) it is refused.
    let png = dir.path().join("half.png");
    let (code, json) = render_json(
        &[
            &["--approximation", "half", "--out", png.to_str().unwrap()][..],
            &small,
        ]
        .concat(),
    );
    assert_eq!(code, Some(0), "{json}");
    assert_eq!(json["approximation"], "half", "{json}");
    assert!(png.exists());
    for args in [
        &["--approximation", "cull", "--tier", "vertex"][..],
        &["--approximation", "half", "--backend", "gl"],
        &["--approximation", "blinn-phong", "--reference"],
    ] {
        let out = dir.path().join("refused.png");
        let (code, json) = render_json(&[args, &small, &["--out", out.to_str().unwrap()]].concat());
        assert_eq!(code, Some(2), "{args:?}: {json}");
        assert!(!out.exists(), "{args:?} wrote an image");
    }
}

#[test]
fn unknown_tiers_and_approximations_are_usage_errors_that_list_the_choices() {
    for (flag, value, listed) in [
        ("--tier", "phong", "vertex, fragment, msaa4, reference"),
        ("--approximation", "fast", "cull, blinn-phong, half"),
    ] {
        let out = xtask(&["render", flag, value]);
        assert_eq!(out.status.code(), Some(2));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(listed), "{err}");
    }
}

#[test]
fn half_precision_without_glslang_is_a_missing_prerequisite_named_with_its_package() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("half.png");
    // An empty PATH: no glslangValidator (the Vulkan loader finds lavapipe without PATH).
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args([
            "render",
            "--approximation",
            "half",
            "--width",
            "64",
            "--height",
            "48",
        ])
        .arg("--out")
        .arg(&png)
        .current_dir(common::root())
        .env_remove("CI")
        .env("PATH", dir.path())
        .env("LUZ_KHRONOS", "binaries")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("glslang-tools"), "{err}");
    assert!(!png.exists());
}
