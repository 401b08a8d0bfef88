//! The `luz` binary's tests, run on a user's project (each file of this folder one module):
//! `cargo test -p luz --test it project::`.

mod common;
mod library;
mod project;
mod recipes;
mod roots;
