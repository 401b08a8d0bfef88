//! The result of a validation run and its renderings: human text (codespan style) and JSON
//! lines in [`json`], SARIF 2.1.0 in [`sarif`]. The JSON and SARIF fields are documented in
//! docs/validate.md.

use std::collections::{BTreeMap, HashMap};

use crate::check::{Outcome, Verdict};
use crate::code::Code;
use crate::diagnostic::{Diagnostic, Severity, SourceDb};
use crate::entry::{Entry, entries};
use crate::front::FrontEnd;
use crate::message::Message;
use crate::source::ShaderSet;
use crate::target::{Target, Targets};

pub mod json;
pub mod sarif;

/// Every outcome of a run, the diagnostics not tied to one permutation (snapshots), and the
/// texts the diagnostics point into.
#[derive(Debug, Default)]
pub struct Report {
    pub outcomes: Vec<Outcome>,
    pub other: Vec<Diagnostic>,
    pub sources: SourceDb,
    /// The external validators that ran.
    pub external: Vec<&'static str>,
    /// Whether the Khronos tools are the libraries linked in (else the binaries): the
    /// validators that ran, and glslang where it is a way in (with `--external off` too).
    pub external_linked: bool,
    /// Snapshots checked and matched, when they were checked.
    pub snapshots: Option<(usize, usize)>,
    /// An I/O error after the checks (a failed `--emit`): the run's exit code is then 2.
    pub io_error: Option<Box<str>>,
    /// The entry points that glslangValidator compiles for naga (OpenGL GLSL, f16
    /// arithmetic: [`crate::front`]), with their front end.
    pub through_glslang: Vec<(String, &'static dyn FrontEnd)>,
    /// The entry points whose `#pragma luz targets(...)` names their targets, with them: the
    /// targets of the run they leave out were not written or checked for them.
    pub file_targets: Vec<(String, Targets)>,
    /// With the [tool cache](crate::tool::cache) on: the Khronos tool answers it gave, and
    /// the tool runs made.
    pub tool_cache: Option<(usize, usize)>,
}

impl Report {
    /// Checks every `planned` permutation of `set` (in parallel; with Khronos' `tools` as
    /// second opinions when given) and reports them: a library's whole `validate`.
    pub fn validate(
        set: &ShaderSet,
        planned: &[crate::check::Planned],
        tools: &crate::external::ExternalTools,
    ) -> Report {
        let entries = entries(set);
        let outcomes = crate::check::check_all(set, planned, tools, &|| {});
        let mut report = Report::for_entries(set, &entries, outcomes);
        report.other.extend(set.problems().iter().cloned());
        report
    }

    /// The report of `outcomes`, checked from `set`.
    pub fn new(set: &ShaderSet, outcomes: Vec<Outcome>) -> Report {
        Report::for_entries(set, &entries(set), outcomes)
    }

    /// [`Report::new`] for entry points already read: what each says of itself (its glslang
    /// path, its pragma's targets) goes into the summary.
    pub fn for_entries(set: &ShaderSet, entries: &[Entry], outcomes: Vec<Outcome>) -> Report {
        let mut sources = SourceDb::default();
        for outcome in &outcomes {
            sources.extend(outcome.sources.clone());
        }
        let mut report = Report {
            outcomes,
            sources,
            ..Report::default()
        };
        report.add_sources(set);
        for outcome in report.outcomes.iter().filter(|o| o.through_fallback) {
            let shader = &outcome.permutation.shader;
            if !report.through_glslang.iter().any(|(s, _)| s == shader) {
                report
                    .through_glslang
                    .push((shader.clone(), crate::front::FALLBACK));
            }
        }
        for entry in entries {
            let listed = report.through_glslang.iter().any(|(s, _)| *s == entry.path);
            if let Some(front) = entry.glslang_front().filter(|_| !listed) {
                report.through_glslang.push((entry.path.clone(), front));
            }
            if let Some(t) = entry.read.as_ref().and_then(|r| r.file_targets) {
                report.file_targets.push((entry.path.clone(), t));
            }
        }
        report
    }

    /// Makes the files of `set` available to the human rendering.
    pub fn add_sources(&mut self, set: &ShaderSet) {
        let files: Vec<String> = self
            .diagnostics()
            .flat_map(|d| d.location.iter().chain(d.labels.iter().map(|(l, _)| l)))
            .map(|l| l.file.clone())
            .collect();
        for file in files {
            if let Some(text) = set.key_of_shown(&file).and_then(|key| set.text_lossy(&key)) {
                self.sources.insert(file.clone(), text);
            }
        }
    }

    /// Every diagnostic: per permutation, in plan order, then the others.
    pub fn diagnostics(&self) -> impl Iterator<Item = &Diagnostic> {
        self.outcomes
            .iter()
            .flat_map(|o| o.diagnostics.iter())
            .chain(self.other.iter())
    }

    pub fn error_count(&self) -> usize {
        self.diagnostics()
            .filter(|d| d.severity == Severity::Error)
            .count()
    }

    /// How many permutations are valid and were not transpiled to each target, by target.
    pub fn not_transpiled_counts(&self) -> Vec<(Target, usize)> {
        Target::ALL
            .into_iter()
            .map(|t| {
                let n = self
                    .outcomes
                    .iter()
                    .filter(|o| o.targets.contains(t) && o.verdict_for(t) == Verdict::NotTranspiled)
                    .count();
                (t, n)
            })
            .filter(|&(_, n)| n > 0)
            .collect()
    }

    /// `all valid`, or `K invalid, E errors`; then the permutations not transpiled, if any.
    fn verdict_words(&self) -> String {
        let verdict = if self.error_count() == 0 {
            "all valid".to_string()
        } else {
            format!(
                "{} invalid, {}",
                self.invalid_count(),
                plural(self.error_count(), "error")
            )
        };
        match self.not_transpiled_line() {
            Some(line) => format!("{verdict}, {line}"),
            None => verdict,
        }
    }

    /// `; the 5 of stages naga has none of by glslangValidator alone`, when there are any
    /// (spirv-val, when it ran, checked their SPIR-V too).
    fn without_naga_words(&self) -> String {
        let n = self
            .outcomes
            .iter()
            .filter(|o| o.stage.naga().is_none())
            .count();
        if n == 0 {
            return String::new();
        }
        let tools = if self.external.contains(&"spirv-val") {
            format!("{} and spirv-val", self.glslang_name())
        } else {
            self.glslang_name().to_string()
        };
        format!("; the {n} of stages naga has none of by {tools} alone")
    }

    /// The external tools that ran, by the names the summary gives them (`glslang and
    /// spirv-val`).
    fn external_words(&self) -> String {
        let names: Vec<&str> = self
            .external
            .iter()
            .map(|&t| match t {
                "glslangValidator" => self.glslang_name(),
                t => t,
            })
            .collect();
        names.join(" and ")
    }

    /// glslang's name in the summary: its command's when the binaries ran, else the library's.
    fn glslang_name(&self) -> &'static str {
        if self.external_linked {
            "glslang"
        } else {
            "glslangValidator"
        }
    }

    /// `3 valid but not transpiled (3 to WGSL, 1 to GLSL)`, when any is.
    fn not_transpiled_line(&self) -> Option<String> {
        let n = self
            .outcomes
            .iter()
            .filter(|o| o.verdict() == Verdict::NotTranspiled)
            .count();
        if n == 0 {
            return None;
        }
        let per_target: Vec<String> = self
            .not_transpiled_counts()
            .into_iter()
            .map(|(t, n)| format!("{n} to {}", t.language()))
            .collect();
        Some(format!(
            "{n} valid but not transpiled ({})",
            per_target.join(", ")
        ))
    }

    pub fn invalid_count(&self) -> usize {
        self.outcomes.iter().filter(|o| !o.is_valid()).count()
    }

    /// 0 when everything is valid, 1 otherwise, 2 after an I/O error ([`Report::io_error`];
    /// for usage errors before a report, 2 is the caller's).
    pub fn exit_code(&self) -> i32 {
        if self.io_error.is_some() || self.diagnostics().any(|d| d.code() == Code::Tool) {
            2
        } else if self.error_count() == 0 {
            0
        } else {
            1
        }
    }

    /// The diagnostics to show: one per distinct (code, position, message); the same mistake in
    /// a shared file fails many permutations, and is shown once with the count.
    pub(crate) fn distinct(&self) -> Vec<(&Diagnostic, usize)> {
        let mut seen: HashMap<(Code, Option<String>, &Message), usize> = HashMap::new();
        let mut order = Vec::new();
        for d in self.diagnostics() {
            let key = (d.code(), d.position(), &d.message);
            match seen.get(&key) {
                Some(&i) => {
                    let entry: &mut (&Diagnostic, usize) = &mut order[i];
                    entry.1 += 1;
                }
                None => {
                    seen.insert(key, order.len());
                    order.push((d, 1));
                }
            }
        }
        order
    }

    /// The human rendering: each distinct diagnostic with its source line and caret, then a
    /// summary line.
    pub fn to_human(&self) -> String {
        let mut out = String::new();
        for (d, count) in self.distinct() {
            let rendered = self.sources.render(d);
            out.push_str(rendered.trim_end());
            out.push('\n');
            if count > 1 {
                out.push_str(&format!(
                    "  = the same {} in {}\n",
                    if d.severity == Severity::Warning {
                        "warning"
                    } else {
                        "error"
                    },
                    plural(count - 1, "more permutation")
                ));
            }
            out.push('\n');
        }
        out.push_str(&self.summary_line());
        out.push('\n');
        out
    }

    pub fn summary_line(&self) -> String {
        let shaders = self.shader_counts();
        let per_shader: Vec<String> = shaders
            .iter()
            .map(|(s, n)| {
                let mut shown = match self.fixed_of(s) {
                    Some(fixed) => format!("{s} ×{n}, {fixed} fixed by the file"),
                    None => format!("{s} ×{n}"),
                };
                if let Some((_, front)) = self.through_glslang.iter().find(|(e, _)| e == s) {
                    shown.push_str(&format!(", {}", crate::front::describe(*front)));
                }
                if let Some((_, t)) = self.file_targets.iter().find(|(e, _)| e == s) {
                    shown.push_str(&format!(
                        ", for {} only (its #pragma luz targets)",
                        t.names().join(" and ")
                    ));
                }
                shown
            })
            .collect();
        let accepted = self.outcomes.iter().filter(|o| o.accepted).count();
        // OpenGL GLSL and f16 shaders reach naga through glslangValidator, whatever
        // `--external` says.
        let mut paths: Vec<&str> = Vec::new();
        for (_, front) in &self.through_glslang {
            let what = front.what();
            if !paths.contains(&what) {
                paths.push(what);
            }
        }
        let front = if paths.is_empty() {
            "naga".to_string()
        } else {
            format!("naga ({} through glslang first)", paths.join(" and "))
        };
        let external = if self.external.is_empty() {
            if paths.is_empty() {
                "naga only".to_string()
            } else {
                front.clone()
            }
        } else {
            // The tools also give their opinion on what naga rejected (a note on each of its
            // diagnostics), which the count of the accepted ones alone would hide.
            let rejected = self.outcomes.iter().filter(|o| o.second_opinion).count();
            let asked = if rejected == 0 {
                String::new()
            } else {
                format!(", and asked about the {rejected} it rejected")
            };
            let form = if self.external_linked {
                " (linked in)"
            } else {
                ""
            };
            format!(
                "{front}, and by {}{form} on the {accepted} naga accepted{asked}",
                self.external_words()
            )
        };
        let snapshots = match self.snapshots {
            Some((checked, matched)) => format!("; snapshots: {matched} of {checked} match"),
            None => String::new(),
        };
        let verdict = self.verdict_words();
        let without_naga = self.without_naga_words();
        format!(
            "{verdict}: {} of {} ({}) checked by {external}{without_naga}{snapshots}",
            plural(self.outcomes.len(), "permutation"),
            plural(shaders.len(), "shader"),
            per_shader.join(", "),
        )
    }

    /// The light defines a shader's files fix themselves, as `NUM_PLIGHTS=2 FOG=1`.
    fn fixed_of(&self, shader: &str) -> Option<String> {
        let p = &self
            .outcomes
            .iter()
            .find(|o| o.permutation.shader == shader)?
            .permutation;
        if p.fixed.is_empty() {
            return None;
        }
        let fixed: Vec<String> = p.fixed.iter().map(|(k, v)| format!("{k}={v}")).collect();
        Some(fixed.join(" "))
    }

    fn shader_counts(&self) -> BTreeMap<&str, usize> {
        let mut counts = BTreeMap::new();
        for o in &self.outcomes {
            *counts.entry(o.permutation.shader.as_str()).or_insert(0) += 1;
        }
        counts
    }
}

fn plural(n: usize, what: &str) -> String {
    if n == 1 {
        format!("1 {what}")
    } else {
        format!("{n} {what}s")
    }
}
