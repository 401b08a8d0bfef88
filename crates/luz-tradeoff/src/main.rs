//! `luz-tradeoff`, run as `cargo xtask tradeoff`: see the crate's documentation and
//! docs/tradeoff.md.

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let args = luz_tradeoff::run::Args::parse();
    luz_tradeoff::run::main(&args)
}
