//! `cargo xtask`: luz's commands as this repository runs them, plus what serves only this
//! repository. Every command of the `luz` binary (`luz::cli::Command`) is one here, through
//! the same code and arguments; `ci` is this repository's own.
//!
//! Exit codes: 0 success, 1 a shader or scene is invalid (or a check failed), 2 usage or I/O
//! errors and missing prerequisites.

mod ci;

use std::ffi::OsString;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(
    name = "cargo xtask",
    bin_name = "cargo xtask",
    version,
    about = "luz: GLSL lighting shaders, validated, transpiled and rendered"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    #[command(flatten)]
    Luz(luz::Command),
    /// What CI runs: formatting, clippy (warnings denied), the tests, `validate --external require`.
    Ci,
}

#[global_allocator]
static ALLOCATOR: luz::Allocator = luz::Allocator;

fn main() -> ExitCode {
    let _workers = luz::cli::serve_tool_worker_if_asked();
    let args: Vec<OsString> = std::env::args_os().collect();
    let cli = match Cli::try_parse_from(&args) {
        Ok(cli) => cli,
        Err(e) => return luz::cli::refused::<Cli>(&e, &args),
    };
    luz::cli::exit(match cli.command {
        Command::Luz(command) => luz::cli::run(command),
        Command::Ci => ci::run(),
    })
}
