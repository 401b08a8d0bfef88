//! `validate`'s cache, on the repository with `--external require`: the first run into an
//! empty cache, then the same command again (the whole report kept) and another command on
//! the same files (the Khronos tools' answers kept, naga's work made again), each through the
//! built binary as a user runs it. The run fails if the same command again takes more than
//! [`SECOND_RUN_GOAL`] (its best of three). Results: docs/performance.md.
//!
//!     cargo bench -p xtask --bench cache --profile dev

use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};

/// The goal: a second run on unchanged shaders within half a second.
const SECOND_RUN_GOAL: Duration = Duration::from_millis(500);

/// `validate --external require` with `extra`, its cache in `cache`; how long it took.
fn validate(cache: &Path, extra: &[&str]) -> Duration {
    let start = Instant::now();
    let out = Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(["validate", "--external", "require"])
        .args(extra)
        .current_dir(luz_test_support::root())
        .env("LUZ_CACHE_DIR", cache)
        .env_remove("CI")
        .output()
        .expect("xtask runs");
    let took = start.elapsed();
    assert!(
        out.status.success(),
        "validate failed: {}",
        String::from_utf8_lossy(&out.stdout)
    );
    took
}

fn bench(c: &mut Criterion) {
    let cache = tempfile::tempdir().unwrap();
    let json = ["--format", "json"];
    let first = validate(cache.path(), &json);
    let mut group = c.benchmark_group("validate cache");
    group.sample_size(10);
    group.warm_up_time(Duration::from_secs(1));
    group.measurement_time(Duration::from_secs(5));
    group.bench_function("the same command again", |b| {
        b.iter(|| validate(cache.path(), &json))
    });
    group.finish();
    // Another command each time (a new format of output): the report is made again, the
    // tools' answers come from the cache.
    let tools_only = [["--format", "human"], ["--format", "sarif"]]
        .iter()
        .map(|f| validate(cache.path(), f))
        .min()
        .unwrap_or_default();
    let again = (0..3)
        .map(|_| validate(cache.path(), &json))
        .min()
        .unwrap_or_default();
    println!(
        "validate --external require: first {:.1} s, same command again {:.3} s ({:.0}x), another command {:.2} s ({:.0}x)",
        first.as_secs_f64(),
        again.as_secs_f64(),
        first.as_secs_f64() / again.as_secs_f64(),
        tools_only.as_secs_f64(),
        first.as_secs_f64() / tools_only.as_secs_f64(),
    );
    assert!(
        again <= SECOND_RUN_GOAL,
        "the same command again took {:.3} s, past the goal of {:.1} s",
        again.as_secs_f64(),
        SECOND_RUN_GOAL.as_secs_f64()
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
