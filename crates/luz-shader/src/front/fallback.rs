//! The way in for Vulkan GLSL that naga's GLSL front end refuses and glslangValidator accepts
//! ([`fallback_front_end`]): glslang's strict Vulkan rules compile it to SPIR-V, its combined
//! image samplers are split ([`crate::front::combined`]), and naga's SPIR-V front end reads it,
//! the way the OpenGL and f16 paths go. No shader is claimed for it up front: the run takes a
//! permutation through it when naga's GLSL front end (or naga's validator, on the module that
//! front end built) has refused it and the Khronos tools accept it.

use crate::code::Code;
use crate::diagnostic::{Diagnostic, Location};
use crate::failure::Failure;
use crate::front::Read;
use crate::front::glslang::read_glslang_spirv;
use crate::source::{Expanded, ShaderSet, Stage};
use crate::target::VulkanEnv;
use crate::tool::glslang::{
    compile_to_spirv, errors as glslang_errors, glslang, or_whole, strict_vulkan_args,
    without_line_directives,
};
use crate::tool::process::cannot_run;

/// glslangValidator -V for `vulkan` on the expanded source, then naga's SPIR-V front end on
/// its SPIR-V. glslang's errors are errors in the shader (`glslang`, at their lines); what
/// the path cannot carry is a `not-transpiled` warning at `main`.
pub fn fallback_front_end(
    set: &ShaderSet,
    stage: Stage,
    expanded: &Expanded,
    vulkan: VulkanEnv,
) -> Result<Read, Failure> {
    let at_main = || fallback_line(set, expanded);
    let limitation = |message: String| {
        Diagnostic::error(Code::NotTranspiled, message)
            .as_warning()
            .at(at_main())
    };
    let tool = glslang()
        .map_err(|e| Failure::many(vec![Diagnostic::error(Code::Tool, e).at(at_main())]))?;
    let input = without_line_directives(&expanded.text);
    let compiled = compile_to_spirv(tool, &strict_vulkan_args(vulkan), stage, &input)
        .map_err(|e| Failure::many(vec![cannot_run(tool, &e).at(at_main())]))?;
    let errors = glslang_errors(set, expanded, Code::Glslang, &compiled.output);
    if !compiled.ok || !errors.is_empty() {
        return Err(Failure::many(or_whole(
            errors,
            Code::Glslang,
            &compiled.output,
        )));
    }
    read_glslang_spirv(set, &compiled.spirv, &limitation)
}

/// Where a finding on a module the fallback read is shown: the shader's `main`.
pub fn fallback_line(set: &ShaderSet, expanded: &Expanded) -> Location {
    expanded.best_place(set)
}
