//! Vulkan GLSL with f16 arithmetic (`#extension GL_EXT_shader_explicit_arithmetic_types_float16`,
//! or `GL_EXT_shader_explicit_arithmetic_types`, `require` or `enable`): naga 30's GLSL front
//! end reads the f16 types but has no f16 overloads of the built-in functions
//! (`dot(f16vec3, f16vec3)` is "Unknown function"), while naga's SPIR-V front end reads the
//! f16 SPIR-V glslang emits ([`half_front_end`]). glslang's strict Vulkan rules (`-V`): an
//! error there is an error in the shader ([`Code::Glslang`]); what naga cannot read of
//! glslang's SPIR-V is the path's limitation ([`Code::F16Path`]).

use std::ops::Range;

use crate::code::Code;
use crate::diagnostic::{Diagnostic, Location};
use crate::failure::Failure;
use crate::front::glslang::strict_vulkan_front_end;
use crate::message::{GlslangPath, Message, PathLimit};
use crate::source::scan;
use crate::source::{Expanded, ShaderSet, Stage};
use crate::target::VulkanEnv;

/// The extensions that give Vulkan GLSL f16 arithmetic (`float16_t`, `f16vec3`, their built-in
/// functions).
pub const F16_EXTENSIONS: &[&str] = &[
    "GL_EXT_shader_explicit_arithmetic_types_float16",
    "GL_EXT_shader_explicit_arithmetic_types",
    "GL_AMD_gpu_shader_half_float",
];

/// The byte range of the first `#extension` directive outside comments that enables f16
/// arithmetic ([`F16_EXTENSIONS`], `require`, `enable` or `warn`, which enables it too).
pub fn f16_extension(text: &str) -> Option<Range<usize>> {
    // A text that never says `extension` has none: answered without going through its lines.
    if !text.contains("extension") {
        return None;
    }
    let mut in_block = false;
    let mut start = 0;
    for line in text.split_inclusive('\n') {
        let code = scan::blank_comments(line, &mut in_block);
        if let Some(("extension", rest)) = scan::directive(&code)
            && let Some((name, behaviour)) = rest.split_once(':')
            && F16_EXTENSIONS.contains(&name.trim())
            && matches!(behaviour.trim(), "require" | "enable" | "warn")
        {
            let indent = code.len() - code.trim_start().len();
            let end = line.trim_end_matches(['\n', '\r']).len();
            return Some(start + indent..start + end);
        }
        start += line.len();
    }
    None
}

/// The f16 `#extension` line of `expanded`, where a finding about the path is shown.
pub fn extension_line(set: &ShaderSet, expanded: &Expanded) -> Location {
    expanded.locate(set, f16_extension(&expanded.text).unwrap_or(0..0))
}

/// The front end of the f16 path: glslangValidator -V (its strict Vulkan rules) on the expanded
/// source, then naga's SPIR-V front end on its SPIR-V. glslang's errors are errors in the
/// shader (`glslang`, at their original lines); what naga cannot read is `f16-path`, at the
/// `#extension` line.
pub fn half_front_end(
    set: &ShaderSet,
    stage: Stage,
    expanded: &Expanded,
    vulkan: VulkanEnv,
) -> Result<crate::front::Read, Failure> {
    let at_extension = || extension_line(set, expanded);
    // A shader glslang accepts that the path does not carry to naga: not transpiled, a warning.
    let limitation = |why: PathLimit| {
        Diagnostic::error(Message::PathLimitation {
            path: GlslangPath::F16,
            why,
        })
        .as_warning()
            .at(at_extension())
            .with_note(
                "glslang -V accepts the shader: this is a limitation of luz's f16 path (glslang to SPIR-V, then naga), not an error in the shader",
            )
    };
    strict_vulkan_front_end(
        set,
        stage,
        expanded,
        vulkan,
        (at_extension(), Code::F16Path),
        &limitation,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn f16_arithmetic_is_told_by_its_extension_outside_comments() {
        let text = "#version 450\n// #extension GL_EXT_shader_explicit_arithmetic_types_float16 : require\n  #extension GL_EXT_shader_explicit_arithmetic_types_float16 : enable\n";
        let r = f16_extension(text).unwrap();
        assert_eq!(
            &text[r],
            "#extension GL_EXT_shader_explicit_arithmetic_types_float16 : enable"
        );
        for text in [
            "#version 450\n#extension GL_EXT_shader_explicit_arithmetic_types : require\n",
            "#version 450\n#extension GL_EXT_shader_explicit_arithmetic_types_float16 : warn\n",
            "#version 450\n#extension GL_AMD_gpu_shader_half_float : enable\n",
        ] {
            assert!(f16_extension(text).is_some(), "{text}");
        }
        for text in [
            "#version 450\n",
            "#version 450\n/* #extension GL_EXT_shader_explicit_arithmetic_types_float16 : require */\n",
            "#version 450\n#extension GL_EXT_shader_explicit_arithmetic_types_float16 : disable\n",
            "#version 450\n#extension GL_EXT_shader_16bit_storage : require\n",
        ] {
            assert_eq!(f16_extension(text), None, "{text}");
        }
    }
}
