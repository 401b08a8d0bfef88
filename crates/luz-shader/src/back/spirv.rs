//! SPIR-V out: naga's SPIR-V writer, and the read-back of what it wrote (naga's SPIR-V front end
//! and validator), skipped with a warning past the bounds that keep the front end's cost down.

use naga::valid::ModuleInfo;

use crate::back::writer::{Emitted, Writer, Writing, with_overrides_at_defaults};
use crate::diagnostic::{Diagnostic, Severity};
use crate::failure::Failure;
use crate::front::spirv::{spirv_bytes, spirv_for_read_back, spirv_in_options};
use crate::limits::MAX_SPIRV_READ_BACK_NESTING;
use crate::message::{Message, SkippedReadBack};
use crate::nesting::Nesting;
use crate::target::{SPIRV_CAPABILITIES, Target};
use crate::valid::validator;

/// The SPIR-V target's writer: naga's SPIR-V, its overrides at their defaults, read back
/// unless the module is past the read-back's bounds. SPIR-V expresses every valid module: what
/// it adds to `unsupported` is a read-back skipped, a warning.
pub struct Spirv;

impl Writer for Spirv {
    fn target(&self) -> Target {
        Target::Spirv
    }

    fn write(
        &self,
        w: &Writing<'_>,
        unsupported: &mut Vec<Diagnostic>,
    ) -> Result<Option<Emitted>, Failure> {
        let (module, info) = with_overrides_at_defaults(w.module, w.info)?;
        let spirv = write_spirv(w.stage, &module, &info)?;
        match spirv_for_read_back(&spirv) {
            Ok(_) if w.nesting.depth_sum > MAX_SPIRV_READ_BACK_NESTING => {
                unsupported.push(read_back_skipped_for_nesting(&w.nesting))
            }
            Ok(words) => read_back_spirv(&words)?,
            Err(cost) => unsupported.push(read_back_skipped(cost)),
        }
        Ok(Some(Emitted::Words(spirv)))
    }
}

/// The SPIR-V writer's options: fixed (not dependent on the build profile) so that the output,
/// and its snapshots, are the same in debug and release builds.
pub fn spirv_options() -> naga::back::spv::Options<'static> {
    use naga::back::spv::WriterFlags;
    naga::back::spv::Options {
        lang_version: (1, 0),
        flags: WriterFlags::ADJUST_COORDINATE_SPACE
            | WriterFlags::LABEL_VARYINGS
            | WriterFlags::CLAMP_FRAG_DEPTH
            | WriterFlags::DEBUG,
        // Descriptor set and binding are the GLSL `layout(set, binding)` as written.
        fake_missing_bindings: true,
        ..Default::default()
    }
}

/// Back end: the module as SPIR-V, with [`spirv_options`], for the stage's `main`.
pub fn write_spirv(
    stage: naga::ShaderStage,
    module: &naga::Module,
    info: &ModuleInfo,
) -> Result<Vec<u32>, Failure> {
    let pipeline = naga::back::spv::PipelineOptions {
        shader_stage: stage,
        entry_point: "main".to_string(),
    };
    let mut words = naga::back::spv::write_vec(module, info, &spirv_options(), Some(&pipeline))
        .map_err(|e| {
            Failure::one(Diagnostic::error(Message::WriterFailed {
                target: Target::Spirv,
                naga: e.to_string(),
            }))
        })?;
    at_subgroup_version(&mut words);
    Ok(words)
}

/// SPIR-V 1.3 in the header of a module that declares a `GroupNonUniform*` capability (the
/// subgroup operations, which SPIR-V 1.0 does not have; naga's writer writes them under the
/// version it is given, 1.0). The rest of what naga writes for 1.0 is SPIR-V 1.3 too.
fn at_subgroup_version(words: &mut [u32]) {
    const OP_CAPABILITY: u32 = 17;
    const GROUP_NON_UNIFORM: std::ops::RangeInclusive<u32> = 61..=68;
    const VERSION_1_3: u32 = 0x0001_0300;
    let mut i = 5;
    let mut subgroups = false;
    while i + 1 < words.len() {
        let (count, op) = ((words[i] >> 16) as usize, words[i] & 0xffff);
        if op == OP_CAPABILITY && GROUP_NON_UNIFORM.contains(&words[i + 1]) {
            subgroups = true;
        }
        i += count.max(1);
    }
    if subgroups && words.len() > 1 && words[1] < VERSION_1_3 {
        words[1] = VERSION_1_3;
    }
}

/// Read-back: the emitted SPIR-V through naga's SPIR-V front end and the validator again.
pub fn read_back_spirv(spirv: &[u32]) -> Result<(), Failure> {
    let bytes = spirv_bytes(spirv);
    let mut reparsed =
        naga::front::spv::parse_u8_slice(&bytes, &spirv_in_options()).map_err(|e| {
            Failure::one(Diagnostic::error(Message::SpirvReparse {
                naga: e.to_string(),
            }))
        })?;
    // naga's SPIR-V front end leaves a compared sampler parameter a plain sampler, in its own
    // SPIR-V as in glslang's.
    crate::front::compare::comparison_samplers(&mut reparsed, &[]);
    validator(SPIRV_CAPABILITIES)
        .validate(&reparsed)
        .map(drop)
        .map_err(|e| {
            Failure::one(Diagnostic::error(Message::SpirvRevalidate {
                naga: e.as_inner().to_string(),
            }))
        })
}

/// The warning of a SPIR-V read-back skipped for the size of the module.
pub fn read_back_skipped(cost: u64) -> Diagnostic {
    skipped_read_back(SkippedReadBack::Cost { cost })
}

/// The `read-back-skipped` warning, saying `why`.
fn skipped_read_back(why: SkippedReadBack) -> Diagnostic {
    let mut d = Diagnostic::error(Message::ReadBackSkipped(why))
        .with_note("spirv-val still checks the SPIR-V (when it runs: --external auto or require)");
    d.severity = Severity::Warning;
    d
}

/// The warning of a SPIR-V read-back skipped for the nesting of the module.
pub fn read_back_skipped_for_nesting(nesting: &Nesting) -> Diagnostic {
    skipped_read_back(SkippedReadBack::Nesting {
        statements: nesting.statements,
        depth: nesting.max_depth as u64,
        depth_sum: nesting.depth_sum,
    })
}
