//! The cache of `validate`: a run of the same command on the same files takes the whole report
//! from it; one asked otherwise takes the Khronos tools' answers from it and reports the same;
//! an edited include, a new file, another environment is a new question; runs sharing the
//! cache agree; `--no-cache` keeps none.

use std::path::Path;
use std::process::{Command, Output};

use serde_json::Value;

use crate::common::{json_lines, root};

/// An OpenGL GLSL shader (glslangValidator is its front end, so its verdict is the tool's) and
/// the header it includes, which has the mistake when `broken`.
fn project(dir: &Path, broken: bool) {
    std::fs::write(
        dir.join("lit.frag"),
        "#version 330 core\n#include \"material.glsl\"\nout vec4 color;\nvoid main() { color = shade(vec3(0.2)); }\n",
    )
    .unwrap();
    let body = if broken {
        "uniform vec3 tint;\nvec4 shade(vec3 c) { return vec4(c * tint, undeclared_alpha); }\n"
    } else {
        "uniform vec3 tint;\nvec4 shade(vec3 c) { return vec4(c * tint, 1.0); }\n"
    };
    std::fs::write(dir.join("material.glsl"), body).unwrap();
}

/// A folder of its own with the [`project`] in `shaders` and an empty `cache` beside it.
fn fresh(broken: bool) -> (tempfile::TempDir, std::path::PathBuf, std::path::PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let (shaders, cache) = (dir.path().join("shaders"), dir.path().join("cache"));
    std::fs::create_dir(&shaders).unwrap();
    project(&shaders, broken);
    (dir, shaders, cache)
}

/// `validate --format json` of `shaders` with `LUZ_CACHE_DIR=cache` and `extra`.
fn run(shaders: &Path, cache: &Path, extra: &[&str]) -> Output {
    run_with_env(shaders, cache, extra, &[])
}

/// [`run`] with `env` set too.
fn run_with_env(shaders: &Path, cache: &Path, extra: &[&str], env: &[(&str, &str)]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(["validate", "--shaders"])
        .arg(shaders)
        .args(["--external", "require", "--format", "json"])
        .args(extra)
        .current_dir(root())
        .env_remove("CI")
        .env("LUZ_CACHE_DIR", cache)
        .envs(env.iter().copied())
        .output()
        .expect("xtask runs")
}

/// The exit code, the diagnostics, and the summary's `tool_cache` (hits, runs).
fn outcome(out: &Output) -> (Option<i32>, Vec<Value>, Value) {
    let lines = json_lines(out);
    let diagnostics = lines
        .iter()
        .filter(|l| l["kind"] == "diagnostic")
        .cloned()
        .collect();
    let summary = lines.last().expect("a summary line");
    (
        out.status.code(),
        diagnostics,
        summary["tool_cache"].clone(),
    )
}

#[test]
fn a_second_run_takes_the_tools_answers_from_the_cache_and_an_edited_include_is_asked_again() {
    let (_dir, shaders, cache) = fresh(true);
    let (code, first, counts) = outcome(&run(&shaders, &cache, &[]));
    assert_eq!(code, Some(1), "{first:?}");
    // glslang's error, on the header's line.
    let at = |d: &Vec<Value>| -> Vec<(String, String, u64)> {
        d.iter()
            .map(|d| {
                let file = d["file"].as_str().unwrap_or_default();
                let name = Path::new(file).file_name().unwrap_or_default();
                (
                    d["code"].to_string(),
                    name.to_string_lossy().into_owned(),
                    d["line"].as_u64().unwrap_or(0),
                )
            })
            .collect()
    };
    assert_eq!(
        at(&first),
        [(
            "\"opengl-glsl\"".to_string(),
            "material.glsl".to_string(),
            2
        )]
    );
    assert_eq!(counts["hits"], 0, "{counts}");
    assert!(counts["runs"].as_u64() > Some(0), "{counts}");

    // Unchanged: the whole report from the cache, as it was.
    let (code, again, counts) = outcome(&run(&shaders, &cache, &[]));
    assert_eq!((code, &again), (Some(1), &first));
    assert_eq!(counts["whole_report"], true, "{counts}");

    // Asked otherwise (the same targets, named): a new report, every tool answer from the
    // cache.
    let named = ["--targets", "spirv,wgsl,glsl"];
    let (code, asked, counts) = outcome(&run(&shaders, &cache, &named));
    assert_eq!((code, &asked), (Some(1), &first));
    assert_eq!(
        (&counts["runs"], &counts["whole_report"]),
        (&0.into(), &false.into()),
        "{counts}"
    );
    assert!(counts["hits"].as_u64() > Some(0), "{counts}");

    // The include fixed: a new question, a new verdict.
    project(&shaders, false);
    let (code, fixed, counts) = outcome(&run(&shaders, &cache, &[]));
    assert_eq!((code, fixed), (Some(0), vec![]));
    assert!(counts["runs"].as_u64() > Some(0), "{counts}");

    // Broken again: the first report, from the cache, as it was.
    project(&shaders, true);
    let (code, back, counts) = outcome(&run(&shaders, &cache, &[]));
    assert_eq!((code, &back), (Some(1), &first));
    assert_eq!(counts["whole_report"], true, "{counts}");
}

#[test]
fn a_run_that_only_reads_the_cache_leaves_it_and_one_that_writes_prunes_it_as_it_ends() {
    let (_dir, shaders, cache) = fresh(true);
    let bound = [("LUZ_CACHE_MAX_MB", "1")];
    let (code, first, _) = outcome(&run_with_env(&shaders, &cache, &[], &bound));
    assert_eq!(code, Some(1), "{first:?}");
    // Entries of other runs, long unused, past the bound: 48 of 64 KiB.
    let old: Vec<std::path::PathBuf> = (0..48u32)
        .map(|i| cache.join(format!("{i:02x}")).join(format!("{i:062x}")))
        .collect();
    let long_ago = std::time::UNIX_EPOCH + std::time::Duration::from_secs(86_400);
    for file in &old {
        std::fs::create_dir_all(file.parent().unwrap()).unwrap();
        std::fs::write(file, vec![0; 64 << 10]).unwrap();
        let f = std::fs::File::options().append(true).open(file).unwrap();
        f.set_modified(long_ago).unwrap();
    }
    // Nothing changed: the report from the cache, and the folder left as it was (walking a
    // large one cost the cached run its speed).
    let (code, again, counts) = outcome(&run_with_env(&shaders, &cache, &[], &bound));
    assert_eq!((code, &again), (Some(1), &first));
    assert_eq!(counts["whole_report"], true, "{counts}");
    assert!(
        old.iter().all(|f| f.exists()),
        "a run that wrote nothing pruned"
    );
    // The include fixed: this run writes, and prunes as it ends.
    project(&shaders, false);
    let (code, fixed, counts) = outcome(&run_with_env(&shaders, &cache, &[], &bound));
    assert_eq!(code, Some(0), "{fixed:?}");
    assert!(counts["runs"].as_u64() > Some(0), "{counts}");
    // Down to three quarters of the bound, the old entries going first.
    let kept: u64 = files(&cache)
        .iter()
        .map(|f| f.metadata().unwrap().len())
        .sum();
    assert!(kept <= 3 << 18, "{kept} bytes kept");
    assert!(old.iter().filter(|f| f.exists()).count() < 12);
    // What it wrote is kept: the same command again takes the report from the cache.
    let (code, _, counts) = outcome(&run_with_env(&shaders, &cache, &[], &bound));
    assert_eq!(code, Some(0));
    assert_eq!(counts["whole_report"], true, "{counts}");
}

#[test]
fn runs_sharing_a_cache_agree_with_a_run_without_one() {
    let (_dir, shaders, cache) = fresh(true);
    let uncached = run(&shaders, &cache, &["--no-cache"]);
    let (code, expected, counts) = outcome(&uncached);
    assert_eq!((code, counts), (Some(1), Value::Null));
    assert!(!cache.exists(), "--no-cache made {}", cache.display());
    // Four runs at once into one empty cache.
    let runs: Vec<_> = (0..4)
        .map(|_| {
            let (s, c) = (shaders.clone(), cache.clone());
            std::thread::spawn(move || run(&s, &c, &[]))
        })
        .collect();
    for r in runs {
        let (code, diagnostics, _) = outcome(&r.join().unwrap());
        assert_eq!((code, diagnostics), (Some(1), expected.clone()));
    }
    let (code, diagnostics, counts) = outcome(&run(&shaders, &cache, &[]));
    assert_eq!((code, diagnostics), (Some(1), expected));
    assert_eq!(counts["whole_report"], true, "{counts}");
}

#[test]
fn a_report_is_made_again_when_the_environment_or_a_file_beside_the_shaders_changes() {
    let (_dir, shaders, cache) = fresh(false);
    let whole = |out: &Output| outcome(out).2["whole_report"].clone();
    assert_eq!(whole(&run(&shaders, &cache, &[])), false);
    assert_eq!(whole(&run(&shaders, &cache, &[])), true);
    // A header nothing includes yet is a file of the set: another key.
    std::fs::write(shaders.join("unused.glsl"), "// later\n").unwrap();
    assert_eq!(whole(&run(&shaders, &cache, &[])), false);
    // So is another environment (a tool's time-out, here).
    let out = run_with_env(&shaders, &cache, &[], &[("LUZ_TOOL_TIMEOUT_SECS", "30")]);
    assert_eq!(whole(&out), false);
}

#[test]
fn a_cache_folder_that_cannot_be_made_is_said_and_the_run_goes_on_without_it() {
    let (dir, shaders, _) = fresh(true);
    let file = dir.path().join("a-file");
    std::fs::write(&file, "").unwrap();
    let out = run(&shaders, &file, &[]);
    let (code, diagnostics, counts) = outcome(&out);
    assert_eq!((code, diagnostics.len(), counts), (Some(1), 1, Value::Null));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("cannot be used") && stderr.contains("running without the cache"),
        "{stderr}"
    );
}

/// A folder of `tools` on PATH before the system's, each `(name, script)` made executable
/// unless `executable` is false; the PATH to run with.
fn tools_first(dir: &Path, tools: &[(&str, &str)], executable: bool) -> String {
    use std::os::unix::fs::PermissionsExt;
    let bin = dir.join("bin");
    std::fs::create_dir_all(&bin).unwrap();
    for (name, script) in tools {
        let file = bin.join(name);
        std::fs::write(&file, script).unwrap();
        let mode = if executable { 0o755 } else { 0o644 };
        std::fs::set_permissions(&file, std::fs::Permissions::from_mode(mode)).unwrap();
    }
    format!(
        "{}:{}",
        bin.display(),
        std::env::var("PATH").unwrap_or_default()
    )
}

/// Where `tool` is on this process's PATH.
fn system_tool(tool: &str) -> String {
    let out = Command::new("sh")
        .args(["-c", &format!("command -v {tool}")])
        .output()
        .unwrap();
    String::from_utf8_lossy(&out.stdout).trim().to_string()
}

#[test]
fn a_tool_that_cannot_be_started_is_a_tool_failure_and_is_not_kept() {
    // The shell that starts a tool exits 126 when the tool is not executable: that is no
    // verdict on the shader, and once the tool is fixed its answer is asked for.
    let (dir, shaders, cache) = fresh(true);
    let real = system_tool("glslangValidator");
    let script = format!("#!/bin/sh\nexec {real} \"$@\"\n");
    let path = tools_first(dir.path(), &[("glslangValidator", &script)], false);
    let env = [("PATH", path.as_str()), ("LUZ_KHRONOS", "binaries")];
    let (code, diagnostics, _) = outcome(&run_with_env(&shaders, &cache, &[], &env));
    assert_eq!(code, Some(2), "{diagnostics:?}");
    assert!(
        diagnostics.iter().any(|d| d["code"] == "tool"
            && d["message"]
                .as_str()
                .unwrap_or_default()
                .contains("could not be started")),
        "{diagnostics:?}"
    );
    tools_first(dir.path(), &[("glslangValidator", &script)], true);
    let (code, fixed, _) = outcome(&run_with_env(&shaders, &cache, &[], &env));
    let (_, uncached, _) = outcome(&run_with_env(&shaders, &cache, &["--no-cache"], &env));
    assert_eq!((code, &fixed), (Some(1), &uncached));
}

#[test]
fn a_tool_s_answers_are_asked_for_again_in_another_environment() {
    // A wrapper that picks the compiler by a variable of its own: the variable changes the
    // answer, so it is part of the question.
    let (dir, shaders, cache) = fresh(false);
    let real = system_tool("glslangValidator");
    std::fs::create_dir_all(dir.path().join("sdk-good")).unwrap();
    std::os::unix::fs::symlink(&real, dir.path().join("sdk-good/glslangValidator")).unwrap();
    let failing = "#!/bin/sh\necho \"ERROR: 0:1: '' : this SDK rejects everything\"\nexit 1\n";
    tools_first(
        &dir.path().join("sdk-bad"),
        &[("glslangValidator", failing)],
        true,
    );
    let wrapper = "#!/bin/sh\nexec \"$SDK/glslangValidator\" \"$@\"\n";
    let path = tools_first(dir.path(), &[("glslangValidator", wrapper)], true);
    let sdk = |name: &str| dir.path().join(name).display().to_string();
    let good = sdk("sdk-good");
    let bad = format!("{}/bin", sdk("sdk-bad"));
    let with = |sdk: &str| {
        let env = [
            ("PATH", path.as_str()),
            ("SDK", sdk),
            ("LUZ_KHRONOS", "binaries"),
        ];
        outcome(&run_with_env(&shaders, &cache, &[], &env)).0
    };
    assert_eq!(with(&good), Some(0));
    assert_eq!(with(&bad), Some(1));
    assert_eq!(with(&good), Some(0));
}

#[test]
fn a_report_in_sarif_is_made_again_when_a_repository_appears_above_the_current_folder() {
    // SARIF names files from the git repository that holds the current folder.
    let (dir, _, cache) = fresh(false);
    let work = dir.path().join("work");
    std::fs::create_dir_all(&work).unwrap();
    let sarif = |cwd: &Path| -> Value {
        let out = Command::new(env!("CARGO_BIN_EXE_xtask"))
            .args([
                "validate",
                "--shaders",
                "../shaders",
                "--external",
                "require",
            ])
            .args(["--format", "sarif"])
            .current_dir(cwd)
            .env_remove("CI")
            .env("LUZ_CACHE_DIR", &cache)
            .output()
            .unwrap();
        let log: Value = serde_json::from_slice(&out.stdout).unwrap();
        log["runs"][0]["originalUriBaseIds"]["SRCROOT"]["uri"].clone()
    };
    let before = sarif(&work);
    std::fs::create_dir(dir.path().join(".git")).unwrap();
    let after = sarif(&work);
    assert_ne!(before, after);
}

/// With no `LUZ_CACHE_DIR`, the cache is the project's (luz.toml's folder, else the current
/// one), never inside a `--shaders` folder: it was written as `DIR/target/luz-cache`, among the
/// shaders of every folder validated.
#[test]
fn the_default_cache_is_never_written_among_the_shaders() {
    let (_dir, shaders, _) = fresh(false);
    let out = Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(["validate", "--shaders"])
        .arg(&shaders)
        .args(["--external", "require", "--format", "json"])
        .current_dir(root())
        .env_remove("CI")
        .env_remove("LUZ_CACHE_DIR")
        .output()
        .expect("xtask runs");
    let summary = json_lines(&out).pop().unwrap();
    assert_eq!(out.status.code(), Some(0), "{summary}");
    // The tools' answers were kept or taken (in the repository's cache, not the folder's).
    let cache = &summary["tool_cache"];
    let used = cache["hits"].as_u64().unwrap() + cache["runs"].as_u64().unwrap();
    assert!(used > 0, "{summary}");
    assert!(
        !shaders.join("target").exists(),
        "the cache went into the shader folder"
    );
}

/// The files under `dir`.
fn files(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap().flatten() {
        let path = entry.path();
        if path.is_dir() {
            out.extend(files(&path));
        } else {
            out.push(path);
        }
    }
    out
}

#[test]
fn an_empty_cache_bound_is_as_unset_and_a_bad_one_is_said() {
    let (_dir, shaders, cache) = fresh(false);
    for (value, warned) in [("", false), ("  ", false), ("many", true)] {
        let out = run_with_env(&shaders, &cache, &[], &[("LUZ_CACHE_MAX_MB", value)]);
        assert_eq!(out.status.code(), Some(0), "{value:?}: {out:?}");
        let said = String::from_utf8_lossy(&out.stderr);
        assert_eq!(
            said.contains("LUZ_CACHE_MAX_MB"),
            warned,
            "{value:?}: {said}"
        );
    }
    // Under `--no-cache` the bound is not read, so not said (it was).
    let out = run_with_env(
        &shaders,
        &cache,
        &["--no-cache"],
        &[("LUZ_CACHE_MAX_MB", "many")],
    );
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    assert!(!String::from_utf8_lossy(&out.stderr).contains("LUZ_CACHE_MAX_MB"));
    // Not UTF-8: said too (it was used as unset, in silence).
    let out = Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(["validate", "--shaders"])
        .arg(&shaders)
        .args(["--external", "require"])
        .current_dir(root())
        .env_remove("CI")
        .env("LUZ_CACHE_DIR", &cache)
        .env(
            "LUZ_CACHE_MAX_MB",
            <std::ffi::OsStr as std::os::unix::ffi::OsStrExt>::from_bytes(b"\xff"),
        )
        .output()
        .expect("xtask runs");
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    assert!(String::from_utf8_lossy(&out.stderr).contains("LUZ_CACHE_MAX_MB"));
}

#[test]
fn a_blank_cache_folder_is_as_unset() {
    let (dir, shaders, _) = fresh(false);
    let target = dir.path().join("target");
    let blank = "  ";
    let out = Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(["validate", "--shaders"])
        .arg(&shaders)
        .args(["--external", "require"])
        .current_dir(dir.path())
        .env_remove("CI")
        .env("LUZ_CACHE_DIR", blank)
        .env("CARGO_TARGET_DIR", &target)
        .output()
        .expect("xtask runs");
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    // The cache went where it goes unset, not into a folder named by the blanks (it did).
    assert!(target.join("luz-cache").is_dir(), "{out:?}");
    assert!(!dir.path().join(blank).exists());
}
