//! OpenGL GLSL in: `#version 330 core` and the like (loose `uniform` variables, no
//! `layout(location)`, no bindings), which naga's GLSL front end does not read.
//!
//! Such a shader is recognized by its `#version` line ([`GlVersion::of`]) and taken through
//! glslangValidator twice, in parallel: once with its OpenGL rules (an error there is an error
//! in the shader, [`Code::OpenglGlsl`], at its original file and line), and once with its
//! relaxed Vulkan rules (`-V -R --auto-map-locations --auto-map-bindings`) to SPIR-V, which
//! naga's SPIR-V front end reads (samplers inside uniform structs hoisted out first,
//! [`crate::front::hoist`]). The module then goes through the same stages as a Vulkan
//! GLSL shader's (validation, WGSL and SPIR-V out, both read back). What the path cannot carry
//! although glslang's OpenGL rules accept it (a version glslang does not compile to SPIR-V,
//! a struct of samplers passed to a function) is [`Code::OpenglPath`]: a
//! limitation of the path, not an error in the shader.
//!
//! glslangValidator is required for this path (Debian package [`crate::tool::khronos::GLSLANG_PACKAGE`]), whatever
//! `--external` says: it is the front end here, not an independent check.

use crate::code::Code;
use crate::diagnostic::{Cause, Diagnostic};
use crate::failure::Failure;
use crate::front::fallback::fallback_front_end;
use crate::front::glslang::read_glslang_spirv;
use crate::front::hoist::hoist_opaque_members;
use crate::message::{GlslangPath, Message, PathLimit, Unwritten};
use crate::source::scan;
use crate::source::{Expanded, ShaderSet, Stage};
use crate::target::VulkanEnv;
use crate::tool::glslang::{
    GlslangError, compile_to_spirv, errors as glslang_errors, or_whole, parse_errors,
    without_line_directives,
};
use crate::tool::glslang_many::check_one;
use crate::tool::khronos::cannot_run;
use crate::tool::khronos::glslang;

/// glslang's rules for the relaxed Vulkan path: OpenGL-style GLSL to SPIR-V (for Vulkan 1.0,
/// glslangValidator's default), with the default uniform block, locations and bindings
/// assigned by glslang.
pub const RELAXED_VULKAN: luz_khronos::Rules = luz_khronos::Rules {
    vulkan: Some("vulkan1.0"),
    relaxed: true,
    auto_map: true,
};

/// The `#version` line of a shader that is OpenGL (or OpenGL ES) GLSL rather than the Vulkan
/// GLSL naga reads (440, 450 or 460, no profile or `core`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GlVersion {
    pub number: u32,
    /// `core`, `compatibility`, `es`, or none.
    pub profile: Option<String>,
}

/// The desktop GLSL versions.
const DESKTOP: &[u32] = &[
    110, 120, 130, 140, 150, 330, 400, 410, 420, 430, 440, 450, 460,
];
/// The OpenGL ES GLSL versions (100 has no profile, the others `es`).
const ES: &[u32] = &[100, 300, 310, 320];

impl GlVersion {
    /// The version of `text` (its first `#version` directive outside comments), when it is
    /// OpenGL GLSL: a desktop version naga does not read (110 … 430, with no profile, `core`
    /// or `compatibility`), any desktop version with `compatibility`, or an ES version. `None`
    /// for what naga reads, for a file without `#version`, and for a version or profile that
    /// is no GLSL's (naga reports those).
    pub fn of(text: &str) -> Option<GlVersion> {
        let mut in_block = false;
        for line in text.lines() {
            let code = scan::blank_comments(line, &mut in_block);
            let Some((name, rest)) = scan::directive(&code) else {
                continue;
            };
            if name != "version" {
                continue;
            }
            let mut words = rest.split_whitespace();
            let number: u32 = words.next()?.parse().ok()?;
            let profile = words.next().map(str::to_string);
            if words.next().is_some() {
                return None;
            }
            let version = GlVersion { number, profile };
            return version.is_opengl().then_some(version);
        }
        None
    }

    /// The number of the first `#version` directive outside comments, OpenGL or not.
    fn number_of(text: &str) -> Option<u32> {
        let mut in_block = false;
        for line in text.lines() {
            let code = scan::blank_comments(line, &mut in_block);
            if let Some(("version", rest)) = scan::directive(&code) {
                return rest.split_whitespace().next()?.parse().ok();
            }
        }
        None
    }

    fn is_opengl(&self) -> bool {
        match self.profile.as_deref() {
            None if self.number == 100 => true,
            None | Some("core") => {
                DESKTOP.contains(&self.number) && !matches!(self.number, 440 | 450 | 460)
            }
            Some("compatibility") => DESKTOP.contains(&self.number),
            Some("es") => ES.contains(&self.number) && self.number != 100,
            Some(_) => false,
        }
    }
}

impl std::fmt::Display for GlVersion {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.profile {
            Some(p) => write!(f, "#version {} {p}", self.number),
            None => write!(f, "#version {}", self.number),
        }
    }
}

/// The number of a shader's `#version` (OpenGL or not), when it has one.
pub fn version_number(text: &str) -> Option<u32> {
    GlVersion::number_of(text)
}

/// Whether an expanded shader takes the OpenGL path.
pub fn is_opengl(expanded: &Expanded) -> bool {
    GlVersion::of(&expanded.text).is_some()
}

/// The front end of the OpenGL path: glslang's OpenGL check and its relaxed Vulkan compile of
/// the expanded source, then naga's SPIR-V front end on that SPIR-V. Each error at its place in
/// the original files.
pub fn front_end(
    set: &ShaderSet,
    stage: Stage,
    expanded: &Expanded,
    vulkan_env: VulkanEnv,
) -> Result<crate::front::Read, Failure> {
    let version = GlVersion::of(&expanded.text).expect("an OpenGL shader");
    let at_version = || expanded.version_line(set);
    // Valid OpenGL GLSL that the path does not carry to naga: not transpiled, a warning.
    let limitation = |why: PathLimit| {
        Diagnostic::error(Message::PathLimitation {
            path: GlslangPath::OpenGl,
            why,
        })
        .as_warning()
            .at(at_version())
            .with_note(
                "glslang's OpenGL rules accept the shader: this is a limitation of luz's OpenGL path (glslang to SPIR-V, then naga), not an error in the shader"
            )
    };
    let tool = glslang().map_err(|why| {
        Failure::one(
            Diagnostic::error(Message::ToolUnavailable {
                code: Code::OpenglPath,
                why: why.clone(),
            })
            .at(at_version()),
        )
    })?;
    let input = without_line_directives(&expanded.text);
    let (opengl, vulkan) = std::thread::scope(|s| {
        let opengl = s.spawn(|| check_one(tool, stage, &input));
        // Samplers inside uniform structs hoisted out: glslang's SPIR-V would keep them in the
        // default uniform block.
        let hoisted = hoist_opaque_members(&input);
        let vulkan_input = hoisted.as_deref().unwrap_or(&input);
        let vulkan = compile_to_spirv(tool, RELAXED_VULKAN, stage, vulkan_input);
        (opengl.join().expect("glslang's thread"), vulkan)
    });
    // At the `#version` line: the failure is of this shader's run (not merged with another
    // shader's in the report).
    let unrunnable = |e: std::io::Error| Failure::many(vec![cannot_run(tool, &e).at(at_version())]);
    let (ok, text) = opengl.map_err(unrunnable)?;
    let errors = glslang_errors(set, expanded, Code::OpenglGlsl, &text);
    if !ok || !errors.is_empty() {
        // Vulkan GLSL written at an OpenGL version (`#version 320 es` with push constants and
        // `gl_VertexIndex`, as Khronos' own samples are): a shader the OpenGL rules refuse for
        // a construct only Vulkan GLSL has is held to glslang's Vulkan rules instead, and read
        // as Vulkan GLSL. Any other refusal is an error in the shader (a mistake in an
        // `#ifdef VULKAN`'s other branch, an OpenGL limit).
        if !errors.iter().any(|e| e.cause == Some(Cause::VulkanOnly)) {
            return Err(Failure::many(or_whole(errors, Code::OpenglGlsl, &text)));
        }
        return fallback_front_end(set, stage, expanded, vulkan_env)
            .map(|read| crate::front::Read {
                fallback: true,
                ..read
            })
            .map_err(|mut f| {
                for d in &mut f.diagnostics {
                    if d.code() == Code::NotTranspiled {
                        d.wrap(|said| Message::ValidNotTranspiled {
                            to: Vec::new(),
                            why: Box::new(Unwritten::Said(said)),
                        });
                    }
                }
                f
            });
    }
    let vulkan = vulkan.map_err(unrunnable)?;
    relaxed_vulkan_verdict(
        set,
        expanded,
        &version,
        (vulkan.ok, &vulkan.output),
        &limitation,
    )?;
    read_glslang_spirv(set, &expanded.defines, &vulkan.spirv, &limitation)
}

/// What glslang's relaxed Vulkan compile (`compiled`: whether it succeeded, its output) says of
/// an OpenGL shader its OpenGL rules accepted: a missing `main` is an error in the shader; any
/// other refusal is the path's `limitation`.
fn relaxed_vulkan_verdict(
    set: &ShaderSet,
    expanded: &Expanded,
    version: &GlVersion,
    compiled: (bool, &str),
    limitation: &dyn Fn(PathLimit) -> Diagnostic,
) -> Result<(), Failure> {
    let (ok, text) = compiled;
    let mut errors = parse_errors(set, expanded, text);
    // glslang's OpenGL check compiles without linking: a shader without `main` passes it,
    // and the relaxed Vulkan compile's link step is the first to say so. An error in the
    // shader (glslangValidator -l rejects it), at its `#version` line.
    // Only when it is glslang's one complaint: a compile error also fails the link step.
    if let Some(missing) = errors
        .iter()
        .find(|e| e.cause == Some(Cause::MissingEntryPoint))
        .filter(|_| {
            errors
                .iter()
                .all(|e| e.cause == Some(Cause::MissingEntryPoint))
        })
    {
        return Err(Failure::many(vec![
            Diagnostic::error(Message::NoMain {
                glslang: missing.message.clone(),
            })
            .at(expanded.version_line(set)),
        ]));
    }
    // When the version itself has no SPIR-V path (`#version 100`, 300 es, 120 …), glslang
    // goes on under another version and its follow-on errors (`varying` in 100) are bogus.
    let of_version = |e: &GlslangError| e.cause == Some(Cause::VersionDirective);
    if errors.iter().any(of_version) {
        errors.retain(of_version);
    }
    if !ok || !errors.is_empty() {
        let refused = |glslang: &str, whole: bool| {
            limitation(PathLimit::RelaxedVulkan {
                version: version.to_string(),
                glslang: glslang.to_string(),
                whole,
            })
        };
        if errors.is_empty() {
            // glslang failed without a line luz can read: its whole output.
            return Err(Failure::one(refused(text.trim(), true)));
        }
        return Err(Failure::many(
            errors
                .into_iter()
                .map(|e| {
                    let mut l = refused(&e.message, false);
                    l.location = e.location.or(l.location);
                    l
                })
                .collect(),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn version(text: &str) -> Option<(u32, Option<&'static str>)> {
        GlVersion::of(text).map(|v| {
            let p = v.profile.map(|p| &*Box::leak(p.into_boxed_str()));
            (v.number, p)
        })
    }

    #[test]
    fn opengl_glsl_is_told_from_vulkan_glsl_by_its_version_and_profile() {
        assert_eq!(version("#version 330 core\n"), Some((330, Some("core"))));
        assert_eq!(
            version("// a\n/* #version 450 */\n  #  version 120\n"),
            Some((120, None))
        );
        assert_eq!(
            version("#version 450 compatibility\n"),
            Some((450, Some("compatibility")))
        );
        assert_eq!(version("#version 310 es\n"), Some((310, Some("es"))));
        assert_eq!(version("#version 100\n"), Some((100, None)));
        // naga's own, no version, and what is no GLSL's: not this path.
        for text in [
            "#version 450\n",
            "#version 460 core\n",
            "#version 440\n",
            "void main() {}\n",
            "#version 999\n",
            "#version 330 smart\n",
            "#version 450 es\n",
            "#version 330 core extra\n",
        ] {
            assert_eq!(version(text), None, "{text}");
        }
    }
}
