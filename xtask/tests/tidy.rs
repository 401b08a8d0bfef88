//! Tidy: the invariants of ARCHITECTURE.md that a machine can check, run by `cargo test` (as
//! rust-analyzer's `tidy` tests do).
//!
//! - the crate dependency rules, from `cargo metadata` (normal dependencies, transitively);
//! - no file of the repository refers to a path outside it;
//! - the light kinds are described once: no crate but the table's (luz-model) names a kind's
//!   define or GPU size;
//! - `vendor/naga` is naga as published plus `vendor/naga.patch`, nothing more.
//!
//! The checks of the repository's files skip `vendor/`: its code is not ours.
//!
//! That every diagnostic code is documented in `docs/validate.md` (and every documented code
//! exists) is checked by luz-shader's tests, next to the codes.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

/// Every package of the resolve graph: its name and the names of its normal (not dev, not
/// build) dependencies.
fn normal_dependency_graph() -> BTreeMap<String, BTreeSet<String>> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    // The host's dependencies only: no other platform's crates need fetching.
    let out = Command::new(cargo)
        .args(["metadata", "--format-version", "1", "--filter-platform"])
        .arg(host_triple())
        .current_dir(root())
        .output()
        .expect("cargo metadata runs");
    assert!(
        out.status.success(),
        "cargo metadata: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let meta: Value = serde_json::from_slice(&out.stdout).expect("cargo metadata prints JSON");
    let name_of: BTreeMap<&str, &str> = meta["packages"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| (p["id"].as_str().unwrap(), p["name"].as_str().unwrap()))
        .collect();
    let mut graph = BTreeMap::new();
    for node in meta["resolve"]["nodes"].as_array().unwrap() {
        let name = name_of[node["id"].as_str().unwrap()].to_string();
        let deps: BTreeSet<String> = node["deps"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|d| {
                d["dep_kinds"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .any(|k| k["kind"].is_null())
            })
            .map(|d| name_of[d["pkg"].as_str().unwrap()].to_string())
            .collect();
        graph.insert(name, deps);
    }
    graph
}

/// The host's target triple, as rustc says it.
fn host_triple() -> String {
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let out = Command::new(rustc).arg("-vV").output().expect("rustc runs");
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .find_map(|l| l.strip_prefix("host: "))
        .expect("rustc -vV names the host")
        .to_string()
}

/// Everything `package` depends on, directly or not, through normal dependencies.
fn closure(graph: &BTreeMap<String, BTreeSet<String>>, package: &str) -> BTreeSet<String> {
    let mut seen = BTreeSet::new();
    let mut todo = vec![package.to_string()];
    while let Some(p) = todo.pop() {
        for d in graph.get(&p).into_iter().flatten() {
            if seen.insert(d.clone()) {
                todo.push(d.clone());
            }
        }
    }
    seen
}

const OURS: &[&str] = &[
    "luz-model",
    "luz-io",
    "luz-scene",
    "luz-shader",
    "luz-reference",
    "luz-render",
    "luz-compare",
    "luz-tradeoff",
    "luz-probe",
    "xtask",
];

/// Crates that talk to a GPU (naga, the shader compiler, is apart: luz-shader may use it), and
/// crates that need a C++ compiler.
fn is_gpu(name: &str) -> bool {
    name == "wgpu" || name.starts_with("wgpu-") || name == "ash"
}
const CPP: &[&str] = &["nv-flip", "nv-flip-sys"];

#[test]
fn crates_depend_only_on_what_the_architecture_allows() {
    let graph = normal_dependency_graph();
    for ours in OURS {
        assert!(graph.contains_key(*ours), "{ours} is not in the workspace");
    }
    // (crate, the crates of ours it may depend on, naga allowed, GPU crates allowed, C++ allowed)
    let rules: &[(&str, &[&str], bool, bool, bool)] = &[
        ("luz-model", &[], false, false, false),
        ("luz-io", &[], false, false, false),
        ("luz-scene", &["luz-model"], false, false, false),
        ("luz-shader", &["luz-model", "luz-io"], true, false, false),
        (
            "luz-reference",
            &["luz-model", "luz-scene"],
            false,
            false,
            false,
        ),
        (
            "luz-render",
            &["luz-model", "luz-io", "luz-scene", "luz-shader"],
            true,
            true,
            false,
        ),
        ("luz-compare", &["luz-io"], false, false, true),
        (
            "luz-tradeoff",
            &[
                "luz-model",
                "luz-io",
                "luz-scene",
                "luz-shader",
                "luz-reference",
                "luz-render",
                "luz-compare",
                "luz-probe",
            ],
            true,
            true,
            true,
        ),
        (
            "luz-probe",
            &[
                "luz-model",
                "luz-io",
                "luz-scene",
                "luz-shader",
                "luz-reference",
                "luz-render",
            ],
            true,
            true,
            false,
        ),
        (
            "xtask",
            &[
                "luz-model",
                "luz-io",
                "luz-scene",
                "luz-shader",
                "luz-reference",
                "luz-render",
                "luz-probe",
            ],
            true,
            true,
            false,
        ),
    ];
    let mut problems = Vec::new();
    for (krate, allowed, naga, gpu, cpp) in rules {
        for d in &closure(&graph, krate) {
            if OURS.contains(&d.as_str()) && !allowed.contains(&d.as_str()) {
                problems.push(format!("{krate} depends on {d}"));
            }
            if !naga && d == "naga" {
                problems.push(format!("{krate} depends on naga"));
            }
            if !gpu && is_gpu(d) {
                problems.push(format!("{krate} depends on the GPU crate {d}"));
            }
            if !cpp && CPP.contains(&d.as_str()) {
                problems.push(format!(
                    "{krate} depends on {d}, which needs a C++ compiler to build"
                ));
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

/// The files of the repository as git lists them (tracked and new, not ignored).
fn repository_files() -> Vec<PathBuf> {
    let out = Command::new("git")
        .args([
            "ls-files",
            "--cached",
            "--others",
            "--exclude-standard",
            "-z",
        ])
        .current_dir(root())
        .output()
        .expect("git runs");
    assert!(out.status.success(), "git ls-files failed");
    out.stdout
        .split(|&b| b == 0)
        .filter(|p| !p.is_empty())
        .map(|p| PathBuf::from(String::from_utf8_lossy(p).into_owned()))
        .filter(|p| root().join(p).is_file() && !p.starts_with("vendor/naga"))
        .collect()
}

fn text_of(path: &Path) -> Option<String> {
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
    let text_ext = [
        "rs", "md", "toml", "glsl", "frag", "vert", "comp", "snap", "json", "txt", "yml", "sh",
    ];
    let is_script = path.starts_with(".ci") || path.starts_with(".cargo");
    if !text_ext.contains(&ext) && !is_script {
        return None;
    }
    std::fs::read_to_string(root().join(path)).ok()
}

/// Paths written `../…` in `text`, as far as they run over path characters.
fn parent_relative_paths(text: &str) -> Vec<&str> {
    let is_path = |c: char| c.is_ascii_alphanumeric() || "._-/".contains(c);
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(i) = rest.find("../") {
        let before_ok = i == 0 || !is_path(rest[..i].chars().next_back().unwrap());
        let end = rest[i..]
            .find(|c: char| !is_path(c))
            .map_or(rest.len(), |e| i + e);
        if before_ok {
            out.push(&rest[i..end]);
        }
        rest = &rest[end..];
    }
    out
}

/// Lexically joins `rel` onto `dir`; `None` if it climbs above the start.
fn resolve_inside(dir: &Path, rel: &str) -> Option<PathBuf> {
    let mut parts: Vec<String> = dir
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    for part in rel.split('/') {
        match part {
            "" | "." => {}
            ".." => {
                parts.pop()?;
            }
            p => parts.push(p.to_string()),
        }
    }
    Some(parts.iter().collect())
}

/// The folder of the crate `path` belongs to (the nearest one above it with a Cargo.toml).
fn crate_of(path: &Path) -> PathBuf {
    let mut dir = path.parent();
    while let Some(d) = dir {
        if root().join(d).join("Cargo.toml").is_file() {
            return d.to_path_buf();
        }
        dir = d.parent();
    }
    PathBuf::new()
}

#[test]
fn no_file_refers_to_a_path_outside_the_repository() {
    let this = Path::new("xtask/tests/tidy.rs");
    let mut problems = Vec::new();
    for path in repository_files() {
        if path == this {
            continue;
        }
        let Some(text) = text_of(&path) else { continue };
        let dir = path.parent().unwrap_or(Path::new(""));
        for (n, line) in text.lines().enumerate() {
            let at = format!("{}:{}", path.display(), n + 1);
            // The workplace's folders beside the repository.
            for outside in ["shared/spec", "shared/notes", "shared/hooks", "/work/"] {
                if line.contains(outside) {
                    problems.push(format!(
                        "{at}: refers to `{outside}`, outside the repository"
                    ));
                }
            }
            for rel in parent_relative_paths(line) {
                // Relative to the file, or (for `CARGO_MANIFEST_DIR/../..`) to its crate.
                let from_file = resolve_inside(dir, rel);
                let from_crate = resolve_inside(&crate_of(&path), rel);
                if from_file.is_none() && from_crate.is_none() {
                    problems.push(format!("{at}: `{rel}` leaves the repository"));
                }
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn the_path_checks_catch_what_they_are_for() {
    assert_eq!(
        parent_relative_paths("see `../shared/spec/x.md` and ../../shaders/"),
        ["../shared/spec/x.md", "../../shaders/"]
    );
    assert_eq!(resolve_inside(Path::new("docs"), "../../x"), None);
    assert_eq!(
        resolve_inside(Path::new("docs"), "../shared/spec/x.md"),
        Some(PathBuf::from("shared/spec/x.md"))
    );
    assert_eq!(resolve_inside(Path::new(""), "../shared/spec/x.md"), None);
    assert_eq!(
        crate_of(Path::new("crates/luz-scene/tests/scenes.rs")),
        PathBuf::from("crates/luz-scene")
    );
    assert_eq!(
        resolve_inside(Path::new("crates/luz-shader/src"), "../../../shaders/"),
        Some(PathBuf::from("shaders"))
    );
}

/// A light kind is described once: its define and its GPU layout are luz-model's. Other
/// crates' sources may not spell a kind's count define or build a kind's GPU struct by hand.
#[test]
fn light_kinds_are_described_in_the_table_only() {
    let defines = luz_scene::LightKind::ALL.map(|k| k.info().define);
    let mut problems = Vec::new();
    for path in repository_files() {
        let p = path.to_string_lossy();
        let is_source = p.ends_with(".rs")
            && !p.starts_with("crates/luz-model/")
            && !p.contains("/tests/")
            && !p.contains("/benches/")
            && !p.contains("/examples/")
            && path != Path::new("xtask/tests/tidy.rs");
        if !is_source {
            continue;
        }
        let Some(text) = text_of(&path) else { continue };
        let code: String = text
            .lines()
            .take_while(|l| !l.starts_with("#[cfg(test)]"))
            .filter(|l| !l.trim_start().starts_with("//"))
            .collect::<Vec<_>>()
            .join("\n");
        for d in defines {
            if code.contains(d) {
                problems.push(format!("{p} spells {d}: read it from luz_model::KINDS"));
            }
        }
        for hand in ["_pad0", "#[repr(C)]"] {
            if code.contains(hand) {
                problems.push(format!(
                    "{p} lays out GPU data by hand ({hand}): derive it with encase"
                ));
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

fn copy_tree(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_tree(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), &target).unwrap();
        }
    }
}

fn files_under(dir: &Path, prefix: &Path, out: &mut BTreeSet<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let entry = entry.unwrap();
        let rel = prefix.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            files_under(&entry.path(), &rel, out);
        } else {
            out.insert(rel);
        }
    }
}

/// `vendor/naga` is the published naga (`vendor/naga.sha256`: the SHA-256 of each of its
/// files, as crates.io ships them) with `vendor/naga.patch` applied, and nothing else: taking
/// the patch back out of a copy (`git apply -R`, which fails if the patch is not applied) must
/// give every published file byte for byte and no other file.
#[test]
fn the_vendored_naga_is_the_published_one_and_its_patch() {
    let vendor = root().join("vendor");
    let copy = tempfile::tempdir().unwrap();
    let naga = copy.path().join("naga");
    copy_tree(&vendor.join("naga"), &naga);

    let out = Command::new("git")
        .args(["apply", "-R", "--whitespace=nowarn"])
        .arg(vendor.join("naga.patch"))
        .current_dir(&naga)
        .output()
        .expect("git runs");
    assert!(
        out.status.success(),
        "vendor/naga.patch does not come back out of vendor/naga (is it applied as it is written?): {}",
        String::from_utf8_lossy(&out.stderr)
    );

    let manifest = std::fs::read_to_string(vendor.join("naga.sha256")).unwrap();
    let listed: BTreeSet<PathBuf> = manifest
        .lines()
        .map(|l| PathBuf::from(l.split_once("  ").expect("`sha256  path` lines").1))
        .collect();
    let mut present = BTreeSet::new();
    files_under(&naga, Path::new(""), &mut present);
    assert_eq!(
        present.symmetric_difference(&listed).collect::<Vec<_>>(),
        Vec::<&PathBuf>::new(),
        "vendor/naga has files the published crate has not, or lacks some of its files"
    );

    let out = Command::new("sha256sum")
        .args(["--check", "--strict", "--quiet"])
        .arg(vendor.join("naga.sha256"))
        .current_dir(&naga)
        .output()
        .expect("sha256sum (coreutils) runs");
    assert!(
        out.status.success(),
        "vendor/naga differs from the published naga by more than vendor/naga.patch:\n{}",
        String::from_utf8_lossy(&out.stdout)
    );
}
