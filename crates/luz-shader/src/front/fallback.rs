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
use crate::front::glslang::strict_vulkan_front_end;
use crate::message::{GlslangPath, Message, PathLimit};
use crate::source::{Expanded, ShaderSet, Stage};
use crate::target::VulkanEnv;

/// glslangValidator -V on the expanded source for `vulkan`, then naga's SPIR-V front end on its
/// SPIR-V. glslang's errors are errors in the shader (`glslang`, at their lines); what
/// the path cannot carry is a `not-transpiled` warning at `main`.
pub fn fallback_front_end(
    set: &ShaderSet,
    stage: Stage,
    expanded: &Expanded,
    vulkan: VulkanEnv,
) -> Result<Read, Failure> {
    let at_main = || fallback_line(set, expanded);
    let limitation = |why: PathLimit| {
        Diagnostic::error(Message::PathLimitation {
            path: GlslangPath::Fallback,
            why,
        })
        .as_warning()
        .at(at_main())
    };
    let through = |env| {
        strict_vulkan_front_end(
            set,
            stage,
            expanded,
            env,
            (at_main(), Code::Tool),
            &limitation,
        )
    };
    // The compile the Khronos tools' verdict came from (at `vulkan`), so that with the tool
    // cache it is not made again; what naga's SPIR-V front end does not read of SPIR-V 1.4 and
    // later (`OpCopyLogical`, `LocalSizeId`) is lowered on the way.
    through(vulkan)
}

/// Where a finding on a module the fallback read is shown: the shader's `main`.
pub fn fallback_line(set: &ShaderSet, expanded: &Expanded) -> Location {
    expanded.best_place(set)
}
