//! Reviewed snapshots of the emitted WGSL, SPIR-V (disassembled) and GLSL for the permutations
//! luz's own luz.toml selects. `cargo xtask validate` and `luz snapshot --check` check the same
//! files, and refuse any that no case refers to.

use luz_shader::project::Project;
use luz_shader::snapshot::{cases, expected_names, planned};
use luz_shader::{ExternalTools, ShaderSet, Targets, check_one};
use luz_test_support::root;

#[test]
fn emitted_code_matches_the_reviewed_snapshots() {
    let set = ShaderSet::builtin();
    let project = Project::load(&root().join("luz.toml")).unwrap();
    let planned = planned(&set, &project, Targets::default()).unwrap();
    let selected = project.snapshots.as_ref().unwrap().select.len();
    assert_eq!(
        planned.len(),
        selected,
        "each selection names one permutation"
    );
    let outcomes: Vec<_> = planned
        .iter()
        .map(|p| check_one(&set, p, &ExternalTools::default()))
        .collect();
    let compiled: Vec<_> = outcomes
        .iter()
        .map(|o| {
            o.compiled
                .as_ref()
                .expect("snapshotted permutations compile")
        })
        .collect();
    let cases = cases(compiled, |_| true);
    assert_eq!(cases.iter().map(|c| c.name.clone()).collect::<Vec<_>>(), {
        let mut names = expected_names(&set, &planned);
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
