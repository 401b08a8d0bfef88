//! A mutation fuzzer over the validate entry point: the repository's shaders,
//! expanded, mutated at the level of their own tokens (deleted, repeated, swapped, replaced by
//! another token of the shaders, a stray byte, a run of brackets) and checked as
//! `cargo xtask validate` checks a permutation. What must hold for every input: no panic
//! escapes, nothing aborts, each case ends (proptest's per-case timeout), and every error of the
//! source's own checks has a place.
//!
//! `cargo test` replays the corpus of earlier failures (`tests/proptest-regressions/fuzz.txt`,
//! once a failure writes it) and a short run of new cases. The longer campaign (docs/robustness.md):
//!
//!     PROPTEST_CASES=5000 cargo test --release -p luz-shader --test it fuzz::

use luz_shader::source::{expand, scan};
use luz_shader::{
    Code, ExternalTools, LightConfig, LightKind, Permutation, Planned, ShaderSet, Stage, check_one,
    define_use,
};
use proptest::prelude::*;
use proptest::sample::Index;

/// The three entry points, expanded (includes resolved): what a mutation starts from.
fn seeds() -> Vec<(Stage, String)> {
    let set = ShaderSet::builtin();
    set.entry_points()
        .into_iter()
        .map(|(entry, stage)| (stage, expand(&set, &entry, &[]).unwrap().text))
        .collect()
}

/// Every distinct token of the repository's shaders, and a few hostile ones.
fn vocabulary(seeds: &[(Stage, String)]) -> Vec<String> {
    let mut out: Vec<String> = seeds
        .iter()
        .flat_map(|(_, text)| {
            text.lines()
                .flat_map(|l| scan::tokens(l).into_iter().map(|(_, t)| t.to_string()))
                .collect::<Vec<_>>()
        })
        .collect();
    for extra in [
        "#include \"x.glsl\"",
        "#define",
        "#if",
        "#endif",
        "#line 1 2",
        "\u{feff}",
        "\0",
        "\r",
        "/*",
        "*/",
        "//",
        "99999999999",
        "1ul",
        "1.0lf",
        "gl_PointSize",
        "main",
    ] {
        out.push(extra.to_string());
    }
    out.sort();
    out.dedup();
    out
}

#[derive(Clone, Debug)]
enum Mutation {
    Delete(Index, u8),
    Repeat(Index, u8, u8),
    Swap(Index, Index),
    Replace(Index, Index),
    Insert(Index, Index),
    Byte(Index, u8),
    Brackets(Index, u16),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (any::<Index>(), 1..8u8).prop_map(|(i, n)| Mutation::Delete(i, n)),
        (any::<Index>(), 1..8u8, 1..4u8).prop_map(|(i, n, k)| Mutation::Repeat(i, n, k)),
        (any::<Index>(), any::<Index>()).prop_map(|(a, b)| Mutation::Swap(a, b)),
        (any::<Index>(), any::<Index>()).prop_map(|(a, b)| Mutation::Replace(a, b)),
        (any::<Index>(), any::<Index>()).prop_map(|(a, b)| Mutation::Insert(a, b)),
        (any::<Index>(), any::<u8>()).prop_map(|(i, b)| Mutation::Byte(i, b)),
        (any::<Index>(), 1..600u16).prop_map(|(i, n)| Mutation::Brackets(i, n)),
    ]
}

/// The text split into tokens and the spaces between them, so that joining gives it back.
fn pieces(text: &str) -> Vec<Vec<u8>> {
    let mut out = Vec::new();
    for line in text.split_inclusive('\n') {
        let mut last = 0;
        for (at, t) in scan::tokens(line) {
            if at > last {
                out.push(line.as_bytes()[last..at].to_vec());
            }
            out.push(t.as_bytes().to_vec());
            last = at + t.len();
        }
        out.push(line.as_bytes()[last..].to_vec());
    }
    out
}

fn apply(mut p: Vec<Vec<u8>>, vocab: &[String], mutations: &[Mutation]) -> Vec<u8> {
    for m in mutations {
        if p.is_empty() {
            break;
        }
        let len = p.len();
        match m {
            Mutation::Delete(i, n) => {
                let at = i.index(len);
                p.drain(at..(at + *n as usize).min(len));
            }
            Mutation::Repeat(i, n, k) => {
                let at = i.index(len);
                let run: Vec<Vec<u8>> = p[at..(at + *n as usize).min(len)].to_vec();
                for _ in 0..*k {
                    p.splice(at..at, run.iter().cloned());
                }
            }
            Mutation::Swap(a, b) => p.swap(a.index(len), b.index(len)),
            Mutation::Replace(a, b) => p[a.index(len)] = vocab[b.index(vocab.len())].clone().into(),
            Mutation::Insert(a, b) => {
                p.insert(a.index(len), vocab[b.index(vocab.len())].clone().into())
            }
            Mutation::Byte(i, b) => p.insert(i.index(len), vec![*b]),
            Mutation::Brackets(i, n) => {
                let at = i.index(len);
                p.insert(at, vec![b'('; *n as usize]);
                p.insert((at + 2).min(p.len()), vec![b')'; *n as usize]);
            }
        }
    }
    p.concat()
}

/// Checks `source` as validate checks one permutation of an entry point of `stage`.
fn check(stage: Stage, source: Vec<u8>) -> Vec<luz_shader::Diagnostic> {
    let name = format!("fuzz.{}", stage.extension());
    let set = ShaderSet::from_files("fuzz", [(name.clone(), source)]);
    let lights = LightConfig::none()
        .with(LightKind::Point, 1)
        .with(LightKind::Directional, 1)
        .with(LightKind::Spot, 1)
        .with_fog(true);
    // As validate plans it: the defines the file leaves open at p1-d1-s1-fog, those it sets
    // itself (uber.frag's maxima) as it sets them.
    let (used, fixed) = define_use(&set, &name);
    let permutation = Permutation::with_lights(&name, used, lights).fixed_by_file(fixed);
    let planned = Planned {
        stage,
        permutation,
        targets: luz_shader::Targets::default(),
    };
    check_one(&set, &planned, &ExternalTools::default()).diagnostics
}

/// The source's own checks always say where.
const PLACED: &[Code] = &[
    Code::Glsl,
    Code::Validate,
    Code::Include,
    Code::IncludeCycle,
    Code::NotUtf8,
    Code::BadCharacter,
    Code::EmptyFile,
    Code::Limit,
];

/// `PROPTEST_CASES`, or a short run of 24 (what `cargo test` spends on new cases).
fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|c| c.parse().ok())
        .unwrap_or(24)
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: cases(),
        timeout: 60_000,
        failure_persistence: Some(Box::new(
            proptest::test_runner::FileFailurePersistence::WithSource("proptest-regressions"),
        )),
        ..ProptestConfig::default()
    })]

    #[test]
    fn no_mutated_shader_crashes_hangs_or_loses_its_place(
        seed in 0..3usize,
        mutations in proptest::collection::vec(mutation(), 1..6),
    ) {
        let seeds = seeds();
        let vocab = vocabulary(&seeds);
        let (stage, text) = &seeds[seed % seeds.len()];
        let source = apply(pieces(text), &vocab, &mutations);
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(|_| {}));
        let diagnostics = std::panic::catch_unwind(|| check(*stage, source));
        std::panic::set_hook(previous);
        let diagnostics = diagnostics.map_err(|_| TestCaseError::fail("a panic escaped check_one"))?;
        for d in &diagnostics {
            prop_assert!(
                !PLACED.contains(&d.code()) || d.location.is_some(),
                "no place: {} {}", d.code(), d.message
            );
            prop_assert!(
                d.location.as_ref().is_none_or(|l| !l.file.starts_with('<')),
                "a pseudo-file: {:?}", d.location
            );
        }
    }
}

#[test]
fn the_unmutated_seeds_validate() {
    for (stage, text) in seeds() {
        let d = check(stage, text.into_bytes());
        assert!(d.is_empty(), "{d:?}");
    }
}
