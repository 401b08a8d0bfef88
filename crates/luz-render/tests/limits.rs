//! Scenes the device cannot hold are refused before anything is drawn, with the field and its
//! line, and nothing is written.

use crate::common;

use std::fmt::Write as _;
use std::path::Path;

use luz_render::{RenderError, render_to_file};
use luz_scene::{LightKind, SceneErrorKind};

/// A scene of `width` × `height` with `point`, `directional` and `spot` lights.
fn scene_text(width: u32, height: u32, point: usize, directional: usize, spot: usize) -> String {
    let mut s = format!(
        "ambient = [0.1, 0.1, 0.1]\n[image]\nwidth = {width}\nheight = {height}\n\
         [[mesh]]\nshape = \"cube\"\ntranslate = [0, 0, -5]\n[mesh.material]\nkd = [0.5, 0.5, 0.5]\n"
    );
    for i in 0..point {
        let x = i as f64 * 0.001;
        writeln!(
            s,
            "[[point_light]]\nposition = [{x}, 1, 0]\nintensity = [0.001, 0.001, 0.001]"
        )
        .unwrap();
    }
    for _ in 0..directional {
        writeln!(
            s,
            "[[directional_light]]\ndirection = [0, -1, -1]\nintensity = [0.001, 0.001, 0.001]"
        )
        .unwrap();
    }
    for _ in 0..spot {
        writeln!(s, "[[spot_light]]\nposition = [0, 3, -5]\ndirection = [0, -1, 0]\nhalf_angle = 30\nintensity = [0.001, 0.001, 0.001]").unwrap();
    }
    s
}

/// Renders `text` to a PNG in a fresh folder: the error, and whether the folder stayed empty.
fn refused(text: &str) -> (RenderError, bool) {
    let scene = common::parse(text, "limits.toml");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.png");
    let err = match render_to_file(common::gpu(), &scene, &out) {
        Ok(t) => panic!("the scene was rendered ({t}), not refused"),
        Err(e) => e,
    };
    let empty = std::fs::read_dir(dir.path()).unwrap().next().is_none();
    (err, empty)
}

/// The 1-based line of the `nth` occurrence of `needle`.
fn line_of(text: &str, needle: &str, nth: usize) -> u32 {
    let at = text.match_indices(needle).nth(nth).expect("needle").0;
    text[..at].matches('\n').count() as u32 + 1
}

#[test]
fn more_point_lights_than_the_device_holds_are_refused() {
    let max = common::gpu().scene_limits().max(LightKind::Point);
    let text = scene_text(8, 8, max + 1, 0, 0);
    let (err, empty) = refused(&text);
    assert!(empty, "something was written");
    assert_eq!(err.exit_code(), 1);
    let e = err
        .as_scene_error()
        .unwrap_or_else(|| panic!("not a scene error: {err}"));
    assert_eq!(
        (e.kind, e.field.as_str()),
        (SceneErrorKind::Limit, "point_light")
    );
    assert_eq!(e.line, line_of(&text, "[[point_light]]", 0));
    let message = err.to_string();
    assert!(message.contains(&format!("at most {max}")), "{message}");
    let excess = line_of(&text, "[[point_light]]", max);
    assert!(
        message.contains(&format!(
            "point_light[{max}], the first one too many, is at line {excess}"
        )),
        "{message}"
    );
}

#[test]
fn more_spot_lights_than_the_device_holds_are_refused() {
    let max = common::gpu().scene_limits().max(LightKind::Spot);
    let (err, empty) = refused(&scene_text(8, 8, 0, 0, max + 1));
    assert!(empty, "something was written");
    let e = err
        .as_scene_error()
        .unwrap_or_else(|| panic!("not a scene error: {err}"));
    assert_eq!(
        (e.kind, e.field.as_str()),
        (SceneErrorKind::Limit, "spot_light")
    );
}

#[test]
fn lights_that_fit_one_type_at_a_time_but_not_together_are_refused() {
    let limits = common::gpu().scene_limits();
    let text = scene_text(8, 8, limits.max(LightKind::Point), 0, 1);
    let (err, empty) = refused(&text);
    assert!(empty, "something was written");
    let e = err
        .as_scene_error()
        .unwrap_or_else(|| panic!("not a scene error: {err}"));
    assert_eq!(e.kind, SceneErrorKind::Limit);
    assert!(
        e.field.contains("point_light") && e.field.contains("spot_light"),
        "{}",
        e.field
    );
    assert_eq!(e.line, line_of(&text, "[[point_light]]", 0));
    assert!(err.to_string().contains("uniform"), "{err}");
}

#[test]
fn the_most_lights_the_device_holds_render() {
    let max = common::gpu().scene_limits().max(LightKind::Point);
    let scene = common::parse(&scene_text(4, 4, max, 0, 0), "most.toml");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("most.png");
    render_to_file(common::gpu(), &scene, &out).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(luz_io::image::read_png(&out).unwrap().dimensions(), (4, 4));
}

#[test]
fn an_image_wider_than_the_device_allows_is_refused() {
    let max = common::gpu().scene_limits().max_dimension;
    let text = scene_text(max + 1, 4, 1, 0, 0);
    let (err, empty) = refused(&text);
    assert!(empty, "something was written");
    let e = err
        .as_scene_error()
        .unwrap_or_else(|| panic!("not a scene error: {err}"));
    assert_eq!(
        (e.kind, e.field.as_str()),
        (SceneErrorKind::Limit, "image.width")
    );
    assert_eq!(e.line, line_of(&text, "width =", 0));
    assert_eq!(e.value, (max + 1).to_string());
}

#[test]
fn an_image_taller_than_the_device_allows_is_refused() {
    let max = common::gpu().scene_limits().max_dimension;
    let text = scene_text(4, max + 1, 1, 0, 0);
    let (err, empty) = refused(&text);
    assert!(empty, "something was written");
    let e = err
        .as_scene_error()
        .unwrap_or_else(|| panic!("not a scene error: {err}"));
    assert_eq!(
        (e.kind, e.field.as_str()),
        (SceneErrorKind::Limit, "image.height")
    );
    assert_eq!(e.line, line_of(&text, "height =", 0));
}

#[test]
fn an_unknown_output_extension_is_refused_before_rendering() {
    let scene = common::scene("practica2");
    let dir = tempfile::tempdir().unwrap();
    let err = render_to_file(common::gpu(), &scene, &dir.path().join("out.jpg")).unwrap_err();
    assert!(matches!(err, RenderError::UnsupportedOutput(_)), "{err}");
    assert_eq!(err.exit_code(), 2);
    assert!(std::fs::read_dir(dir.path()).unwrap().next().is_none());
    assert!(!Path::new(&dir.path().join("out.jpg")).exists());
}
