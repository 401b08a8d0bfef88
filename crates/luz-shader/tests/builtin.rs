//! The repository's shaders: every permutation of the default matrix compiles and validates.

use luz_shader::{DEFAULT_MAX_LIGHTS, ExternalTools, ShaderSet, check_all, plan};

#[test]
fn every_default_permutation_is_valid() {
    let set = ShaderSet::builtin();
    let planned = plan(&set, DEFAULT_MAX_LIGHTS, &[]);
    assert_eq!(
        planned.len(),
        257,
        "128 fragment permutations, the vertex shader, 128 of the lighting probe"
    );
    let outcomes = check_all(&set, &planned, &ExternalTools::default(), &|| {});
    let report = luz_shader::Report::new(&set, outcomes);
    assert_eq!(report.error_count(), 0, "{}", report.to_human());
}
