//! The reviewed snapshots of what naga emits: WGSL, a SPIR-V disassembly and GLSL ES for a
//! representative subset of the permutations (all of them are still validated).
//!
//! One list of cases serves both the insta test (`tests/snapshots.rs`, which writes and reviews
//! them) and `cargo xtask validate` (which checks them without insta, and also refuses snapshot
//! files that no case refers to).

use std::path::Path;

use crate::check::{DEFAULT_MAX_LIGHTS, Planned, plan};
use crate::code::Code;
use crate::diagnostic::{Diagnostic, Location};
use crate::entry::Entry;
use crate::pipeline::{Compiled, Output};
use crate::source::{ShaderSet, Stage};
use crate::target::Target;

/// The permutations whose output is snapshotted: every light type alone, fog alone, nothing, the
/// default scene's permutation, the largest of the default matrix, the vertex shader, the
/// Gouraud (vertex tier) pair in the default scene's permutation, the lighting probe with one
/// light of each type, the uber-shader (at its own maxima), and the approximations (culling,
/// Blinn-Phong, half precision: WGSL and SPIR-V only, as its file says) in the default scene's
/// permutation.
pub const SNAPSHOT_PERMUTATIONS: &[(&str, &str)] = &[
    ("gouraud.frag", "default"),
    ("gouraud.vert", "p2-d1-s1-fog"),
    ("phong.vert", "default"),
    ("phong.frag", "p0-d0-s0-nofog"),
    ("phong.frag", "p1-d0-s0-nofog"),
    ("phong.frag", "p0-d1-s0-nofog"),
    ("phong.frag", "p0-d0-s1-nofog"),
    ("phong.frag", "p0-d0-s0-fog"),
    ("phong.frag", "p2-d1-s1-fog"),
    ("phong.frag", "p3-d3-s3-fog"),
    ("phong_blinn.frag", "p2-d1-s1-fog"),
    ("phong_cull.frag", "p2-d1-s1-fog"),
    ("phong_half.frag", "p2-d1-s1-fog"),
    ("probe.comp", "p1-d1-s1-fog"),
    ("uber.frag", "default"),
];

/// Where the snapshot files are, relative to the workspace root.
pub const SNAPSHOT_DIR: &str = "crates/luz-shader/tests/snapshots/output";

/// One snapshot: its name (the file is `<name>.snap`) and its contents.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SnapshotCase {
    pub name: String,
    pub contents: String,
}

/// The snapshotted permutations of `set`, whatever matrix a run checks.
pub fn planned(set: &ShaderSet) -> Vec<Planned> {
    plan(set, DEFAULT_MAX_LIGHTS, &[])
        .into_iter()
        .filter(|p| {
            SNAPSHOT_PERMUTATIONS
                .contains(&(p.permutation.shader.as_str(), p.permutation.name.as_str()))
        })
        .collect()
}

/// The file stem shared by a permutation's snapshots: `phong_frag@p1-d0-s0-nofog`.
fn base_name(shader: &str, permutation: &str) -> String {
    format!("{}@{permutation}", shader.replace(['/', '.'], "_"))
}

/// The names of every snapshot the list calls for (what a snapshot file must be to be
/// referenced): each target of the built-in shader, as its `#pragma luz targets` narrows them.
pub fn expected_names() -> Vec<String> {
    let set = ShaderSet::builtin();
    SNAPSHOT_PERMUTATIONS
        .iter()
        .flat_map(|(shader, name)| {
            let base = base_name(shader, name);
            let stage = Stage::from_path(shader).unwrap_or(Stage::Fragment);
            let targets = Entry::read(&set, shader, stage)
                .read
                .and_then(|r| r.file_targets)
                .unwrap_or_default();
            targets
                .iter()
                .map(move |t| format!("{base}.{}", t.snapshot_extension()))
        })
        .collect()
}

/// The snapshot cases among `compiled` (permutations not in [`SNAPSHOT_PERMUTATIONS`] are
/// skipped).
pub fn cases<'a>(compiled: impl IntoIterator<Item = &'a Compiled>) -> Vec<SnapshotCase> {
    let mut out = Vec::new();
    for c in compiled {
        let p = &c.permutation;
        if !SNAPSHOT_PERMUTATIONS.contains(&(p.shader.as_str(), p.name.as_str())) {
            continue;
        }
        let base = base_name(&p.shader, &p.name);
        for target in Target::ALL {
            let contents = match c.output(target) {
                Some(Output::Text(text)) => text.to_string(),
                Some(Output::Words(words)) => disassemble(words),
                None => continue,
            };
            out.push(SnapshotCase {
                name: format!("{base}.{}", target.snapshot_extension()),
                contents,
            });
        }
    }
    out.sort_by(|a, b| a.name.cmp(&b.name));
    out
}

/// A readable disassembly of a SPIR-V module (rspirv's).
pub fn disassemble(words: &[u32]) -> String {
    use rspirv::binary::Disassemble;
    match rspirv::dr::load_words(words) {
        Ok(module) => module.disassemble(),
        Err(e) => format!("; rspirv cannot load this module: {e}"),
    }
}

/// The contents of an insta snapshot file (after its `---` metadata block), normalized as insta
/// compares them: trailing whitespace trimmed, CRLF as LF.
pub fn read_snapshot_file(text: &str) -> String {
    let mut lines = text.split_inclusive('\n');
    let mut body_start = 0;
    if lines.next().is_some_and(|l| l.trim_end() == "---") {
        let mut offset = text.find('\n').map_or(text.len(), |i| i + 1);
        for line in lines {
            offset += line.len();
            if line.trim_end() == "---" {
                body_start = offset;
                break;
            }
        }
    }
    text[body_start.min(text.len())..]
        .trim_end()
        .replace("\r\n", "\n")
}

/// Compares `cases` with the snapshot files in `dir`: a missing, different or unreferenced
/// snapshot is an error. Returns the diagnostics and how many snapshots matched.
pub fn check(dir: &Path, cases: &[SnapshotCase]) -> (Vec<Diagnostic>, usize) {
    let hint = "review with `cargo insta review` after `cargo test -p luz-shader --test it snapshots::` (see README)";
    let mut out = Vec::new();
    let mut matched = 0;
    for case in cases {
        let path = dir.join(format!("{}.snap", case.name));
        match std::fs::read_to_string(&path) {
            Ok(text) => {
                if read_snapshot_file(&text) == case.contents.trim_end().replace("\r\n", "\n") {
                    matched += 1;
                } else {
                    out.push(
                        Diagnostic::error(
                            Code::Snapshot,
                            format!(
                                "{} differs from its reviewed snapshot {}",
                                case.name,
                                path.display()
                            ),
                        )
                        .with_note(hint)
                        // At the snapshot file, so that SARIF consumers (code scanning takes no
                        // result without a location) can show it.
                        .at(Location::new(
                            path.display().to_string(),
                            1,
                            1,
                            0..0,
                        )),
                    );
                }
            }
            Err(e) => out.push(
                Diagnostic::error(
                    Code::Snapshot,
                    format!(
                        "no reviewed snapshot for {} ({}: {e})",
                        case.name,
                        path.display()
                    ),
                )
                .with_note(hint)
                // Where the snapshot is to be: SARIF consumers take no result without a
                // location (the differing snapshot is shown at its file too).
                .at(Location::new(path.display().to_string(), 1, 1, 0..0)),
            ),
        }
    }
    let expected = expected_names();
    if let Ok(entries) = std::fs::read_dir(dir) {
        let mut names: Vec<String> = entries
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        for name in names {
            let referenced = name
                .strip_suffix(".snap")
                .is_some_and(|n| expected.iter().any(|e| e == n));
            let pending = name.ends_with(".snap.new") || name.ends_with(".pending-snap");
            if !referenced {
                let file = dir.join(&name).display().to_string();
                out.push(Diagnostic::error(
                    Code::Snapshot,
                    if pending {
                        format!("{} is an unreviewed snapshot: accept or reject it with `cargo insta review`", dir.join(&name).display())
                    } else {
                        format!("{} is not referenced by any snapshotted permutation: delete it", dir.join(&name).display())
                    },
                ).at(Location::new(file, 1, 1, 0..0)));
            }
        }
    }
    (out, matched)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_missing_snapshot_has_a_location_for_sarif() {
        let dir = tempfile::tempdir().unwrap();
        let case = SnapshotCase {
            name: "phong_frag@p0-d0-s0-nofog.wgsl".to_string(),
            contents: "fn main() {}".to_string(),
        };
        let (diagnostics, matched) = check(dir.path(), &[case]);
        assert_eq!(matched, 0);
        let missing = diagnostics
            .iter()
            .find(|d| d.message.starts_with("no reviewed snapshot"))
            .expect("the missing snapshot is reported");
        let location = missing.location.as_ref().expect("a location");
        assert!(
            location
                .file
                .ends_with("phong_frag@p0-d0-s0-nofog.wgsl.snap")
        );
    }

    #[test]
    fn snapshot_bodies_are_read_after_the_metadata() {
        let text = "---\nsource: x.rs\nexpression: y\n---\nline 1\nline 2\n\n";
        assert_eq!(read_snapshot_file(text), "line 1\nline 2");
    }
}
