//! The whole default matrix through luz-shader (parse, validate, emit WGSL and SPIR-V, read both
//! back and validate; no external tools), in process and parallel over the cores, against the
//! same permutations through `glslangValidator -V` + `spirv-val`, one process each (also
//! parallel over the cores), measured in the same run so that the ratio is meaningful on a
//! noisy machine. Results: docs/performance.md.
//!
//!     cargo bench -p luz-shader --bench matrix

use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};
use luz_shader::{DEFAULT_MAX_LIGHTS, ExternalTools, ShaderSet, check_all, plan, source};
use rayon::prelude::*;

fn khronos_pipeline(dir: &Path, files: &[(String, &'static str)]) {
    files.par_iter().for_each(|file| khronos_one(dir, file));
}

fn khronos_one(dir: &Path, (name, stage): &(String, &'static str)) {
    let glsl = dir.join(name);
    let spv = dir.join(format!("{name}.spv"));
    let ok = Command::new("glslangValidator")
        .args(["-V", "-S", stage, "-o"])
        .arg(&spv)
        .arg(&glsl)
        .output()
        .expect("glslangValidator (apt-get install glslang-tools)")
        .status
        .success();
    assert!(ok, "glslangValidator rejects {name}");
    let ok = Command::new("spirv-val")
        .args(["--target-env", "vulkan1.1"])
        .arg(&spv)
        .output()
        .expect("spirv-val (apt-get install spirv-tools)")
        .status
        .success();
    assert!(ok, "spirv-val rejects {name}");
}

fn bench(c: &mut Criterion) {
    let set = ShaderSet::builtin();
    // The matrix: the light shaders (phong.frag's 128 permutations and phong.vert);
    // `validate` also checks the lighting probe's 128.
    let planned: Vec<_> = plan(&set, DEFAULT_MAX_LIGHTS, &[])
        .into_iter()
        .filter(|p| p.permutation.shader.starts_with("phong."))
        .collect();
    let n = planned.len();

    // The Khronos pipeline reads files: the expanded sources are written once, outside the timing.
    let dir = tempfile::tempdir().unwrap();
    let files: Vec<(String, &'static str)> = planned
        .iter()
        .map(|p| {
            let e = source::expand(&set, &p.permutation.shader, &p.permutation.defines).unwrap();
            let name = format!("{}-{}.glsl", p.permutation.shader, p.permutation.name);
            std::fs::write(dir.path().join(&name), e.text).unwrap();
            (name, p.stage.extension())
        })
        .collect();

    let tools = ExternalTools::default();
    let mut group = c.benchmark_group("default matrix");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(10));
    group.bench_function(format!("luz-shader, {n} permutations"), |b| {
        b.iter(|| {
            let outcomes = check_all(&set, &planned, &tools, &|| {});
            assert!(outcomes.iter().all(|o| o.is_valid()));
        })
    });
    group.bench_function(
        format!("glslangValidator + spirv-val, {n} permutations"),
        |b| b.iter(|| khronos_pipeline(dir.path(), &files)),
    );
    group.finish();

    // One more pass of each, back to back, for the ratio printed at the end.
    let reps = 5;
    let start = Instant::now();
    for _ in 0..reps {
        check_all(&set, &planned, &tools, &|| {});
    }
    let ours = start.elapsed().as_secs_f64() / reps as f64;
    let start = Instant::now();
    khronos_pipeline(dir.path(), &files);
    let theirs = start.elapsed().as_secs_f64();
    let start = Instant::now();
    for file in &files {
        khronos_one(dir.path(), file);
    }
    let sequential = start.elapsed().as_secs_f64();
    println!(
        "matrix of {n}: luz-shader {:.1} ms ({:.2} ms/permutation); glslangValidator + spirv-val \
         in parallel {:.0} ms ({:.1} ms/permutation, {:.0}x), one after the other {:.0} ms \
         ({:.1} ms/permutation, {:.0}x)",
        ours * 1e3,
        ours * 1e3 / n as f64,
        theirs * 1e3,
        theirs * 1e3 / n as f64,
        theirs / ours,
        sequential * 1e3,
        sequential * 1e3 / n as f64,
        sequential / ours,
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
