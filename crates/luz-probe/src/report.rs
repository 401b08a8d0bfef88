//! The report of a run: one JSON object per case and a summary, or a table for a person.

use std::fmt::Write as _;

use serde_json::{Value, json};

use crate::compare::CaseReport;

/// Every case of a run, and what it ran on.
#[derive(Debug)]
pub struct Report {
    /// The adapter's name.
    pub adapter: String,
    pub samples_per_case: u32,
    pub seed: u64,
    pub cases: Vec<CaseReport>,
}

/// A figure for JSON: an infinite one is `null` (no bound).
fn finite_or_null(x: f64) -> Value {
    if x.is_finite() { json!(x) } else { Value::Null }
}

/// A figure for a person: "-" for no bound.
fn figure(x: f64) -> String {
    if !x.is_finite() {
        "-".into()
    } else if x >= 1e6 {
        format!("{x:.2e}")
    } else {
        format!("{x:.1}")
    }
}

impl CaseReport {
    /// The case's `case` object.
    pub fn json(&self) -> Value {
        let worst = self.worst.as_ref().map(|(x, o)| {
            let input: serde_json::Map<String, Value> = x
                .named_args()
                .into_iter()
                .map(|(n, v)| (n, json!(format!("{v:e}"))))
                .collect();
            json!({
                "input": input,
                "gpu": o.gpu.iter().map(|g| format!("{g:e}")).collect::<Vec<_>>(),
                "f64": o.f64,
                "ulp": finite_or_null(o.ulp),
                "bound_ulp": finite_or_null(o.bound_ulp),
                "status": format!("{:?}", o.status).to_lowercase(),
            })
        });
        json!({
            "kind": "case",
            "case": self.case,
            "function": self.function.glsl_name(),
            "stage": self.stage.name(),
            "samples": self.samples,
            "max_ulp": finite_or_null(self.max_ulp),
            "max_abs": finite_or_null(self.max_abs),
            "bound_ulp": finite_or_null(self.bound_ulp),
            "non_finite": self.non_finite,
            "out_of_range": self.out_of_range,
            "broken": self.broken,
            "discontinuities": self.discontinuities,
            "unbounded": self.unbounded,
            "worst": worst,
        })
    }

    /// The case's row of the table.
    fn row(&self) -> String {
        let worst = self.worst.as_ref().map_or(0.0, |(_, o)| o.ulp);
        format!(
            "{:<8} {:<20} {:<42} {:>9} {:>9} {:>9} {:>9.2e} {:>7} {:>4} {:>5} {:>6} {:>5} {:>5}",
            self.stage.name(),
            self.function.glsl_name(),
            self.case,
            figure(self.max_ulp),
            figure(worst),
            figure(self.bound_ulp),
            self.max_abs,
            self.samples,
            self.non_finite,
            self.out_of_range,
            self.broken,
            self.discontinuities,
            self.unbounded,
        )
    }
}

impl Report {
    /// The cases that broke a bound or gave an output not finite or out of range.
    pub fn failed_cases(&self) -> usize {
        self.cases.iter().filter(|r| r.failed()).count()
    }

    /// The `summary` object.
    pub fn summary(&self) -> Value {
        let sum = |f: fn(&CaseReport) -> usize| self.cases.iter().map(f).sum::<usize>();
        json!({
            "kind": "summary",
            "adapter": self.adapter,
            "cases": self.cases.len(),
            "samples_per_case": self.samples_per_case,
            "seed": self.seed,
            "failed_cases": self.failed_cases(),
            "broken": sum(|r| r.broken),
            "non_finite": sum(|r| r.non_finite),
            "out_of_range": sum(|r| r.out_of_range),
            "discontinuities": sum(|r| r.discontinuities),
            "unbounded": sum(|r| r.unbounded),
        })
    }

    /// One `case` object a line, then the summary.
    pub fn json_lines(&self) -> String {
        let mut lines: Vec<String> = self.cases.iter().map(|r| r.json().to_string()).collect();
        lines.push(self.summary().to_string());
        lines.join("\n") + "\n"
    }

    /// A table of the cases, the worst input of each case that failed, and the summary.
    pub fn human(&self) -> String {
        let mut out = String::new();
        let _ = writeln!(
            out,
            "{:<8} {:<20} {:<42} {:>9} {:>9} {:>9} {:>9} {:>7} {:>4} {:>5} {:>6} {:>5} {:>5}",
            "stage",
            "function",
            "case",
            "max_ulp",
            "worst",
            "bound",
            "max_abs",
            "samples",
            "nonf",
            "range",
            "broken",
            "edge",
            "unbnd"
        );
        for r in &self.cases {
            let _ = writeln!(out, "{}", r.row());
        }
        for r in self.cases.iter().filter(|r| r.failed()) {
            let _ = writeln!(
                out,
                "FAILED {} {} [{}]: worst {}",
                r.stage.name(),
                r.function.glsl_name(),
                r.case,
                r.json()["worst"]
            );
        }
        let _ = writeln!(out, "{}", self.summary());
        out
    }
}
