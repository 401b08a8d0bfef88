//! Running a tool: found on PATH, fed its input on stdin, given room on its stack, stopped
//! after [`TOOL_TIMEOUT`]; a crash or a time-out is an error, not a verdict.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use crate::limits::{TOOL_STACK_KIB, TOOL_TIMEOUT};

/// A program on PATH.
pub fn find_on_path(name: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|dir| dir.join(name))
        .find(|candidate| candidate.is_file())
}

/// [`TOOL_TIMEOUT`], or the whole seconds of `LUZ_TOOL_TIMEOUT_SECS` when it is set (the
/// tests' hanging tool is stopped after 1 s). A value [`timeout_setting`] refuses is the
/// default here; a run checks it first.
pub fn tool_timeout() -> std::time::Duration {
    timeout_setting().ok().flatten().unwrap_or(TOOL_TIMEOUT)
}

/// `LUZ_TOOL_TIMEOUT_SECS`, when it is set and not empty: a whole number of seconds, at least
/// 1 (0 would stop every call of a tool before it answered), or why it is not one.
pub fn timeout_setting() -> Result<Option<std::time::Duration>, String> {
    let Some(value) = crate::tool::setting("LUZ_TOOL_TIMEOUT_SECS") else {
        return Ok(None);
    };
    match value.to_str().map(str::trim).map(str::parse::<u64>) {
        Some(Ok(secs)) if secs > 0 => Ok(Some(std::time::Duration::from_secs(secs))),
        _ => Err(format!(
            "LUZ_TOOL_TIMEOUT_SECS={value:?}: say how many seconds a Khronos tool may take, a whole number from 1 (unset: {} s)",
            TOOL_TIMEOUT.as_secs()
        )),
    }
}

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

/// Runs a command with `input` on its standard input; returns (success, stdout + stderr),
/// through the [tool cache](crate::tool::cache) (keyed on the program, its arguments, the
/// environment and folder it is given and inherits, and `input`).
pub fn run_with_input(command: Command, input: &[u8]) -> std::io::Result<(bool, String)> {
    let parts = cache_key(&command, input);
    let parts: Vec<&[u8]> = parts.iter().map(Vec::as_slice).collect();
    let answer = crate::tool::cache::through(&parts, || {
        let (ok, output) = run_uncached(command, input)?;
        Ok(crate::tool::cache::Answer {
            ok,
            output,
            data: Vec::new(),
        })
    })?;
    Ok((answer.ok, answer.output))
}

/// The [tool cache](crate::tool::cache)'s key of [`run_with_input`]`(command, input)`.
pub fn cache_key(command: &Command, input: &[u8]) -> Vec<Vec<u8>> {
    let mut parts: Vec<Vec<u8>> = vec![
        b"run".to_vec(),
        crate::tool::cache::identity(Path::new(command.get_program())),
        crate::tool::cache::inherited().to_vec(),
    ];
    parts.extend(command.get_args().map(os_bytes));
    for (key, value) in command.get_envs() {
        parts.push(os_bytes(key));
        parts.push(value.map(os_bytes).unwrap_or_default());
    }
    parts.push(
        command
            .get_current_dir()
            .map(|d| os_bytes(d.as_os_str()))
            .unwrap_or_default(),
    );
    parts.push(input.to_vec());
    parts
}

/// The bytes of an OS string, for a cache key.
pub fn os_bytes(s: &std::ffi::OsStr) -> Vec<u8> {
    s.to_string_lossy().into_owned().into_bytes()
}

/// [`run_with_input`] without the cache. A tool killed by a signal (a crash) or that runs
/// longer than [`tool_timeout`] (it is then killed) is an error, not a verdict on the input.
pub fn run_uncached(command: Command, input: &[u8]) -> std::io::Result<(bool, String)> {
    let (ok, mut out, err) = run_uncached_apart(command, input)?;
    out.push_str(&err);
    Ok((ok, out))
}

/// [`run_uncached`], its standard output and error apart.
pub fn run_uncached_apart(
    command: Command,
    input: &[u8],
) -> std::io::Result<(bool, String, String)> {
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
    let out = String::from_utf8_lossy(&stdout.join().unwrap_or_default()).into_owned();
    let err = String::from_utf8_lossy(&stderr.join().unwrap_or_default()).into_owned();
    let text = format!("{out}{err}");
    #[cfg(unix)]
    {
        use std::os::unix::process::ExitStatusExt;
        if let Some(signal) = status.signal() {
            return Err(failed(
                &format!("it crashed (killed by signal {signal})"),
                &text,
            ));
        }
    }
    // The shell that raises the stack limit exits 126 (found, not executable) or 127 (not
    // found: a missing interpreter or library) when the tool cannot be started: no verdict.
    if let Some(code @ (126 | 127)) = status.code() {
        return Err(failed(
            &format!("it could not be started (exit {code})"),
            &text,
        ));
    }
    Ok((status.success(), out, err))
}

/// A run that is no verdict: `what` happened, with the tool's output when it said anything.
fn failed(what: &str, output: &str) -> std::io::Error {
    match output.trim() {
        "" => std::io::Error::other(what.to_string()),
        said => std::io::Error::other(format!("{what}: {said}")),
    }
}
