//! Large inputs: a sum of 100,000 terms, 5,000 small functions and 4,000,000 newlines
//! inside one expression, through luz-shader
//! (`check_one`, what `validate` runs per permutation; no external tools), against
//! `glslangValidator -V` on the same file, measured in the same run so that the ratio is
//! meaningful on a noisy machine. Before the timings, each input's time is printed stage by
//! stage (expansion and bounds, naga's GLSL front end, validation, each writer and read-back).
//! The run fails if luz-shader takes more than 3x glslangValidator's time on an input (each
//! side's best of three runs, in turn). Results: docs/performance.md.
//!
//!     cargo bench -p luz-shader --bench large

use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};
use luz_shader::back::spirv::spirv_options;
use luz_shader::front::spirv::spirv_in_options;
use luz_shader::target::{SPIRV_CAPABILITIES, WGSL_CAPABILITIES};
use luz_shader::{
    ExternalTools, Permutation, Planned, ShaderSet, Stage, Target, Targets, check_one, source,
};
use naga::valid::{ValidationFlags, Validator};

const HEAD: &str = "#version 450\nlayout(location = 0) out vec4 fragColor;\n";

/// The sum of `xtask/tests/hostile_shaders.rs`: `float x = v + v + ... + v;`.
fn sum(terms: usize) -> String {
    let terms = vec!["v"; terms].join(" + ");
    format!(
        "{HEAD}layout(location = 0) in float v;\nvoid main() {{\n    float x = {terms};\n    fragColor = vec4(x);\n}}\n"
    )
}

/// `n` small functions called from `main`; with `distinct`, each has its own constant
/// (`x * 17.0`), as in the hostile test, else all share theirs (`x * 2.0`).
fn functions(n: usize, distinct: bool) -> String {
    let mut text = String::from(HEAD);
    for i in 0..n {
        let k = if distinct { i } else { 2 };
        text.push_str(&format!(
            "float f{i}(float x) {{ return x * {k}.0 + 1.0; }}\n"
        ));
    }
    text.push_str("void main() {\n    float x = 0.0;\n");
    for i in 0..n {
        text.push_str(&format!("    x += f{i}(x);\n"));
    }
    text.push_str("    fragColor = vec4(x);\n}\n");
    text
}

/// `vec4(1.0` and `)` with `lines` newlines between them (4 MB for 4,000,000): nothing for naga
/// to do but count lines, so the time is that of the scans of each line.
fn newlines(lines: usize) -> String {
    format!(
        "{HEAD}void main() {{\n    fragColor = vec4(1.0{});\n}}\n",
        "\n".repeat(lines)
    )
}

struct Input {
    name: &'static str,
    text: String,
    targets: Targets,
}

fn inputs() -> Vec<Input> {
    let spirv_only = Targets::NONE.with(Target::Spirv);
    vec![
        Input {
            name: "sum of 100,000 terms, --targets spirv",
            text: sum(100_000),
            targets: spirv_only,
        },
        Input {
            name: "5,000 functions, 5,000 constants",
            text: functions(5_000, true),
            targets: Targets::default(),
        },
        Input {
            name: "5,000 functions, shared constants",
            text: functions(5_000, false),
            targets: Targets::default(),
        },
        Input {
            name: "4,000,000 newlines in one expression, --targets spirv",
            text: newlines(4_000_000),
            targets: spirv_only,
        },
    ]
}

fn timed<T>(what: &str, f: impl FnOnce() -> T) -> T {
    let start = Instant::now();
    let out = f();
    println!(
        "  {what:<28} {:>9.1} ms",
        start.elapsed().as_secs_f64() * 1e3
    );
    out
}

/// Each stage of the pipeline on its own (as `compile` runs them), on a thread with
/// `compile`'s stack.
fn stages(input: &Input) {
    let text = input.text.clone();
    let targets = input.targets;
    std::thread::Builder::new()
        .stack_size(luz_shader::limits::COMPILE_STACK_BYTES)
        .spawn(move || {
            let set = ShaderSet::from_files("large", [("large.frag", text)]);
            let expanded = timed("expand", || {
                source::expand(&set, "large.frag", &[]).unwrap()
            });
            timed("check_bounds", || expanded.check_bounds(&set).unwrap());
            let naga_text = timed("naga_text", || expanded.naga_text());
            let module = timed("GLSL front end", || {
                naga::front::glsl::Frontend::default()
                    .parse(
                        &naga::front::glsl::Options::from(naga::ShaderStage::Fragment),
                        &naga_text,
                    )
                    .unwrap()
            });
            let info = timed("validate", || {
                Validator::new(ValidationFlags::all(), targets.capabilities())
                    .validate(&module)
                    .unwrap()
            });
            if targets.contains(Target::Wgsl) {
                let wgsl = timed("WGSL out", || {
                    naga::back::wgsl::write_string(
                        &module,
                        &info,
                        naga::back::wgsl::WriterFlags::empty(),
                    )
                    .unwrap()
                });
                let back = timed("WGSL read-back: parse", || {
                    naga::front::wgsl::parse_str(&wgsl).unwrap()
                });
                timed("WGSL read-back: validate", || {
                    Validator::new(ValidationFlags::all(), WGSL_CAPABILITIES)
                        .validate(&back)
                        .unwrap()
                });
            }
            if targets.contains(Target::Spirv) {
                let pipeline = naga::back::spv::PipelineOptions {
                    shader_stage: naga::ShaderStage::Fragment,
                    entry_point: "main".to_string(),
                };
                let spirv = timed("SPIR-V out", || {
                    naga::back::spv::write_vec(&module, &info, &spirv_options(), Some(&pipeline))
                        .unwrap()
                });
                let cost = luz_shader::front::spirv::spirv_read_back_cost(&spirv);
                println!(
                    "  SPIR-V read-back cost       {cost:>9} (limit {})",
                    luz_shader::limits::MAX_SPIRV_READ_BACK_COST
                );
                // What `compile` reads back (the nulls merged when that brings the cost
                // within the bound); with LUZ_BENCH_FORCE_READ_BACK, what it skips too.
                let words = timed("SPIR-V nulls merged", || {
                    luz_shader::front::spirv::spirv_for_read_back(&spirv).map(|w| w.to_vec())
                });
                let forced = std::env::var_os("LUZ_BENCH_FORCE_READ_BACK").is_some();
                let words = match words {
                    Ok(words) => Some(words),
                    Err(merged_cost) => {
                        println!("  SPIR-V cost, nulls merged   {merged_cost:>9}");
                        forced.then(|| spirv.clone())
                    }
                };
                if let Some(words) = words {
                    let bytes: Vec<u8> = words.iter().flat_map(|w| w.to_le_bytes()).collect();
                    let back = timed("SPIR-V read-back: parse", || {
                        naga::front::spv::parse_u8_slice(&bytes, &spirv_in_options()).unwrap()
                    });
                    timed("SPIR-V read-back: validate", || {
                        Validator::new(ValidationFlags::all(), SPIRV_CAPABILITIES)
                            .validate(&back)
                            .unwrap()
                    });
                } else {
                    println!("  SPIR-V read-back             skipped (as compile skips it)");
                }
            }
            if targets.contains(Target::Glsl) {
                timed("GLSL out", || {
                    use naga::back::glsl::{Options, PipelineOptions, Writer};
                    let options = Options {
                        version: luz_shader::target::GLSL_VERSION,
                        ..Options::default()
                    };
                    let pipeline = PipelineOptions {
                        shader_stage: naga::ShaderStage::Fragment,
                        entry_point: "main".to_string(),
                        multiview: None,
                    };
                    let mut out = String::new();
                    Writer::new(
                        &mut out,
                        &module,
                        &info,
                        &options,
                        &pipeline,
                        naga::proc::BoundsCheckPolicies::default(),
                    )
                    .unwrap()
                    .write()
                    .unwrap();
                    out
                });
            }
        })
        .unwrap()
        .join()
        .unwrap();
}

/// glslangValidator -V on the file, with a stack of 1 GiB: at the default 8 MiB it crashes
/// (SIGSEGV) on the 100,000-term sum.
fn glslang(file: &Path, spv: &Path) {
    let status = Command::new("sh")
        .args([
            "-c",
            "ulimit -s 1048576 && exec glslangValidator -V -o \"$1\" \"$2\" >/dev/null",
            "sh",
        ])
        .arg(spv)
        .arg(file)
        .status()
        .expect("glslangValidator (apt-get install glslang-tools)");
    assert!(
        status.success(),
        "glslangValidator rejects {}",
        file.display()
    );
}

fn bench(c: &mut Criterion) {
    let tools = ExternalTools::default();
    let dir = tempfile::tempdir().unwrap();
    let mut group = c.benchmark_group("large inputs");
    group.sample_size(10);
    group.warm_up_time(Duration::from_secs(1));
    group.measurement_time(Duration::from_secs(10));
    for input in inputs() {
        println!("{}: {} bytes, stage by stage", input.name, input.text.len());
        stages(&input);
        let set = ShaderSet::from_files("large", [("large.frag", input.text.clone())]);
        let planned = Planned {
            stage: Stage::Fragment,
            permutation: Permutation::default_for("large.frag"),
            targets: input.targets,
        };
        let file = dir.path().join("large.frag");
        std::fs::write(&file, &input.text).unwrap();
        let spv = dir.path().join("large.spv");
        group.bench_function(format!("luz-shader, {}", input.name), |b| {
            b.iter(|| assert!(check_one(&set, &planned, &tools).is_valid()))
        });
        group.bench_function(format!("glslangValidator -V, {}", input.name), |b| {
            b.iter(|| glslang(&file, &spv))
        });
        // The goal, held here rather than in a timed test: within 3x of glslangValidator.
        // Each side's best of three runs, taken in turn, so that load from elsewhere falls on
        // both.
        let (mut ours, mut theirs) = (f64::INFINITY, f64::INFINITY);
        for _ in 0..3 {
            let start = Instant::now();
            assert!(check_one(&set, &planned, &tools).is_valid());
            ours = ours.min(start.elapsed().as_secs_f64());
            let start = Instant::now();
            glslang(&file, &spv);
            theirs = theirs.min(start.elapsed().as_secs_f64());
        }
        println!(
            "{}: luz-shader {:.2} s, glslangValidator -V {:.2} s (best of 3 each): {:.1}x",
            input.name,
            ours,
            theirs,
            ours / theirs
        );
        assert!(
            ours <= GOAL_RATIO * theirs,
            "{}: luz-shader is {:.1}x glslangValidator's time, past the goal of {GOAL_RATIO}x",
            input.name,
            ours / theirs
        );
    }
    group.finish();
}

/// Issue 9's goal: validation within 3x of glslangValidator's time on large inputs.
const GOAL_RATIO: f64 = 3.0;

criterion_group!(benches, bench);
criterion_main!(benches);
