//! `cargo xtask render --tier` and `--approximation` as a user runs them.

mod common;

use common::xtask;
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
        assert_eq!(image::open(&png).unwrap().width(), 64);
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
    for args in [
        &["--approximation", "cull", "--tier", "vertex"][..],
        &["--approximation", "half"],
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
