//! glslang on naga's GLSL ES output, as `validate` checks it: linked in (a call a source, on
//! both cores), and glslangValidator with one process for a batch of sources
//! (`tool::glslang_many::check_many`), against a process per source (`check_one`), on the same
//! 64 outputs of the repository's matrix, in the same run. glslangValidator's start-up is most
//! of a run, and the batch pays it once: the run **fails if the batch or the library is not at
//! least 4× faster** than a process per source (best of 3 each, back to back).
//!
//!     cargo bench -p luz-shader --bench glsl_out

use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};
use luz_shader::tool::glslang_many::{check_many, check_one};
use luz_shader::tool::khronos::{self, Tool};
use luz_shader::tool::process::find_on_path;
use luz_shader::{DEFAULT_MAX_LIGHTS, ExternalTools, ShaderSet, Stage, Target, check_all, plan};

/// The batch's least advantage over a process per source.
const MIN_RATIO: f64 = 4.0;

fn bench(c: &mut Criterion) {
    let tool = Tool::Binary(
        find_on_path("glslangValidator")
            .expect("glslangValidator on PATH (apt-get install glslang-tools)"),
    );
    let linked = khronos::glslang().expect("glslang").clone();
    assert!(
        matches!(linked, Tool::Linked(_)),
        "glslang linked in (apt-get install glslang-dev, then rebuild): {linked}"
    );
    let set = ShaderSet::builtin();
    let planned: Vec<_> = plan(&set, DEFAULT_MAX_LIGHTS, &[])
        .into_iter()
        .filter(|p| p.permutation.shader == "phong.frag")
        .take(64)
        .collect();
    let outcomes = check_all(&set, &planned, &ExternalTools::default(), &|| {});
    let outputs: Vec<(Stage, String)> = outcomes
        .iter()
        .filter_map(|o| {
            let compiled = o.compiled.as_ref()?;
            Some((compiled.stage, compiled.text(Target::Glsl)?.to_string()))
        })
        .collect();
    let sources: Vec<(Stage, &str)> = outputs.iter().map(|(s, g)| (*s, g.as_str())).collect();
    let n = sources.len();
    assert_eq!(n, 64, "64 GLSL ES outputs of phong.frag");

    let batched = || {
        let answers = check_many(&tool, &sources);
        assert!(answers.iter().all(|a| a.as_ref().is_ok_and(|(ok, _)| *ok)));
    };
    let in_process = || {
        let answers = check_many(&linked, &sources);
        assert!(answers.iter().all(|a| a.as_ref().is_ok_and(|(ok, _)| *ok)));
    };
    let one_each = || {
        for (stage, source) in &sources {
            assert!(check_one(&tool, *stage, source).unwrap().0);
        }
    };
    let mut group = c.benchmark_group("glslangValidator on naga's GLSL ES");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(10));
    group.bench_function(format!("one process, {n} sources"), |b| b.iter(batched));
    group.bench_function(format!("linked in, {n} sources"), |b| b.iter(in_process));
    group.bench_function(format!("a process per source, {n} sources"), |b| {
        b.iter(one_each)
    });
    group.finish();

    let best = |f: &dyn Fn()| {
        (0..3)
            .map(|_| {
                let start = Instant::now();
                f();
                start.elapsed().as_secs_f64()
            })
            .fold(f64::INFINITY, f64::min)
    };
    let (ours, library, theirs) = (best(&batched), best(&in_process), best(&one_each));
    let ratio = theirs / ours;
    let library_ratio = theirs / library;
    println!(
        "{n} GLSL ES outputs: one process {:.0} ms ({ratio:.1}x), linked in {:.0} ms ({library_ratio:.1}x), a process each {:.0} ms",
        ours * 1e3,
        library * 1e3,
        theirs * 1e3
    );
    assert!(
        ratio >= MIN_RATIO,
        "the batch is only {ratio:.1}x faster than a process per source (at least {MIN_RATIO}x)"
    );
    assert!(
        library_ratio >= MIN_RATIO,
        "the library is only {library_ratio:.1}x faster than a process per source (at least {MIN_RATIO}x)"
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
