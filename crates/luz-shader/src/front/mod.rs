//! The front ends: each way a shader's text becomes a naga module, with its errors placed in
//! the user's files. One [`FrontEnd`] per way in, registered in [`FRONT_ENDS`]; the first that
//! claims an expanded shader reads it ([`of`]):
//!
//! - [`opengl`]: OpenGL GLSL (`#version 330 core` and the like), through glslangValidator;
//! - [`half`]: Vulkan GLSL with f16 arithmetic, through glslangValidator;
//! - [`naga_glsl`]: Vulkan GLSL, naga's own GLSL front end (it claims what is left).
//!
//! [`FALLBACK`] ([`fallback`]) claims nothing: a Vulkan GLSL shader that naga's GLSL front end
//! refuses and the Khronos tools accept is taken through it, glslang's SPIR-V read by naga.
//! [`glslang`] is what the glslang ways share (glslang's SPIR-V read by naga's SPIR-V front end,
//! [`spirv`]). A new way in is a new module and one entry in [`FRONT_ENDS`].

pub mod combined;
pub mod compare;
pub mod fallback;
pub mod flat;
pub mod glslang;
pub mod half;
pub mod hoist;
pub mod lower;
pub mod naga_glsl;
pub mod opengl;
pub mod spirv;
pub mod varyings;

use crate::diagnostic::{Diagnostic, Location};
use crate::failure::Failure;
use crate::source::{Expanded, ShaderSet, Stage};
use crate::target::VulkanEnv;

/// What a front end read: the module, and the combined image samplers it split into a texture
/// and a sampler on the way ([`combined`]).
#[derive(Debug)]
pub struct Read {
    pub module: naga::Module,
    pub split: Vec<combined::SplitSampler>,
    /// Whether it was read as Vulkan GLSL through [`fallback`] (an OpenGL ES version's Vulkan
    /// GLSL, on the OpenGL path).
    pub fallback: bool,
}

/// One way from an expanded shader to a naga module.
pub trait FrontEnd: Sync + std::fmt::Debug {
    /// What the shaders on this path are, for the summary.
    fn what(&self) -> &'static str;

    /// Whether it reads `expanded` (asked in [`FRONT_ENDS`]' order).
    fn claims(&self, expanded: &Expanded) -> bool;

    /// The module, or the shader's errors at their places in the original files (a path
    /// through glslang compiles for `vulkan`).
    fn parse(
        &self,
        set: &ShaderSet,
        stage: Stage,
        expanded: &Expanded,
        vulkan: VulkanEnv,
    ) -> Result<Read, Failure>;

    /// The line that chose this path and what it is (`#version`), when the path goes through
    /// glslangValidator: naga then read the module from glslang's SPIR-V, whose spans are no
    /// places in the GLSL, so a finding on the module is shown there. `None` for a front end
    /// whose module spans are places in the expanded text.
    fn path_line(&self, set: &ShaderSet, expanded: &Expanded) -> Option<(Location, &'static str)>;

    /// Whether glslangValidator compiled the shader: its strict Vulkan rules, as an independent
    /// check, would only repeat the front end (or refuse what the path allows).
    fn through_glslang(&self) -> bool {
        false
    }

    /// What the summary says of a shader this front end read, when it is a glslang path.
    fn described(&self) -> String {
        format!("{} through glslang", self.what())
    }
}

/// Every front end, in the order they are asked; the last claims every shader.
pub static FRONT_ENDS: &[&dyn FrontEnd] = &[&OpenGl, &Half, &NagaGlsl];

/// The way in for Vulkan GLSL that naga's GLSL front end refuses and the Khronos tools accept
/// ([`fallback`]).
pub static FALLBACK: &dyn FrontEnd = &Fallback;

/// The front end that reads `expanded`.
pub fn of(expanded: &Expanded) -> &'static dyn FrontEnd {
    FRONT_ENDS
        .iter()
        .copied()
        .find(|f| f.claims(expanded))
        .unwrap_or(&NagaGlsl)
}

/// A finding on the module `front` read (a validation error, a global's layout): as it is
/// when the module's spans are places in the expanded text, else at the path's line.
pub fn place_on_module(
    front: &dyn FrontEnd,
    set: &ShaderSet,
    expanded: &Expanded,
    d: Diagnostic,
) -> Diagnostic {
    match front.path_line(set, expanded) {
        Some((place, what)) => glslang::at_path_line(place, what, d),
        None => d,
    }
}

/// What the summary says of a shader on a glslang path.
pub fn describe(front: &dyn FrontEnd) -> String {
    front.described()
}

/// OpenGL GLSL ([`opengl`]).
#[derive(Debug)]
pub struct OpenGl;

impl FrontEnd for OpenGl {
    fn what(&self) -> &'static str {
        "OpenGL GLSL"
    }
    fn claims(&self, expanded: &Expanded) -> bool {
        opengl::is_opengl(expanded)
    }

    fn parse(
        &self,
        set: &ShaderSet,
        stage: Stage,
        e: &Expanded,
        vulkan: VulkanEnv,
    ) -> Result<Read, Failure> {
        // The relaxed Vulkan rules compile for glslang's default environment: the path only
        // carries the shader to naga, and the OpenGL rules are its verdict (`vulkan` is for a
        // shader they reject and glslang's Vulkan rules accept).
        opengl::front_end(set, stage, e, vulkan)
    }
    fn path_line(&self, set: &ShaderSet, e: &Expanded) -> Option<(Location, &'static str)> {
        Some((e.version_line(set), "#version"))
    }
    fn through_glslang(&self) -> bool {
        true
    }
}

/// Vulkan GLSL with f16 arithmetic ([`half`]).
#[derive(Debug)]
pub struct Half;

impl FrontEnd for Half {
    fn what(&self) -> &'static str {
        "f16 arithmetic"
    }
    fn claims(&self, expanded: &Expanded) -> bool {
        half::f16_extension(&expanded.text).is_some()
    }

    fn parse(
        &self,
        set: &ShaderSet,
        stage: Stage,
        e: &Expanded,
        vulkan: VulkanEnv,
    ) -> Result<Read, Failure> {
        half::half_front_end(set, stage, e, vulkan)
    }
    fn path_line(&self, set: &ShaderSet, e: &Expanded) -> Option<(Location, &'static str)> {
        Some((half::extension_line(set, e), "f16 #extension"))
    }
    fn through_glslang(&self) -> bool {
        true
    }
}

/// Vulkan GLSL, naga's GLSL front end ([`naga_glsl`]).
#[derive(Debug)]
pub struct NagaGlsl;

impl FrontEnd for NagaGlsl {
    fn what(&self) -> &'static str {
        "Vulkan GLSL"
    }
    fn claims(&self, _: &Expanded) -> bool {
        true
    }

    fn parse(
        &self,
        set: &ShaderSet,
        stage: Stage,
        e: &Expanded,
        _: VulkanEnv,
    ) -> Result<Read, Failure> {
        naga_glsl::parse_glsl(set, stage, e).map(|module| Read {
            module,
            split: Vec::new(),
            fallback: false,
        })
    }
    fn path_line(&self, _: &ShaderSet, _: &Expanded) -> Option<(Location, &'static str)> {
        None
    }
}

/// Vulkan GLSL that naga's GLSL front end refuses, through glslangValidator ([`fallback`]).
#[derive(Debug)]
pub struct Fallback;

impl FrontEnd for Fallback {
    fn what(&self) -> &'static str {
        "Vulkan GLSL that naga's GLSL front end refuses"
    }
    fn described(&self) -> String {
        "read from glslang's SPIR-V".to_string()
    }
    fn claims(&self, _: &Expanded) -> bool {
        false
    }

    fn parse(
        &self,
        set: &ShaderSet,
        stage: Stage,
        e: &Expanded,
        vulkan: VulkanEnv,
    ) -> Result<Read, Failure> {
        fallback::fallback_front_end(set, stage, e, vulkan)
    }
    fn path_line(&self, set: &ShaderSet, e: &Expanded) -> Option<(Location, &'static str)> {
        Some((fallback::fallback_line(set, e), "`main`"))
    }
    fn through_glslang(&self) -> bool {
        true
    }
}
