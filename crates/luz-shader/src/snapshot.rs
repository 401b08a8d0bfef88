//! Reviewed snapshots of what naga emits: WGSL, a SPIR-V disassembly and GLSL for the
//! permutations a project selects (`[snapshots]` of its luz.toml; all of them are still
//! validated). The files are insta `.snap` files: `cargo insta review` reviews them, and
//! `luz snapshot` writes, checks and accepts them without insta.
//!
//! luz's own selection is in its luz.toml: every light kind alone, fog alone, nothing, the
//! default scene's permutation, the largest of the default matrix, the vertex shader, the
//! Gouraud pair, the probe, the uber-shader and the approximations.

use std::path::{Path, PathBuf};

use crate::check::Planned;
use crate::diagnostic::{Diagnostic, Location};
use crate::entry::Entry;
use crate::message::{Message, SnapshotProblem};
use crate::permutation::Permutation;
use crate::pipeline::{Compiled, Output};
use crate::project::Project;
use crate::source::{ShaderSet, Stage};
use crate::target::{Target, Targets};

/// One snapshot: its name (the file is `<name>.snap`) and its contents.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SnapshotCase {
    pub name: String,
    /// The shader it is an output of (under the root).
    pub shader: String,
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
    let mut planned = project.plan_for(set, &[], targets)?;
    for select in &snapshots.select {
        let Some(name) = &select.permutation else {
            continue;
        };
        if !planned
            .iter()
            .any(|p| select.selects(&p.permutation.shader, &p.permutation.name))
        {
            return Err(format!(
                "the snapshot selection of line {} of luz.toml names the permutation `{name}` of `{}`, which is not one of its permutations (`luz validate --list` lists them)",
                select.line, select.shader
            ));
        }
    }
    planned.retain(|p| snapshots.selects(&p.permutation.shader, &p.permutation.name));
    Ok(planned)
}

/// A project's snapshots checked, as `validate` checks them: the permutations its
/// `[snapshots]` selects compiled (naga alone) and compared with the files of its snapshot
/// folder. The diagnostics (a permutation that does not compile among them) and how many
/// snapshots matched; none without `[snapshots]`.
pub fn check_project(
    set: &ShaderSet,
    project: &Project,
) -> Result<(Vec<Diagnostic>, usize), String> {
    let Some(snapshots) = &project.snapshots else {
        return Ok((Vec::new(), 0));
    };
    let targets = project.run_targets();
    let planned = planned(set, project, targets)?;
    let outcomes = crate::check::check_all(
        set,
        &planned,
        &crate::external::ExternalTools::default(),
        &|| {},
    );
    let mut failed: Vec<Diagnostic> = outcomes
        .iter()
        .filter(|o| o.compiled.is_none())
        .flat_map(|o| o.diagnostics.iter().cloned())
        .collect();
    let cases = cases(outcomes.iter().filter_map(|o| o.compiled.as_ref()), |_| {
        true
    });
    let (mut diagnostics, matched) = check(&snapshots.dir, &cases, &expected_names(set, &planned));
    failed.append(&mut diagnostics);
    Ok((failed, matched))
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
                .map(move |t| format!("{base}.{}", p.targets.snapshot_extension(t)))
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
                name: format!("{base}.{}", c.targets.snapshot_extension(target)),
                shader: p.shader.clone(),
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

/// How a case stands against its snapshot file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum State {
    /// The file holds the case's contents.
    Matches,
    /// The file holds other contents (its body, as insta compares it).
    Differs { old: String },
    /// There is no file (or it cannot be read: why).
    Missing { why: String },
}

/// A case, its snapshot file, and how it stands.
#[derive(Clone, Debug)]
pub struct Compared<'a> {
    pub case: &'a SnapshotCase,
    pub path: PathBuf,
    pub state: State,
}

/// Each of `cases` against its file `dir/<name>.snap`.
pub fn compare<'a>(dir: &Path, cases: &'a [SnapshotCase]) -> Vec<Compared<'a>> {
    cases
        .iter()
        .map(|case| {
            let path = dir.join(format!("{}.snap", case.name));
            let state = match std::fs::read_to_string(&path) {
                Ok(text) => {
                    let old = read_snapshot_file(&text);
                    if old == normalized_body(&case.contents) {
                        State::Matches
                    } else {
                        State::Differs { old }
                    }
                }
                Err(e) => State::Missing { why: e.to_string() },
            };
            Compared { case, path, state }
        })
        .collect()
}

/// A snapshot's body as insta compares it: trailing white space trimmed, CRLF as LF.
fn normalized_body(text: &str) -> String {
    text.trim_end().replace("\r\n", "\n")
}

impl Stray {
    /// Whether it is the `.snap.new` of one of the `expected` snapshots (a change waiting for
    /// review, not a file nobody refers to).
    pub fn is_pending_for(&self, expected: &[String]) -> bool {
        let name = self
            .path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned());
        name.as_deref()
            .and_then(|n| n.strip_suffix(".snap.new"))
            .is_some_and(|n| expected.iter().any(|e| e == n))
    }
}

/// A file of the snapshot folder that no case refers to.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Stray {
    pub path: PathBuf,
    /// A `.snap.new` or `.pending-snap` (a snapshot never reviewed), not a `.snap`.
    pub pending: bool,
}

/// The snapshot files (`.snap`, `.snap.new`, `.pending-snap`) of `dir` that are none of the
/// `expected` snapshots (`<name>.snap`), in name order.
pub fn strays(dir: &Path, expected: &[String]) -> Vec<Stray> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    // Only files shaped as snapshots: whatever else the folder holds is not luz's to report
    // or remove.
    let mut names: Vec<String> = entries
        .filter_map(|e| e.ok())
        .filter(|e| e.file_type().is_ok_and(|t| t.is_file()))
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| {
            n.ends_with(".snap") || n.ends_with(".snap.new") || n.ends_with(".pending-snap")
        })
        .collect();
    names.sort();
    names
        .into_iter()
        .filter(|name| {
            !name
                .strip_suffix(".snap")
                .is_some_and(|n| expected.iter().any(|e| e == n))
        })
        .map(|name| Stray {
            pending: name.ends_with(".snap.new") || name.ends_with(".pending-snap"),
            path: dir.join(name),
        })
        .collect()
}

/// A snapshot file as insta writes one: a metadata block naming where it comes from, then the
/// contents.
pub fn snap_file(source: &str, case: &SnapshotCase) -> String {
    format!(
        "---\nsource: {source}\n---\n{}\n",
        normalized_body(&case.contents)
    )
}

/// A unified diff of a snapshot's `old` and `new` contents, headed by the file's path.
pub fn unified_diff(path: &Path, old: &str, new: &str) -> String {
    let shown = path.display().to_string();
    similar::TextDiff::from_lines(old, new)
        .unified_diff()
        .context_radius(3)
        .header(&shown, &format!("{shown}.new"))
        .to_string()
}

/// Compares `cases` with the snapshot files in `dir`: a missing or different snapshot is an
/// error, and so is a file of `dir` that is none of the `expected` names. Returns the
/// diagnostics and how many snapshots matched.
pub fn check(dir: &Path, cases: &[SnapshotCase], expected: &[String]) -> (Vec<Diagnostic>, usize) {
    let mut out = Vec::new();
    let mut matched = 0;
    // At the snapshot file, or where it is to be: SARIF consumers (code scanning) take no
    // result without a location.
    // SARIF names the file from its absolute path: the shown one is relative to the current
    // folder, not to the folder SARIF's relative names are resolved from.
    let at = |path: &Path| {
        let mut l = Location::new(path.display().to_string(), 1, 1, 0..0);
        l.os_path = std::path::absolute(path).ok();
        l
    };
    for c in compare(dir, cases) {
        let (case, path) = (c.case.name.clone(), c.path.display().to_string());
        let problem = match &c.state {
            State::Matches => {
                matched += 1;
                continue;
            }
            State::Differs { .. } => SnapshotProblem::Differs { case, path },
            State::Missing { why } => SnapshotProblem::Missing {
                case,
                path,
                why: why.to_string(),
            },
        };
        out.push(
            Diagnostic::error(Message::Snapshot(problem))
                .with_note(HINT)
                .at(at(&c.path)),
        );
    }
    for stray in strays(dir, expected) {
        let path = stray.path.display().to_string();
        let problem = if stray.pending {
            SnapshotProblem::Unreviewed { path }
        } else {
            SnapshotProblem::Unreferenced { path }
        };
        out.push(Diagnostic::error(Message::Snapshot(problem)).at(at(&stray.path)));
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
            shader: "phong.frag".to_string(),
            contents: "fn main() {}".to_string(),
        };
        let (diagnostics, matched) = check(dir.path(), &[case], &[]);
        assert_eq!(matched, 0);
        let missing = diagnostics
            .iter()
            .find(|d| {
                matches!(
                    d.message,
                    Message::Snapshot(SnapshotProblem::Missing { .. })
                )
            })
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
