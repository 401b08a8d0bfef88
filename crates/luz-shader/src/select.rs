//! The one permutation a scene selects, for the render crate.

use luz_model::LightConfig;

use crate::check::{Planned, check_one, define_use};
use crate::external::ExternalTools;
use crate::permutation::Permutation;
use crate::pipeline::Compiled;
use crate::report::Report;
use crate::source::{ShaderSet, Stage};
use crate::target::Targets;

/// Compiles the one permutation of `shader` that `lights` selects (what a scene needs), for
/// the render crate: the naga module it hands to wgpu, and the reflection it lays data out by.
// The report is the error whole (it renders itself); the path is taken once per scene.
#[allow(clippy::result_large_err)]
pub fn compile_for(set: &ShaderSet, shader: &str, lights: LightConfig) -> Result<Compiled, Report> {
    let stage = set.stage_of(shader).unwrap_or(Stage::Fragment);
    let (used, fixed) = define_use(set, shader);
    let permutation = Permutation::with_lights(shader, used, lights).fixed_by_file(fixed);
    let planned = Planned {
        stage,
        permutation,
        targets: Targets::default(),
    };
    let mut outcome = check_one(set, &planned, &ExternalTools::default());
    match outcome.compiled.take() {
        Some(c) if outcome.is_valid() => Ok(c),
        compiled => {
            outcome.compiled = compiled;
            Err(Report::new(set, vec![outcome]))
        }
    }
}
