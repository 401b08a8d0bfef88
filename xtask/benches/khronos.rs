//! `validate` on the repository against Khronos' tools, each through the built binary as a user
//! runs it, in one run (the machine is noisy; the ratios are what is compared):
//!
//! - `--external off` (naga, and glslang as the f16 front end) against glslangValidator -V +
//!   spirv-val on the same expanded permutations, a process each, two at a time;
//! - `--external require` with glslang and SPIRV-Tools linked in, against the same with
//!   `LUZ_KHRONOS=binaries` (a process per check).
//!
//! Every run is `--no-cache`. The bench fails when `--external require` takes more than
//! [`REQUIRE_GOAL`], when the libraries are less than [`MIN_LIBRARY_RATIO`] times faster than
//! the binaries, or `--external off` less than [`MIN_OFF_RATIO`] times faster than the
//! Khronos tools (a floor below which it has regressed; the goal, 50×, is not met). Results:
//! docs/performance.md.
//!
//!     cargo bench -p xtask --bench khronos --profile dev

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};

const REQUIRE_GOAL: Duration = Duration::from_secs(10);
const MIN_LIBRARY_RATIO: f64 = 5.0;
const MIN_OFF_RATIO: f64 = 25.0;

/// `validate --no-cache` with `args` and `env`; how long it took.
fn validate(args: &[&str], env: &[(&str, &str)]) -> Duration {
    let start = Instant::now();
    let out = Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(["validate", "--no-cache"])
        .args(args)
        .current_dir(luz_test_support::root())
        .envs(env.iter().copied())
        .env_remove("CI")
        .output()
        .expect("xtask runs");
    let took = start.elapsed();
    assert!(
        out.status.success(),
        "validate {args:?} failed: {}",
        String::from_utf8_lossy(&out.stdout)
    );
    took
}

/// glslangValidator -V then spirv-val, both for vulkan1.1, on one expanded source whose stage
/// is its folder's extension (`--emit`'s layout: `DIR/phong.frag/NAME.glsl`).
fn khronos_one(source: &Path) {
    let stage = source
        .parent()
        .and_then(|d| d.extension())
        .and_then(|e| e.to_str())
        .expect("a stage");
    let spv = source.with_extension("check.spv");
    let run = |program: &str, args: &[&std::ffi::OsStr]| {
        let ok = Command::new(program)
            .args(args)
            .output()
            .unwrap_or_else(|e| panic!("{program}: {e}"))
            .status
            .success();
        assert!(ok, "{program} rejects {}", source.display());
    };
    run(
        "glslangValidator",
        &[
            "-V".as_ref(),
            "--target-env".as_ref(),
            "vulkan1.1".as_ref(),
            "-S".as_ref(),
            stage.as_ref(),
            "-o".as_ref(),
            spv.as_os_str(),
            source.as_os_str(),
        ],
    );
    run(
        "spirv-val",
        &[
            "--target-env".as_ref(),
            "vulkan1.1".as_ref(),
            spv.as_os_str(),
        ],
    );
}

/// [`khronos_one`] on every source, two at a time (the machine's cores).
fn khronos_all(sources: &[PathBuf]) -> Duration {
    let start = Instant::now();
    let (a, b) = sources.split_at(sources.len() / 2);
    std::thread::scope(|s| {
        s.spawn(|| a.iter().for_each(|p| khronos_one(p)));
        b.iter().for_each(|p| khronos_one(p));
    });
    start.elapsed()
}

fn best_of_two(f: impl Fn() -> Duration) -> Duration {
    f().min(f())
}

fn bench(c: &mut Criterion) {
    let emitted = tempfile::tempdir().unwrap();
    let dir = emitted.path().to_str().unwrap();
    validate(&["--external", "off", "--emit", dir], &[]);
    let mut sources = Vec::new();
    for shader in std::fs::read_dir(emitted.path()).unwrap() {
        for file in std::fs::read_dir(shader.unwrap().path()).unwrap() {
            let path = file.unwrap().path();
            let name = path.to_string_lossy();
            if name.ends_with(".glsl") && !name.ends_with(".es.glsl") {
                sources.push(path);
            }
        }
    }
    assert!(sources.len() > 700, "{} expanded sources", sources.len());

    let off = ["--external", "off"];
    let mut group = c.benchmark_group("validate");
    group.sample_size(10);
    group.warm_up_time(Duration::from_secs(1));
    group.measurement_time(Duration::from_secs(20));
    group.bench_function("--external off", |b| b.iter(|| validate(&off, &[])));
    group.finish();

    let require = ["--external", "require"];
    let linked = best_of_two(|| validate(&off, &[]));
    let khronos = khronos_all(&sources);
    let require_linked = best_of_two(|| validate(&require, &[("LUZ_KHRONOS", "library")]));
    let require_binaries = validate(&require, &[("LUZ_KHRONOS", "binaries")]);
    let off_ratio = khronos.as_secs_f64() / linked.as_secs_f64();
    let library_ratio = require_binaries.as_secs_f64() / require_linked.as_secs_f64();
    println!(
        "{} permutations: --external off {:.2} s, glslangValidator + spirv-val {:.1} s ({off_ratio:.0}x); --external require linked in {:.2} s, as binaries {:.1} s ({library_ratio:.1}x)",
        sources.len(),
        linked.as_secs_f64(),
        khronos.as_secs_f64(),
        require_linked.as_secs_f64(),
        require_binaries.as_secs_f64(),
    );
    assert!(
        require_linked <= REQUIRE_GOAL,
        "--external require took {:.1} s, past {} s",
        require_linked.as_secs_f64(),
        REQUIRE_GOAL.as_secs()
    );
    assert!(
        library_ratio >= MIN_LIBRARY_RATIO,
        "the libraries are only {library_ratio:.1}x faster than the binaries (at least {MIN_LIBRARY_RATIO}x)"
    );
    assert!(
        off_ratio >= MIN_OFF_RATIO,
        "--external off is only {off_ratio:.1}x faster than the Khronos tools (at least {MIN_OFF_RATIO}x)"
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
