//! SARIF 2.1.0, for code-scanning annotations: a [`Report`] as one run of the tool `luz`, and
//! the log of a run that failed before there was a report. Documented in docs/validate.md.
//!
//! File names become URIs with the `url` crate (percent-encoded, so `my shader#1.frag` stays a
//! file name), relative to `SRCROOT`: the root of the git repository luz ran in, or the folder
//! it ran in outside one. GitHub resolves relative URIs from the repository root.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde_json::json;
use serde_sarif::sarif;
use url::Url;

use crate::code::Code;
use crate::diagnostic::{Diagnostic, Location, Severity};
use crate::paths::lexical;
use crate::report::Report;
use crate::source::ShaderSet;

/// The `uriBaseId` of relative URIs.
pub const SRCROOT: &str = "SRCROOT";

/// How diagnostics' file names become URIs.
#[derive(Clone, Debug)]
pub struct SarifPaths {
    /// The folder `SRCROOT` names (absolute).
    pub srcroot: PathBuf,
    /// The folder that relative file names in diagnostics are relative to (absolute).
    pub files_relative_to: PathBuf,
    /// How the shader folder is shown in diagnostics (`shaders/`, or empty for `.`): a
    /// diagnostic's `shader` joined to it names its entry point's file.
    pub shader_root: String,
}

impl SarifPaths {
    /// `SRCROOT` is [`srcroot`] of `cwd`; relative file names are relative to `files_relative_to`.
    pub fn new(cwd: &Path, files_relative_to: &Path) -> SarifPaths {
        SarifPaths {
            srcroot: srcroot(cwd),
            files_relative_to: lexical(files_relative_to),
            shader_root: String::new(),
        }
    }

    /// The same, for diagnostics of the shaders of `set`.
    pub fn for_set(mut self, set: &ShaderSet) -> SarifPaths {
        self.shader_root = set.display_path("");
        self
    }

    /// For a run in the current folder, whose file names are relative to it.
    pub fn current_dir() -> SarifPaths {
        let cwd = std::env::current_dir().unwrap_or_else(|_| PathBuf::from("/"));
        SarifPaths::new(&cwd, &cwd)
    }

    /// `SRCROOT` as an absolute `file://` URI ending in `/`.
    pub fn srcroot_uri(&self) -> String {
        Url::from_directory_path(&self.srcroot)
            .map(String::from)
            .unwrap_or_else(|()| "file:///".to_string())
    }

    /// A file as a SARIF artifact location: a relative, percent-encoded URI against `SRCROOT`
    /// when the file is under it, an absolute `file://` URI otherwise.
    pub fn artifact_location(&self, file: &str) -> sarif::ArtifactLocation {
        self.artifact_location_of(file, Path::new(file))
    }

    /// [`SarifPaths::artifact_location`] of a location: from the path the operating system
    /// names the file by, when the location has one (a file name that is not UTF-8).
    pub fn location_artifact(&self, l: &Location) -> sarif::ArtifactLocation {
        match &l.os_path {
            Some(path) => self.artifact_location_of(&l.file, path),
            None => self.artifact_location(&l.file),
        }
    }

    fn artifact_location_of(&self, file: &str, os_path: &Path) -> sarif::ArtifactLocation {
        let path = lexical(&self.files_relative_to.join(os_path));
        let file_url = Url::from_file_path(&path).ok();
        // Through a symbolic link the path may name a file under SRCROOT by another way:
        // compare the real paths too.
        let relative = relative_uri(&self.srcroot, &path).or_else(|| {
            let root = std::fs::canonicalize(&self.srcroot).ok()?;
            relative_uri(&root, &std::fs::canonicalize(&path).ok()?)
        });
        match (relative, file_url) {
            (Some(rel), _) if !rel.is_empty() => sarif::ArtifactLocation::builder()
                .uri(rel)
                .uri_base_id(SRCROOT.to_string())
                .build(),
            (_, Some(url)) => sarif::ArtifactLocation::builder()
                .uri(String::from(url))
                .build(),
            // Not representable as a file URI (not absolute after joining): as written.
            _ => sarif::ArtifactLocation::builder()
                .uri(file.to_string())
                .build(),
        }
    }
}

/// `path` as a percent-encoded URI relative to the folder `root`, if it is under it. A first
/// segment with a colon (`a:b.frag`) would read as a scheme: it is written `./a:b.frag`.
fn relative_uri(root: &Path, path: &Path) -> Option<String> {
    path.strip_prefix(root).ok()?;
    let base = Url::from_directory_path(root).ok()?;
    let rel = base.make_relative(&Url::from_file_path(path).ok()?)?;
    let first = rel.split('/').next().unwrap_or("");
    Some(if first.contains(':') {
        format!("./{rel}")
    } else {
        rel
    })
}

/// The root of the git repository that contains `dir` (the nearest folder upwards with a `.git`
/// folder or file), if any.
pub fn repository_root(dir: &Path) -> Option<PathBuf> {
    let dir = lexical(dir);
    dir.ancestors()
        .find(|d| d.join(".git").exists())
        .map(Path::to_path_buf)
}

/// The folder `SRCROOT` names for a run in `cwd`: the repository root, else `cwd` itself.
pub fn srcroot(cwd: &Path) -> PathBuf {
    repository_root(cwd).unwrap_or_else(|| lexical(cwd))
}

/// Where a location's byte range ends, as SARIF's 1-based `endLine` and exclusive `endColumn`
/// (in characters): counted from the start position over the text of the range. A range whose
/// text is not at hand ends one character after its start (or at it, if empty).
pub fn end_position(text: Option<&str>, location: &Location) -> (u32, u32) {
    let range = &location.range;
    let Some(covered) = text.and_then(|t| t.get(range.clone())) else {
        let width = u32::from(!range.is_empty());
        return (location.line, location.column + width);
    };
    match covered.rfind('\n') {
        None => (
            location.line,
            location.column + covered.chars().count() as u32,
        ),
        Some(last) => (
            location.line + covered.matches('\n').count() as u32,
            covered[last + 1..].chars().count() as u32 + 1,
        ),
    }
}

fn message(text: impl Into<String>) -> sarif::Message {
    sarif::Message::builder().text(text.into()).build()
}

fn driver(rules: Vec<sarif::ReportingDescriptor>) -> sarif::Tool {
    sarif::Tool::builder()
        .driver(
            sarif::ToolComponent::builder()
                .name("luz".to_string())
                .version(env!("CARGO_PKG_VERSION").to_string())
                .rules(rules)
                .build(),
        )
        .build()
}

/// The rule of a code: its description, and its help as full description and help.
fn rule(code: Code) -> sarif::ReportingDescriptor {
    let text = |t: &str| sarif::MultiformatMessageString::builder().text(t).build();
    sarif::ReportingDescriptor::builder()
        .id(code.to_string())
        .short_description(text(code.description()))
        .full_description(text(code.help()))
        .help(text(&format!(
            "{} Every code is described in docs/validate.md (\"Codes\").",
            code.help()
        )))
        .default_configuration(
            sarif::ReportingConfiguration::builder()
                .level(json!("error"))
                .build(),
        )
        .build()
}

/// `automationDetails`: the category of the run, so that code scanning keeps luz's alerts
/// apart from another tool's uploaded for the same commit.
fn automation_details() -> sarif::RunAutomationDetails {
    sarif::RunAutomationDetails::builder()
        .id("luz/validate/".to_string())
        .build()
}

fn log(run: sarif::Run) -> String {
    let log = sarif::Sarif::builder()
        .schema(sarif::SCHEMA_URL.to_string())
        .version(json!("2.1.0"))
        .runs(vec![run])
        .build();
    serde_json::to_string_pretty(&log).unwrap_or_default()
}

fn base_ids(paths: &SarifPaths) -> BTreeMap<String, sarif::ArtifactLocation> {
    let base = sarif::ArtifactLocation::builder()
        .uri(paths.srcroot_uri())
        .build();
    [(SRCROOT.to_string(), base)].into_iter().collect()
}

impl Report {
    /// SARIF 2.1.0: one run of the tool `luz`, one rule per diagnostic code, one result per
    /// distinct diagnostic, with its labels as related locations and its notes in the message
    /// (and in `properties.notes`).
    pub fn to_sarif(&self, paths: &SarifPaths) -> String {
        let mut codes: Vec<Code> = self.diagnostics().map(|d| d.code()).collect();
        codes.sort_by_key(|c| c.as_str());
        codes.dedup();
        let rules = codes.iter().map(|&c| rule(c)).collect();
        let results: Vec<sarif::Result> = self
            .distinct()
            .into_iter()
            .map(|(d, count)| self.sarif_result(d, count, paths))
            .collect();
        let invocation = match &self.io_error {
            None => sarif::Invocation::builder()
                .execution_successful(true)
                .build(),
            Some(e) => sarif::Invocation::builder()
                .execution_successful(false)
                .exit_code(i64::from(self.exit_code()))
                .tool_execution_notifications(vec![
                    sarif::Notification::builder()
                        .level(json!("error"))
                        .message(message(e.to_string()))
                        .build(),
                ])
                .build(),
        };
        let run = sarif::Run::builder()
            .tool(driver(rules))
            .automation_details(automation_details())
            .invocations(vec![invocation])
            .column_kind(json!("unicodeCodePoints"))
            .original_uri_base_ids(base_ids(paths))
            .results(results)
            .build();
        log(run)
    }

    fn sarif_location(&self, l: &Location, paths: &SarifPaths) -> sarif::Location {
        let (end_line, end_column) = end_position(self.sources.get(&l.file), l);
        sarif::Location::builder()
            .physical_location(
                sarif::PhysicalLocation::builder()
                    .artifact_location(paths.location_artifact(l))
                    .region(
                        sarif::Region::builder()
                            .start_line(i64::from(l.line))
                            .start_column(i64::from(l.column))
                            .end_line(i64::from(end_line))
                            .end_column(i64::from(end_column))
                            .build(),
                    )
                    .build(),
            )
            .build()
    }

    /// `partialFingerprints`: what tracks a result across commits (GitHub code scanning
    /// matches alerts by it). `luz/v1` hashes the code, the file's URI, the text of the line
    /// (trimmed, so that moving the line keeps it) and the message without its paths, not the
    /// line number nor the folder the run started in.
    fn fingerprints(
        &self,
        d: &Diagnostic,
        l: &Location,
        location: &sarif::Location,
    ) -> BTreeMap<String, String> {
        use sha2::Digest;
        let uri = location
            .physical_location
            .as_ref()
            .and_then(|p| p.artifact_location.as_ref())
            .and_then(|a| a.uri.clone())
            .unwrap_or_default();
        let line = self
            .sources
            .get(&l.file)
            .and_then(|text| text.lines().nth((l.line as usize).saturating_sub(1)))
            .unwrap_or_default()
            .trim();
        // The message without the paths in it: they are shown relative to the current folder.
        let text = d.message.to_string();
        let message: Vec<&str> = text
            .split_whitespace()
            .filter(|w| !w.contains(['/', '\\']))
            .collect();
        let message = message.join(" ");
        let mut hash = sha2::Sha256::new();
        for part in [d.code().as_str(), &uri, line, &message] {
            hash.update(part.as_bytes());
            hash.update([0]);
        }
        let hex: String = hash.finalize()[..16]
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect();
        [("luz/v1".to_string(), hex)].into_iter().collect()
    }

    fn sarif_result(&self, d: &Diagnostic, count: usize, paths: &SarifPaths) -> sarif::Result {
        let mut text = d.message.to_string();
        if let Some(p) = d.permutation_summary() {
            text.push_str(&format!(" ({p}"));
            if count > 1 {
                text.push_str(&format!(", and {} more permutations", count - 1));
            }
            text.push(')');
        }
        for note in &d.notes {
            text.push_str(&format!("\nnote: {note}"));
        }
        let mut result = sarif::Result::builder()
            .rule_id(d.code().to_string())
            .level(match d.severity {
                Severity::Error => sarif::ResultLevel::Error,
                Severity::Warning => sarif::ResultLevel::Warning,
            })
            .message(message(text))
            .build();
        // GitHub takes no result without a location: one that has no place of its own (a
        // spirv-val rejection, an internal error) is shown at the top of its entry point.
        let entry_point = || {
            let shader = d.shader.as_ref()?;
            Some(Location::new(
                format!("{}{shader}", paths.shader_root),
                1,
                1,
                0..0,
            ))
        };
        if let Some(l) = d.location.clone().or_else(entry_point) {
            let location = self.sarif_location(&l, paths);
            result.partial_fingerprints = Some(self.fingerprints(d, &l, &location));
            result.locations = Some(vec![location]);
        }
        if !d.labels.is_empty() {
            result.related_locations = Some(
                d.labels
                    .iter()
                    .enumerate()
                    .map(|(i, (l, m))| {
                        let mut location = self.sarif_location(l, paths);
                        location.id = Some(i as i64);
                        location.message = Some(message(m.clone()));
                        location
                    })
                    .collect(),
            );
        }
        let mut properties = BTreeMap::new();
        if !d.notes.is_empty() {
            let notes: Vec<String> = d.notes.iter().map(ToString::to_string).collect();
            properties.insert("notes".to_string(), json!(notes));
        }
        if let (Some(shader), Some(permutation)) = (&d.shader, &d.permutation) {
            properties.insert("shader".to_string(), json!(shader));
            properties.insert("permutation".to_string(), json!(permutation));
            properties.insert("permutations".to_string(), json!(count));
        }
        if !properties.is_empty() {
            result.properties = Some(
                sarif::PropertyBag::builder()
                    .additional_properties(properties)
                    .build(),
            );
        }
        result
    }
}

/// The SARIF log of a run that failed before there was a report (a usage or I/O error): a run
/// of `luz` with no results, whose invocation was not successful and says why.
pub fn failure_log(failure: &str, exit_code: i32, paths: &SarifPaths) -> String {
    let notification = sarif::Notification::builder()
        .level(json!("error"))
        .message(message(failure))
        .build();
    let invocation = sarif::Invocation::builder()
        .execution_successful(false)
        .exit_code(i64::from(exit_code))
        .tool_execution_notifications(vec![notification])
        .build();
    let run = sarif::Run::builder()
        .tool(driver(Vec::new()))
        .automation_details(automation_details())
        .invocations(vec![invocation])
        .column_kind(json!("unicodeCodePoints"))
        .original_uri_base_ids(base_ids(paths))
        .results(Vec::new())
        .build();
    log(run)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::message::{Message, SnapshotProblem, SpirvOf};

    fn paths(srcroot: &str, relative_to: &str) -> SarifPaths {
        SarifPaths {
            srcroot: PathBuf::from(srcroot),
            files_relative_to: PathBuf::from(relative_to),
            shader_root: String::new(),
        }
    }

    #[test]
    fn a_colon_in_the_first_segment_is_not_a_scheme() {
        let p = paths("/repo", "/repo");
        let uri = p.artifact_location("a:b.frag").uri.unwrap();
        assert_eq!(uri, "./a:b.frag");
        let base = Url::parse("file:///repo/").unwrap();
        assert_eq!(base.join(&uri).unwrap().path(), "/repo/a:b.frag");
        assert_eq!(
            p.artifact_location("dir/a:b.frag").uri.unwrap(),
            "dir/a:b.frag"
        );
    }

    #[test]
    fn a_path_through_a_symbolic_link_is_relative_to_srcroot() {
        let dir = tempfile::tempdir().unwrap();
        let repo = dir.path().join("repo");
        std::fs::create_dir_all(repo.join("inc")).unwrap();
        std::fs::write(repo.join("inc/a.frag"), "").unwrap();
        let link = dir.path().join("link");
        std::os::unix::fs::symlink(&repo, &link).unwrap();
        let p = SarifPaths {
            srcroot: std::fs::canonicalize(&repo).unwrap(),
            files_relative_to: link.join("inc"),
            shader_root: String::new(),
        };
        let loc = p.artifact_location("a.frag");
        assert_eq!(loc.uri.as_deref(), Some("inc/a.frag"));
        assert_eq!(loc.uri_base_id.as_deref(), Some(SRCROOT));
    }

    #[test]
    fn file_names_become_percent_encoded_uris_relative_to_srcroot() {
        let p = paths("/repo", "/repo/sub");
        let a = p.artifact_location("my shader#1.frag");
        assert_eq!(a.uri.as_deref(), Some("sub/my%20shader%231.frag"));
        assert_eq!(a.uri_base_id.as_deref(), Some(SRCROOT));
        let a = p.artifact_location("../ä b.frag");
        assert_eq!(a.uri.as_deref(), Some("%C3%A4%20b.frag"));
        let a = p.artifact_location("100%.frag");
        assert_eq!(a.uri.as_deref(), Some("sub/100%25.frag"));
    }

    #[test]
    fn files_outside_srcroot_are_absolute_file_uris() {
        let p = paths("/repo", "/repo");
        let a = p.artifact_location("/elsewhere/a b.frag");
        assert_eq!(a.uri.as_deref(), Some("file:///elsewhere/a%20b.frag"));
        assert_eq!(a.uri_base_id, None);
        let a = p.artifact_location("../x.frag");
        assert_eq!(a.uri.as_deref(), Some("file:///x.frag"));
    }

    #[test]
    fn srcroot_is_the_repository_root_else_the_folder() {
        let dir = tempfile::tempdir().unwrap();
        let root = dir.path().join("repo");
        std::fs::create_dir_all(root.join("a/b")).unwrap();
        let outside = dir.path().join("plain");
        std::fs::create_dir_all(&outside).unwrap();
        // Outside any repository (a tempdir is not in one): the folder itself.
        if repository_root(&outside).is_none() {
            assert_eq!(srcroot(&outside), outside);
        }
        // A worktree's `.git` is a file: it counts too.
        std::fs::write(root.join(".git"), "gitdir: elsewhere\n").unwrap();
        assert_eq!(srcroot(&root.join("a/b")), root);
        assert_eq!(repository_root(&root.join("a/./b/..")), Some(root.clone()));
        let p = SarifPaths::new(&root.join("a"), &root.join("a"));
        assert_eq!(
            p.artifact_location("b/c.frag").uri.as_deref(),
            Some("a/b/c.frag")
        );
        assert!(p.srcroot_uri().starts_with("file:///") && p.srcroot_uri().ends_with("/repo/"));
    }

    #[test]
    fn regions_end_where_the_byte_range_ends() {
        let text = "line one\n  é x = 1;\nend\n";
        let start = text.find('é').unwrap();
        let at =
            |range: std::ops::Range<usize>, line, column| Location::new("f", line, column, range);
        // `é x` on line 2, from column 3: ends before column 6.
        assert_eq!(
            end_position(Some(text), &at(start..start + 4, 2, 3)),
            (2, 6)
        );
        // Across a newline: ends on line 3.
        let end = text.find("end").unwrap();
        assert_eq!(end_position(Some(text), &at(start..end + 2, 2, 3)), (3, 3));
        // Empty: ends where it starts.
        assert_eq!(end_position(Some(text), &at(start..start, 2, 3)), (2, 3));
        // Without the text, or inside a character: one character wide.
        assert_eq!(end_position(None, &at(start..start + 4, 2, 3)), (2, 4));
        assert_eq!(
            end_position(Some(text), &at(start + 1..start + 2, 2, 4)),
            (2, 5)
        );
        assert_eq!(end_position(None, &at(0..0, 1, 1)), (1, 1));
    }

    #[test]
    fn a_diagnostic_without_a_place_is_shown_at_its_entry_point() {
        let set = ShaderSet::from_files("shaders", [("phong.frag", "#version 450\n")]);
        let mut report = Report::default();
        report.other.push(
            Diagnostic::error(Message::SpirvValRejects {
                vulkan: crate::target::VulkanEnv::Vulkan1_1,
                of: SpirvOf::Naga,
                output: "bad".to_string(),
            })
            .in_permutation("phong.frag", "default", &[]),
        );
        report.other.push(Diagnostic::error(Message::Snapshot(
            SnapshotProblem::Differs {
                case: "x".to_string(),
                path: "x.snap".to_string(),
            },
        )));
        let log: serde_json::Value =
            serde_json::from_str(&report.to_sarif(&paths("/r", "/r").for_set(&set))).unwrap();
        let results = &log["runs"][0]["results"];
        let location = &results[0]["locations"][0]["physicalLocation"];
        assert_eq!(location["artifactLocation"]["uri"], "shaders/phong.frag");
        assert_eq!(location["region"]["startLine"], 1);
        assert_eq!(location["region"]["endColumn"], 1);
        // Nothing to point at: no location.
        assert!(results[1].get("locations").is_none(), "{}", results[1]);
    }

    #[test]
    fn a_failure_log_is_an_unsuccessful_invocation_with_the_message() {
        let log: serde_json::Value =
            serde_json::from_str(&failure_log("cannot read x", 2, &paths("/r", "/r"))).unwrap();
        let run = &log["runs"][0];
        assert_eq!(log["version"], "2.1.0");
        assert_eq!(run["tool"]["driver"]["name"], "luz");
        assert_eq!(run["results"], json!([]));
        let invocation = &run["invocations"][0];
        assert_eq!(invocation["executionSuccessful"], false);
        assert_eq!(invocation["exitCode"], 2);
        let n = &invocation["toolExecutionNotifications"][0];
        assert_eq!(n["level"], "error");
        assert_eq!(n["message"]["text"], "cannot read x");
        assert_eq!(run["originalUriBaseIds"][SRCROOT]["uri"], "file:///r/");
    }
}
