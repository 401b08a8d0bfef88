//! glslangValidator as the front end, in place of naga's GLSL front end: glslang compiles the
//! expanded source to SPIR-V, and naga's SPIR-V front end reads that. From the naga module on,
//! such a shader goes through the same stages as any other (validation for the targets, WGSL,
//! SPIR-V and GLSL ES out, read back). Two kinds of shader take this path ([`FrontEnd::of`]):
//!
//! - OpenGL GLSL (`#version 330 core` and the like): [`crate::opengl`], glslang's OpenGL check
//!   and its relaxed Vulkan rules;
//! - Vulkan GLSL with f16 arithmetic (`#extension GL_EXT_shader_explicit_arithmetic_types_float16`,
//!   or `GL_EXT_shader_explicit_arithmetic_types`, `require` or `enable`): naga 30's GLSL front
//!   end reads the f16 types but has no f16 overloads of the built-in functions
//!   (`dot(f16vec3, f16vec3)` is "Unknown function"), while naga's SPIR-V front end reads the
//!   f16 SPIR-V glslang emits ([`half_front_end`]). glslang's strict Vulkan rules (`-V`): an
//!   error there is an error in the shader ([`Code::Glslang`]); what naga cannot read of
//!   glslang's SPIR-V is the path's limitation ([`Code::F16Path`]).
//!
//! glslangValidator (Debian package [`GLSLANG_PACKAGE`]) is required on both paths, whatever
//! `--external` says: it is the front end here, not an independent check. Its SPIR-V goes
//! through a [`luz_io::Scratch`] file, removed when done and when a signal stops the process.

use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use naga::valid::{Capabilities, ValidationFlags, Validator};

use crate::code::Code;
use crate::compile::{Failure, MAX_SPIRV_READ_BACK_COST, spirv_for_read_back, spirv_in_options};
use crate::diagnostic::Diagnostic;
use crate::external::{SPIRV_TARGET_ENV, compile_to_spirv, find_on_path, without_line_directives};
use crate::scan;
use crate::source::{Expanded, ShaderSet, Stage, expand};

/// The Debian package that brings glslangValidator.
pub const GLSLANG_PACKAGE: &str = "glslang-tools";

/// The extensions that give Vulkan GLSL f16 arithmetic (`float16_t`, `f16vec3`, their built-in
/// functions).
pub const F16_EXTENSIONS: &[&str] = &[
    "GL_EXT_shader_explicit_arithmetic_types_float16",
    "GL_EXT_shader_explicit_arithmetic_types",
    "GL_AMD_gpu_shader_half_float",
];

/// Which front end reads a shader, when it is not naga's GLSL front end.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrontEnd {
    /// OpenGL GLSL, told by its `#version` ([`crate::opengl`]).
    OpenGl,
    /// Vulkan GLSL that enables f16 arithmetic ([`half_front_end`]).
    Half,
}

impl FrontEnd {
    /// The glslang front end of an expanded shader, or `None` for naga's GLSL front end.
    pub fn of(expanded: &Expanded) -> Option<FrontEnd> {
        if crate::opengl::is_opengl(expanded) {
            Some(FrontEnd::OpenGl)
        } else if f16_extension(&expanded.text).is_some() {
            Some(FrontEnd::Half)
        } else {
            None
        }
    }

    /// What the shaders on this path are, for the summary.
    pub fn what(self) -> &'static str {
        match self {
            FrontEnd::OpenGl => "OpenGL GLSL",
            FrontEnd::Half => "f16 arithmetic",
        }
    }

    /// What the summary says of a shader on this path.
    pub fn describe(self) -> String {
        format!("{} through glslangValidator", self.what())
    }
}

/// `d` shown at the line that chose the path (the `#version` of OpenGL GLSL, the f16
/// `#extension`), its labels dropped: the module was read from glslang's SPIR-V, whose spans
/// are not places in the GLSL.
pub fn at_path_line(
    set: &ShaderSet,
    expanded: &Expanded,
    front: FrontEnd,
    mut d: Diagnostic,
) -> Diagnostic {
    let (location, line) = match front {
        FrontEnd::OpenGl => (crate::opengl::version_line(set, expanded), "#version"),
        FrontEnd::Half => (
            expanded.locate(set, f16_extension(&expanded.text).unwrap_or(0..0)),
            "f16 #extension",
        ),
    };
    d.labels.clear();
    d.location = Some(location);
    d.with_note(format!(
        "shown at the {line} line: naga read this module from glslang's SPIR-V, which holds no positions in the GLSL"
    ))
}

/// Whether glslang compiled the shader (its strict Vulkan rules, as an independent check, would
/// only repeat the front end, or refuse the loose uniforms OpenGL GLSL is allowed).
pub fn compiled_by_glslang(expanded: &Expanded) -> bool {
    FrontEnd::of(expanded).is_some()
}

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

/// The entry points of `set` that take a glslang front end, with it (their expansion without
/// defines; one whose expansion fails is not counted: its failure is reported as any shader's).
pub fn glslang_entries(set: &ShaderSet) -> Vec<(String, FrontEnd)> {
    set.entry_points()
        .into_iter()
        .filter_map(|(entry, _)| {
            let front = FrontEnd::of(&expand(set, &entry, &[]).ok()?)?;
            Some((entry, front))
        })
        .collect()
}

/// glslangValidator on PATH (looked up once per process).
pub fn glslang() -> Result<&'static Path, String> {
    static FOUND: OnceLock<Option<PathBuf>> = OnceLock::new();
    FOUND
        .get_or_init(|| find_on_path("glslangValidator"))
        .as_deref()
        .ok_or_else(|| {
            format!(
                "glslangValidator is required for OpenGL GLSL (`#version 330 core` and the like) and for Vulkan GLSL with f16 arithmetic, and is not on PATH; install it with `apt-get install -y {GLSLANG_PACKAGE}` (Debian package `{GLSLANG_PACKAGE}`)"
            )
        })
}

/// The check a command makes before its run: when `set` holds shaders that take a glslang
/// front end, glslangValidator must be on PATH. The error names the shaders and the package.
pub fn require_glslang(set: &ShaderSet) -> Result<(), String> {
    let entries = glslang_entries(set);
    if entries.is_empty() {
        return Ok(());
    }
    glslang().map(drop).map_err(|e| {
        let shown: Vec<String> = entries
            .iter()
            .map(|(entry, front)| format!("{} ({})", set.display_path(entry), front.describe()))
            .collect();
        format!("{e}: {}", shown.join(", "))
    })
}

/// How a path words its limitations: a diagnostic for a message.
pub(crate) type Limitation<'a> = &'a dyn Fn(String) -> Diagnostic;

/// naga's SPIR-V front end on glslang's SPIR-V, then naga's validator with every capability
/// (what only the targets lack is reported by the common validation stage, as for any
/// shader). A module too large to read, one naga cannot read and one it reads but rejects are
/// the path's limitations.
pub(crate) fn read_glslang_spirv(
    bytes: &[u8],
    limitation: Limitation,
) -> Result<naga::Module, Failure> {
    // naga's SPIR-V front end grows with functions × module-scope constants and globals: the
    // bound of the read-back (compile::spirv_for_read_back), duplicate null constants merged.
    let words = spirv_words(bytes);
    let readable = spirv_for_read_back(&words).map_err(|cost| {
        failure(vec![limitation(format!(
            "glslang's SPIR-V of this shader is too large for naga's SPIR-V front end, whose time and memory grow with functions × (module-scope constants + globals): {cost} here, past luz's limit of {MAX_SPIRV_READ_BACK_COST}"
        ))])
    })?;
    // naga reads bytes: glslang's own, or the merged module's.
    let merged: Vec<u8>;
    let readable_bytes = match &readable {
        std::borrow::Cow::Borrowed(_) => bytes,
        std::borrow::Cow::Owned(w) => {
            merged = w.iter().flat_map(|w| w.to_le_bytes()).collect();
            &merged
        }
    };
    let module = naga::front::spv::parse_u8_slice(readable_bytes, &spirv_in_options())
    .map_err(|e| {
        let d = if count_op(&words, OP_TYPE_SAMPLED_IMAGE) > 0 {
            limitation(format!(
                "naga's SPIR-V front end cannot read the SPIR-V glslang produced for this shader: it samples a texture through a combined image sampler (`sampler2D` and the like), which glslang emits as one `OpTypeSampledImage` uniform and naga's SPIR-V reader cannot load ({e})"
            ))
            .with_note(
                "luz's glslang path cannot carry a shader that declares a `sampler*` (alone, in an array or in a struct) until naga reads combined image samplers; a Vulkan GLSL shader that naga's GLSL front end reads (#version 450 with a separate `texture2D` and `sampler`, and no f16) can",
            )
        } else {
            limitation(format!(
                "naga's SPIR-V front end cannot read the SPIR-V glslang produced for this shader: {e}"
            ))
            .with_note("naga's SPIR-V front end does not read every construct glslang emits")
        };
        failure(vec![d])
    })?;
    if let Err(e) = Validator::new(ValidationFlags::all(), Capabilities::all()).validate(&module) {
        let message = error_with_cause(e.as_inner());
        let mut d = limitation(format!(
            "naga's validator rejects the module naga read from glslang's SPIR-V: {message}"
        ));
        if message.contains("Multiple bindings at location") {
            d = d.with_note(PARTIAL_LOCATIONS);
        }
        return Err(failure(vec![d]));
    }
    Ok(module)
}

/// Why two inputs or outputs share a location, and what to do.
const PARTIAL_LOCATIONS: &str = "when only some inputs or outputs of a stage have a layout(location), glslang's --auto-map-locations numbers the others from 0 as well, over the ones given: put a layout(location) on every `in` and `out` of the stage, or on none";

/// The front end of the f16 path: glslangValidator -V (its strict Vulkan rules) on the expanded
/// source, then naga's SPIR-V front end on its SPIR-V. glslang's errors are errors in the
/// shader (`glslang`, at their original lines); what naga cannot read is `f16-path`, at the
/// `#extension` line.
pub fn half_front_end(
    set: &ShaderSet,
    stage: Stage,
    expanded: &Expanded,
) -> Result<naga::Module, Failure> {
    let at_extension = || {
        let range = f16_extension(&expanded.text).unwrap_or(0..0);
        expanded.locate(set, range)
    };
    let limitation = |message: String| {
        Diagnostic::error(Code::F16Path, message)
            .at(at_extension())
            .with_note(
                "glslangValidator -V accepts the shader: this is a limitation of luz's f16 path (glslang to SPIR-V, then naga), not an error in the shader",
            )
    };
    let tool = glslang()
        .map_err(|e| failure(vec![Diagnostic::error(Code::F16Path, e).at(at_extension())]))?;
    let input = without_line_directives(&expanded.text);
    let compiled = compile_to_spirv(
        tool,
        &["-V", "--target-env", SPIRV_TARGET_ENV],
        stage,
        &input,
    )
    .map_err(|e| {
        failure(vec![
            Diagnostic::error(Code::Tool, format!("cannot run {}: {e}", tool.display()))
                .at(at_extension()),
        ])
    })?;
    let errors = crate::opengl::glslang_errors(set, expanded, Code::Glslang, &compiled.output);
    if !compiled.ok || !errors.is_empty() {
        return Err(failure(or_whole(errors, Code::Glslang, &compiled.output)));
    }
    read_glslang_spirv(&compiled.spirv, &limitation)
}

/// The errors, or when glslang failed without a line luz can read, its whole output as one.
pub(crate) fn or_whole(errors: Vec<Diagnostic>, code: Code, text: &str) -> Vec<Diagnostic> {
    if !errors.is_empty() {
        return errors;
    }
    vec![Diagnostic::error(
        code,
        format!("glslangValidator rejected the shader:\n{}", text.trim()),
    )]
}

pub(crate) fn failure(diagnostics: Vec<Diagnostic>) -> Failure {
    Failure {
        diagnostics,
        ..Failure::default()
    }
}

pub(crate) fn error_with_cause(e: &dyn std::error::Error) -> String {
    let mut message = e.to_string();
    let mut cur = e.source();
    while let Some(c) = cur {
        if c.source().is_none() {
            message.push_str(&format!(": {c}"));
        }
        cur = c.source();
    }
    message
}

const OP_TYPE_SAMPLED_IMAGE: u32 = 27;

/// The words of a SPIR-V module's little-endian bytes (a trailing partial word dropped).
pub(crate) fn spirv_words(bytes: &[u8]) -> Vec<u32> {
    bytes
        .chunks_exact(4)
        .map(|w| u32::from_le_bytes([w[0], w[1], w[2], w[3]]))
        .collect()
}

/// The number of instructions with opcode `op` of a SPIR-V module (0 for what is not SPIR-V).
fn count_op(words: &[u32], op: u32) -> usize {
    let mut i = 5;
    let mut count = 0;
    while i < words.len() {
        let word_count = (words[i] >> 16) as usize;
        if words[i] & 0xffff == op {
            count += 1;
        }
        i += word_count.max(1);
    }
    count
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

    #[test]
    fn instructions_are_counted_in_spirv_words() {
        let header = [0x0723_0203u32, 0x0001_0000, 0, 10, 0];
        // OpFunction (5 words), OpFunctionEnd (1), OpFunction again.
        let body = [
            5 << 16 | 54,
            1,
            2,
            0,
            3,
            1 << 16 | 56,
            5 << 16 | 54,
            1,
            2,
            0,
            3,
        ];
        let bytes: Vec<u8> = header
            .iter()
            .chain(&body)
            .flat_map(|w| w.to_le_bytes())
            .collect();
        const OP_FUNCTION: u32 = 54;
        assert_eq!(count_op(&spirv_words(&bytes), OP_FUNCTION), 2);
        assert_eq!(count_op(&spirv_words(b"not spir-v"), OP_FUNCTION), 0);
    }
}
