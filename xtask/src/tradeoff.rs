//! `cargo xtask tradeoff`: every quality tier of every scene timed on the adapter and held
//! against the f64 reference (docs/tradeoff.md). The work is the `luz-tradeoff` crate's: it
//! needs FLIP (luz-compare, C++), which the rest of the front door must not, so this command
//! runs its binary through cargo with the arguments as given.

use std::process::Command;

use crate::{CommandError, workspace_root};

#[derive(clap::Args, Debug)]
#[command(disable_help_flag = true)]
pub struct Args {
    /// The arguments of luz-tradeoff (`cargo xtask tradeoff --help` lists them).
    #[arg(trailing_var_arg = true, allow_hyphen_values = true)]
    pub args: Vec<String>,
}

/// Runs luz-tradeoff; its own output and messages pass through, its exit code is ours.
pub fn run(args: &Args) -> Result<(), CommandError> {
    let root = workspace_root();
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let status = Command::new(cargo)
        .current_dir(&root)
        .args(["run", "--quiet", "--package", "luz-tradeoff", "--"])
        .args(&args.args)
        .env("LUZ_WORKSPACE", &root)
        .status()
        .map_err(|e| CommandError::usage(format!("cannot run cargo for luz-tradeoff: {e}")))?;
    match status.code() {
        Some(0) => Ok(()),
        Some(code) => Err(CommandError {
            code: u8::try_from(code).unwrap_or(2),
            message: String::new(),
        }),
        None => Err(CommandError::usage("luz-tradeoff was stopped by a signal")),
    }
}
