//! Reviewed snapshots of what naga emits: WGSL, a SPIR-V disassembly and GLSL for the
//! permutations a project selects (`[snapshots]` of its luz.toml; all of them are still
//! validated). The files are insta `.snap` files: `cargo insta review` reviews them, and
//! `luz snapshot` writes, checks and accepts them without insta.
//!
//! luz's own selection is in its luz.toml: every light kind alone, fog alone, nothing, the
//! default scene's permutation, the largest of the default matrix, the vertex shader, the
//! Gouraud pair, the probe, the uber-shader and the approximations.

use std::path::Path;

use crate::check::{Planned, plan_project};
use crate::code::Code;
use crate::diagnostic::{Diagnostic, Location};
use crate::entry::{Entry, entries};
use crate::permutation::Permutation;
use crate::pipeline::{Compiled, Output};
use crate::project::Project;
use crate::source::{ShaderSet, Stage};
use crate::target::{Target, Targets};

/// One snapshot: its name (the file is `<name>.snap`) and its contents.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SnapshotCase {
    pub name: String,
    pub contents: String,
}

/// The permutations of `set` that `project` snapshots, as its rules span them (whatever
/// matrix a run checks), each validated for `targets`. None without `[snapshots]`.
pub fn planned(
    set: &ShaderSet,
    project: &Project,
    targets: Targets,
) -> Result<Vec<Planned>, String> {
    let Some(snapshots) = &project.snapshots else {
        return Ok(Vec::new());
    };
    let mut planned = plan_project(&entries(set), project, &[])?;
    planned.retain(|p| snapshots.selects(&p.permutation.shader, &p.permutation.name));
    for p in &mut planned {
        p.targets = targets;
        p.permutation = p.permutation.clone().with_user_defines(&project.defines)?;
    }
    Ok(planned)
}

/// The file stem shared by a permutation's snapshots: `phong_frag@p1-d0-s0-nofog`.
fn base_name(shader: &str, permutation: &str) -> String {
    format!("{}@{permutation}", shader.replace(['/', '.'], "_"))
}

/// The names of every snapshot `planned` calls for (what a snapshot file must be to be
/// referenced): each target it is validated for, as its file's `#pragma luz targets` narrows
/// them.
pub fn expected_names(set: &ShaderSet, planned: &[Planned]) -> Vec<String> {
    planned
        .iter()
        .flat_map(|p| {
            let shader = &p.permutation.shader;
            let base = base_name(shader, &p.permutation.name);
            let stage = set.stage_of(shader).unwrap_or(Stage::Fragment);
            let targets = Entry::read(set, shader, stage)
                .read
                .and_then(|r| r.file_targets)
                .unwrap_or_default()
                .intersection(p.targets);
            targets
                .iter()
                .map(move |t| format!("{base}.{}", t.snapshot_extension()))
        })
        .collect()
}

/// The snapshot cases among `compiled`: those whose permutation `selected` says, each
/// target's output, sorted by name.
pub fn cases<'a>(
    compiled: impl IntoIterator<Item = &'a Compiled>,
    selected: impl Fn(&Permutation) -> bool,
) -> Vec<SnapshotCase> {
    let mut out = Vec::new();
    for c in compiled {
        let p = &c.permutation;
        if !selected(p) {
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

/// What a snapshot diagnostic says to do.
pub const HINT: &str = "write the new ones with `luz snapshot`, then review them with `cargo insta review` or take them with `luz snapshot --accept`";

/// Compares `cases` with the snapshot files in `dir`: a missing or different snapshot is an
/// error, and so is a file of `dir` that is none of the `expected` names. Returns the
/// diagnostics and how many snapshots matched.
pub fn check(dir: &Path, cases: &[SnapshotCase], expected: &[String]) -> (Vec<Diagnostic>, usize) {
    let hint = HINT;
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
                        format!("{} is an unreviewed snapshot: accept it with `luz snapshot --accept` or `cargo insta review`, or delete it", dir.join(&name).display())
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
        let (diagnostics, matched) = check(dir.path(), &[case], &[]);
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
