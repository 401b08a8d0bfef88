//! The command line: luz's commands (`Command`), how one runs, and how a refused command line
//! is answered. The `luz` binary parses [`Luz`]; `cargo xtask` flattens [`Command`] into its
//! own commands, so both run the same code through the same arguments.
//!
//! Exit codes: 0 success, 1 a shader or scene is invalid (or a check failed), 2 usage or I/O
//! errors and missing prerequisites.

use std::ffi::OsString;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

use crate::error::{CommandError, error_json};
use crate::validate;
#[cfg(feature = "gpu")]
use crate::{backends, probe, render};

/// `luz`: the installed binary's command line.
#[derive(Parser)]
#[command(
    name = "luz",
    version,
    long_version = long_version(),
    about = "luz: GLSL shaders validated in every permutation, transpiled and read back; scenes rendered and held against f64"
)]
pub struct Luz {
    #[command(subcommand)]
    pub command: Command,
}

/// `luz --version`: the version, and whether glslang and SPIRV-Tools are linked in.
fn long_version() -> &'static str {
    static TEXT: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    TEXT.get_or_init(|| {
        let khronos = match luz_shader::tool::khronos::linked_versions() {
            Ok(v) => format!("glslang {} and {} linked in", v.glslang, v.spirv_tools),
            Err(why) => format!("glslang and SPIRV-Tools not linked in: {why}"),
        };
        format!(
            "{}
{khronos}",
            env!("CARGO_PKG_VERSION")
        )
    })
}

/// luz's commands.
#[derive(Subcommand)]
pub enum Command {
    /// Parse, validate, transpile and re-validate every shader permutation; check the snapshots.
    Validate(validate::Args),
    /// Write, check (`--check`) or accept (`--accept`) the snapshots of the outputs of the
    /// permutations the project's `[snapshots]` selects, as insta `.snap` files.
    Snapshot(crate::snapshot::Args),
    /// Render a scene headless on wgpu (or with the f64 reference) to a PNG or EXR.
    #[cfg(feature = "gpu")]
    Render(render::Args),
    /// Render a scene on every backend the machine has (Vulkan, GL), an image each
    /// (`<out>.<backend>.png`), and compare them: `render --backend all`.
    #[cfg(feature = "gpu")]
    Backends(render::Args),
    /// Time every quality tier of every scene and measure its error against the f64 reference:
    /// a table, tradeoff.json, tradeoff.md and charts (docs/tradeoff.md).
    #[cfg(feature = "flip")]
    Tradeoff(luz_tradeoff::run::Args),
    /// Each lighting function on the adapter (compute and fragment) against f64, within the
    /// Vulkan precision bounds (docs/precision.md).
    #[cfg(feature = "gpu")]
    Probe(probe::Args),
}

/// Runs one command.
pub fn run(command: Command) -> Result<(), CommandError> {
    // Every command compiles shaders and may call the Khronos tools: what the environment asks
    // of them is checked first (`validate` checks it itself, to answer in its format).
    if !matches!(command, Command::Validate(_)) {
        luz_shader::tool::khronos::check_environment().map_err(CommandError::usage)?;
    }
    match command {
        Command::Validate(args) => validate::run(&args),
        Command::Snapshot(args) => crate::snapshot::run(&args),
        #[cfg(feature = "gpu")]
        Command::Render(args) => render::run(&args, backends::render_all),
        #[cfg(feature = "gpu")]
        Command::Backends(args) => backends::run(args),
        #[cfg(feature = "flip")]
        Command::Tradeoff(args) => crate::tradeoff::run(&args),
        #[cfg(feature = "gpu")]
        Command::Probe(args) => probe::run(&args),
    }
}

/// The whole `luz` binary: the command line parsed, the command run, its exit code.
pub fn main() -> ExitCode {
    let _workers = serve_tool_worker_if_asked();
    let args: Vec<OsString> = std::env::args_os().collect();
    match Luz::try_parse_from(&args) {
        Ok(cli) => exit(run(cli.command)),
        Err(e) => refused::<Luz>(&e, &args),
    }
}

/// First thing in a binary's `main`: serves as a worker of the linked-in Khronos tools when
/// started as one (and exits), else has the run's calls to them go to workers
/// (`luz_shader::tool::khronos::serve_worker_if_asked`), which are waited for when what it
/// returns is dropped: keep it until `main` returns.
pub fn serve_tool_worker_if_asked() -> luz_shader::tool::khronos::Workers {
    luz_shader::tool::khronos::serve_worker_if_asked()
}

/// A command's result as the process's exit code, its message on stderr.
pub fn exit(result: Result<(), CommandError>) -> ExitCode {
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

/// A command line clap refuses (a missing, repeated or unknown argument, a value out of
/// range) for the command line `C`: clap's message with the usage on stderr, exit 2; under
/// `--format json` also one `error` object on stdout, as every other failure. `--help` and
/// `--version` print and exit 0.
pub fn refused<C: clap::CommandFactory>(e: &clap::Error, args: &[OsString]) -> ExitCode {
    if !e.use_stderr() {
        let _ = e.print();
        return ExitCode::SUCCESS;
    }
    let code = 2;
    let mut message = with_usage(C::command(), &e.render().to_string(), args);
    if let Some(missing) = without_feature(args) {
        message = format!("{message}\n\n{missing}");
    }
    match asked_format(args) {
        Some("json") => println!("{}", error_json(&message, code)),
        Some("sarif") => {
            let cwd = std::env::current_dir().unwrap_or_else(|_| ".".into());
            let paths = luz_shader::SarifPaths::new(&cwd, &cwd);
            println!(
                "{}",
                luz_shader::report::sarif::failure_log(&message, i32::from(code), &paths)
            );
        }
        _ => {}
    }
    eprintln!("{message}");
    ExitCode::from(code)
}

/// What a command line that names a command this build lacks is told: the feature it needs.
fn without_feature(args: &[OsString]) -> Option<String> {
    let command = args.get(1)?.to_str()?;
    let feature = match command {
        "render" | "backends" | "probe" if cfg!(not(feature = "gpu")) => "gpu",
        "tradeoff" if cfg!(not(feature = "flip")) => "flip",
        _ => return None,
    };
    Some(format!(
        "`{command}` is in luz's `{feature}` feature, which this luz was built without: install it with its default features (`cargo install --path crates/luz`)"
    ))
}

/// clap's message, with the usage of the subcommand (or of the whole `command`) where clap
/// left it out (`a value is required for '--scene <FILE>'` has none).
fn with_usage(mut command: clap::Command, message: &str, args: &[OsString]) -> String {
    let message = message.trim_end();
    if message.contains("Usage:") {
        return message.to_string();
    }
    command.build();
    let sub = args.get(1).and_then(|a| a.to_str());
    let usage = match sub.and_then(|s| command.find_subcommand_mut(s)) {
        Some(sub) => sub.render_usage(),
        None => command.render_usage(),
    };
    match message.split_once("\n\nFor more information") {
        Some((error, rest)) => format!("{error}\n\n{usage}\n\nFor more information{rest}"),
        None => format!("{message}\n\n{usage}"),
    }
}

/// The machine format the command line asks for (`--format json`, `--format=sarif`), even
/// when it is refused for another argument.
fn asked_format(args: &[OsString]) -> Option<&'static str> {
    let args: Vec<&str> = args.iter().filter_map(|a| a.to_str()).collect();
    ["json", "sarif"].into_iter().find(|f| {
        args.windows(2).any(|w| w[0] == "--format" && w[1] == *f)
            || args.contains(&format!("--format={f}").as_str())
    })
}
