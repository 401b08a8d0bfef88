//! The repository's shaders: every permutation of the default matrix compiles and validates.

use luz_shader::{DEFAULT_MAX_LIGHTS, ExternalTools, ShaderSet, check_all, plan};

#[test]
fn every_default_permutation_is_valid() {
    let set = ShaderSet::builtin();
    let planned = plan(&set, DEFAULT_MAX_LIGHTS, &[]);
    assert_eq!(
        planned.len(),
        643,
        "128 permutations each of phong.frag, its approximations phong_cull.frag and \
         phong_blinn.frag, gouraud.vert (the vertex tier) and the lighting probe; one each of \
         phong.vert and gouraud.frag, which use no light define, and of uber.frag, which fixes \
         its own counts"
    );
    let outcomes = check_all(&set, &planned, &ExternalTools::default(), &|| {});
    let report = luz_shader::Report::new(&set, outcomes);
    assert_eq!(report.error_count(), 0, "{}", report.to_human());
}
