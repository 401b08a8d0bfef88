//! OpenGL GLSL in: `#version 330 core` and the like (loose `uniform` variables, no
//! `layout(location)`, no bindings), which naga's GLSL front end does not read.
//!
//! Such a shader is recognized by its `#version` line ([`GlVersion::of`]) and taken through
//! glslangValidator twice, in parallel: once with its OpenGL rules (an error there is an error
//! in the shader, [`Code::OpenglGlsl`], at its original file and line), and once with its
//! relaxed Vulkan rules (`-V -R --auto-map-locations --auto-map-bindings`) to SPIR-V, which
//! naga's SPIR-V front end reads. The module then goes through the same stages as a Vulkan
//! GLSL shader's (validation, WGSL and SPIR-V out, both read back). What the path cannot carry
//! although glslang's OpenGL rules accept it (a version glslang does not compile to SPIR-V,
//! samplers inside structs that naga's SPIR-V front end cannot read) is [`Code::OpenglPath`]: a
//! limitation of the path, not an error in the shader.
//!
//! glslangValidator is required for this path (Debian package [`GLSLANG_PACKAGE`]), whatever
//! `--external` says: it is the front end here, not an independent check.

use std::process::Command;

use crate::code::Code;
use crate::compile::Failure;
use crate::diagnostic::{Diagnostic, Location};
use crate::external::{
    compile_to_spirv, glslang_location, run_with_input, without_line_directives,
};
use crate::glslang_front::{
    FrontEnd, failure, glslang, glslang_entries, or_whole, read_glslang_spirv,
};
use crate::scan;
use crate::source::{Expanded, ShaderSet, Stage};

pub use crate::glslang_front::{GLSLANG_PACKAGE, require_glslang};

/// glslangValidator's arguments for the relaxed Vulkan path: OpenGL-style GLSL to SPIR-V, with
/// the default uniform block, locations and bindings assigned by glslang.
pub const RELAXED_VULKAN_ARGS: &[&str] =
    &["-V", "-R", "--auto-map-locations", "--auto-map-bindings"];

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

/// The entry points of `set` that are OpenGL GLSL (their expansion without defines; one whose
/// expansion fails is not counted: its failure is reported as any shader's).
pub fn opengl_entries(set: &ShaderSet) -> Vec<String> {
    glslang_entries(set)
        .into_iter()
        .filter(|(_, front)| *front == FrontEnd::OpenGl)
        .map(|(entry, _)| entry)
        .collect()
}

/// The front end of the OpenGL path: glslang's OpenGL check and its relaxed Vulkan compile of
/// the expanded source, then naga's SPIR-V front end on that SPIR-V. Each error at its place in the original files.
pub fn front_end(
    set: &ShaderSet,
    stage: Stage,
    expanded: &Expanded,
) -> Result<naga::Module, Failure> {
    let version = GlVersion::of(&expanded.text).expect("an OpenGL shader");
    let at_version = || version_line(set, expanded);
    let limitation = |message: String| {
        Diagnostic::error(Code::OpenglPath, message)
            .at(at_version())
            .with_note(
                "glslangValidator's OpenGL rules accept the shader: this is a limitation of luz's OpenGL path (glslang to SPIR-V, then naga), not an error in the shader"
            )
    };
    let tool = glslang().map_err(|e| {
        failure(vec![
            Diagnostic::error(Code::OpenglPath, e).at(at_version()),
        ])
    })?;
    let input = without_line_directives(&expanded.text);
    let (opengl, vulkan) = std::thread::scope(|s| {
        let opengl = s.spawn(|| {
            let mut c = Command::new(tool);
            c.args(["--stdin", "-S", stage.extension()]);
            run_with_input(c, input.as_bytes())
        });
        let vulkan = compile_to_spirv(tool, RELAXED_VULKAN_ARGS, stage, &input);
        (opengl.join().expect("glslang's thread"), vulkan)
    });
    // At the `#version` line: the failure is of this shader's run (not merged with another
    // shader's in the report).
    let cannot_run = |e: std::io::Error| {
        failure(vec![
            Diagnostic::error(Code::Tool, format!("cannot run {}: {e}", tool.display()))
                .at(at_version()),
        ])
    };
    let (ok, text) = opengl.map_err(cannot_run)?;
    let errors = glslang_errors(set, expanded, Code::OpenglGlsl, &text);
    if !ok || !errors.is_empty() {
        return Err(failure(or_whole(errors, Code::OpenglGlsl, &text)));
    }
    let vulkan = vulkan.map_err(cannot_run)?;
    let (ok, text) = (vulkan.ok, vulkan.output.as_str());
    let mut errors = glslang_errors(set, expanded, Code::OpenglPath, text);
    // glslang's OpenGL check compiles without linking: a shader without `main` passes it,
    // and the relaxed Vulkan compile's link step is the first to say so. An error in the
    // shader (glslangValidator -l rejects it), at its `#version` line.
    if let Some(missing) = errors
        .iter()
        .find(|d| d.message.contains("Missing entry point"))
    {
        return Err(failure(vec![
            Diagnostic::error(
                Code::OpenglGlsl,
                format!(
                    "the shader has no `main` function ({})",
                    missing.message.trim_start_matches("glslangValidator: ")
                ),
            )
            .at(at_version()),
        ]));
    }
    // When the version itself has no SPIR-V path (`#version 100`, 300 es, 120 …), glslang
    // goes on under another version and its follow-on errors (`varying` in 100) are bogus.
    if errors.iter().any(|d| d.message.contains("#version:")) {
        errors.retain(|d| d.message.contains("#version:"));
    }
    if !ok || !errors.is_empty() {
        let errors = or_whole(errors, Code::OpenglPath, text);
        return Err(failure(
            errors
                .into_iter()
                .map(|d| {
                    let message = format!(
                        "glslang's relaxed Vulkan rules (-V -R) do not compile this {version} shader to SPIR-V: {}",
                        d.message.trim_start_matches("glslangValidator: ")
                    );
                    let mut l = limitation(message);
                    l.location = d.location.or(l.location);
                    l
                })
                .collect(),
        ));
    }
    read_glslang_spirv(&vulkan.spirv, &limitation)
}

/// The `#version` line of the entry point, from its `#` to the end of the line: where a
/// finding about the path (not about a line of the shader) is shown. Line 1 when there is none.
pub(crate) fn version_line(set: &ShaderSet, expanded: &Expanded) -> Location {
    let file = set.display_path(&expanded.entry);
    let text = set.text_lossy(&expanded.entry).unwrap_or_default();
    let mut in_block = false;
    let mut start = 0;
    for (index, line) in text.split_inclusive('\n').enumerate() {
        let code = scan::blank_comments(line, &mut in_block);
        if matches!(scan::directive(&code), Some(("version", _))) {
            let indent = code.len() - code.trim_start().len();
            let content = line.trim_end_matches(['\n', '\r']);
            return Location::new(
                file,
                index as u32 + 1,
                content[..indent].chars().count() as u32 + 1,
                start + indent..start + content.len(),
            );
        }
        start += line.len();
    }
    Location::new(file, 1, 1, 0..0)
}

/// glslang's `ERROR:` lines as diagnostics of `code`, each at its line of the original file
/// (`ERROR: 0:12: 'foo' : undeclared identifier`, `ERROR: stdin:12: …`); an error without a
/// line (`ERROR: #version: …`) at the `#version` line.
pub fn glslang_errors(
    set: &ShaderSet,
    expanded: &Expanded,
    code: Code,
    text: &str,
) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    let terminated = text.contains("compilation terminated");
    let mut last = None;
    for line in text.lines() {
        let Some(rest) = line.strip_prefix("ERROR: ") else {
            continue;
        };
        let rest = rest.trim_end();
        if rest.contains("compilation terminated") {
            break;
        }
        if rest.ends_with("compilation errors.  No code generated.")
            || rest.ends_with("compilation errors. No code generated.")
        {
            continue;
        }
        let mut parts = rest.splitn(3, ':');
        let (first, second, third) = (parts.next(), parts.next(), parts.next());
        let numbered = second.and_then(|n| n.trim().parse::<u32>().ok());
        match (numbered, third) {
            (Some(line_no), Some(message)) => {
                let message = message.trim();
                // When glslang gives up inside an `#if`, it reports `missing #endif` at the
                // line it stopped on: an artefact of stopping, not of the shader.
                if terminated && message.ends_with("missing #endif") && last == Some(line_no) {
                    continue;
                }
                last = Some(line_no);
                let mut d = Diagnostic::error(code, format!("glslangValidator: {message}"));
                if let Some(loc) = glslang_location(set, expanded, line_no, message) {
                    d = d.at(loc);
                }
                out.push(d);
            }
            _ => {
                let message = match (first, second) {
                    (Some(what), Some(why)) => format!("{}: {}", what.trim(), why.trim()),
                    _ => rest.to_string(),
                };
                out.push(
                    Diagnostic::error(code, format!("glslangValidator: {message}"))
                        .at(version_line(set, expanded)),
                );
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::source::expand;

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

    #[test]
    fn glslang_errors_are_placed_on_the_original_lines() {
        let set = ShaderSet::from_files(
            "s",
            [
                (
                    "a.frag",
                    "#version 330 core\n#include \"b.glsl\"\nvoid main() {}\n",
                ),
                ("b.glsl", "uniform vec3 c;\nfloat x = c;\n"),
            ],
        );
        let e = expand(&set, "a.frag", &[("N".to_string(), "1".to_string())]).unwrap();
        // Line 4 of the expansion (after the define luz wrote) is line 2 of b.glsl.
        let text = "stdin\nERROR: 0:4: '=' :  cannot convert\nERROR: 0:4: '' : missing #endif \nERROR: 0:4: '' : compilation terminated \nERROR: 3 compilation errors.  No code generated.\n";
        let d = glslang_errors(&set, &e, Code::OpenglGlsl, text);
        assert_eq!(d.len(), 1, "{d:?}");
        assert_eq!(d[0].code, Code::OpenglGlsl);
        assert_eq!(d[0].position().as_deref(), Some("s/b.glsl:2:9"));
        // An error without a line: at the `#version` line.
        let d = glslang_errors(
            &set,
            &e,
            Code::OpenglPath,
            "ERROR: #version: compilation for SPIR-V does not support the compatibility profile\n",
        );
        assert_eq!(
            d[0].message,
            "glslangValidator: #version: compilation for SPIR-V does not support the compatibility profile"
        );
        assert_eq!(d[0].position().as_deref(), Some("s/a.frag:1:1"));
        assert_eq!(d[0].location.as_ref().unwrap().range, 0..17);
    }

    #[test]
    fn the_version_line_is_found_after_comments_and_indentation() {
        let text = "/* a\n#version 120 */\n  #version 330 core\nvoid main() {}\n";
        let set = ShaderSet::from_files("s", [("a.frag", text)]);
        let e = expand(&set, "a.frag", &[]).unwrap();
        let l = version_line(&set, &e);
        assert_eq!((l.line, l.column), (3, 3));
        assert_eq!(&text[l.range], "#version 330 core");
    }
}
