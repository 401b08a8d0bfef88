//! `luz`: see the library's documentation (`luz::cli`) and the README.

#[global_allocator]
static ALLOCATOR: luz::Allocator = luz::Allocator;

fn main() -> std::process::ExitCode {
    luz::cli::main()
}
