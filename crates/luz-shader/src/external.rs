//! Khronos' own tools as independent checks: `glslangValidator -V` on every expanded GLSL source,
//! `spirv-val` on every SPIR-V module naga emits, and `glslangValidator` (OpenGL ES rules) on
//! every GLSL ES module naga emits.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use crate::code::Code;
use crate::compile::Compiled;
use crate::diagnostic::{Diagnostic, Location};
use crate::source::{Expanded, ShaderSet, Stage};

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

/// The SPIR-V environment that `spirv-val` checks against.
pub const SPIRV_TARGET_ENV: &str = "vulkan1.1";

/// The external tools found for this run.
#[derive(Clone, Debug, Default)]
pub struct ExternalTools {
    pub spirv_val: Option<PathBuf>,
    pub glslang: Option<PathBuf>,
}

impl ExternalTools {
    /// Looks the tools up on PATH. With `Require`, a missing tool is an error that says which
    /// Debian package brings it.
    pub fn find(mode: ExternalMode) -> Result<ExternalTools, String> {
        if mode == ExternalMode::Off {
            return Ok(ExternalTools::default());
        }
        let tools = ExternalTools {
            spirv_val: find_on_path("spirv-val"),
            glslang: find_on_path("glslangValidator"),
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

    /// Runs every available tool on one compiled permutation.
    pub fn check(&self, set: &ShaderSet, compiled: &Compiled) -> Vec<Diagnostic> {
        let mut out = Vec::new();
        // A shader that glslang compiled itself (crate::glslang_front) is not compiled again:
        // for an f16 one it would repeat the front end; an OpenGL one's loose uniforms its
        // strict Vulkan rules would refuse.
        if let Some(glslang) = &self.glslang
            && !crate::glslang_front::compiled_by_glslang(&compiled.expanded)
        {
            // glslang's SPIR-V is kept (in a scratch folder, removed when done and on a
            // signal) when naga's is there to hold it against.
            let scratch = compiled
                .spirv
                .as_ref()
                .and_then(|_| luz_io::Scratch::new("luz-glslang-", "out.spv").ok());
            let spv = scratch
                .as_ref()
                .map_or(Path::new("/dev/null"), |s| s.file());
            let verdict = run_glslang(glslang, set, compiled.stage, &compiled.expanded, spv);
            if verdict.is_empty()
                && let (Some(scratch), Some(ours)) = (&scratch, &compiled.spirv)
                && let Ok(bytes) = std::fs::read(scratch.file())
            {
                let theirs = crate::glslang_front::spirv_words(&bytes);
                out.extend(layout_mismatches(set, compiled, ours, &theirs));
            }
            out.extend(verdict);
        }
        if let (Some(spirv_val), Some(spirv)) = (&self.spirv_val, &compiled.spirv) {
            out.extend(run_spirv_val(spirv_val, spirv));
        }
        if let (Some(glslang), Some(glsl)) = (&self.glslang, &compiled.glsl) {
            out.extend(run_glslang_on_glsl_out(glslang, compiled.stage, glsl));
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
    ) -> Option<Result<SecondOpinion, Box<Diagnostic>>> {
        let glslang = self.glslang.as_ref()?;
        Some(khronos_opinion(
            glslang,
            self.spirv_val.as_deref(),
            stage,
            expanded,
        ))
    }
}

/// The Khronos tools' opinion of a permutation naga rejected ([`ExternalTools::second_opinion`]).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum SecondOpinion {
    /// `glslangValidator -V` rejects the expanded source too.
    GlslangRejects,
    /// `glslangValidator -V` accepts it; `spirv_val` is spirv-val's verdict on the SPIR-V
    /// glslang emitted (`Err` holds its message), or `None` when spirv-val is not available.
    GlslangAccepts {
        spirv_val: Option<Result<(), String>>,
    },
}

impl SecondOpinion {
    /// The note each of naga's diagnostics gets.
    pub fn note(&self) -> String {
        const LIMITATION: &str =
            "this may be a limitation of naga rather than an error in the shader";
        match self {
            SecondOpinion::GlslangRejects => "glslangValidator rejects it too".to_string(),
            SecondOpinion::GlslangAccepts { spirv_val: None } => format!(
                "naga rejects; glslangValidator accepts (spirv-val, not on PATH, was not run on its SPIR-V): {LIMITATION}"
            ),
            SecondOpinion::GlslangAccepts {
                spirv_val: Some(Ok(())),
            } => format!(
                "naga rejects; glslangValidator accepts and spirv-val --target-env {SPIRV_TARGET_ENV} accepts its SPIR-V: {LIMITATION}"
            ),
            SecondOpinion::GlslangAccepts {
                spirv_val: Some(Err(message)),
            } => format!(
                "naga rejects; glslangValidator accepts, but spirv-val --target-env {SPIRV_TARGET_ENV} rejects glslang's SPIR-V: {message}"
            ),
        }
    }
}

/// [`ExternalTools::second_opinion`] with the tools found.
fn khronos_opinion(
    glslang: &Path,
    spirv_val: Option<&Path>,
    stage: Stage,
    expanded: &Expanded,
) -> Result<SecondOpinion, Box<Diagnostic>> {
    let cannot_run = |tool: &Path, e: &dyn std::fmt::Display| {
        Box::new(Diagnostic::error(
            Code::Tool,
            format!("cannot run {}: {e}", tool.display()),
        ))
    };
    // glslang's SPIR-V goes to a scratch folder of luz_io's (compile_to_spirv): removed when
    // done, and when a signal stops the run.
    let input = without_line_directives(&expanded.text);
    let compiled = compile_to_spirv(
        glslang,
        &["-V", "--target-env", SPIRV_TARGET_ENV],
        stage,
        &input,
    )
    .map_err(|e| cannot_run(glslang, &e))?;
    if !compiled.ok {
        return Ok(SecondOpinion::GlslangRejects);
    }
    let Some(spirv_val) = spirv_val else {
        return Ok(SecondOpinion::GlslangAccepts { spirv_val: None });
    };
    let verdict =
        spirv_val_verdict(spirv_val, &compiled.spirv).map_err(|e| cannot_run(spirv_val, &e))?;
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
        let shown = if buffer.name.is_empty() {
            "a buffer".to_string()
        } else {
            format!("`{}`", buffer.name)
        };
        let mut d = Diagnostic::error(
            Code::LayoutMismatch,
            format!("naga and glslangValidator lay out {shown} differently: {diff}"),
        )
        .with_note(
            "naga's GLSL front end computes the block's layout itself: data laid out as glslangValidator, the Khronos reference front end, lays it out is misread through naga's SPIR-V (spirv-val checks each module alone and cannot see this)",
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
        d = d.at(crate::compile::declaration(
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

/// A program on PATH.
pub(crate) fn find_on_path(name: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|dir| dir.join(name))
        .find(|candidate| candidate.is_file())
}

/// How long an external tool may run on one input before luz stops it: generous (glslang
/// takes well under a second on the largest shader here), so that a tool that hangs cannot
/// hang a run.
pub const TOOL_TIMEOUT: std::time::Duration = std::time::Duration::from_secs(60);

/// [`TOOL_TIMEOUT`], or the whole seconds of `LUZ_TOOL_TIMEOUT_SECS` when it is set (the
/// tests' hanging tool is stopped after 1 s).
fn tool_timeout() -> std::time::Duration {
    std::env::var("LUZ_TOOL_TIMEOUT_SECS")
        .ok()
        .and_then(|s| s.trim().parse().ok())
        .map_or(TOOL_TIMEOUT, std::time::Duration::from_secs)
}

/// The stack a tool gets, in KiB: glslangValidator recurses once per operator, and at the
/// default 8 MiB it crashes (SIGSEGV) on a sum of 100,000 terms that it compiles with more.
pub const TOOL_STACK_KIB: u32 = 1 << 20;

/// `command` run through `/bin/sh` with its stack limit raised to [`TOOL_STACK_KIB`] (as far as
/// the hard limit allows; `exec`, so that the tool's own exit status and signal are what is
/// seen). Its arguments, environment and folder are carried over.
#[cfg(unix)]
fn with_stack_room(command: Command) -> Command {
    let mut sh = Command::new("/bin/sh");
    sh.arg("-c")
        .arg(format!(
            "ulimit -s {TOOL_STACK_KIB} 2>/dev/null || ulimit -s unlimited 2>/dev/null; exec \"$0\" \"$@\""
        ))
        .arg(command.get_program())
        .args(command.get_args());
    for (key, value) in command.get_envs() {
        match value {
            Some(v) => sh.env(key, v),
            None => sh.env_remove(key),
        };
    }
    if let Some(dir) = command.get_current_dir() {
        sh.current_dir(dir);
    }
    sh
}

#[cfg(not(unix))]
fn with_stack_room(command: Command) -> Command {
    command
}

/// Runs a command with `input` on its standard input; returns (success, stdout + stderr).
/// A tool killed by a signal (a crash) or that runs longer than [`tool_timeout`] (it is then
/// killed) is an error, not a verdict on the input.
pub(crate) fn run_with_input(command: Command, input: &[u8]) -> std::io::Result<(bool, String)> {
    use std::io::Read;
    use wait_timeout::ChildExt;
    let mut command = with_stack_room(command);
    let mut child = command
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()?;
    let mut stdin = child.stdin.take().expect("piped stdin");
    let input = input.to_vec();
    let writer = std::thread::spawn(move || stdin.write_all(&input));
    let reader = |pipe: Option<Box<dyn Read + Send>>| {
        std::thread::spawn(move || {
            let mut bytes = Vec::new();
            if let Some(mut pipe) = pipe {
                let _ = pipe.read_to_end(&mut bytes);
            }
            bytes
        })
    };
    let stdout = reader(
        child
            .stdout
            .take()
            .map(|p| Box::new(p) as Box<dyn Read + Send>),
    );
    let stderr = reader(
        child
            .stderr
            .take()
            .map(|p| Box::new(p) as Box<dyn Read + Send>),
    );
    let timeout = tool_timeout();
    let status = match child.wait_timeout(timeout)? {
        Some(status) => status,
        None => {
            let _ = child.kill();
            let _ = child.wait();
            return Err(std::io::Error::new(
                std::io::ErrorKind::TimedOut,
                format!(
                    "it ran for more than {} s and was stopped (the tool hangs)",
                    timeout.as_secs()
                ),
            ));
        }
    };
    // The tool may stop reading early (a broken pipe is then not our error to report).
    let _ = writer.join();
    let mut text = String::from_utf8_lossy(&stdout.join().unwrap_or_default()).into_owned();
    text.push_str(&String::from_utf8_lossy(&stderr.join().unwrap_or_default()));
    #[cfg(unix)]
    {
        use std::os::unix::process::ExitStatusExt;
        if let Some(signal) = status.signal() {
            return Err(std::io::Error::other(format!(
                "it crashed (killed by signal {signal}){}",
                if text.trim().is_empty() {
                    String::new()
                } else {
                    format!(": {}", text.trim())
                }
            )));
        }
    }
    Ok((status.success(), text))
}

/// One glslangValidator compile to SPIR-V: whether it succeeded, its output, and the SPIR-V
/// (empty when it wrote none).
pub(crate) struct GlslangSpirv {
    pub ok: bool,
    pub output: String,
    pub spirv: Vec<u8>,
}

/// Runs glslangValidator with `args` on `input` (the stage given by `-S`), writing its SPIR-V
/// into a scratch file, and reads it.
pub(crate) fn compile_to_spirv(
    tool: &Path,
    args: &[&str],
    stage: Stage,
    input: &str,
) -> std::io::Result<GlslangSpirv> {
    let scratch = luz_io::Scratch::new("luz-glslang-", "out.spv")?;
    let mut c = Command::new(tool);
    c.args(args)
        .args(["--stdin", "-S", stage.extension(), "-o"])
        .arg(scratch.file());
    let (ok, output) = run_with_input(c, input.as_bytes())?;
    let spirv = if ok {
        std::fs::read(scratch.file())?
    } else {
        Vec::new()
    };
    Ok(GlslangSpirv { ok, output, spirv })
}

/// `glslangValidator -V` on the expanded source, its SPIR-V written to `out` (`/dev/null` when
/// only its verdict matters): no diagnostic when it accepts.
fn run_glslang(
    tool: &Path,
    set: &ShaderSet,
    stage: Stage,
    expanded: &Expanded,
    out: &Path,
) -> Vec<Diagnostic> {
    let mut command = Command::new(tool);
    command
        .args([
            "-V",
            "--target-env",
            SPIRV_TARGET_ENV,
            "--stdin",
            "-S",
            stage.extension(),
            "-o",
        ])
        .arg(out);
    let input = without_line_directives(&expanded.text);
    let (ok, text) = match run_with_input(command, input.as_bytes()) {
        Ok(r) => r,
        Err(e) => {
            return vec![Diagnostic::error(
                Code::Tool,
                format!("cannot run {}: {e}", tool.display()),
            )];
        }
    };
    if ok {
        return Vec::new();
    }
    let mut out = Vec::new();
    for line in text.lines() {
        let Some(rest) = line.strip_prefix("ERROR: ") else {
            continue;
        };
        // `stdin:12: message`, or after a `#line N S` directive `S:12: message`.
        let Some((_, rest)) = rest.split_once(':') else {
            continue;
        };
        let Some((line_no, message)) = rest.split_once(':') else {
            continue;
        };
        let message = message.trim();
        if message.contains("compilation terminated") {
            continue;
        }
        let mut d = Diagnostic::error(Code::Glslang, format!("glslangValidator: {message}"));
        if let Ok(line_no) = line_no.trim().parse::<u32>()
            && let Some(loc) = glslang_location(set, expanded, line_no, message)
        {
            d = d.at(loc);
        }
        out.push(d);
    }
    if out.is_empty() {
        out.push(Diagnostic::error(
            Code::Glslang,
            format!("glslangValidator rejected the shader:\n{}", text.trim()),
        ));
    }
    out
}

/// The expanded text with each `#line` directive made an empty line: glslang then reports the
/// lines of the expanded text (which luz maps back to the files) instead of the numbers and
/// source strings the directive sets. Every other line is as it was.
pub(crate) fn without_line_directives(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut in_block = false;
    for line in text.lines() {
        let code = crate::scan::blank_comments(line, &mut in_block);
        if !matches!(crate::scan::directive(&code), Some(("line", _))) {
            out.push_str(line);
        }
        out.push('\n');
    }
    out
}

/// glslang reports a line of the expanded source and no column: map the line back, and point
/// at the token it quotes (`'foo' : undeclared identifier`) when that is on the line.
pub(crate) fn glslang_location(
    set: &ShaderSet,
    expanded: &Expanded,
    line: u32,
    message: &str,
) -> Option<Location> {
    let range = expanded.line_range(line)?;
    let line_text = &expanded.text[range.clone()];
    let token = message
        .strip_prefix('\'')
        .and_then(|m| m.split_once('\''))
        .map(|(t, _)| t)
        .filter(|t| !t.is_empty());
    // `'' : numeric literal too big` names no token: the line's first number is the literal.
    let literal = || {
        message.contains("literal").then(|| {
            crate::scan::tokens(line_text)
                .into_iter()
                .find(|(_, t)| t.starts_with(|c: char| c.is_ascii_digit()))
                .map(|(c, t)| (c, t.len()))
        })?
    };
    let found = token.and_then(|t| find_token(line_text, t).map(|c| (c, t.len())));
    let (col, len) = match found.or_else(literal) {
        Some(found) => found,
        None => {
            let indent = line_text.len() - line_text.trim_start().len();
            (indent, line_text.trim().len())
        }
    };
    Some(expanded.locate(set, range.start + col..range.start + col + len))
}

/// The byte offset of `token` in `line`: its first occurrence as a whole identifier (not
/// inside a longer one: `nope` is not found in `nope2`), else its first occurrence at all.
fn find_token(line: &str, token: &str) -> Option<usize> {
    let ident = |c: char| c.is_ascii_alphanumeric() || c == '_';
    let whole = line.match_indices(token).map(|(i, _)| i).find(|&i| {
        let joined_before = token.starts_with(ident) && line[..i].ends_with(ident);
        let joined_after = token.ends_with(ident) && line[i + token.len()..].starts_with(ident);
        !joined_before && !joined_after
    });
    whole.or_else(|| line.find(token))
}

/// `spirv-val --target-env` [`SPIRV_TARGET_ENV`] on a module's bytes: `Ok(Err(output))` when
/// it rejects the module, `Err` when it cannot be run (or crashed, or timed out).
fn spirv_val_verdict(tool: &Path, bytes: &[u8]) -> std::io::Result<Result<(), String>> {
    let mut command = Command::new(tool);
    command.args(["--target-env", SPIRV_TARGET_ENV, "-"]);
    let (ok, text) = run_with_input(command, bytes)?;
    Ok(if ok {
        Ok(())
    } else {
        Err(text.trim().to_string())
    })
}

fn run_spirv_val(tool: &Path, spirv: &[u32]) -> Vec<Diagnostic> {
    let bytes: Vec<u8> = spirv.iter().flat_map(|w| w.to_le_bytes()).collect();
    match spirv_val_verdict(tool, &bytes) {
        Ok(Ok(())) => Vec::new(),
        Ok(Err(text)) => vec![Diagnostic::error(
            Code::SpirvVal,
            format!(
                "spirv-val --target-env {SPIRV_TARGET_ENV} rejects the SPIR-V naga emitted:\n{text}"
            ),
        )],
        Err(e) => vec![Diagnostic::error(
            Code::Tool,
            format!("cannot run {}: {e}", tool.display()),
        )],
    }
}

/// glslangValidator on naga's GLSL ES output, with the rules of its `#version 320 es` (no `-V`:
/// OpenGL ES semantics, as a GL driver compiles it).
fn run_glslang_on_glsl_out(tool: &Path, stage: Stage, glsl: &str) -> Vec<Diagnostic> {
    let mut command = Command::new(tool);
    command.args(["--stdin", "-S", stage.extension()]);
    match run_with_input(command, glsl.as_bytes()) {
        Ok((true, _)) => Vec::new(),
        Ok((false, text)) => vec![Diagnostic::error(
            Code::GlslangGlslOut,
            format!(
                "glslangValidator rejects the GLSL ES naga emitted (line numbers are the emitted \
                 text's):\n{}",
                text.trim()
            ),
        )],
        Err(e) => vec![Diagnostic::error(
            Code::Tool,
            format!("cannot run {}: {e}", tool.display()),
        )],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_token_is_found_as_a_whole_identifier_not_inside_a_longer_one() {
        let line = "    float nope2 = 1.0; color = vec4(nope);";
        assert_eq!(find_token(line, "nope"), Some(36));
        assert_eq!(find_token(line, "nope2"), Some(10));
        // A token that is no identifier is found where it first is; one only inside a longer
        // identifier, there as before.
        assert_eq!(find_token(line, "="), Some(16));
        assert_eq!(find_token("nopex", "nope"), Some(0));
    }

    /// glslangValidator is installed wherever the tests run (`.ci/run`): not found is a failure.
    fn glslang() -> PathBuf {
        find_on_path("glslangValidator").expect(
            "glslangValidator on PATH (Debian package glslang-tools; `.ci/run` installs it)",
        )
    }

    #[test]
    fn glslang_holds_naga_s_glsl_es_output_to_the_es_rules() {
        let good = "#version 320 es\nprecision highp float;\nlayout(location = 0) out vec4 c;\nvoid main() { c = vec4(1.0); }\n";
        let d = run_glslang_on_glsl_out(&glslang(), Stage::Fragment, good);
        assert!(d.is_empty(), "{d:?}");
        // `double` is desktop GLSL: an ES compiler refuses it.
        let bad = "#version 320 es\nprecision highp float;\nlayout(location = 0) out vec4 c;\nvoid main() { double d = 1.0; c = vec4(float(d)); }\n";
        let d = run_glslang_on_glsl_out(&glslang(), Stage::Fragment, bad);
        assert_eq!(d.len(), 1, "{d:?}");
        assert_eq!(d[0].code, Code::GlslangGlslOut);
        assert!(d[0].message.contains("0:4:"), "{}", d[0].message);
    }

    #[test]
    fn line_directives_are_blanked_for_glslang_and_nothing_else() {
        let text = "#version 450\n  #line 100 5\n/* #line 3 */ int a;\nint b;\n";
        assert_eq!(
            without_line_directives(text),
            "#version 450\n\n/* #line 3 */ int a;\nint b;\n"
        );
    }
}
