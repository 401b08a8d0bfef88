//! Hostile scenes, mutated from the repository's own (docs/robustness.md, "Scenes"): every
//! value replaced by each of a list of hostile values, every line deleted or doubled, the file
//! cut at every byte, and bytes flipped (a fixed-seed generator, so a failure reproduces).
//! Whatever the input: no panic, and an accepted scene is one f32 can render (every number
//! finite); a rejected one names its line (and, unless the TOML itself is broken, its field).

use luz_scene::{SceneErrorKind, parse_scene};
use std::path::Path;

/// What a value may be replaced by.
const HOSTILE: &[&str] = &[
    "1e400",
    "-1e400",
    "nan",
    "inf",
    "-inf",
    "0",
    "-1",
    "1e-45",
    "3.5e38",
    "-0.0",
    "18446744073709551616",
    "\"x\"",
    "[]",
    "[1, 2]",
    "[1, 2, 3, 4]",
    "[1, 2, \"junk\"]",
    "[[1, 2, 3]]",
    "{}",
    "{ x = 1 }",
    "true",
    "1979-05-27",
    "[1e400, 0, 0]",
    "[nan, 0, 0]",
    "[0, 0, 0]",
    "[1e-45, 1e-45, 1e-45]",
];

fn scenes() -> Vec<(String, String)> {
    let root = luz_test_support::root();
    ["practica2", "spheres"]
        .iter()
        .map(|n| {
            let text = std::fs::read_to_string(root.join(format!("scenes/{n}.toml"))).unwrap();
            (n.to_string(), text)
        })
        .collect()
}

/// Every mutant of `text`.
fn mutants(text: &str) -> Vec<String> {
    let lines: Vec<&str> = text.lines().collect();
    let mut out = Vec::new();
    for (i, line) in lines.iter().enumerate() {
        let with = |new: &str| {
            let mut l = lines.clone();
            l[i] = new;
            l.join("\n") + "\n"
        };
        if let Some((key, _)) = line.split_once('=') {
            for v in HOSTILE {
                out.push(with(&format!("{key}= {v}")));
            }
        }
        out.push(with(""));
        let mut doubled = lines.clone();
        doubled.insert(i, line);
        out.push(doubled.join("\n"));
    }
    for cut in 0..=text.len() {
        if text.is_char_boundary(cut) {
            out.push(text[..cut].to_string());
        }
    }
    // Byte flips, as text where they stay UTF-8 (load_scene's UTF-8 check is tested apart).
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut next = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        seed
    };
    for _ in 0..2000 {
        let mut bytes = text.as_bytes().to_vec();
        let at = next() as usize % bytes.len();
        bytes[at] = b" =[]{},.\"#\n0123456789-exyz_"[next() as usize % 27];
        if let Ok(s) = String::from_utf8(bytes) {
            out.push(s);
        }
    }
    out
}

#[test]
fn no_mutant_of_the_repositorys_scenes_panics_or_is_accepted_unrenderable_or_unplaced() {
    let mut counts = [0usize; 3];
    for (name, text) in scenes() {
        for (i, m) in mutants(&text).iter().enumerate() {
            let result = std::panic::catch_unwind(|| parse_scene(m, Path::new("m.toml")));
            let result = result.unwrap_or_else(|_| panic!("{name} mutant {i} panicked:\n{m}"));
            match result {
                Ok(scene) => {
                    counts[0] += 1;
                    let c = &scene.camera;
                    let numbers = [c.fov, c.near, c.far, scene.ambient.x];
                    assert!(numbers.iter().all(|x| x.is_finite()), "{name} {i}:\n{m}");
                    for mesh in &scene.meshes {
                        assert!(mesh.scale.min_element() > 0.0, "{name} {i}:\n{m}");
                        assert!(mesh.model_matrix().is_finite(), "{name} {i}:\n{m}");
                    }
                }
                Err(e) => {
                    counts[1] += 1;
                    assert!(e.line >= 1 && e.column >= 1, "{name} {i}: {e}\n{m}");
                    if e.kind != SceneErrorKind::Syntax && !e.field.is_empty() {
                        counts[2] += 1;
                    }
                    assert!(
                        e.kind == SceneErrorKind::Syntax || !e.field.is_empty(),
                        "{name} {i}: no field: {e}\n{m}"
                    );
                }
            }
        }
    }
    eprintln!(
        "{} mutants: {} accepted, {} rejected ({} of them at a named field, the rest TOML \
         syntax errors)",
        counts[0] + counts[1],
        counts[0],
        counts[1],
        counts[2]
    );
    assert!(counts[1] > 1000);
}
