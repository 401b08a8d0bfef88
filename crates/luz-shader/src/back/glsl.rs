//! GLSL out: naga's GLSL writer, in GLSL ES 3.20 for wgpu's GL backend or the version a project
//! chose. naga's GLSL front end reads only Vulkan GLSL, so there is no read-back:
//! glslangValidator checks the text (`external`).

use naga::valid::ModuleInfo;

use crate::back::cannot_express;
use crate::code::Code;
use crate::diagnostic::Diagnostic;
use crate::failure::Failure;
use crate::target::{GlslVersion, Target};

/// Back end: the module as GLSL `version` for the stage's `main`, with the writer
/// flags wgpu's GL backend sets (clip space adjusted to GL's, the point size written). naga's
/// GLSL front end reads only Vulkan GLSL, so there is no read-back: glslangValidator checks
/// the text (`external`).
pub fn write_glsl(
    stage: naga::ShaderStage,
    module: &naga::Module,
    info: &ModuleInfo,
    version: GlslVersion,
) -> Result<String, Failure> {
    use naga::back::glsl::{Error, Options, PipelineOptions, Writer, WriterFlags};
    let options = Options {
        version: version.naga(),
        writer_flags: WriterFlags::ADJUST_COORDINATE_SPACE | WriterFlags::FORCE_POINT_SIZE,
        ..Options::default()
    };
    let pipeline = PipelineOptions {
        shader_stage: stage,
        entry_point: "main".to_string(),
        multiview: None,
    };
    // naga's GLSL writer has no binding arrays (it reaches `unreachable!`), and GLSL ES none.
    let arrays = module.global_variables.iter().any(|(_, g)| {
        matches!(
            module.types[g.ty].inner,
            naga::TypeInner::BindingArray { .. }
        )
    });
    if arrays {
        return Err(Failure::one(cannot_express(
            Target::Glsl,
            "it declares an array of textures, samplers or buffers (a binding array), which naga's GLSL writer has none of",
        )));
    }
    let mut out = String::new();
    let policies = naga::proc::BoundsCheckPolicies::default();
    Writer::new(&mut out, module, info, &options, &pipeline, policies)
        .and_then(|mut w| w.write().map(drop))
        .map_err(|e| {
            Failure::many(vec![match e {
                Error::MissingFeatures(_)
                | Error::UnsupportedScalar(_)
                | Error::MultipleImmediateData
                | Error::ImageMultipleSamplers
                | Error::FirstSamplingNotSupported
                | Error::UnsupportedExternal(_) => cannot_express(Target::Glsl, &e.to_string()),
                _ => Diagnostic::error(Code::GlslOut, format!("naga's GLSL back end failed: {e}")),
            }])
        })?;
    Ok(out)
}
