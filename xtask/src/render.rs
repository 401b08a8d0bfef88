//! `cargo xtask render` (being written).

use crate::Failure;

#[derive(clap::Args, Debug)]
pub struct Args {}

pub fn run(_args: &Args) -> Result<(), Failure> {
    Err(Failure::usage("render: not implemented yet"))
}
