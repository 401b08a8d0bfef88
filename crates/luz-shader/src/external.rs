//! Khronos' own tools as independent checks: `glslangValidator -V` on every expanded GLSL source,
//! `spirv-val` on every SPIR-V module naga emits, and `glslangValidator` (OpenGL ES rules) on
//! every GLSL ES module naga emits.

use crate::code::Code;
use crate::diagnostic::Diagnostic;
use crate::front::naga_glsl::declaration;
use crate::front::opengl;
use crate::front::spirv::{spirv_bytes, spirv_words};
use crate::message::{Message, SpirvOf};
use crate::note::{self, Accepted, Note};
use crate::pipeline::Compiled;
use crate::source::{Expanded, ShaderSet, Stage};
use crate::target::{Target, VulkanEnv};
use crate::tool::glslang::{
    compile_to_spirv, errors as glslang_errors, or_whole, strict_vulkan, without_line_directives,
};
use crate::tool::glslang_many;
use crate::tool::khronos::cannot_run;
use crate::tool::khronos::{self, Tool, glslang};
use crate::tool::spirv_val;

/// When the external validators run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ExternalMode {
    /// When they are on PATH.
    #[default]
    Auto,
    /// Always; their absence is an error (CI).
    Require,
    /// Never: naga alone.
    Off,
}

/// The external tools found for this run: linked in, or binaries on PATH ([`khronos`]).
#[derive(Clone, Debug, Default)]
pub struct ExternalTools {
    pub spirv_val: Option<Tool>,
    pub glslang: Option<Tool>,
}

impl ExternalTools {
    /// The tools linked in, or looked up on PATH. With `Require`, a missing tool is an error
    /// that says which Debian package brings it.
    pub fn find(mode: ExternalMode) -> Result<ExternalTools, String> {
        // What the environment asks of the tools is checked whatever the mode: a bad value is
        // an error even in a run that calls no tool.
        khronos::check_environment()?;
        if mode == ExternalMode::Off {
            return Ok(ExternalTools::default());
        }
        let tools = ExternalTools {
            spirv_val: khronos::spirv_val().map_err(|e| e.to_string())?.cloned(),
            // The one lookup of glslang, which the glslang front ends share.
            glslang: glslang().ok().cloned(),
        };
        if mode == ExternalMode::Require {
            let mut missing = Vec::new();
            if tools.spirv_val.is_none() {
                missing.push("spirv-val (Debian package `spirv-tools`)");
            }
            if tools.glslang.is_none() {
                missing.push("glslangValidator (Debian package `glslang-tools`)");
            }
            if !missing.is_empty() {
                return Err(format!(
                    "--external require: not found on PATH: {}; install with `apt-get install -y spirv-tools glslang-tools`, or run with --external auto|off",
                    missing.join(", ")
                ));
            }
        }
        Ok(tools)
    }

    /// The tools that will run, for the summary line.
    pub fn names(&self) -> Vec<&'static str> {
        let mut out = Vec::new();
        if self.glslang.is_some() {
            out.push("glslangValidator");
        }
        if self.spirv_val.is_some() {
            out.push("spirv-val");
        }
        out
    }

    /// glslangValidator on naga's GLSL output of each (stage, text), in as few processes as
    /// it allows ([`glslang_many`]); nothing when glslangValidator is not there. The
    /// diagnostics are not yet placed in a permutation.
    pub fn check_glsl_out(&self, outputs: &[(Stage, &str)]) -> Vec<Vec<Diagnostic>> {
        let Some(tool) = &self.glslang else {
            return vec![Vec::new(); outputs.len()];
        };
        glslang_many::check_many(tool, outputs)
            .into_iter()
            .map(|answer| glsl_out_verdict(tool, answer))
            .collect()
    }

    /// Runs every available tool on one compiled permutation, for Vulkan `vulkan`, but
    /// glslangValidator on naga's GLSL output, which [`ExternalTools::check_glsl_out`] runs on
    /// many permutations at once.
    pub fn check_but_glsl_out(
        &self,
        set: &ShaderSet,
        compiled: &Compiled,
        vulkan: VulkanEnv,
    ) -> Vec<Diagnostic> {
        let mut out = Vec::new();
        // A shader that glslang compiled itself (a glslang front end) is not compiled again:
        // for an f16 one it would repeat the front end; an OpenGL one's loose uniforms its
        // strict Vulkan rules would refuse.
        if let Some(glslang) = &self.glslang
            && !compiled.front.through_glslang()
        {
            let (verdict, theirs) = run_glslang(glslang, set, compiled, vulkan);
            if let (Some(theirs), Some(ours)) = (theirs, compiled.spirv()) {
                out.extend(layout_mismatches(
                    set,
                    compiled,
                    ours,
                    &spirv_words(&theirs),
                ));
            }
            out.extend(verdict);
        }
        // Each target's output, by the Khronos tool that reads it.
        for target in Target::ALL {
            match target {
                Target::Spirv => {
                    if let (Some(tool), Some(spirv)) = (&self.spirv_val, compiled.spirv()) {
                        out.extend(run_spirv_val(tool, spirv, vulkan));
                    }
                }
                // No Khronos tool reads WGSL: naga's read-back is its check. The GLSL
                // output's check is `check_glsl_out`.
                Target::Glsl | Target::Wgsl => {}
            }
        }
        let p = &compiled.permutation;
        out.into_iter()
            .map(|d| d.in_permutation(&p.shader, &p.name, &p.defines))
            .collect()
    }

    /// What the Khronos tools say of a permutation that naga rejected, so that a user can tell
    /// a real error from a limitation of naga: `None` when glslangValidator is not available;
    /// else whether it accepts the expanded source, and when it does (and spirv-val is
    /// available), spirv-val's verdict on the SPIR-V glslang compiled it to (written to a
    /// temporary file, removed when done). `Some(Err(_))`: a tool could not be run, crashed
    /// or timed out (a `tool` diagnostic, not a verdict).
    pub fn second_opinion(
        &self,
        stage: Stage,
        expanded: &Expanded,
        vulkan: VulkanEnv,
    ) -> Option<Result<SecondOpinion, Box<Diagnostic>>> {
        let glslang = self.glslang.as_ref()?;
        Some(khronos_opinion(
            glslang,
            self.spirv_val.as_ref(),
            stage,
            expanded,
            vulkan,
        ))
    }
}

/// The Khronos tools' verdict on a permutation of a stage naga has none of (geometry,
/// tessellation, mesh, ray tracing): for OpenGL GLSL, glslangValidator's OpenGL rules; else
/// glslangValidator -V for `vulkan` (or the oldest Vulkan that has the stage, if later), then
/// spirv-val (when `spirv_val` is there) on its SPIR-V. `Ok`: what accepted it, for the note;
/// `Err`: the errors, at the user's lines.
pub fn without_naga(
    set: &ShaderSet,
    stage: Stage,
    expanded: &Expanded,
    vulkan: VulkanEnv,
    spirv_val: Option<&Tool>,
) -> Result<Note, Vec<Diagnostic>> {
    let at_main = || expanded.best_place(set);
    let unrunnable = |tool: &Tool, e: &dyn std::fmt::Display| {
        let d = cannot_run(tool, e);
        vec![d.at(at_main())]
    };
    let glslang = glslang().map_err(|why| {
        vec![
            Diagnostic::error(Message::ToolUnavailable {
                code: Code::Tool,
                why: why.clone(),
            })
            .at(at_main()),
        ]
    })?;
    let input = without_line_directives(&expanded.text);
    if opengl::is_opengl(expanded) {
        let (ok, text) =
            glslang_many::check_one(glslang, stage, &input).map_err(|e| unrunnable(glslang, &e))?;
        let errors = glslang_errors(set, expanded, Code::OpenglGlsl, &text);
        if !ok || !errors.is_empty() {
            return Err(or_whole(errors, Code::OpenglGlsl, &text));
        }
        return Ok(Note::Accepted(Accepted::OpenGl));
    }
    let vulkan = vulkan.max(stage.min_vulkan());
    let compiled = compile_to_spirv(glslang, strict_vulkan(vulkan), stage, &input)
        .map_err(|e| unrunnable(glslang, &e))?;
    if !compiled.ok {
        let errors = glslang_errors(set, expanded, Code::Glslang, &compiled.output);
        return Err(or_whole(errors, Code::Glslang, &compiled.output));
    }
    let Some(spirv_val) = spirv_val else {
        return Ok(Note::Accepted(Accepted::Vulkan {
            vulkan,
            spirv_val: false,
        }));
    };
    match spirv_val::verdict(spirv_val, &compiled.spirv, vulkan) {
        Ok(Ok(())) => Ok(Note::Accepted(Accepted::Vulkan {
            vulkan,
            spirv_val: true,
        })),
        Ok(Err(text)) => Err(vec![
            Diagnostic::error(Message::SpirvValRejects {
                vulkan,
                of: SpirvOf::Glslang {
                    stage: stage.to_string(),
                },
                output: text,
            })
            .at(at_main()),
        ]),
        Err(e) => Err(unrunnable(spirv_val, &e)),
    }
}

/// The Khronos tools' opinion of a permutation naga rejected ([`ExternalTools::second_opinion`]).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum SecondOpinion {
    /// `glslangValidator -V` rejects the expanded source too; its output.
    GlslangRejects { output: String },
    /// `glslangValidator -V` accepts it; `spirv_val` is spirv-val's verdict on the SPIR-V
    /// glslang emitted (`Err` holds its message), or `None` when spirv-val is not available.
    GlslangAccepts {
        spirv_val: Option<Result<(), String>>,
    },
}

impl SecondOpinion {
    /// Whether the Khronos tools accept the shader: glslangValidator does, and spirv-val (when
    /// it ran) accepts glslang's SPIR-V.
    pub fn accepts(&self) -> bool {
        matches!(
            self,
            SecondOpinion::GlslangAccepts {
                spirv_val: None | Some(Ok(()))
            }
        )
    }

    /// The note each of naga's diagnostics gets (spirv-val ran for `vulkan`).
    pub fn note(&self, vulkan: VulkanEnv) -> Note {
        Note::SecondOpinion(match self {
            SecondOpinion::GlslangRejects { .. } => note::SecondOpinion::GlslangRejects,
            SecondOpinion::GlslangAccepts { spirv_val } => note::SecondOpinion::GlslangAccepts {
                vulkan,
                spirv_val: spirv_val.clone(),
            },
        })
    }
}

/// [`ExternalTools::second_opinion`] with the tools found.
fn khronos_opinion(
    glslang: &Tool,
    spirv_val: Option<&Tool>,
    stage: Stage,
    expanded: &Expanded,
    vulkan: VulkanEnv,
) -> Result<SecondOpinion, Box<Diagnostic>> {
    let unrunnable = |tool: &Tool, e: &dyn std::fmt::Display| Box::new(cannot_run(tool, e));
    // glslang's SPIR-V goes to a scratch folder of luz_io's (compile_to_spirv): removed when
    // done, and when a signal stops the run.
    let input = without_line_directives(&expanded.text);
    let compiled = compile_to_spirv(glslang, strict_vulkan(vulkan), stage, &input)
        .map_err(|e| unrunnable(glslang, &e))?;
    if !compiled.ok {
        return Ok(SecondOpinion::GlslangRejects {
            output: compiled.output,
        });
    }
    let Some(spirv_val) = spirv_val else {
        return Ok(SecondOpinion::GlslangAccepts { spirv_val: None });
    };
    let verdict = spirv_val::verdict(spirv_val, &compiled.spirv, vulkan)
        .map_err(|e| unrunnable(spirv_val, &e))?;
    Ok(SecondOpinion::GlslangAccepts {
        spirv_val: Some(verdict.map_err(|text| one_line(&text))),
    })
}

/// Each buffer whose layout naga's SPIR-V (`ours`) and glslangValidator's (`theirs`) give
/// differently ([`crate::spirv_layout`]), as a `layout-mismatch` at the buffer's declaration.
fn layout_mismatches(
    set: &ShaderSet,
    compiled: &Compiled,
    ours: &[u32],
    theirs: &[u32],
) -> Vec<Diagnostic> {
    use crate::spirv_layout::{BufferKey, buffers, first_difference};
    let theirs = buffers(theirs);
    let mut out = Vec::new();
    for buffer in buffers(ours) {
        let Some(diff) = theirs
            .iter()
            .find(|b| b.key == buffer.key)
            .and_then(|b| first_difference(&buffer, b))
        else {
            continue;
        };
        let mut d = Diagnostic::error(Message::LayoutMismatch {
            block: buffer.name.clone(),
            diff,
        })
        .with_note(
            "naga's GLSL front end computes the block's layout itself: data laid out as glslang, the Khronos reference front end, lays it out is misread through naga's SPIR-V (spirv-val checks each module alone and cannot see this)",
        );
        // The block's declaration: the global naga bound the same way.
        let declared = compiled
            .module
            .global_variables
            .iter()
            .find(|(_, g)| match buffer.key {
                BufferKey::PushConstant => g.space == naga::AddressSpace::Immediate,
                BufferKey::Binding {
                    set: group,
                    binding,
                } => g.binding == Some(naga::ResourceBinding { group, binding }),
            });
        d = d.at(declaration(
            set,
            &compiled.expanded,
            &compiled.module,
            declared.map(|(h, _)| h),
        ));
        out.push(d);
    }
    out
}

/// A tool's multi-line output as one line, for a note.
fn one_line(text: &str) -> String {
    text.lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join(" ")
}

/// `glslangValidator -V` on the expanded source (its SPIR-V in a scratch folder of
/// luz_io's, removed when done and on a signal): no diagnostic and its SPIR-V when it accepts.
fn run_glslang(
    tool: &Tool,
    set: &ShaderSet,
    compiled: &Compiled,
    vulkan: VulkanEnv,
) -> (Vec<Diagnostic>, Option<Vec<u8>>) {
    let expanded = &compiled.expanded;
    let input = without_line_directives(&expanded.text);
    let compiled = match compile_to_spirv(tool, strict_vulkan(vulkan), compiled.stage, &input) {
        Ok(compiled) => compiled,
        Err(e) => {
            let d = cannot_run(tool, &e);
            return (vec![d], None);
        }
    };
    if compiled.ok {
        return (Vec::new(), Some(compiled.spirv));
    }
    let errors = glslang_errors(set, expanded, Code::Glslang, &compiled.output);
    (or_whole(errors, Code::Glslang, &compiled.output), None)
}

fn run_spirv_val(tool: &Tool, spirv: &[u32], vulkan: VulkanEnv) -> Vec<Diagnostic> {
    let bytes = spirv_bytes(spirv);
    match spirv_val::verdict(tool, &bytes, vulkan) {
        Ok(Ok(())) => Vec::new(),
        Ok(Err(output)) => vec![Diagnostic::error(Message::SpirvValRejects {
            vulkan,
            of: SpirvOf::Naga,
            output,
        })],
        Err(e) => vec![cannot_run(tool, &e)],
    }
}

/// glslangValidator on naga's GLSL output, with the rules of its `#version` (no `-V`: OpenGL
/// or OpenGL ES semantics, as a GL driver compiles it).
#[cfg(test)]
fn run_glslang_on_glsl_out(tool: &Tool, stage: Stage, glsl: &str) -> Vec<Diagnostic> {
    glsl_out_verdict(tool, glslang_many::check_one(tool, stage, glsl))
}

/// The diagnostics of glslangValidator's answer on naga's GLSL output.
fn glsl_out_verdict(tool: &Tool, answer: std::io::Result<(bool, String)>) -> Vec<Diagnostic> {
    match answer {
        Ok((true, _)) => Vec::new(),
        Ok((false, text)) => vec![Diagnostic::error(Message::GlslangRejectsGlslOut {
            output: text.trim().to_string(),
        })],
        Err(e) => vec![cannot_run(tool, &e)],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// glslangValidator is installed wherever the tests run (`.ci/run`): not found is a failure.
    fn binary() -> Tool {
        Tool::Binary(
            crate::tool::process::find_on_path("glslangValidator").expect(
                "glslangValidator on PATH (Debian package glslang-tools; `.ci/run` installs it)",
            ),
        )
    }

    /// glslang as linked in (`.ci/run` installs glslang-dev): not linked is a failure.
    fn linked() -> Tool {
        let tool = khronos::glslang().expect("glslang linked in").clone();
        assert!(matches!(tool, Tool::Linked(_)), "{tool}");
        tool
    }

    #[test]
    fn glslang_holds_naga_s_glsl_es_output_to_the_es_rules() {
        for glslang in [binary, linked] {
            es_rules(glslang);
        }
    }

    fn es_rules(glslang: fn() -> Tool) {
        let good = "#version 320 es\nprecision highp float;\nlayout(location = 0) out vec4 c;\nvoid main() { c = vec4(1.0); }\n";
        let d = run_glslang_on_glsl_out(&glslang(), Stage::Fragment, good);
        assert!(d.is_empty(), "{d:?}");
        // `double` is desktop GLSL: an ES compiler refuses it.
        let bad = "#version 320 es\nprecision highp float;\nlayout(location = 0) out vec4 c;\nvoid main() { double d = 1.0; c = vec4(float(d)); }\n";
        let d = run_glslang_on_glsl_out(&glslang(), Stage::Fragment, bad);
        assert_eq!(d.len(), 1, "{d:?}");
        let Message::GlslangRejectsGlslOut { output } = &d[0].message else {
            panic!("{:?}", d[0].message);
        };
        assert!(output.contains("0:4:"), "{output}");
    }
}
