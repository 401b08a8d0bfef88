//! GLSL out: naga's GLSL writer, in GLSL ES 3.20 for wgpu's GL backend or the version a project
//! chose. naga's GLSL front end reads only Vulkan GLSL, so there is no read-back:
//! glslangValidator checks the text (`external`).

use naga::valid::ModuleInfo;

use crate::back::writer::{
    Emitted, Writer, Writing, cannot_express, expressible, too_much_text,
    with_overrides_at_defaults,
};
use crate::diagnostic::Diagnostic;
use crate::failure::Failure;
use crate::message::{Message, Unexpressible};
use crate::target::{GlslVersion, Target};

/// The GLSL target's writer: naga's GLSL in the run's version, overrides at their defaults
/// and the line that says so after `#version`.
pub struct Glsl;

impl Writer for Glsl {
    fn target(&self) -> Target {
        Target::Glsl
    }

    fn write(
        &self,
        w: &Writing<'_>,
        unsupported: &mut Vec<Diagnostic>,
    ) -> Result<Option<Emitted>, Failure> {
        if let Some(why) = too_much_text(&w.nesting) {
            unsupported.push(cannot_express(Target::Glsl, why));
            return Ok(None);
        }
        let (module, info) = with_overrides_at_defaults(w.module, w.info)?;
        match write_glsl(w.stage, &module, &info, w.targets.glsl()) {
            Ok(glsl) => Ok(Some(Emitted::Text(match overrides_fixed_line(w.module) {
                Some(line) => after_first_line(&glsl, &line),
                None => glsl,
            }))),
            Err(f) => expressible(f, unsupported),
        }
    }
}

/// The line a GLSL output carries after its `#version` when the module has overrides: GLSL
/// (the ES and desktop profiles naga writes) has no specialization constants, so each one is
/// written at its default value, and the output says which and at what.
pub fn overrides_fixed_line(module: &naga::Module) -> Option<String> {
    if module.overrides.is_empty() {
        return None;
    }
    let fixed: Vec<String> = module
        .overrides
        .iter()
        .map(|(_, o)| {
            let name = o.name.clone().unwrap_or_else(|| "(unnamed)".into());
            let id = o.id.map(|id| format!(" (id {id})")).unwrap_or_default();
            let value = match o.init.map(|h| &module.global_expressions[h]) {
                Some(naga::Expression::Literal(l)) => literal(l),
                Some(_) => "its initializer".into(),
                None => "none (the pipeline must set it)".into(),
            };
            format!("{name}{id} = {value}")
        })
        .collect();
    Some(format!(
        "// luz: GLSL has no specialization constants; written at their defaults: {}",
        fixed.join(", ")
    ))
}

fn literal(l: &naga::Literal) -> String {
    use naga::Literal as L;
    match *l {
        L::Bool(b) => b.to_string(),
        L::I32(v) => v.to_string(),
        L::U32(v) => format!("{v}u"),
        L::F32(v) => format!("{v:?}"),
        L::F64(v) | L::AbstractFloat(v) => format!("{v:?}"),
        L::I64(v) | L::AbstractInt(v) => v.to_string(),
        L::U64(v) => v.to_string(),
        L::F16(v) => format!("{v}"),
        L::U16(v) => v.to_string(),
        L::I16(v) => v.to_string(),
    }
}

/// `text` with `line` after its first line (a GLSL output's `#version`, which must come first).
fn after_first_line(text: &str, line: &str) -> String {
    match text.split_once('\n') {
        Some((first, rest)) => format!("{first}\n{line}\n{rest}"),
        None => format!("{text}\n{line}\n"),
    }
}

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
            Unexpressible::BindingArray,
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
                | Error::UnsupportedExternal(_) => {
                    cannot_express(Target::Glsl, Unexpressible::Naga(e.to_string()))
                }
                _ => Diagnostic::error(Message::WriterFailed {
                    target: Target::Glsl,
                    naga: e.to_string(),
                }),
            }])
        })?;
    Ok(out)
}
