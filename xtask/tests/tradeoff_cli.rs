//! `cargo xtask tradeoff` as a user runs it: the JSON object and every file, on a small scene
//! and a few frames.

use crate::common::{root, xtask};

fn tradeoff(args: &[&str]) -> std::process::Output {
    xtask(&[&["tradeoff"], args].concat())
}

#[test]
fn a_run_writes_the_table_the_json_the_charts_and_the_images() {
    let out = tempfile::tempdir().unwrap();
    let scene = root().join("scenes/practica2.toml");
    let o = tradeoff(&[
        "--scene",
        scene.to_str().unwrap(),
        "--size",
        "160x120",
        "--frames",
        "2",
        "--no-scaling",
        "--format",
        "json",
        "--out",
        out.path().to_str().unwrap(),
    ]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let report: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    for key in ["adapter", "backend", "timing", "rows"] {
        assert!(report.get(key).is_some(), "no {key}: {report}");
    }
    let rows = report["rows"].as_array().unwrap();
    let tiers: Vec<&str> = rows.iter().map(|r| r["tier"].as_str().unwrap()).collect();
    for tier in ["vertex", "fragment", "msaa4", "reference"] {
        assert!(tiers.contains(&tier), "no {tier} row: {tiers:?}");
    }
    for row in rows {
        for key in [
            "scene",
            "tier",
            "approximation",
            "shader",
            "width",
            "height",
            "lights",
            "frame_ms",
            "pipeline_ms",
            "mean_abs_lsb",
            "max_abs_lsb",
            "image_mean_abs_lsb",
            "image_max_abs_lsb",
            "psnr_db",
            "flip_mean",
            "flip_max",
            "pareto",
        ] {
            assert!(row.get(key).is_some(), "row without {key}: {row}");
        }
        assert_eq!(
            (row["width"].as_u64(), row["height"].as_u64()),
            (Some(160), Some(120))
        );
        assert!(row["frame_ms"].as_f64().unwrap() > 0.0, "{row}");
    }
    // The per-pixel tiers are also drawn by the uber-shader, to the same image.
    for tier in ["fragment", "msaa4"] {
        let of = |shader: &str| {
            rows.iter()
                .find(|r| r["tier"] == tier && r["shader"] == shader)
                .unwrap_or_else(|| panic!("no {shader} {tier} row"))
        };
        let (s, u) = (of("specialized"), of("uber"));
        assert_eq!(s["image_mean_abs_lsb"], u["image_mean_abs_lsb"], "{s}\n{u}");
    }
    assert!(
        rows.iter().all(|r| r["study"] == "tiers"),
        "--no-scaling ran a study"
    );
    // Something is on the front, and the reference (no error) always is.
    let reference = rows.iter().find(|r| r["tier"] == "reference").unwrap();
    assert_eq!(reference["pareto"], true, "{reference}");
    assert_eq!(reference["image_max_abs_lsb"], 0.0, "{reference}");
    assert!(reference["shader"].is_null(), "{reference}");
    for file in [
        "tradeoff.json",
        "tradeoff.md",
        "practica2-chart.png",
        "practica2-chart.svg",
    ] {
        let p = out.path().join(file);
        assert!(
            p.metadata().is_ok_and(|m| m.len() > 0),
            "{file} not written"
        );
    }
    let md = std::fs::read_to_string(out.path().join("tradeoff.md")).unwrap();
    assert!(md.contains("| practica2 | msaa4 |"), "{md}");
}

#[test]
fn bad_arguments_are_usage_errors() {
    for args in [
        &["--tiers", "phong"][..],
        &["--size", "640"],
        &["--frames", "0"],
        &["--bogus"],
        // The reference is rendered at every size: a huge one is refused before any work.
        &["--size", "100000x100000"],
    ] {
        let o = tradeoff(args);
        assert_eq!(
            o.status.code(),
            Some(2),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
    let o = tradeoff(&["--scene", "/nonexistent/scene.toml", "--out", "/tmp"]);
    assert_eq!(
        o.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(String::from_utf8_lossy(&o.stderr).contains("/nonexistent/scene.toml"));
}
