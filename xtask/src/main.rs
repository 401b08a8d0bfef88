//! `cargo xtask`: the front door of luz. One module per command, as in rust-analyzer's xtask.
//!
//! Exit codes: 0 success, 1 a shader or scene is invalid (or a check failed), 2 usage or I/O
//! errors and missing prerequisites.

mod ci;
mod probe;
mod progress;
mod render;
mod tradeoff;
mod validate;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(
    name = "cargo xtask",
    about = "luz: GLSL lighting shaders, validated, transpiled and rendered"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Parse, validate, transpile and re-validate every shader permutation; check the snapshots.
    Validate(validate::Args),
    /// Render a scene headless on wgpu (or with the f64 reference) to a PNG or EXR.
    Render(render::Args),
    /// Time every quality tier of every scene and measure its error against the f64 reference:
    /// a table, tradeoff.json, tradeoff.md and charts (docs/tradeoff.md).
    Tradeoff(tradeoff::Args),
    /// Each lighting function on the adapter (compute and fragment) against f64, within the
    /// Vulkan precision bounds (docs/precision.md).
    Probe(probe::Args),
    /// What CI runs: formatting, clippy (warnings denied), the tests, `validate --external require`.
    Ci,
}

/// The workspace root (xtask lives one level below it).
pub fn workspace_root() -> PathBuf {
    let manifest = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    manifest.parent().map(PathBuf::from).unwrap_or(manifest)
}

/// A failure of a command: its exit code and what to print.
pub struct Failure {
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

impl Failure {
    pub fn usage(message: impl Into<String>) -> Failure {
        Failure {
            code: 2,
            message: message.into(),
        }
    }
    pub fn invalid(message: impl Into<String>) -> Failure {
        Failure {
            code: 1,
            message: message.into(),
        }
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Validate(args) => validate::run(&args),
        Command::Render(args) => render::run(&args),
        Command::Tradeoff(args) => tradeoff::run(&args),
        Command::Probe(args) => probe::run(&args),
        Command::Ci => ci::run(),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            if !f.message.is_empty() {
                eprintln!("{}", f.message);
            }
            ExitCode::from(f.code)
        }
    }
}
