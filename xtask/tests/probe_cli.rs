//! `cargo xtask probe` as a user (and CI) runs it: every function of `lighting.glsl` in both
//! stages, at the default sample count, within its bound, finite and in range.

use crate::common;

use crate::common::json_lines;

use std::collections::BTreeSet;

use luz_render::probe::functions::{ProbeFunction, ProbeStage};

#[test]
fn every_function_in_both_stages_stays_within_its_bound() {
    let out = common::xtask(&["probe", "--format", "json"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    let lines = json_lines(&out);
    let (summary, cases) = lines.split_last().expect("some output");
    for c in cases {
        assert_eq!(c["kind"], "case", "{c}");
        for field in [
            "case",
            "function",
            "stage",
            "samples",
            "max_ulp",
            "max_abs",
            "bound_ulp",
            "non_finite",
            "out_of_range",
            "worst",
        ] {
            assert!(c.get(field).is_some(), "{field} missing: {c}");
        }
        assert_eq!(c["samples"], 1000, "{c}");
        assert_eq!(c["non_finite"], 0, "{c}");
        assert_eq!(c["out_of_range"], 0, "{c}");
        assert_eq!(c["broken"], 0, "{c}");
        assert!(c["worst"]["input"].is_object(), "{c}");
    }
    let functions: BTreeSet<(String, String)> = cases
        .iter()
        .map(|c| (c["function"].to_string(), c["stage"].to_string()))
        .collect();
    // Every function of the probe's table, a new kind's light term among them.
    for f in ProbeFunction::ALL.map(ProbeFunction::glsl_name) {
        for stage in ProbeStage::ALL.map(ProbeStage::name) {
            assert!(
                functions.contains(&(format!("\"{f}\""), format!("\"{stage}\""))),
                "{f} in {stage} is not probed"
            );
        }
    }
    // The same cases in both stages.
    let per_stage = |s: &str| cases.iter().filter(|c| c["stage"] == s).count();
    assert_eq!(per_stage("compute"), per_stage("fragment"));
    assert_eq!(summary["kind"], "summary", "{summary}");
    assert_eq!(summary["failed_cases"], 0, "{summary}");
    assert!(summary["adapter"].as_str().is_some_and(|a| !a.is_empty()));
    assert_eq!(out.status.code(), Some(0), "stderr: {stderr}");
}

#[test]
fn a_sample_count_of_zero_is_a_usage_error() {
    let out = common::xtask(&["probe", "--samples", "0"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
}
