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
        "--sequence-length",
        "4",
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
            "compile_ms",
            "first_frame_ms",
            "to_first_frame_ms",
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
        // The time to a first frame is its three parts, each measured.
        let part = |k: &str| row[k].as_f64().unwrap();
        let sum = part("compile_ms") + part("pipeline_ms") + part("first_frame_ms");
        assert!((part("to_first_frame_ms") - sum).abs() < 1e-9, "{row}");
        assert!(part("first_frame_ms") > 0.0, "{row}");
        if row["shader"].is_string() {
            assert!(
                part("compile_ms") > 0.0 && part("pipeline_ms") > 0.0,
                "{row}"
            );
        }
    }
    // The per-pixel tiers are also drawn by the uber-shader and the override-specialized
    // shader, to the same image.
    for tier in ["fragment", "msaa4"] {
        let of = |shader: &str| {
            rows.iter()
                .find(|r| r["tier"] == tier && r["shader"] == shader)
                .unwrap_or_else(|| panic!("no {shader} {tier} row"))
        };
        let s = of("specialized");
        for u in [of("uber"), of("override")] {
            assert_eq!(s["image_mean_abs_lsb"], u["image_mean_abs_lsb"], "{s}\n{u}");
        }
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
    sequence_rows(&report, out.path(), &md);
    html_page(rows, out.path());
}

/// tradeoff.html shows every file it names, each variant's image beside its difference from
/// the reference, and needs no script.
fn html_page(rows: &[serde_json::Value], out: &std::path::Path) {
    let html = std::fs::read_to_string(out.join("tradeoff.html")).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>"), "{html}");
    assert!(!html.contains("<script"), "{html}");
    let sources: Vec<&str> = html
        .split("src=\"")
        .skip(1)
        .filter_map(|rest| rest.split('"').next())
        .collect();
    for src in &sources {
        assert!(
            out.join(src).is_file(),
            "tradeoff.html shows {src}, not written"
        );
    }
    for file in ["practica2-chart.svg", "practica2-sequence.svg"] {
        assert!(sources.contains(&file), "{file} not on the page");
    }
    for row in rows.iter().filter(|r| r["shader"].is_string()) {
        let image = row["image"].as_str().unwrap();
        let difference = row["difference_image"].as_str().unwrap();
        assert_eq!(difference, image.replace(".png", "-difference.png"));
        assert!(
            sources.contains(&image) && sources.contains(&difference),
            "{row}"
        );
    }
}

/// The sequence study of a run on practica2 alone, 4 configurations: each strategy drawn the
/// first time and again, with the parts that add up to each total, where they cross, a chart.
fn sequence_rows(report: &serde_json::Value, out: &std::path::Path, md: &str) {
    let rows = report["sequence"].as_array().unwrap();
    let drawn: Vec<(bool, &str)> = rows
        .iter()
        .map(|r| {
            (
                r["repeat"].as_bool().unwrap(),
                r["shader"].as_str().unwrap(),
            )
        })
        .collect();
    let strategies = ["specialized", "override", "uber"];
    let expected: Vec<(bool, &str)> = [false, true]
        .into_iter()
        .flat_map(|repeat| strategies.map(|s| (repeat, s)))
        .collect();
    assert_eq!(drawn, expected);
    for r in rows {
        assert_eq!(r["configurations"], 4, "{r}");
        let part = |k: &str| r[k].as_f64().unwrap();
        let pipelines = if r["shader"] == "uber" { 1 } else { 4 };
        assert_eq!(r["pipelines"], pipelines, "{r}");
        let totals = r["totals"].as_array().unwrap();
        let frames: Vec<u64> = totals
            .iter()
            .map(|t| t["frames"].as_u64().unwrap())
            .collect();
        assert_eq!(frames, [1, 10, 100, 1000]);
        let at_one = part("compile_ms") + part("pipeline_ms") + part("first_frames_ms");
        assert!(
            (totals[0]["ms"].as_f64().unwrap() - at_one).abs() < 1e-6,
            "{r}"
        );
        let at_ten = at_one + 9.0 * part("warm_frames_ms");
        assert!(
            (totals[1]["ms"].as_f64().unwrap() - at_ten).abs() < 1e-6,
            "{r}"
        );
    }
    // Each pair of strategies, each pass: where they cross, or which is faster throughout.
    assert_eq!(report["crossovers"].as_array().unwrap().len(), 6);
    assert!(md.contains("## The sequence study"), "{md}");
    for file in ["practica2-sequence.png", "practica2-sequence.svg"] {
        assert!(out.join(file).is_file(), "{file} not written");
    }
}

/// A scene beyond the uber-shader's maxima has no sequence study, and the report says why.
#[test]
fn a_scene_the_uber_shader_cannot_draw_is_left_out_of_the_sequence_saying_so() {
    let dir = tempfile::tempdir().unwrap();
    let mut text = String::from(
        "[image]\nwidth = 32\nheight = 24\n[[mesh]]\nshape = \"cube\"\ntranslate = [0, 0, -5]\n\
         [mesh.material]\nkd = [1, 1, 1]\n",
    );
    for _ in 0..17 {
        text.push_str(
            "[[directional_light]]\ndirection = [0, 0, -1]\nintensity = [0.01, 0.01, 0.01]\n",
        );
    }
    let scene = dir.path().join("many.toml");
    std::fs::write(&scene, text).unwrap();
    let out = dir.path().join("out");
    let o = tradeoff(&[
        "--scene",
        scene.to_str().unwrap(),
        "--tiers",
        "vertex",
        "--frames",
        "1",
        "--no-scaling",
        "--sequence-length",
        "1",
        "--format",
        "json",
        "--out",
        out.to_str().unwrap(),
    ]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let report: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(report["sequence"], serde_json::json!([]));
    assert_eq!(report["sequence_skipped"], serde_json::json!(["many"]));
    let md = std::fs::read_to_string(out.join("tradeoff.md")).unwrap();
    assert!(md.contains("many: no sequence study"), "{md}");
}

#[test]
fn bad_arguments_are_usage_errors() {
    for args in [
        &["--tiers", "phong"][..],
        &["--size", "640"],
        &["--frames", "0"],
        &["--bogus"],
        &["--sequence-length", "0"],
        &["--sequence-length", "65"],
        &["--no-sequence", "--sequence-length", "4"],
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
    // Two scenes of one name would mix their rows, fronts, crossovers and files: refused
    // before anything is measured.
    let scene = root().join("scenes/practica2.toml");
    let copy = tempfile::tempdir().unwrap();
    std::fs::copy(&scene, copy.path().join("practica2.toml")).unwrap();
    let other = copy.path().join("practica2.toml");
    let out = copy.path().join("out");
    for second in [&scene, &other] {
        let o = tradeoff(&[
            "--scene",
            scene.to_str().unwrap(),
            "--scene",
            second.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{stderr}");
        assert!(stderr.contains("both are named `practica2`"), "{stderr}");
        assert!(!out.join("tradeoff.json").exists());
    }
}
