//! What the glslang front ends share ([`crate::front::opengl`], [`crate::front::half`]):
//! glslangValidator compiles the expanded source to SPIR-V, and naga's SPIR-V front end reads
//! that. From the naga module on, such a shader goes through the same stages as any other.
//! glslangValidator is required on these paths, whatever `--external` says: it is the front
//! end here, not an independent check. Its SPIR-V goes through a [`luz_io::Scratch`] folder,
//! removed when done and when a signal stops the process.

use naga::valid::Capabilities;

use crate::code::Code;
use crate::diagnostic::{Cause, Diagnostic, Location, error_with_cause};
use crate::failure::Failure;
use crate::front::Read;
use crate::front::spirv::{spirv_bytes, spirv_for_read_back, spirv_in_options, spirv_words};
use crate::front::{combined, compare, flat, lower, varyings};
use crate::message::{Message, PathLimit, Rewrite};
use crate::note::Note;
use crate::source::{Expanded, ShaderSet, Stage};
use crate::target::VulkanEnv;
use crate::tool::glslang::{
    compile_to_spirv, errors as glslang_errors, or_whole, strict_vulkan, without_line_directives,
};
use crate::tool::khronos::cannot_run;
use crate::tool::khronos::glslang;
use crate::valid::validator;

/// `d` shown at the line that chose the path (the `#version` of OpenGL GLSL, the f16
/// `#extension`), its labels dropped: the module was read from glslang's SPIR-V, whose spans
/// are not places in the GLSL.
pub fn at_path_line(place: Location, what: &str, mut d: Diagnostic) -> Diagnostic {
    d.labels.clear();
    d.location = Some(place);
    d.with_note(Note::AtPathLine {
        what: what.to_string(),
    })
}

/// How a path reports its limitations: a diagnostic for what it cannot carry.
pub type Limitation<'a> = &'a dyn Fn(PathLimit) -> Diagnostic;

/// glslangValidator -V for `vulkan` (its strict Vulkan rules) on the expanded source, then
/// [`read_glslang_spirv`]: the f16 path's and the fallback's way. glslang's errors are errors
/// in the shader (`glslang`, at their original lines); a glslang that cannot be run is shown at
/// `place` with `missing` as its code when it is not on PATH.
pub fn strict_vulkan_front_end(
    set: &ShaderSet,
    stage: Stage,
    expanded: &Expanded,
    vulkan: VulkanEnv,
    (place, missing): (Location, Code),
    limitation: Limitation,
) -> Result<Read, Failure> {
    let at = |d: Diagnostic| Failure::many(vec![d.at(place.clone())]);
    let tool = glslang().map_err(|why| {
        at(Diagnostic::error(Message::ToolUnavailable {
            code: missing,
            why: why.clone(),
        }))
    })?;
    let input = without_line_directives(&expanded.text);
    let compiled = compile_to_spirv(tool, strict_vulkan(vulkan), stage, &input)
        .map_err(|e| at(cannot_run(tool, &e)))?;
    let mut errors = glslang_errors(set, expanded, Code::Glslang, &compiled.output);
    // The link step's "Missing entry point" after a compile error is a follow-on of it.
    if errors
        .iter()
        .any(|e| e.cause != Some(Cause::MissingEntryPoint))
    {
        errors.retain(|e| e.cause != Some(Cause::MissingEntryPoint));
    }
    if !compiled.ok || !errors.is_empty() {
        return Err(Failure::many(or_whole(
            errors,
            Code::Glslang,
            &compiled.output,
        )));
    }
    read_glslang_spirv(set, &expanded.defines, &compiled.spirv, limitation)
}

/// naga's SPIR-V front end on glslang's SPIR-V once [`prepared`] (what naga does not read of
/// it lowered, integer vertex outputs flat, matrix and array varyings split, combined image
/// samplers split), its shadow maps' samplers and the parameters that take them made comparison
/// samplers ([`compare::comparison_samplers`]), then naga's validator with every capability
/// (what only the targets lack is reported by the common validation stage, as for any shader).
/// `defines` are the permutation's, for the bindings they give. A module too large to read,
/// one the rewrites or naga cannot read and one naga reads but rejects are the path's
/// limitations.
pub fn read_glslang_spirv(
    set: &ShaderSet,
    defines: &[(String, String)],
    bytes: &[u8],
    limitation: Limitation,
) -> Result<Read, Failure> {
    let words = spirv_words(bytes);
    let (words, split) = prepared(set, defines, &words)
        .map_err(|why| Failure::one(limitation(PathLimit::Rewrite(why))))?;
    // naga's SPIR-V front end grows with functions × module-scope constants and globals: the
    // bound of the read-back (compile::spirv_for_read_back), duplicate null constants merged.
    let readable = spirv_for_read_back(&words)
        .map_err(|cost| Failure::one(limitation(PathLimit::TooLarge { cost })))?;
    let mut module = naga::front::spv::parse_u8_slice(&spirv_bytes(&readable), &spirv_in_options())
        .map_err(|e| {
            Failure::many(vec![
                limitation(PathLimit::NagaCannotRead {
                    naga: e.to_string(),
                })
                .with_note("naga's SPIR-V front end does not read every construct glslang emits"),
            ])
        })?;
    compare::comparison_samplers(&mut module, &split);
    if let Err(e) = validator(Capabilities::all()).validate(&module) {
        let mut d = limitation(PathLimit::NagaRejects {
            naga: error_with_cause(e.as_inner()),
        });
        if is_location_collision(e.as_inner()) {
            d = d.with_note(PARTIAL_LOCATIONS);
        }
        return Err(Failure::many(vec![d]));
    }
    Ok(Read {
        module,
        split,
        fallback: false,
    })
}

/// glslang's SPIR-V as naga's SPIR-V front end can read it, loaded by rspirv once for the
/// rewrites: constructs naga does not read lowered ([`lower::lower`]), integer vertex outputs
/// flat, matrix and array varyings split, combined samplers split; `words` itself when none
/// applies. What was split of the combined samplers.
fn prepared<'w>(
    set: &ShaderSet,
    defines: &[(String, String)],
    words: &'w [u32],
) -> Result<(std::borrow::Cow<'w, [u32]>, Vec<combined::SplitSampler>), Rewrite> {
    use rspirv::binary::Assemble;
    let literal = lower::literal_local_size(words);
    let mut module =
        rspirv::dr::load_words(literal.as_deref().unwrap_or(words)).map_err(|e| Rewrite::Load {
            rspirv: e.to_string(),
        })?;
    let lowered = lower::lower(&mut module);
    let flat = flat::flat_outputs(&mut module);
    let varyings = varyings::split_varyings(&mut module);
    // The run's own defines (`-D`) may give bindings; the light defines of the permutation do
    // not, and leaving them out computes the ceilings once per run, not once per permutation.
    let lights: Vec<&str> = crate::permutation::light_defines().collect();
    let given: Vec<(String, String)> = defines
        .iter()
        .filter(|(name, _)| !lights.contains(&name.as_str()))
        .cloned()
        .collect();
    let ceilings = crate::source::bindings::ceilings(set, &given);
    let split = combined::split(&mut module, &ceilings).map_err(Rewrite::Split)?;
    let lowered = lowered || literal.is_some();
    Ok(
        match (lowered || flat || varyings || split.is_some(), split) {
            (false, _) => (std::borrow::Cow::Borrowed(words), Vec::new()),
            (true, split) => (
                std::borrow::Cow::Owned(module.assemble()),
                split.unwrap_or_default(),
            ),
        },
    )
}

/// Whether naga's validator refuses two inputs or outputs of a stage at one location.
fn is_location_collision(e: &naga::valid::ValidationError) -> bool {
    use naga::valid::{EntryPointError, ValidationError, VaryingError};
    matches!(
        e,
        ValidationError::EntryPoint {
            source: EntryPointError::Argument(_, VaryingError::BindingCollision { .. })
                | EntryPointError::Result(VaryingError::BindingCollision { .. }),
            ..
        }
    )
}

/// Why two inputs or outputs share a location, and what to do.
const PARTIAL_LOCATIONS: &str = "when only some inputs or outputs of a stage have a layout(location), glslang's --auto-map-locations numbers the others from 0 as well, over the ones given: put a layout(location) on every `in` and `out` of the stage, or on none";
