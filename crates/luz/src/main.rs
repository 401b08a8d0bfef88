//! `luz`: see the library's documentation (`luz::cli`) and the README.

fn main() -> std::process::ExitCode {
    luz::cli::main()
}
