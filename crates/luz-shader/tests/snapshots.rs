//! Reviewed snapshots of the emitted WGSL and SPIR-V (disassembled) for the representative
//! permutations of `luz_shader::snapshot::SNAPSHOT_PERMUTATIONS`. `cargo xtask validate` checks
//! the same files, and refuses any that no case refers to.

use luz_shader::snapshot::{SNAPSHOT_PERMUTATIONS, cases, expected_names, planned};
use luz_shader::{ExternalTools, ShaderSet, check_one};

#[test]
fn emitted_code_matches_the_reviewed_snapshots() {
    let set = ShaderSet::builtin();
    let outcomes: Vec<_> = planned(&set)
        .iter()
        .map(|p| check_one(&set, p, &ExternalTools::default()))
        .collect();
    assert_eq!(outcomes.len(), SNAPSHOT_PERMUTATIONS.len());
    let compiled: Vec<_> = outcomes
        .iter()
        .map(|o| {
            o.compiled
                .as_ref()
                .expect("snapshotted permutations compile")
        })
        .collect();
    let cases = cases(compiled);
    assert_eq!(cases.iter().map(|c| c.name.clone()).collect::<Vec<_>>(), {
        let mut names = expected_names();
        names.sort();
        names
    });
    insta::with_settings!({
        snapshot_path => "snapshots/output",
        prepend_module_to_snapshot => false,
        omit_expression => true,
    }, {
        for case in &cases {
            insta::assert_snapshot!(case.name.as_str(), case.contents);
        }
    });
}
