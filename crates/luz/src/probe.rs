//! `luz probe`: every function of `shaders/lighting.glsl` (and `shadeFragment`) run on
//! the adapter in both stages and held against f64 within the Vulkan precision bounds
//! (luz-probe; docs/precision.md explains the bounds and the figures). This module is the
//! command line and the printing.
//!
//! Exit codes: 0 every sample within its bound, finite and in range; 1 a bound broken, or an
//! output not finite or out of range; 2 usage, or no adapter.

use luz_probe::Report;
use luz_render::Gpu;

use crate::error::{CommandError, write_stdout};
use crate::output::{self, Format};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Samples per case (function × region × stage).
    #[arg(long, value_name = "N", default_value_t = 1000, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    pub samples: u32,
    /// Output format: a table for a person (and the worst input of every case that fails), or
    /// one JSON object per case a line, then a summary object.
    #[arg(long, default_value_t = Format::Human, value_parser = output::human_or_json())]
    pub format: Format,
    /// The adapter whose name contains NAME (default: WGPU_ADAPTER_NAME, else the first).
    #[arg(long, value_name = "NAME")]
    pub adapter: Option<String>,
    /// The seed of the sampling (the same seed gives the same inputs).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

pub fn run(args: &Args) -> Result<(), CommandError> {
    let failed = |e: luz_render::RenderError| CommandError::usage(format!("probe: {e}"));
    let gpu = Gpu::new(args.adapter.as_deref()).map_err(failed)?;
    let adapter = gpu.adapter().to_string();
    if args.format == Format::Human {
        println!("adapter: {adapter}");
    }
    let cases = luz_probe::run(&gpu, args.samples as usize, args.seed).map_err(failed)?;
    let report = Report {
        adapter,
        samples_per_case: args.samples,
        seed: args.seed,
        cases,
    };
    let text = match args.format {
        Format::Human => report.human(),
        Format::Json => report.json_lines(),
        Format::Sarif => unreachable!("probe's --format parser takes human or json"),
    };
    write_stdout(&text)
        .map_err(|e| CommandError::usage(format!("probe: writing the report: {e}")))?;
    if report.failed_cases() > 0 {
        return Err(CommandError::invalid(format!(
            "probe: {} of {} cases broke a bound or gave an output that is not finite or not in range",
            report.failed_cases(),
            report.cases.len()
        )));
    }
    Ok(())
}
