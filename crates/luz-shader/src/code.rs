//! The diagnostic codes: which check made a finding. One enum holds, per code, its stable
//! string (what JSON lines and SARIF carry), a short description and a longer help text (the
//! SARIF rules). The table in docs/validate.md ("### Codes") documents the same codes; the test
//! `tests/codes_documented.rs` keeps the two in step.

use std::fmt;

use serde::{Serialize, Serializer};

/// A diagnostic code. Its string ([`Code::as_str`]) is stable: consumers of the JSON lines and
/// of SARIF match on it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Code {
    Glsl,
    Validate,
    Include,
    IncludeCycle,
    NotUtf8,
    BadCharacter,
    EmptyFile,
    Limit,
    WgslOut,
    SpirvOut,
    GlslOut,
    WgslReparse,
    WgslRevalidate,
    SpirvReparse,
    SpirvRevalidate,
    TargetUnsupported,
    NotTranspiled,
    ReadBackSkipped,
    Glslang,
    SpirvVal,
    LayoutMismatch,
    OpenglGlsl,
    OpenglPath,
    F16Path,
    Pragma,
    GlslangGlslOut,
    Tool,
    Internal,
    Snapshot,
}

impl Code {
    /// Every code, in pipeline order.
    pub const ALL: [Code; 29] = [
        Code::Glsl,
        Code::Validate,
        Code::Include,
        Code::IncludeCycle,
        Code::NotUtf8,
        Code::BadCharacter,
        Code::EmptyFile,
        Code::Limit,
        Code::WgslOut,
        Code::SpirvOut,
        Code::GlslOut,
        Code::WgslReparse,
        Code::WgslRevalidate,
        Code::SpirvReparse,
        Code::SpirvRevalidate,
        Code::TargetUnsupported,
        Code::NotTranspiled,
        Code::ReadBackSkipped,
        Code::Glslang,
        Code::SpirvVal,
        Code::LayoutMismatch,
        Code::OpenglGlsl,
        Code::OpenglPath,
        Code::F16Path,
        Code::Pragma,
        Code::GlslangGlslOut,
        Code::Tool,
        Code::Internal,
        Code::Snapshot,
    ];

    /// The stable string: `glsl`, `include-cycle`, …
    pub const fn as_str(self) -> &'static str {
        match self {
            Code::Glsl => "glsl",
            Code::Validate => "validate",
            Code::Include => "include",
            Code::IncludeCycle => "include-cycle",
            Code::NotUtf8 => "not-utf8",
            Code::BadCharacter => "bad-character",
            Code::EmptyFile => "empty-file",
            Code::Limit => "limit",
            Code::WgslOut => "wgsl-out",
            Code::SpirvOut => "spirv-out",
            Code::GlslOut => "glsl-out",
            Code::WgslReparse => "wgsl-reparse",
            Code::WgslRevalidate => "wgsl-revalidate",
            Code::SpirvReparse => "spirv-reparse",
            Code::SpirvRevalidate => "spirv-revalidate",
            Code::TargetUnsupported => "target-unsupported",
            Code::NotTranspiled => "not-transpiled",
            Code::ReadBackSkipped => "read-back-skipped",
            Code::Glslang => "glslang",
            Code::SpirvVal => "spirv-val",
            Code::LayoutMismatch => "layout-mismatch",
            Code::OpenglGlsl => "opengl-glsl",
            Code::OpenglPath => "opengl-path",
            Code::F16Path => "f16-path",
            Code::Pragma => "pragma",
            Code::GlslangGlslOut => "glslang-glsl-out",
            Code::Tool => "tool",
            Code::Internal => "internal",
            Code::Snapshot => "snapshot",
        }
    }

    /// The code whose string is `s`.
    pub fn from_name(s: &str) -> Option<Code> {
        Code::ALL.into_iter().find(|c| c.as_str() == s)
    }

    /// One line: what failed.
    pub const fn description(self) -> &'static str {
        match self {
            Code::Glsl => "naga's GLSL front end rejects the source",
            Code::Validate => "naga's validator rejects the module",
            Code::Include => "an #include cannot be resolved",
            Code::IncludeCycle => "includes form a cycle",
            Code::NotUtf8 => "a source file (or its name) is not UTF-8",
            Code::BadCharacter => "a source file holds a control character (a NUL byte)",
            Code::EmptyFile => "a shader file is empty",
            Code::Limit => "a shader passes one of luz's stated bounds",
            Code::WgslOut => "naga cannot emit the module as WGSL",
            Code::SpirvOut => "naga cannot emit the module as SPIR-V",
            Code::GlslOut => "naga cannot emit the module as GLSL ES",
            Code::WgslReparse => "the emitted WGSL does not read back",
            Code::WgslRevalidate => "the emitted WGSL does not validate",
            Code::SpirvReparse => "the emitted SPIR-V does not read back",
            Code::SpirvRevalidate => "the emitted SPIR-V does not validate",
            Code::TargetUnsupported => "a target (WGSL, SPIR-V) cannot express the shader",
            Code::NotTranspiled => {
                "the Khronos tools accept the shader, and naga cannot carry it to the targets"
            }
            Code::ReadBackSkipped => "a warning: the SPIR-V of a large module was not read back",
            Code::Glslang => "glslang -V rejects the expanded source",
            Code::SpirvVal => "spirv-val rejects the emitted SPIR-V",
            Code::LayoutMismatch => {
                "naga's SPIR-V lays out a buffer otherwise than glslang's for the same GLSL"
            }
            Code::OpenglGlsl => "glslang's OpenGL rules reject an OpenGL GLSL shader",
            Code::OpenglPath => {
                "the OpenGL path (glslang to SPIR-V, then naga) cannot carry an OpenGL GLSL shader"
            }
            Code::F16Path => {
                "the f16 path (glslang to SPIR-V, then naga) cannot carry a Vulkan GLSL shader with f16 arithmetic"
            }
            Code::Pragma => "a `#pragma luz` line luz cannot read",
            Code::GlslangGlslOut => "glslang rejects the GLSL ES naga emitted",
            Code::Tool => "an external tool crashed, hung or could not be run (exit 2)",
            Code::Internal => "naga or luz panicked (a bug, not the shader's fault)",
            Code::Snapshot => "the emitted code differs from its reviewed snapshot",
        }
    }

    /// A paragraph: what the check is, and what to do about a finding.
    // Long: one arm per code, the help texts side by side, as docs/validate.md lists them.
    pub const fn help(self) -> &'static str {
        match self {
            Code::Glsl => {
                "naga's GLSL front end (GLSL 450) could not parse the shader after its includes \
                 were resolved and the permutation's defines written after #version: a syntax \
                 error, an unknown identifier or field, or a construct naga does not support. The \
                 location is in the original file; fix the source there."
            }
            Code::Validate => {
                "naga parsed the shader, but its validator (all ValidationFlags) rejects the \
                 module: a type mismatch, an invalid expression or a misuse of a binding. The \
                 message names the function and the cause; the notes give the chain of causes."
            }
            Code::Include => {
                "An #include \"file\" could not be resolved: the file is missing, the path leaves \
                 the shader root, or the directive is malformed. Paths are relative to the \
                 including file, and includes are read even inside an inactive #if block."
            }
            Code::IncludeCycle => {
                "Files include each other in a cycle; the message lists the chain. Guard shared \
                 files with #ifndef / #define, or break the cycle."
            }
            Code::NotUtf8 => {
                "A source file is not valid UTF-8; the location is the first invalid byte. Save \
                 GLSL sources as UTF-8 (or ASCII). A file whose name is not UTF-8 is not read \
                 and reported under this code too: rename it."
            }
            Code::BadCharacter => {
                "A source file holds a control character other than tab, line feed, carriage \
                 return, vertical tab and form feed (a NUL byte, say): GLSL allows none. The \
                 location is the character; remove it."
            }
            Code::Limit => {
                "The shader passes one of the bounds luz states (docs/robustness.md): its \
                 expansion is larger than 4 MiB or resolves more than 10,000 includes, brackets nest deeper than 256, one statement \
                 has more than 200,000 operands, expanding its macros adds more than 2^20 tokens, \
                 or it has more than 100,000 blocks ({}, if, loops, switch). \
                 They keep a hostile input from exhausting the stack, the memory or the time of \
                 a run; split the shader or guard its includes."
            }
            Code::EmptyFile => {
                "An entry point (.vert, .frag, .comp) is empty: a shader needs at least \
                 #version 450 and a main function."
            }
            Code::WgslOut => {
                "naga validated the module but its WGSL back end could not write it: a \
                 limitation of naga's WGSL writer. Report it with the expanded source \
                 (--emit DIR)."
            }
            Code::SpirvOut => {
                "naga validated the module but its SPIR-V back end could not write it: a \
                 limitation of naga's SPIR-V writer. Report it with the expanded source \
                 (--emit DIR)."
            }
            Code::GlslOut => {
                "naga validated the module but its GLSL back end could not write it as GLSL ES \
                 3.20 (what wgpu's GL backend runs): a limitation of naga's GLSL writer. \
                 Report it with the expanded source (--emit DIR)."
            }
            Code::WgslReparse => {
                "The WGSL that naga emitted does not parse with naga's own WGSL front end: the \
                 round trip is broken (a naga bug). The labels point into the emitted WGSL."
            }
            Code::WgslRevalidate => {
                "The WGSL that naga emitted parses back but the resulting module does not \
                 validate (a naga bug). The location is in the emitted WGSL."
            }
            Code::SpirvReparse => {
                "The SPIR-V that naga emitted does not parse with naga's own SPIR-V front end: \
                 the round trip is broken (a naga bug)."
            }
            Code::SpirvRevalidate => {
                "The SPIR-V that naga emitted parses back but the resulting module does not \
                 validate in naga (a naga bug)."
            }
            Code::NotTranspiled => {
                "A warning, not an error: naga rejects the shader, and glslang -V \
                 accepts it (and spirv-val its SPIR-V, when it is there): the shader is valid, \
                 and naga cannot read, validate or write it, so no target was written for it. \
                 The message names the part of naga (its GLSL front end, its validator, a \
                 writer) and its words, at the construct. --deny-not-transpiled makes it an \
                 error, for a project that needs every target written."
            }
            Code::TargetUnsupported => {
                "The shader is valid, but one of the targets it is validated for cannot express \
                 it: WGSL has no gl_PointSize and no f64, say, and naga's WGSL writer cannot \
                 keep std140's stride of 16 for an array in a uniform block. If you do not \
                 target it, choose \
                 the targets with --targets (spirv, wgsl, glsl, comma-separated); all three \
                 are checked by default."
            }
            Code::ReadBackSkipped => {
                "A warning, not an error: naga's SPIR-V front end takes time and memory that \
                 grow with the module's functions × its module-scope constants and globals, \
                 and this module is past luz's bound (1,000,000) even with its duplicate null \
                 constants merged: many functions with distinct constants; or it walks the \
                 enclosing blocks for each value a nested block uses, and this module's \
                 statements × their depth are past 100,000,000 (a long else-if or ?: chain). \
                 Its SPIR-V was not read back by naga; spirv-val still checks it when it runs."
            }
            Code::Glslang => {
                "Khronos' reference compiler, glslang -V, rejects the expanded source \
                 that naga accepted: the shader relies on something naga allows and the \
                 specification does not. The line is mapped back to the original file; the \
                 column is that of the token glslang quotes."
            }
            Code::SpirvVal => {
                "Khronos' spirv-val (--target-env vulkan1.1) rejects the SPIR-V that naga \
                 emitted: the module would be refused by a Vulkan driver."
            }
            Code::LayoutMismatch => {
                "naga's GLSL front end computes std140 and std430 layouts itself, and for this \
                 buffer its SPIR-V has another member offset or stride than the SPIR-V \
                 glslang (the Khronos reference front end) compiles from the same \
                 source: data laid out as the one expects is misread by the other. spirv-val \
                 checks each module on its own and cannot see it. naga's layout is the one \
                 luz emits (and wgpu runs); until naga agrees, reorder or pad the block's \
                 members until both compilers give the same offsets, which this check then \
                 confirms."
            }
            Code::OpenglGlsl => {
                "The shader is OpenGL GLSL (#version 330 core and the like: a version naga's \
                 GLSL front end does not read), and glslang, with its OpenGL rules, \
                 rejects it: an error in the shader. The line is mapped back to the original \
                 file; the column is that of the token glslang quotes."
            }
            Code::OpenglPath => {
                "glslang's OpenGL rules accept the OpenGL GLSL shader, but luz's path \
                 for it cannot carry it on: glslang's relaxed Vulkan rules (-V -R) do not \
                 compile it to SPIR-V (desktop GLSL before 140, the compatibility profile, ES \
                 before 310), naga's SPIR-V front end cannot read what glslang produced \
                 (samplers inside structs), or naga's validator rejects that module. A \
                 limitation of the path, not an error in the shader. Also reported when \
                 glslang (linked in, or glslangValidator from the Debian package glslang-tools), \
                 which the path needs, cannot be run."
            }
            Code::F16Path => {
                "The shader is Vulkan GLSL with f16 arithmetic (it enables \
                 GL_EXT_shader_explicit_arithmetic_types_float16): naga's GLSL front end reads \
                 the f16 types but has no f16 overloads of the built-in functions, so luz \
                 compiles it with glslang -V to SPIR-V and reads that with naga's \
                 SPIR-V front end. glslang accepts the shader (an error there is `glslang`), \
                 but naga cannot read glslang's SPIR-V, or naga's validator rejects what it \
                 read: a limitation of the path, not an error in the shader. Also reported \
                 when glslang (linked in, or glslangValidator from the Debian package \
                 glslang-tools), which the path needs, cannot be run."
            }
            Code::Pragma => {
                "A `#pragma luz` line names what luz does not know. The one luz reads is \
                 `#pragma luz targets(spirv, wgsl)`: the targets the file is meant for, which \
                 narrow those of the run (--targets) for this shader. Other #pragma lines are \
                 left to the compilers, which ignore what they do not know."
            }
            Code::GlslangGlslOut => {
                "Khronos' glslang, with the OpenGL ES rules of the #version naga wrote \
                 (320 es), rejects the GLSL ES that naga emitted for wgpu's GL backend: a GL \
                 driver would refuse it too (a naga bug). The message quotes glslang's lines \
                 of the emitted GLSL (--emit DIR writes it)."
            }
            Code::Tool => {
                "An external tool luz runs (glslang, spirv-val: linked in, or binaries) could not be run, \
                 crashed (was killed by a signal) or ran longer than luz's timeout (60 s) and \
                 was stopped: a failure of the tool, not a verdict on the shader. The run exits \
                 with 2."
            }
            Code::Internal => {
                "naga or luz panicked while checking this permutation. This is a bug in naga or \
                 in luz, not in the shader: report it with the expanded source (--emit DIR). \
                 The run goes on with the other permutations."
            }
            Code::Snapshot => {
                "The emitted WGSL or SPIR-V of a snapshotted permutation differs from its \
                 reviewed insta snapshot, has none, or a snapshot file is not referenced by any \
                 permutation. Review the change with cargo insta review."
            }
        }
    }
}

impl fmt::Display for Code {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl Serialize for Code {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(self.as_str())
    }
}

impl PartialEq<&str> for Code {
    fn eq(&self, other: &&str) -> bool {
        self.as_str() == *other
    }
}

impl From<Code> for String {
    fn from(code: Code) -> String {
        code.as_str().to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_code_has_a_distinct_string_that_reads_back() {
        let mut names: Vec<&str> = Code::ALL.iter().map(|c| c.as_str()).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), Code::ALL.len());
        for code in Code::ALL {
            assert_eq!(Code::from_name(code.as_str()), Some(code));
            assert!(!code.description().is_empty() && !code.help().is_empty());
        }
        assert_eq!(Code::from_name("nope"), None);
    }

    #[test]
    fn codes_serialize_as_their_strings() {
        assert_eq!(
            serde_json::to_string(&Code::IncludeCycle).unwrap(),
            "\"include-cycle\""
        );
        assert_eq!(Code::SpirvVal.to_string(), "spirv-val");
    }
}
