//! How a command fails: its exit code and its message.

/// Why a command failed: its exit code (1 invalid, 2 usage, I/O or a missing prerequisite) and
/// the message for stderr (empty when the command has printed it already). The libraries'
/// errors become one where the command prints them (`render::Problem`, the shader report).
pub struct CommandError {
    pub code: u8,
    pub message: String,
}

/// An error without a place, as `validate` and `render` print it under `--format json`:
/// `{"kind": "error", "message", "exit_code"}`.
pub fn error_json(message: &str, exit_code: u8) -> serde_json::Value {
    serde_json::json!({
        "kind": "error",
        "message": message,
        "exit_code": exit_code,
    })
}

/// `text` on standard output. A reader that went away (`| head`) is no error: it wanted no
/// more. Any other failure (a full disk) is the caller's to report: the text is lost.
pub fn write_stdout(text: &str) -> std::io::Result<()> {
    use std::io::Write as _;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        other => other,
    }
}

impl CommandError {
    /// Exit 2: usage, I/O, a missing prerequisite.
    pub fn usage(message: impl Into<String>) -> CommandError {
        CommandError {
            code: 2,
            message: message.into(),
        }
    }
    /// Exit 1: a shader or scene is invalid, or a check failed.
    pub fn invalid(message: impl Into<String>) -> CommandError {
        CommandError {
            code: 1,
            message: message.into(),
        }
    }
}
