//! `luz tradeoff`: every quality tier of every scene timed on the adapter and held against the
//! f64 reference (docs/tradeoff.md). The work is the `luz-tradeoff` crate's; this module prints
//! its report on stdout (a table, or with `--format json` `tradeoff.json`'s object). A failure
//! goes to stderr, or under `--format json` to stdout as one `error` object.

use std::io::IsTerminal;

use luz_tradeoff::run::Args;

use crate::error::{CommandError, error_json};
use crate::project;

pub fn run(args: &Args) -> Result<(), CommandError> {
    match luz_tradeoff::run::run(args, &project::root()) {
        Ok(report) if args.json => println!("{}", report.json()),
        Ok(report) => {
            println!("{}", report.heading());
            println!("{}", report.table());
            print!("{}", report.unavailable_lines());
            if !report.sequence.is_empty() || !report.sequence_skipped.is_empty() {
                print!("\nthe sequence study\n{}", report.sequence_table());
            }
        }
        Err(e) => {
            let (code, message) = (e.exit_code(), e.message(std::io::stderr().is_terminal()));
            if args.json {
                println!("{}", error_json(&message, code));
                return Err(CommandError {
                    code,
                    message: String::new(),
                });
            }
            return Err(CommandError { code, message });
        }
    }
    Ok(())
}
