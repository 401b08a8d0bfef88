//! `cargo xtask render` as a user runs it, on the adapter the machine has (lavapipe in CI).

use crate::common;

use std::path::Path;
use std::process::Output;

use crate::common::{json_lines, xtask};
use serde_json::Value;

fn stdout(out: &Output) -> String {
    String::from_utf8_lossy(&out.stdout).into_owned()
}

#[test]
fn renders_the_default_scene_to_a_png_and_says_where_with_what_and_how_long() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("practica2.png");
    let out = xtask(&["render", "--out", png.to_str().unwrap()]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}{}",
        stdout(&out),
        String::from_utf8_lossy(&out.stderr)
    );
    let text = stdout(&out);
    assert!(text.contains("adapter: "), "{text}");
    assert!(text.contains("time: "), "{text}");
    assert!(text.contains("practica2.png (640×480 PNG"), "{text}");
    let image = luz_io::image::read_png(&png).unwrap();
    assert_eq!(image.dimensions(), (640, 480));
    // The cube is lit in the middle and the background (no fog colour: black) in the corner.
    assert_eq!(image.pixel(0, 0), [0, 0, 0, 255]);
    assert!(image.pixel(320, 240)[0] > 0);
}

#[test]
fn the_reference_renders_the_same_scene_within_one_lsb_in_the_middle() {
    let dir = tempfile::tempdir().unwrap();
    let gpu = dir.path().join("gpu.png");
    let reference = dir.path().join("reference.png");
    let size = ["--width", "160", "--height", "120"];
    let a = xtask(&[&["render", "--out", gpu.to_str().unwrap()][..], &size].concat());
    let b = xtask(
        &[
            &[
                "render",
                "--reference",
                "--out",
                reference.to_str().unwrap(),
            ][..],
            &size,
        ]
        .concat(),
    );
    assert_eq!(a.status.code(), Some(0), "{}", stdout(&a));
    assert_eq!(b.status.code(), Some(0), "{}", stdout(&b));
    assert!(stdout(&b).contains("f64 reference"));
    let a = luz_io::image::read_png(&gpu).unwrap();
    let b = luz_io::image::read_png(&reference).unwrap();
    for (x, y) in [(80, 60), (70, 50), (90, 70)] {
        let (p, q) = (a.pixel(x, y), b.pixel(x, y));
        for c in 0..4 {
            assert!(
                p[c].abs_diff(q[c]) <= 1,
                "pixel ({x}, {y}): GPU {p:?}, reference {q:?}"
            );
        }
    }
}

#[test]
fn a_bad_scene_names_the_field_and_line_exits_1_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("bad.png");
    let out = xtask(&[
        "render",
        "--scene",
        "tests/fixtures/scenes/zero-attenuation.toml",
        "--out",
        png.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    // Drawn as the shader diagnostics are: error[code]: field ..., ┌─ file:line:column, the
    // line; no colour, since stderr is not a terminal here.
    assert!(
        err.contains("error[scene-invalid]: point_light[0].attenuation = [0, 0, 0.2]: k0"),
        "{err}"
    );
    assert!(err.contains("zero-attenuation.toml:16:15\n"), "{err}");
    assert!(err.contains("16 │ attenuation = [0, 0, 0.2]\n"), "{err}");
    assert!(err.contains("point_light[0].attenuation"), "{err}");
    assert!(!err.contains('\x1b'), "{err}");
    assert!(!png.exists());
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        0,
        "no temporary left either"
    );
}

#[test]
fn usage_errors_exit_2_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = xtask(&[
        "render",
        "--out",
        dir.path().join("x.jpg").to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let out = xtask(&["render", "--scene", "tests/fixtures/scenes/missing.toml"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("missing.toml"));
    let out = xtask(&["render", "--out", "/no/such/folder/x.png"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("does not exist"));
    let out = xtask(&["render", "--adapter", "no-such-adapter-anywhere"]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

/// The JSON objects of stdout, one a line (each line must be one).

#[test]
fn json_a_bad_scene_is_one_diagnostic_with_field_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("bad.png");
    let out = xtask(&[
        "render",
        "--format",
        "json",
        "--scene",
        "tests/fixtures/scenes/zero-attenuation.toml",
        "--out",
        png.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    let lines = json_lines(&out);
    assert_eq!(lines.len(), 1, "{}", stdout(&out));
    let d = &lines[0];
    assert_eq!(d["kind"], "diagnostic");
    assert_eq!(d["severity"], "error");
    assert_eq!(d["code"], "scene-invalid");
    assert_eq!(d["field"], "point_light[0].attenuation");
    assert_eq!(d["value"], "[0, 0, 0.2]");
    assert_eq!(
        (d["line"].as_u64(), d["column"].as_u64()),
        (Some(16), Some(15))
    );
    assert_eq!(d["file"], "tests/fixtures/scenes/zero-attenuation.toml");
    assert_eq!(d["source_line"], "attenuation = [0, 0, 0.2]");
    assert!(
        d["message"].as_str().unwrap().contains("k0 must be > 0"),
        "{d}"
    );
    assert_eq!(d["notes"], serde_json::json!([]));
    assert_eq!(d["labels"], serde_json::json!([]));
    // The text is still on stderr, and nothing is written.
    assert!(String::from_utf8_lossy(&out.stderr).contains("error[scene-invalid]"));
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

#[test]
fn json_a_render_is_one_render_object_with_the_path_adapter_and_timings() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("small.png");
    let size = ["--width", "64", "--height", "48"];
    let out = xtask(
        &[
            &["render", "--format", "json", "--out", png.to_str().unwrap()][..],
            &size,
        ]
        .concat(),
    );
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}{}",
        stdout(&out),
        String::from_utf8_lossy(&out.stderr)
    );
    let lines = json_lines(&out);
    assert_eq!(lines.len(), 1, "{}", stdout(&out));
    let r = &lines[0];
    assert_eq!(r["kind"], "render");
    assert_eq!(r["renderer"], "gpu");
    assert!(r["out"].as_str().unwrap().ends_with("small.png"), "{r}");
    assert_eq!(
        (r["width"].as_u64(), r["height"].as_u64()),
        (Some(64), Some(48))
    );
    assert_eq!(r["format"], "PNG");
    assert!(r["bytes"].as_u64().unwrap() > 0, "{r}");
    assert!(!r["adapter"]["name"].as_str().unwrap().is_empty(), "{r}");
    assert!(r["adapter"]["backend"].is_string(), "{r}");
    for part in [
        "adapter", "compile", "pipeline", "upload", "frame", "encode", "write", "total",
    ] {
        assert!(
            r["timings_ms"][part].as_f64().unwrap() >= 0.0,
            "{part}: {r}"
        );
    }
    assert!(r["total_ms"].as_f64().unwrap() > 0.0, "{r}");
    assert_eq!(
        luz_io::image::read_png(&png).unwrap().dimensions(),
        (64, 48)
    );

    let exr = dir.path().join("small.exr");
    let out = xtask(
        &[
            &[
                "render",
                "--reference",
                "--format",
                "json",
                "--out",
                exr.to_str().unwrap(),
            ][..],
            &size,
        ]
        .concat(),
    );
    assert_eq!(out.status.code(), Some(0), "{}", stdout(&out));
    let lines = json_lines(&out);
    assert_eq!(lines.len(), 1, "{}", stdout(&out));
    assert_eq!(lines[0]["renderer"], "reference");
    assert_eq!(lines[0]["format"], "EXR");
    assert!(lines[0]["adapter"].is_null());
    assert!(lines[0]["timings_ms"]["render"].as_f64().unwrap() >= 0.0);
}

#[test]
fn json_errors_without_a_place_are_error_objects_with_their_exit_code() {
    let dir = tempfile::tempdir().unwrap();
    let out = xtask(&[
        "render",
        "--format",
        "json",
        "--out",
        dir.path().join("x.jpg").to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let lines = json_lines(&out);
    assert_eq!(lines.len(), 1, "{}", stdout(&out));
    assert_eq!(lines[0]["kind"], "error");
    assert_eq!(lines[0]["exit_code"], 2);
    assert!(
        lines[0]["message"].as_str().unwrap().contains(".png"),
        "{}",
        lines[0]
    );

    let out = xtask(&[
        "render",
        "--format",
        "json",
        "--adapter",
        "no-such-adapter-anywhere",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let lines = json_lines(&out);
    assert_eq!(lines.len(), 1, "{}", stdout(&out));
    assert_eq!(lines[0]["kind"], "error");
    assert_eq!(lines[0]["exit_code"], 2);

    // A scene that cannot be read names its file, without a line.
    let out = xtask(&[
        "render",
        "--format",
        "json",
        "--scene",
        "tests/fixtures/scenes/missing.toml",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let lines = json_lines(&out);
    assert_eq!(lines[0]["code"], "scene-io");
    assert_eq!(lines[0]["file"], "tests/fixtures/scenes/missing.toml");
    assert!(lines[0]["line"].is_null());
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

/// The bad scenes of `tests/fixtures/scenes/`: (file, code, field, line, column).
const SCENE_FIXTURES: &[(&str, &str, Option<&str>, u64, u64)] = &[
    (
        "zero-attenuation.toml",
        "scene-invalid",
        Some("point_light[0].attenuation"),
        16,
        15,
    ),
    ("long-vector.toml", "scene-format", Some("camera.eye"), 3, 7),
    (
        "long-position.toml",
        "scene-format",
        Some("point_light[0].position"),
        3,
        12,
    ),
    (
        "inline-table.toml",
        "scene-format",
        Some("mesh[0].material.kd"),
        5,
        19,
    ),
    ("dotted-key.toml", "scene-format", Some("camera.up"), 3, 1),
    ("not-utf8.toml", "scene-syntax", None, 2, 5),
    (
        "near-1e-12.toml",
        "scene-invalid",
        Some("camera.near"),
        3,
        8,
    ),
    ("fov-1e-30.toml", "scene-invalid", Some("camera.fov"), 3, 7),
    (
        "scale-1e-45.toml",
        "scene-invalid",
        Some("mesh[0].scale"),
        6,
        9,
    ),
    (
        "far-light-1e20.toml",
        "scene-invalid",
        Some("point_light[0].position"),
        10,
        12,
    ),
    (
        "sphere-4096.toml",
        "scene-invalid",
        Some("mesh[0].segments"),
        6,
        12,
    ),
    (
        "mesh-budget.toml",
        "scene-invalid",
        Some("mesh[1].subdivisions"),
        13,
        16,
    ),
];

#[test]
fn each_bad_scene_fixture_exits_1_at_its_field_line_and_column_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    for &(file, code, field, line, column) in SCENE_FIXTURES {
        let scene = format!("tests/fixtures/scenes/{file}");
        for renderer in [&[][..], &["--reference"][..]] {
            let png = dir.path().join("out.png");
            let args = [
                &["render", "--format", "json", "--scene", &scene][..],
                &["--out", png.to_str().unwrap()][..],
                renderer,
            ]
            .concat();
            let out = xtask(&args);
            assert_eq!(
                out.status.code(),
                Some(1),
                "{file} {renderer:?}: {}",
                String::from_utf8_lossy(&out.stderr)
            );
            let lines = json_lines(&out);
            assert_eq!(lines.len(), 1, "{file}: {}", stdout(&out));
            let d = &lines[0];
            assert_eq!(d["code"], code, "{file}: {d}");
            assert_eq!(d["field"].as_str(), field, "{file}: {d}");
            assert_eq!(d["file"], scene, "{file}");
            assert_eq!(
                (d["line"].as_u64(), d["column"].as_u64()),
                (Some(line), Some(column)),
                "{file}: {d}"
            );
            assert!(!png.exists(), "{file}: an image was written");
        }
    }
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

#[test]
fn a_scene_at_the_mesh_budget_renders() {
    // mesh-budget.toml without the plane that crosses the budget: a sphere of exactly 2^22
    // triangles, the most a scene may hold (docs/scenes.md, "Mesh budget"). On the GPU path,
    // whose buffers the budget is derived from (the reference takes 8 s and 0.6 GB on it).
    let fixture = common::root().join("tests/fixtures/scenes/mesh-budget.toml");
    let text = std::fs::read_to_string(fixture).unwrap();
    let plane = "[[mesh]]\nshape = \"plane\"\nsubdivisions = 1\ntranslate = [0, -2, -6]\n\
                 [mesh.material]\nkd = [0.5, 0.5, 0.5]\n\n";
    assert!(text.contains(plane), "{text}");
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("at-budget.toml");
    std::fs::write(&scene, text.replace(plane, "")).unwrap();
    let png = dir.path().join("at-budget.png");
    let out = xtask(&[
        "render",
        "--scene",
        scene.to_str().unwrap(),
        "--width",
        "32",
        "--height",
        "24",
        "--out",
        png.to_str().unwrap(),
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}{}",
        stdout(&out),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(png.exists());
}

#[test]
fn the_reference_refuses_what_no_device_holds_at_once_and_names_the_option_or_field() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("huge.png");
    let png = png.to_str().unwrap();
    // Sizes on the command line: the overflow that panicked, the allocation that aborted.
    for (w, h) in [("4294967295", "4294967295"), ("100000", "100000")] {
        let out = xtask(&[
            "render",
            "--reference",
            "--width",
            w,
            "--height",
            h,
            "--out",
            png,
        ]);
        assert_eq!(out.status.code(), Some(1), "{w}×{h}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(&format!("--width {w}: ")), "{err}");
        assert!(err.contains("at most 8192 pixels"), "{err}");
    }
    // The same sizes in the file, and 200,000 point lights: refused at their line.
    let scene = dir.path().join("big.toml");
    std::fs::write(&scene, "[image]\nwidth = 64\nheight = 100000\n").unwrap();
    let out = xtask(&[
        "render",
        "--reference",
        "--format",
        "json",
        "--scene",
        scene.to_str().unwrap(),
        "--out",
        png,
    ]);
    assert_eq!(out.status.code(), Some(1));
    let d = &json_lines(&out)[0];
    assert_eq!(
        (d["code"].as_str(), d["field"].as_str()),
        (Some("scene-limit"), Some("image.height"))
    );
    assert_eq!(d["line"], 3);
    let lights = "[[point_light]]\nposition = [0, 0, 1]\n".repeat(200_000);
    std::fs::write(&scene, format!("ambient = [0.1, 0.1, 0.1]\n{lights}")).unwrap();
    let started = std::time::Instant::now();
    let out = xtask(&[
        "render",
        "--reference",
        "--format",
        "json",
        "--scene",
        scene.to_str().unwrap(),
        "--out",
        png,
    ]);
    assert_eq!(
        out.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let d = &json_lines(&out)[0];
    assert_eq!(
        (d["code"].as_str(), d["field"].as_str()),
        (Some("scene-limit"), Some("point_light"))
    );
    assert_eq!(d["line"], 2);
    assert!(
        d["message"]
            .as_str()
            .unwrap()
            .contains("200000 point lights"),
        "{d}"
    );
    eprintln!("200,000 point lights refused in {:?}", started.elapsed());
    assert!(!Path::new(png).exists());
    // What the GPU path accepts, the reference renders: the same bound, 8192.
    let out = xtask(&[
        "render",
        "--reference",
        "--width",
        "8193",
        "--height",
        "8",
        "--out",
        png,
    ]);
    assert_eq!(out.status.code(), Some(1));
}

#[test]
fn the_output_may_not_be_the_scene_file_by_any_name() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("scene.png");
    let text = std::fs::read_to_string(common::root().join("scenes/practica2.toml")).unwrap();
    std::fs::write(&scene, &text).unwrap();
    let link = dir.path().join("link.png");
    std::os::unix::fs::symlink(&scene, &link).unwrap();
    let hard = dir.path().join("hard.png");
    std::fs::hard_link(&scene, &hard).unwrap();
    let dotted = dir.path().join(".").join("scene.png");
    for renderer in [&[][..], &["--reference"][..]] {
        for out_path in [&scene, &link, &hard, &dotted] {
            for format in ["human", "json"] {
                let args = [
                    &[
                        "render",
                        "--format",
                        format,
                        "--scene",
                        scene.to_str().unwrap(),
                    ][..],
                    &["--out", out_path.to_str().unwrap()][..],
                    renderer,
                ]
                .concat();
                let out = xtask(&args);
                assert_eq!(out.status.code(), Some(2), "{out_path:?} {renderer:?}");
                let err = String::from_utf8_lossy(&out.stderr);
                assert!(err.contains("that is the scene file"), "{err}");
                if format == "json" {
                    assert_eq!(json_lines(&out)[0]["kind"], "error");
                }
                assert_eq!(
                    std::fs::read_to_string(&scene).unwrap(),
                    text,
                    "the scene was overwritten"
                );
            }
        }
    }
}

/// Command lines clap refuses, for a subcommand: (arguments after the subcommand, a part of
/// clap's message).
const REFUSED: &[(&str, &[&str], &str)] = &[
    ("render", &["--scene"], "a value is required"),
    ("render", &["--out"], "a value is required"),
    (
        "render",
        &["--scene", "a.toml", "--scene", "b.toml"],
        "cannot be used multiple times",
    ),
    (
        "render",
        &["--reference", "--reference"],
        "cannot be used multiple times",
    ),
    ("render", &["--width", "wide"], "invalid value"),
    ("render", &["--width", "0"], "invalid value"),
    ("render", &["--width", "-5"], "unexpected argument"),
    ("render", &["--height", "4294967296"], "invalid value"),
    ("render", &["--supersample", "4"], "--reference"),
    (
        "render",
        &["--reference", "--supersample", "99"],
        "invalid value",
    ),
    (
        "render",
        &["--reference", "--adapter", "llvmpipe"],
        "cannot be used with",
    ),
    ("render", &["--format", "xml"], "invalid value"),
    ("render", &["--bogus"], "unexpected argument"),
    ("render", &["scene.toml"], "unexpected argument"),
    ("validate", &["--shaders"], "a value is required"),
    (
        "validate",
        &["--max-lights", "1", "--max-lights", "2"],
        "cannot be used multiple times",
    ),
    ("validate", &["--max-lights", "many"], "invalid value"),
    ("validate", &["--max-lights", "-1"], "unexpected argument"),
    ("validate", &["--external", "sometimes"], "invalid value"),
    (
        "validate",
        &["--list", "--list"],
        "cannot be used multiple times",
    ),
    ("validate", &["--bogus"], "unexpected argument"),
    ("ci", &["--bogus"], "unexpected argument"),
];

#[test]
fn refused_command_lines_exit_2_with_the_usage_in_either_format() {
    for &(command, args, says) in REFUSED {
        for json in [false, true] {
            let mut line = vec![command];
            if json && !args.contains(&"--format") {
                line.extend(["--format", "json"]);
            }
            line.extend(args);
            let out = xtask(&line);
            let err = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(2), "{line:?}: {err}");
            assert!(err.contains(says), "{line:?}: {err}");
            assert!(
                err.contains(&format!("Usage: cargo xtask {command}")),
                "{line:?}: {err}"
            );
            if json && !args.contains(&"--format") {
                let lines = json_lines(&out);
                assert_eq!(lines.len(), 1, "{line:?}: {}", stdout(&out));
                assert_eq!(lines[0]["kind"], "error", "{line:?}");
                assert_eq!(lines[0]["exit_code"], 2, "{line:?}");
                let message = lines[0]["message"].as_str().unwrap();
                assert!(
                    message.contains(says) && message.contains("Usage:"),
                    "{message}"
                );
            } else {
                assert_eq!(stdout(&out), "", "{line:?}");
            }
        }
    }
    // validate's SARIF gets a log whose invocation failed, with the usage.
    let out = xtask(&["validate", "--format=sarif", "--max-lights", "many"]);
    assert_eq!(out.status.code(), Some(2));
    let log: Value = serde_json::from_str(stdout(&out).trim()).unwrap();
    let invocation = &log["runs"][0]["invocations"][0];
    assert_eq!(invocation["executionSuccessful"], false, "{log}");
    assert!(
        log.to_string().contains("Usage: cargo xtask validate"),
        "{log}"
    );
    // No subcommand, or an unknown one.
    for line in [&[][..], &["paint"][..]] {
        let out = xtask(line);
        assert_eq!(out.status.code(), Some(2), "{line:?}");
        assert!(String::from_utf8_lossy(&out.stderr).contains("Usage: cargo xtask"));
    }
    // --help is not an error.
    let out = xtask(&["render", "--help"]);
    assert_eq!(out.status.code(), Some(0));
    assert!(stdout(&out).contains("--reference"));
}
