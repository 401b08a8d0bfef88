//! A report as JSON lines (docs/validate.md documents the fields).

use serde_json::{Value, json};

use crate::diagnostic::{Diagnostic, Severity};
use crate::permutation::Permutation;
use crate::report::Report;
use crate::source::Stage;

impl Report {
    /// JSON lines: one `permutation` object per permutation, one `diagnostic` object per
    /// diagnostic, and a final `summary` object.
    pub fn to_json_lines(&self, with_reflection: bool) -> String {
        let mut out = String::new();
        for o in &self.outcomes {
            let mut v = permutation_json(o.stage, &o.permutation);
            v["valid"] = json!(o.is_valid());
            v["verdict"] = json!(o.verdict());
            v["targets"] = o
                .targets
                .iter()
                .map(|t| (t.name().to_string(), json!(o.verdict_for(t))))
                .collect::<serde_json::Map<String, Value>>()
                .into();
            let errors = o
                .diagnostics
                .iter()
                .filter(|d| d.severity == Severity::Error)
                .count();
            v["errors"] = json!(errors);
            v["warnings"] = json!(o.diagnostics.len() - errors);
            if o.through_fallback {
                v["glslang_fallback"] = json!(true);
            }
            if with_reflection && let Some(c) = &o.compiled {
                v["reflection"] = serde_json::to_value(&c.reflection).unwrap_or(Value::Null);
            }
            out.push_str(&v.to_string());
            out.push('\n');
        }
        for d in self.diagnostics_json() {
            out.push_str(&d.to_string());
            out.push('\n');
        }
        let shaders = self.shader_counts();
        let summary = json!({
            "kind": "summary",
            "shaders": shaders.len(),
            "permutations": self.outcomes.len(),
            "valid": self.outcomes.len() - self.invalid_count(),
            "invalid": self.invalid_count(),
            "not_transpiled": self
                .not_transpiled_counts()
                .into_iter()
                .map(|(t, n)| (t.name().to_string(), json!(n)))
                .collect::<serde_json::Map<String, Value>>(),
            "errors": self.error_count(),
            "external": self.external,
            "external_form": (!self.external.is_empty()).then_some(if self.external_linked { "library" } else { "binaries" }),
            "file_targets": self
                .file_targets
                .iter()
                .map(|(e, t)| (e.clone(), json!(t.names())))
                .collect::<serde_json::Map<String, Value>>(),
            "snapshots": self.snapshots.map(|(c, m)| json!({"checked": c, "matched": m})),
            "tool_cache": self.tool_cache.map(|(hits, runs)| json!({"hits": hits, "runs": runs, "whole_report": false})),
            "exit_code": self.exit_code(),
            "error": self.io_error,
        });
        out.push_str(&summary.to_string());
        out.push('\n');
        out
    }

    /// The `diagnostic` objects of the JSON lines, one per diagnostic (what other commands
    /// print for a shader failure, in the same schema).
    pub fn diagnostics_json(&self) -> Vec<Value> {
        self.diagnostics()
            .map(|d| self.diagnostic_json(d))
            .collect()
    }

    fn diagnostic_json(&self, d: &Diagnostic) -> Value {
        let loc = |l: &crate::diagnostic::Location| {
            json!({
                "file": l.file,
                "line": l.line,
                "column": l.column,
                "source_line": self.sources.source_line(l),
            })
        };
        let mut v = json!({
            "kind": "diagnostic",
            "severity": d.severity,
            "code": d.code(),
            "message": d.message.to_string(),
            "file": Value::Null,
            "line": Value::Null,
            "column": Value::Null,
            "source_line": Value::Null,
            "shader": d.shader,
            "permutation": d.permutation,
            "defines": defines_json(&d.defines),
            "notes": d.notes.iter().map(ToString::to_string).collect::<Vec<_>>(),
            "labels": d.labels.iter().map(|(l, m)| {
                let mut v = loc(l);
                v["message"] = json!(m);
                v
            }).collect::<Vec<_>>(),
        });
        if let Some(l) = &d.location {
            for (k, x) in loc(l).as_object().into_iter().flatten() {
                v[k] = x.clone();
            }
        }
        v
    }
}

/// The `permutation` object of the JSON lines (also what `--list` prints).
pub fn permutation_json(stage: Stage, p: &Permutation) -> Value {
    json!({
        "kind": "permutation",
        "shader": p.shader,
        "stage": stage,
        "permutation": p.name,
        "defines": defines_json(&p.defines),
        "fixed_by_file": defines_json(&p.fixed),
    })
}

fn defines_json(defines: &[(String, String)]) -> Value {
    Value::Object(defines.iter().map(|(k, v)| (k.clone(), json!(v))).collect())
}
