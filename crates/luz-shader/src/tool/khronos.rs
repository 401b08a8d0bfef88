//! Which form of the Khronos tools a run calls: glslang and SPIRV-Tools linked in (crate
//! `luz-khronos`, a function call each), or glslangValidator and spirv-val found on PATH (a
//! process each). `LUZ_KHRONOS=library` or `binaries` chooses; unset, the libraries when the
//! build linked them in. Both give the same verdicts and logs (`luz-khronos`'s parity tests).

use std::path::PathBuf;
use std::sync::OnceLock;

use crate::diagnostic::Diagnostic;
use crate::message::{Message, Unavailable};
use crate::tool::process::find_on_path;

pub use luz_khronos::Workers;

/// The Debian package that brings glslangValidator.
pub const GLSLANG_PACKAGE: &str = "glslang-tools";

/// One Khronos tool as this run calls it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Tool {
    /// Linked in: the library and its version (`glslang 12.0.0`).
    Linked(String),
    /// A binary at this path.
    Binary(PathBuf),
}

impl Tool {
    /// What identifies the tool in a cache key: the library's version, or the binary's path,
    /// size and modification time.
    pub fn identity(&self) -> Vec<u8> {
        match self {
            Tool::Linked(version) => format!("linked\0{version}").into_bytes(),
            Tool::Binary(path) => crate::tool::cache::identity(path),
        }
    }
}

impl std::fmt::Display for Tool {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Tool::Linked(version) => write!(f, "{version} (linked in)"),
            Tool::Binary(path) => write!(f, "{}", path.display()),
        }
    }
}

/// A tool that could not be run (or crashed, or timed out): a `tool` diagnostic, not a verdict
/// on the shader.
pub fn cannot_run(tool: &Tool, e: &dyn std::fmt::Display) -> Diagnostic {
    Diagnostic::error(Message::CannotRun {
        tool: tool.to_string(),
        why: e.to_string(),
    })
}

/// The two forms.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Form {
    Library,
    Binaries,
}

/// The form `LUZ_KHRONOS` asks for (spaces around it ignored); unset or blank, the libraries
/// when linked in, else the binaries.
pub fn form() -> Result<Form, Unavailable> {
    let asked = crate::tool::setting("LUZ_KHRONOS").unwrap_or_default();
    match asked.to_str().map(str::trim) {
        Some("library") => Ok(Form::Library),
        Some("binaries") => Ok(Form::Binaries),
        Some("") if luz_khronos::linked().is_ok() => Ok(Form::Library),
        Some("") => Ok(Form::Binaries),
        _ => Err(Unavailable::Form {
            asked: format!("{asked:?}"),
        }),
    }
}

/// What the environment asks of the Khronos tools (`LUZ_KHRONOS`, `LUZ_TOOL_TIMEOUT_SECS`),
/// checked: a bad value is an error of the run whatever it runs (a command calls this first).
pub fn check_environment() -> Result<(), String> {
    form().map_err(|e| e.to_string())?;
    crate::tool::process::timeout_setting().map(drop)
}

/// The libraries' versions, or why there are none (`luz --version`).
pub fn linked_versions() -> Result<luz_khronos::Versions, &'static str> {
    luz_khronos::linked()
}

/// The libraries' versions, or why they cannot be used (for `LUZ_KHRONOS=library`).
fn linked() -> Result<luz_khronos::Versions, Unavailable> {
    luz_khronos::linked().map_err(|why| Unavailable::NotLinked { why })
}

/// glslang as this run calls it (decided once per process).
pub fn glslang() -> Result<&'static Tool, Unavailable> {
    static FOUND: OnceLock<Result<Tool, Unavailable>> = OnceLock::new();
    FOUND
        .get_or_init(|| match form()? {
            Form::Library => Ok(Tool::Linked(format!("glslang {}", linked()?.glslang))),
            Form::Binaries => find_on_path("glslangValidator").map(Tool::Binary).ok_or(
                Unavailable::NoGlslangValidator {
                    package: GLSLANG_PACKAGE,
                },
            ),
        })
        .as_ref()
        .map_err(Clone::clone)
}

/// spirv-val as this run calls it, when there is one (decided once per process).
pub fn spirv_val() -> Result<Option<&'static Tool>, Unavailable> {
    static FOUND: OnceLock<Result<Option<Tool>, Unavailable>> = OnceLock::new();
    FOUND
        .get_or_init(|| match form()? {
            Form::Library => Ok(Some(Tool::Linked(linked()?.spirv_tools))),
            Form::Binaries => Ok(find_on_path("spirv-val").map(Tool::Binary)),
        })
        .as_ref()
        .map(Option::as_ref)
        .map_err(Clone::clone)
}

/// The stack a linked tool's call runs on: the room a tool's process is given.
pub fn stack_bytes() -> usize {
    crate::limits::TOOL_STACK_KIB as usize * 1024
}

/// The room a linked tool's call is given: a tool process's stack and time-out.
pub fn room() -> luz_khronos::Room {
    luz_khronos::Room {
        stack_bytes: stack_bytes(),
        timeout: crate::tool::process::tool_timeout(),
    }
}

/// First thing in a program's `main`: when the program was started as a worker of the
/// linked-in tools, serves their calls and exits; otherwise has this run's calls to them go to
/// such workers, so that a crash or a hang in glslang ends a worker, not the run. A program
/// that never calls it calls the libraries in its own process.
pub fn serve_worker_if_asked() -> luz_khronos::Workers {
    luz_khronos::serve_if_asked()
}
