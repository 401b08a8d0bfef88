//! Tidy: the invariants of ARCHITECTURE.md that a machine can check, run by `cargo test` (as
//! rust-analyzer's `tidy` tests do).
//!
//! - the crate dependency rules, from `cargo metadata` (normal dependencies, transitively);
//! - no file of the repository refers to a path outside it;
//! - the light kinds are described once: no crate but the table's (luz-model) names a kind's
//!   define or GPU size;
//! - `vendor/naga` is naga as published plus `vendor/naga.patch`, nothing more;
//! - every file of a `tests/` folder is compiled into a test binary (the crates list theirs,
//!   `autotests = false`).
//!
//! The checks of the repository's files skip `vendor/`: its code is not ours.
//!
//! That every diagnostic code is documented in `docs/validate.md` (and every documented code
//! exists) is checked by luz-shader's tests, next to the codes.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::process::Command;

use luz_test_support::root;
use serde_json::Value;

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
    "luz",
    "luz-model",
    "luz-io",
    "luz-scene",
    "luz-shader",
    "luz-reference",
    "luz-render",
    "luz-compare",
    "luz-tradeoff",
    "luz-probe",
    "luz-test-support",
    "luz-khronos",
    "xtask",
];

/// Crates that talk to a GPU (naga, the shader compiler, is apart: luz-shader may use it), and
/// crates that need a C++ compiler.
fn is_gpu(name: &str) -> bool {
    name == "wgpu" || name.starts_with("wgpu-") || name == "ash"
}
const CPP: &[&str] = &["nv-flip", "nv-flip-sys"];

/// The crates of ours that `luz`, the binary's crate, may depend on: all but itself, the
/// tests' helpers and xtask.
fn luz_dependencies() -> Vec<&'static str> {
    OURS.iter()
        .copied()
        .filter(|c| !["luz", "luz-test-support", "xtask"].contains(c))
        .collect()
}

#[test]
fn luz_without_default_features_needs_no_gpu_crate_and_no_cpp() {
    let tree = cargo_tree(&[
        "--package",
        "luz",
        "--no-default-features",
        "--edges",
        "normal",
        "--prefix",
        "none",
        "--format",
        "{p}",
        "--target",
        &host_triple(),
    ]);
    let names: BTreeSet<&str> = tree.lines().filter_map(|l| l.split(' ').next()).collect();
    assert!(names.contains("luz-shader"), "{tree}");
    let bad: Vec<&&str> = names
        .iter()
        .filter(|n| {
            is_gpu(n)
                || CPP.contains(n)
                || ["luz-render", "luz-compare", "luz-tradeoff", "luz-probe"].contains(n)
        })
        .collect();
    assert!(
        bad.is_empty(),
        "luz --no-default-features depends on {bad:?}"
    );
}

/// `cargo tree --locked ARGS` of the workspace: its output.
fn cargo_tree(args: &[&str]) -> String {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(cargo)
        .args(["tree", "--locked"])
        .args(args)
        .current_dir(root())
        .output()
        .expect("cargo tree runs");
    assert!(
        out.status.success(),
        "cargo tree: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Each package of a `cargo tree` (`args`), with the feature sets it is built with (one for
/// the target, one for build scripts and proc macros when they differ).
fn features_of(args: &[&str]) -> BTreeMap<String, BTreeSet<String>> {
    let tree = cargo_tree(&[args, &["--prefix", "none", "--format", "{p}|{f}"]].concat());
    let mut packages: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for line in tree.lines() {
        let Some((package, features)) = line.split_once('|') else {
            continue;
        };
        let features = features.trim_end_matches(" (*)").to_string();
        let name = package.split(" (").next().unwrap_or(package).to_string();
        packages.entry(name).or_default().insert(features);
    }
    packages
}

/// `cargo xtask ci` builds xtask, then the tests, whose dev-dependencies turn on features of
/// their own; a crate built with other features is built again, with all above it. xtask's
/// manifest turns those features on too: this holds it to the tests' build.
#[test]
fn the_xtask_build_and_the_test_build_give_each_dependency_the_same_features() {
    let xtask = features_of(&["--package", "xtask", "--edges", "normal,build"]);
    let tests = features_of(&["--workspace", "--edges", "normal,build,dev"]);
    let differ: Vec<String> = xtask
        .iter()
        .filter(|(name, sets)| tests.get(*name) != Some(sets))
        .map(|(name, sets)| format!("{name}: xtask {sets:?}, tests {:?}", tests.get(name)))
        .collect();
    assert!(
        differ.is_empty(),
        "turn these features on in xtask/Cargo.toml's [dependencies] too:\n{}",
        differ.join("\n")
    );
}

/// `cargo install --path crates/luz --no-default-features` builds, with no warning (clippy
/// sees the default features only).
#[test]
fn luz_without_default_features_builds_without_warnings() {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(cargo)
        .args([
            "check",
            "--package",
            "luz",
            "--no-default-features",
            "--message-format",
            "short",
        ])
        .current_dir(root())
        .output()
        .expect("cargo check runs");
    let said = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{said}");
    assert!(!said.contains("warning"), "{said}");
}

#[test]
fn crates_depend_only_on_what_the_architecture_allows() {
    let graph = normal_dependency_graph();
    let luz = luz_dependencies();
    let xtask = [&["luz"], &luz[..]].concat();
    for ours in OURS {
        assert!(graph.contains_key(*ours), "{ours} is not in the workspace");
    }
    // (crate, the crates of ours it may depend on, naga allowed, GPU crates allowed, C++ allowed)
    let rules: &[(&str, &[&str], bool, bool, bool)] = &[
        ("luz-model", &[], false, false, false),
        ("luz-io", &[], false, false, false),
        ("luz-scene", &["luz-model"], false, false, false),
        // C++ only when the system's glslang is there, else none: it is not needed to build.
        ("luz-khronos", &[], false, false, false),
        (
            "luz-shader",
            &["luz-model", "luz-io", "luz-khronos"],
            true,
            false,
            false,
        ),
        (
            "luz-reference",
            &["luz-model", "luz-scene"],
            false,
            false,
            false,
        ),
        (
            "luz-render",
            &[
                "luz-model",
                "luz-io",
                "luz-scene",
                "luz-shader",
                "luz-khronos",
            ],
            true,
            true,
            false,
        ),
        ("luz-compare", &["luz-io"], false, false, true),
        // Tests' helpers: only ever a dev-dependency, as no crate's list here names it.
        ("luz-test-support", &[], false, false, false),
        (
            "luz-tradeoff",
            &[
                "luz-model",
                "luz-io",
                "luz-scene",
                "luz-shader",
                "luz-khronos",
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
                "luz-khronos",
                "luz-reference",
                "luz-render",
            ],
            true,
            true,
            false,
        ),
        // With its default features; without them, see
        // `luz_without_default_features_needs_no_gpu_crate_and_no_cpp`.
        ("luz", &luz, true, true, true),
        ("xtask", &xtask, true, true, true),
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
            // luz-khronos' `#[repr(C)]` structs are the C++ side's, not GPU data.
            let ffi = p.starts_with("crates/luz-khronos/") && hand == "#[repr(C)]";
            if code.contains(hand) && !ffi {
                problems.push(format!(
                    "{p} lays out GPU data by hand ({hand}): derive it with encase"
                ));
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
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
    luz_test_support::copy_tree(&vendor.join("naga"), &naga);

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

/// A crate's modules (one a file: `a/b.rs` and `a/b/mod.rs` are `a::b`, `lib.rs` or `main.rs`
/// the root) and the code of each outside its tests (from the first `#[cfg(test)]` on). The
/// binaries beside a library (`main.rs`, `bin/`) are crates of their own, not its modules.
fn modules_of(src: &Path) -> BTreeMap<Vec<String>, String> {
    let mut out = BTreeMap::new();
    let library = src.join("lib.rs").exists();
    for path in rust_files(src) {
        let rel = path.strip_prefix(src).unwrap();
        if library && (rel == Path::new("main.rs") || rel.starts_with("bin")) {
            continue;
        }
        let mut parts: Vec<String> = rel
            .components()
            .map(|c| c.as_os_str().to_string_lossy().into_owned())
            .collect();
        let file = parts.pop().unwrap();
        let stem = file.trim_end_matches(".rs");
        if parts.is_empty() && matches!(stem, "lib" | "main") {
            // the root
        } else if stem != "mod" {
            parts.push(stem.to_string());
        }
        let text = std::fs::read_to_string(&path).unwrap();
        let code = text
            .split("\n#[cfg(test)]")
            .next()
            .unwrap_or_default()
            .lines()
            .map(|l| l.split("//").next().unwrap_or_default())
            .collect::<Vec<_>>()
            .join("\n");
        out.insert(parts, code);
    }
    out
}

/// The `.rs` files under `dir`, at any depth.
fn rust_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().and_then(|e| e.to_str()) == Some("rs") {
                out.push(path);
            }
        }
    }
    out
}

/// The paths a module's code names: each `crate::…`, `super::…` and `self::…` path of a `use`,
/// each `crate::…` and `super::…` path in code, and each `use` of a child module by its name,
/// as module paths from the root (the items at their ends included: the caller keeps the
/// longest prefix that is a module).
fn named_paths(module: &[String], code: &str, children: &BTreeSet<String>) -> Vec<Vec<String>> {
    let is_ident = |c: char| c.is_ascii_alphanumeric() || c == '_';
    // `use a::{b, c::d}` becomes `a::b` and `a::c::d`.
    fn flatten(prefix: &str, tree: &str, out: &mut Vec<String>) {
        let tree = tree.trim();
        match tree.find('{') {
            Some(open) if tree.ends_with('}') => {
                let head = format!("{prefix}{}", &tree[..open]);
                let inner = &tree[open + 1..tree.len() - 1];
                let (mut depth, mut start) = (0, 0);
                for (i, c) in inner.char_indices() {
                    match c {
                        '{' => depth += 1,
                        '}' => depth -= 1,
                        ',' if depth == 0 => {
                            flatten(&head, &inner[start..i], out);
                            start = i + 1;
                        }
                        _ => {}
                    }
                }
                flatten(&head, &inner[start..], out);
            }
            _ if !tree.is_empty() => out.push(format!("{prefix}{tree}")),
            _ => {}
        }
    }
    let mut paths = Vec::new();
    for statement in code.split(';') {
        let s = statement.trim();
        let s = s
            .strip_prefix("pub(crate) ")
            .or(s.strip_prefix("pub "))
            .unwrap_or(s);
        if let Some(tree) = s.strip_prefix("use ") {
            let tree: String = tree.split_whitespace().collect();
            flatten("", &tree, &mut paths);
        }
    }
    // Paths in code, outside `use` (a `super::super::…` path once, from its start).
    for start in ["crate::", "super::"] {
        for (i, _) in code.match_indices(start) {
            if i > 0 && code[..i].ends_with(|c: char| is_ident(c) || c == ':') {
                continue;
            }
            let rest = &code[i..];
            let end = rest
                .find(|c: char| !(is_ident(c) || c == ':'))
                .unwrap_or(rest.len());
            // `crate::{…}` and `super::*` are a `use`'s, flattened above.
            if !rest[..end].ends_with("::") {
                paths.push(rest[..end].to_string());
            }
        }
    }
    paths
        .into_iter()
        .filter_map(|p| {
            let mut parts: Vec<&str> = p.split("::").filter(|s| !s.is_empty()).collect();
            let mut from: Vec<String> = match parts.first().copied() {
                Some("crate") => {
                    parts.remove(0);
                    Vec::new()
                }
                Some("super") => {
                    let ups = parts.iter().take_while(|s| **s == "super").count();
                    parts.drain(..ups);
                    module[..module.len().saturating_sub(ups)].to_vec()
                }
                Some("self") => {
                    parts.remove(0);
                    module.to_vec()
                }
                Some(first) if children.contains(first) => {
                    let mut m = module.to_vec();
                    m.push(first.to_string());
                    parts.remove(0);
                    m
                }
                _ => return None,
            };
            from.extend(parts.iter().map(|s| s.to_string()));
            Some(from)
        })
        .collect()
}

/// The import graph of a crate's modules: an edge from each module to each other module whose
/// items it names (the longest prefix of a named path that is a module).
fn module_graph(src: &Path) -> BTreeMap<Vec<String>, BTreeSet<Vec<String>>> {
    let modules = modules_of(src);
    let mut graph = BTreeMap::new();
    for (module, code) in &modules {
        let children: BTreeSet<String> = modules
            .keys()
            .filter(|m| m.len() == module.len() + 1 && m.starts_with(module))
            .map(|m| m.last().unwrap().clone())
            .collect();
        let mut edges = BTreeSet::new();
        for path in named_paths(module, code, &children) {
            let target = (0..=path.len())
                .rev()
                .map(|n| path[..n].to_vec())
                .find(|prefix| modules.contains_key(prefix))
                .unwrap_or_default();
            if &target != module {
                edges.insert(target);
            }
        }
        graph.insert(module.clone(), edges);
    }
    graph
}

/// A cycle of the graph, as the modules along it, if there is one.
fn a_cycle(graph: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>) -> Option<Vec<String>> {
    fn visit(
        node: &Vec<String>,
        graph: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>,
        done: &mut BTreeSet<Vec<String>>,
        path: &mut Vec<Vec<String>>,
    ) -> Option<Vec<String>> {
        if let Some(at) = path.iter().position(|n| n == node) {
            let name = |m: &Vec<String>| {
                if m.is_empty() {
                    "crate".to_string()
                } else {
                    m.join("::")
                }
            };
            let mut cycle: Vec<String> = path[at..].iter().map(name).collect();
            cycle.push(name(node));
            return Some(cycle);
        }
        if done.contains(node) {
            return None;
        }
        path.push(node.clone());
        for next in graph.get(node).into_iter().flatten() {
            if let Some(cycle) = visit(next, graph, done, path) {
                return Some(cycle);
            }
        }
        path.pop();
        done.insert(node.clone());
        None
    }
    let mut done = BTreeSet::new();
    graph
        .keys()
        .find_map(|node| visit(node, graph, &mut done, &mut Vec::new()))
}

/// The crates whose modules are held to one direction of imports: all of the workspace's.
const LAYERED: &[&str] = &[
    "crates/luz",
    "crates/luz-compare",
    "crates/luz-io",
    "crates/luz-model",
    "crates/luz-probe",
    "crates/luz-reference",
    "crates/luz-render",
    "crates/luz-scene",
    "crates/luz-shader",
    "crates/luz-tradeoff",
    "xtask",
];

#[test]
fn no_module_imports_a_module_that_imports_it_back() {
    for krate in LAYERED {
        let graph = module_graph(&root().join(krate).join("src"));
        assert!(!graph.is_empty(), "{krate}: the modules were not found");
        if let Some(cycle) = a_cycle(&graph) {
            panic!(
                "{krate}: its modules import each other in a cycle: {}. Move what both need into a module below them (the layers are in the crate's lib.rs), and import it by its own path, not through a re-export",
                cycle.join(" -> ")
            );
        }
    }
}

#[test]
fn the_cycle_check_finds_a_cycle_through_a_group_a_parent_and_a_re_export() {
    let dir = tempfile::tempdir().unwrap();
    let src = dir.path();
    let write = |rel: &str, text: &str| {
        let path = src.join(rel);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, text).unwrap();
    };
    write("lib.rs", "pub mod a;\npub mod b;\n");
    write(
        "a/mod.rs",
        "pub mod inner;\npub use inner::I;\npub struct A;\n",
    );
    write(
        "a/inner.rs",
        "use crate::{b::B, x};\n// use crate::lib;\npub struct I;\n#[cfg(test)]\nmod tests { use super::super::*; }\n",
    );
    write("b.rs", "pub struct B;\nfn f() { let _ = crate::a::A; }\n");
    let graph = module_graph(src);
    let m = |s: &str| -> Vec<String> {
        s.split("::")
            .filter(|p| !p.is_empty())
            .map(String::from)
            .collect()
    };
    // The root declares its modules and names none of their items.
    assert_eq!(graph[&m("")], BTreeSet::new());
    // A re-export of a child's item is an edge to the child.
    assert_eq!(graph[&m("a")], BTreeSet::from([m("a::inner")]));
    // `crate::x` is no module: an item of the root. Comments and tests do not count.
    assert_eq!(graph[&m("a::inner")], BTreeSet::from([m("b"), m("")]));
    assert_eq!(graph[&m("b")], BTreeSet::from([m("a")]));
    assert_eq!(
        a_cycle(&graph).unwrap(),
        ["a", "a::inner", "b", "a"].map(String::from)
    );
    // Without the edge back, no cycle.
    write("b.rs", "pub struct B;\n");
    assert_eq!(a_cycle(&module_graph(src)), None);
    // A `super::` path in code is an edge (`super::super::` from the grandparent), and a
    // grouped `use` names its members, not the module it starts from.
    write(
        "a/inner.rs",
        "use crate::{b::B};\nfn f() { let _ = super::super::b::B; let _ = super::A; }\n",
    );
    let graph = module_graph(src);
    assert_eq!(graph[&m("a::inner")], BTreeSet::from([m("a"), m("b")]));
    assert_eq!(
        a_cycle(&graph).unwrap(),
        ["a", "a::inner", "a"].map(String::from)
    );
}

/// The most lines a source file may have outside its tests, and a function outside tests.
const MAX_FILE_LINES: usize = 800;
const MAX_FUNCTION_LINES: usize = 80;

/// Each file and function of `src` over the bounds, outside tests, as `path:line: what`. A
/// function whose lines just above it (its doc, attributes and comments) hold a comment
/// starting `// Long:` says why it is long, and is not listed.
fn oversized(src: &Path) -> Vec<String> {
    let mut out = Vec::new();
    for path in rust_files(src) {
        let text = std::fs::read_to_string(&path).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        let end = lines
            .iter()
            .position(|l| l.starts_with("#[cfg(test)]"))
            .unwrap_or(lines.len());
        let shown = path.strip_prefix(root()).unwrap_or(&path).display();
        if end > MAX_FILE_LINES {
            out.push(format!("{shown}: {end} lines (at most {MAX_FILE_LINES})"));
        }
        out.extend(long_functions(&lines[..end]).into_iter().map(|(at, n)| {
            format!(
                "{shown}:{}: a function of {n} lines (at most {MAX_FUNCTION_LINES})",
                at + 1
            )
        }));
    }
    out.sort();
    out
}

/// The functions of `lines` longer than [`MAX_FUNCTION_LINES`] without a `// Long:` comment
/// above them: (index of the `fn` line, lines from it to its closing brace).
fn long_functions(lines: &[&str]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        let line = lines[i];
        let code = line.trim_start();
        let indent = &line[..line.len() - code.len()];
        let is_fn = [
            "fn ",
            "pub fn ",
            "pub(crate) fn ",
            "pub(super) fn ",
            "const fn ",
            "pub const fn ",
        ]
        .iter()
        .any(|p| code.starts_with(p));
        if !is_fn || code.ends_with(';') {
            i += 1;
            continue;
        }
        let close = format!("{indent}}}");
        let end = (i..lines.len())
            .find(|&j| lines[j] == close)
            .unwrap_or(lines.len() - 1);
        let explained = lines[..i]
            .iter()
            .rev()
            .take_while(|l| {
                let l = l.trim_start();
                l.starts_with("//") || l.starts_with("#[")
            })
            .any(|l| l.trim_start().starts_with("// Long:"));
        if end + 1 - i > MAX_FUNCTION_LINES && !explained {
            out.push((i, end + 1 - i));
        }
        i = end + 1;
    }
    out
}

/// The code held to the size bounds: every crate of ours.
const SIZED: &[&str] = &[
    "crates/luz/src",
    "crates/luz-probe/src",
    "crates/luz-compare/src",
    "crates/luz-io/src",
    "crates/luz-model/src",
    "crates/luz-reference/src",
    "crates/luz-render/src",
    "crates/luz-scene/src",
    "crates/luz-shader/src",
    "crates/luz-test-support/src",
    "crates/luz-tradeoff/src",
    "xtask/src",
];

#[test]
fn no_file_or_function_is_longer_than_the_bounds_without_saying_why() {
    let found: Vec<String> = SIZED
        .iter()
        .flat_map(|s| oversized(&root().join(s)))
        .collect();
    assert!(
        found.is_empty(),
        "over the bounds (split them, or say why above a function with `// Long: …`):\n{}",
        found.join("\n")
    );
}

#[test]
fn the_size_check_counts_a_function_to_its_brace_and_reads_the_reason() {
    let body = |n: usize| vec!["    x();"; n];
    let mut lines = vec!["fn short() {", "}", "/// Doc.", "pub fn long() {"];
    lines.extend(body(MAX_FUNCTION_LINES));
    lines.push("}");
    let long_at = 3;
    assert_eq!(long_functions(&lines), [(long_at, MAX_FUNCTION_LINES + 2)]);
    let mut explained = vec!["// Long: a table.", "#[inline]", "fn table() {"];
    explained.extend(body(MAX_FUNCTION_LINES));
    explained.push("}");
    assert!(long_functions(&explained).is_empty());
    // A nested function is counted to its own brace, at its own indentation.
    let mut nested = vec!["impl A {", "    fn f() {"];
    nested.extend(body(MAX_FUNCTION_LINES - 2));
    nested.extend(["    }", "}"]);
    assert!(long_functions(&nested).is_empty());
}

/// `code` with its comments, strings and character literals blanked (same length).
fn code_only(text: &str) -> String {
    let b = text.as_bytes();
    let mut out = b.to_vec();
    let mut i = 0;
    while i < b.len() {
        match b[i] {
            b'/' if b.get(i + 1) == Some(&b'/') => {
                while i < b.len() && b[i] != b'\n' {
                    out[i] = b' ';
                    i += 1;
                }
            }
            b'r' if (i == 0 || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_'))
                && matches!(b.get(i + 1), Some(b'#' | b'"')) =>
            {
                // A raw string: to its `"` and as many `#` as it opened with.
                let hashes = b[i + 1..].iter().take_while(|&&c| c == b'#').count();
                if b.get(i + 1 + hashes) != Some(&b'"') {
                    i += 1;
                    continue;
                }
                let close = format!("\"{}", "#".repeat(hashes));
                let body = i + 2 + hashes;
                let end = text[body..].find(&close).map_or(b.len(), |k| body + k);
                for c in &mut out[body..end] {
                    if *c != b'\n' {
                        *c = b' ';
                    }
                }
                i = end + close.len();
            }
            b'"' => {
                i += 1;
                while i < b.len() && b[i] != b'"' {
                    if b[i] == b'\\' {
                        out[i] = b' ';
                        i += 1;
                    }
                    if i < b.len() && b[i] != b'\n' {
                        out[i] = b' ';
                    }
                    i += 1;
                }
                i += 1;
            }
            b'\'' if b.get(i + 2) == Some(&b'\'') => {
                out[i + 1] = b' ';
                i += 3;
            }
            _ => i += 1,
        }
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// The patterns of each `match` in `code` (a [`code_only`] text): the text of each arm before
/// its `=>`, per match.
fn match_patterns(code: &str) -> Vec<Vec<String>> {
    let b = code.as_bytes();
    let is_ident = |c: u8| c.is_ascii_alphanumeric() || c == b'_';
    let mut out = Vec::new();
    for (at, _) in code.match_indices("match") {
        let bounded =
            (at == 0 || !is_ident(b[at - 1])) && b.get(at + 5).is_some_and(|&c| !is_ident(c));
        if !bounded {
            continue;
        }
        // The block after the scrutinee: the first `{` outside brackets.
        let mut depth = 0i32;
        let Some(open) = (at + 5..b.len()).find(|&i| {
            match b[i] {
                b'(' | b'[' => depth += 1,
                b')' | b']' => depth -= 1,
                b'{' if depth == 0 => return true,
                _ => {}
            }
            false
        }) else {
            continue;
        };
        let (mut arms, mut pattern, mut in_pattern) = (Vec::new(), String::new(), true);
        let (mut depth, mut i) = (0i32, open + 1);
        while i < b.len() {
            let c = b[i];
            match c {
                b'(' | b'[' | b'{' => depth += 1,
                b')' | b']' | b'}' if depth == 0 => break,
                b')' | b']' | b'}' => {
                    depth -= 1;
                    if depth == 0 && c == b'}' && !in_pattern {
                        // A block body ends its arm (a comma may follow), unless the body
                        // goes on (`.method()`, `?`, `else`).
                        let rest = code[i + 1..].trim_start();
                        let goes_on = rest.starts_with('.')
                            || rest.starts_with('?')
                            || rest.starts_with("else");
                        if !goes_on {
                            in_pattern = true;
                            i = code.len() - rest.len() + usize::from(rest.starts_with(','));
                            continue;
                        }
                    }
                }
                b',' if depth == 0 && !in_pattern => in_pattern = true,
                b'=' if depth == 0 && in_pattern && b.get(i + 1) == Some(&b'>') => {
                    arms.push(std::mem::take(&mut pattern).trim().to_string());
                    in_pattern = false;
                    i += 2;
                    continue;
                }
                _ => {}
            }
            if in_pattern {
                pattern.push(c as char);
            }
            i += 1;
        }
        out.push(arms);
    }
    out
}

/// Why each wildcard over a light kind in `code` is one: a `match` whose patterns name a
/// `LightKind::` and has an arm `_` (or `_ if …`), or a `matches!` of a kind, which is a match
/// with a wildcard. (Picking the lights of one kind out of a list, `ViewLight::Point(p) =>
/// Some(p), _ => None`, is no dispatch over kinds and is not looked for.)
fn kind_wildcards(code: &str) -> Vec<String> {
    let names_kind = |p: &str| p.contains("LightKind::");
    let mut out = Vec::new();
    for arms in match_patterns(code) {
        let wildcard = arms.iter().any(|p| {
            p.trim_start_matches(|c: char| c == ',' || c.is_whitespace()) == "_"
                || p.trim_start_matches(|c: char| c == ',' || c.is_whitespace())
                    .starts_with("_ if")
        });
        if wildcard && arms.iter().any(|p| names_kind(p)) {
            out.push(format!("a match over a light kind has a `_` arm: {arms:?}"));
        } else if wildcard && dispatches_over_per_kind_enum(&arms) {
            out.push(format!(
                "a match over two kinds of a per-kind enum has a `_` arm: {arms:?}"
            ));
        }
    }
    for (at, _) in code.match_indices("matches!(") {
        let call = &code[at..code.len().min(at + 200)];
        if names_kind(call.split(')').next().unwrap_or_default())
            || names_kind(call.lines().next().unwrap_or_default())
        {
            out.push(format!(
                "`matches!` over a light kind: {}",
                call.lines().next().unwrap_or_default().trim()
            ));
        }
    }
    out
}

/// The enums with one variant per light kind, besides `LightKind` itself.
const PER_KIND_ENUMS: [&str; 4] = ["ViewLight", "Light", "LightInput", "BoundedKind"];

/// Whether `arms` name two variants or more of one per-kind enum: a dispatch over kinds, whose
/// `_` would take a new kind for another (picking one kind out, `ViewLight::Point(p) =>
/// Some(p), _ => None`, names one).
fn dispatches_over_per_kind_enum(arms: &[String]) -> bool {
    PER_KIND_ENUMS.iter().any(|name| {
        let mut variants: Vec<&str> = Vec::new();
        for arm in arms {
            let prefix = format!("{name}::");
            for (at, _) in arm.match_indices(&prefix) {
                let joined = arm[..at].ends_with(|c: char| c.is_alphanumeric() || c == '_');
                let rest = &arm[at + prefix.len()..];
                let end = rest
                    .find(|c: char| !(c.is_alphanumeric() || c == '_'))
                    .unwrap_or(rest.len());
                if !joined && end > 0 && !variants.contains(&&rest[..end]) {
                    variants.push(&rest[..end]);
                }
            }
        }
        variants.len() >= 2
    })
}

/// A new light kind is pointed out by the compiler at every `match` over kinds: none may have
/// a wildcard arm, which would treat the new kind as another without a word.
#[test]
fn no_match_over_light_kinds_has_a_wildcard_arm() {
    let mut problems = Vec::new();
    for path in repository_files() {
        let p = path.to_string_lossy();
        if !p.ends_with(".rs") || path == Path::new("xtask/tests/tidy.rs") {
            continue;
        }
        let Some(text) = text_of(&path) else { continue };
        problems.extend(
            kind_wildcards(&code_only(&text))
                .into_iter()
                .map(|why| format!("{p}: {why}")),
        );
    }
    assert!(
        problems.is_empty(),
        "name every kind (the compiler then points at each match when a kind is added):\n{}",
        problems.join("\n")
    );
}

#[test]
fn the_wildcard_check_tells_a_match_over_kinds_from_others() {
    let flagged = |code: &str| kind_wildcards(&code_only(code)).len();
    assert_eq!(
        flagged("match k { LightKind::Point => 1, _ => 2 }"),
        1,
        "a wildcard over kinds"
    );
    assert_eq!(
        flagged(
            "match k { LightKind::Point => { a() } LightKind::Spot | LightKind::Directional => 2 }"
        ),
        0
    );
    // A match over strings whose arms give kinds may have its wildcard.
    assert_eq!(
        flagged("match s { \"point\" => LightKind::Point, _ => { LightKind::Spot } }"),
        0
    );
    assert_eq!(flagged("if matches!(l.kind(), LightKind::Point) {}"), 1);
    // A dispatch over two kinds of a per-kind enum with a fallback, as a probe once had;
    // picking one kind out is not.
    assert_eq!(
        flagged(
            "match f { ViewLight::Point(p) => a(p), ViewLight::Directional(d) => b(d), _ => c() }"
        ),
        1
    );
    assert_eq!(
        flagged("match l { ViewLight::Point(p) => Some(p), _ => None }"),
        0
    );
    assert_eq!(
        flagged("match l { SceneLight::Point(p) => 1, SceneLight::Spot(s) => 2, _ => 3 }"),
        0,
        "not a per-kind enum of the list"
    );
    assert_eq!(
        flagged("match k { LightKind::Point => p, _ if x => q, }"),
        1
    );
    assert_eq!(
        flagged("match v { ViewLight::Point(p) => Some(p), _ => None }"),
        0
    );
    // Comments and strings (raw ones too) do not count.
    assert_eq!(
        flagged("// match k { LightKind::Point => 1, _ => 2 }\nlet s = \"_ =>\";"),
        0
    );
    assert_eq!(
        flagged("let s = r#\"\" match k { LightKind::Point => 1, _ => 2 }\"#;"),
        0
    );
}

/// The files of `tests/` folders that no test binary compiles: a file directly in a `tests/`
/// folder (`F.rs`, or `F/mod.rs`) is either the root of a test binary (one of `roots`, each
/// with its text) or declared `mod F;` by a root in the same folder. With `autotests = false`
/// cargo builds only the binaries a Cargo.toml lists, so a file that none declares would never
/// run.
fn uncompiled_test_files(roots: &[(PathBuf, String)], files: &[PathBuf]) -> Vec<PathBuf> {
    let module_of = |path: &Path| -> Option<(PathBuf, String)> {
        let parent = path.parent()?;
        let (folder, stem) = if path.file_name()? == "mod.rs" {
            (parent.parent()?, parent.file_name()?)
        } else if path.extension()? == "rs" {
            (parent, path.file_stem()?)
        } else {
            return None;
        };
        (folder.file_name()? == "tests")
            .then(|| (folder.to_path_buf(), stem.to_string_lossy().into_owned()))
    };
    files
        .iter()
        .filter(|path| {
            let Some((folder, stem)) = module_of(path) else {
                return false;
            };
            let declaration = format!("mod {stem};");
            let is_root = roots.iter().any(|(root, _)| root == *path);
            let declared = roots.iter().any(|(root, text)| {
                root.parent() == Some(folder.as_path())
                    && text.lines().any(|l| l.trim() == declaration)
            });
            !is_root && !declared
        })
        .cloned()
        .collect()
}

#[test]
fn every_file_of_a_tests_folder_is_compiled_into_a_test_binary() {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(cargo)
        .args(["metadata", "--format-version", "1", "--no-deps"])
        .current_dir(root())
        .output()
        .expect("cargo metadata runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let meta: Value = serde_json::from_slice(&out.stdout).expect("cargo metadata prints JSON");
    let root = root();
    let mut roots = Vec::new();
    for target in meta["packages"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|p| p["targets"].as_array().unwrap())
        .filter(|t| t["kind"].as_array().unwrap().iter().any(|k| k == "test"))
    {
        let path = Path::new(target["src_path"].as_str().unwrap());
        let path = path
            .canonicalize()
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let text = std::fs::read_to_string(&path).unwrap();
        let relative = path
            .strip_prefix(&root)
            .expect("a test target of the workspace");
        roots.push((relative.to_path_buf(), text));
    }
    assert!(!roots.is_empty(), "cargo metadata lists no test target");
    let uncompiled = uncompiled_test_files(&roots, &repository_files());
    assert!(
        uncompiled.is_empty(),
        "no test binary compiles these (declare each `mod NAME;` in its folder's tests/it.rs): {uncompiled:?}"
    );
}

#[test]
fn the_test_file_check_finds_a_file_no_binary_declares() {
    let roots = [(
        PathBuf::from("crates/a/tests/it.rs"),
        "//! Doc.\n\nmod common;\nmod kept;\n".to_string(),
    )];
    let files: Vec<PathBuf> = [
        "crates/a/tests/it.rs",
        "crates/a/tests/kept.rs",
        "crates/a/tests/common/mod.rs",
        "crates/a/tests/forgotten.rs",
        "crates/a/tests/lost/mod.rs",
        "crates/a/tests/snapshots/x.snap",
        "crates/a/tests/kept/helper.rs",
        "crates/b/tests/kept.rs",
        "crates/a/src/lib.rs",
    ]
    .iter()
    .map(PathBuf::from)
    .collect();
    assert_eq!(
        uncompiled_test_files(&roots, &files),
        [
            "crates/a/tests/forgotten.rs",
            "crates/a/tests/lost/mod.rs",
            "crates/b/tests/kept.rs"
        ]
        .map(PathBuf::from)
    );
}
