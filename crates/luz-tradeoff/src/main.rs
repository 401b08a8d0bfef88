//! `luz-tradeoff`, run as `cargo xtask tradeoff`: see the crate's documentation and
//! docs/tradeoff.md. The run prints its report on stdout (a table, or with `--format json`
//! `tradeoff.json`'s object); a failure goes to stderr, or under `--format json` to stdout as
//! one `error` object, and its exit code is the process's.

use std::io::IsTerminal;
use std::process::ExitCode;

use clap::Parser;
use luz_tradeoff::run::{Args, run};

fn main() -> ExitCode {
    let args = Args::parse();
    match run(&args) {
        Ok(report) if args.json => println!("{}", report.json()),
        Ok(report) => {
            println!("{}", report.heading());
            println!("{}", report.table());
            print!("{}", report.unavailable_lines());
        }
        Err(e) => {
            let (code, message) = (e.exit_code(), e.message(std::io::stderr().is_terminal()));
            if args.json {
                println!(
                    "{}",
                    serde_json::json!({"kind": "error", "message": message, "exit_code": code})
                );
            } else {
                eprintln!("{message}");
            }
            return ExitCode::from(code);
        }
    }
    ExitCode::SUCCESS
}
