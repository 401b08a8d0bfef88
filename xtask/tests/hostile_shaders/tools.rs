//! The Khronos tools beside naga: glslangValidator's and spirv-val's verdict on what naga
//! rejects, with tools that fail or are missing, and what the summary says of them.

use super::{HEAD, diagnose, diagnose_with_path, folder};
use crate::common::xtask;

/// A folder holding the real glslangValidator (a symbolic link) and, when given, a fake
/// spirv-val: the shell script `spirv_val`.
fn tools_folder(spirv_val: Option<&str>) -> tempfile::TempDir {
    use std::os::unix::fs::PermissionsExt;
    let bin = tempfile::tempdir().unwrap();
    let path = std::env::var_os("PATH").unwrap();
    let glslang = std::env::split_paths(&path)
        .map(|d| d.join("glslangValidator"))
        .find(|p| p.is_file())
        .expect("glslangValidator on PATH (`.ci/run` installs glslang-tools)");
    std::os::unix::fs::symlink(glslang, bin.path().join("glslangValidator")).unwrap();
    if let Some(script) = spirv_val {
        let fake = bin.path().join("spirv-val");
        // The run's PATH is this folder alone: the script finds its own tools.
        std::fs::write(&fake, format!("#!/bin/sh\nPATH=/usr/bin:/bin\n{script}\n")).unwrap();
        std::fs::set_permissions(&fake, std::fs::Permissions::from_mode(0o755)).unwrap();
    }
    bin
}

/// A shader naga cannot carry by either way in: its GLSL front end refuses the buffer reference,
/// its SPIR-V front end glslang's physical storage buffers. glslang takes it, and spirv-val
/// takes the SPIR-V glslang compiles it to.
const NAGA_CANNOT_CARRY: &str = "#version 450\n#extension GL_EXT_buffer_reference : require\nlayout(location = 0) out vec4 fragColor;\nlayout(buffer_reference, std430) buffer Data { vec4 v; };\nlayout(push_constant) uniform Push { Data data; } push;\nvoid main() {\n    fragColor = push.data.v;\n}\n";

#[test]
fn a_shader_naga_s_glsl_front_end_refuses_goes_through_glslang_s_spirv() {
    // naga's preprocessor refuses the `lf` suffix; through glslang's SPIR-V, naga reads it.
    let text = format!(
        "{HEAD}void main() {{\n    double d = 1.0lf;\n    fragColor = vec4(float(d));\n}}\n"
    );
    let (code, places, d) = diagnose("s.frag", &text, &["--external", "require"]);
    // Valid for SPIR-V; WGSL and GLSL ES have no f64.
    assert_eq!(code, Some(0), "{d:?}");
    assert!(
        places.iter().all(|p| p.0 == "target-unsupported") && places.len() == 2,
        "{d:?}"
    );
    // With no glslangValidator to carry it, naga's rejection stands.
    let (code, _, _) = diagnose("s.frag", &text, &["--external", "off"]);
    assert_eq!(code, Some(1));
}

#[test]
fn glslang_says_whether_it_agrees_with_a_naga_rejection() {
    let text = NAGA_CANNOT_CARRY;
    let spirv = ["--targets", "spirv"];
    let (code, places, d) = diagnose(
        "s.frag",
        text,
        &[&["--external", "require"][..], &spirv].concat(),
    );
    // Valid, not transpiled: warnings at what naga refused, that name the part of naga.
    assert!(!places.is_empty(), "{d:?}");
    assert_eq!(code, Some(0), "{d:?}");
    assert!(places.iter().all(|p| p.0 == "not-transpiled"), "{d:?}");
    assert!(
        d[0]["message"]
            .as_str()
            .unwrap()
            .starts_with("valid, not transpiled to SPIR-V: naga's SPIR-V front end cannot read"),
        "{d:?}"
    );
    for d in &d {
        assert_eq!(d["severity"], "warning", "{d:?}");
        assert!(
            d["message"]
                .as_str()
                .unwrap()
                .contains("naga's GLSL front end cannot read it: "),
            "{d:?}"
        );
        assert_eq!(
            d["notes"][0],
            "naga rejects; glslang accepts and spirv-val --target-env vulkan1.1 accepts \
             its SPIR-V: this may be a limitation of naga rather than an error in the shader",
            "{d:?}"
        );
    }
    // A project that needs every target written makes it an error.
    let (code, places, d) = diagnose(
        "s.frag",
        text,
        &[
            &["--external", "require", "--deny-not-transpiled"][..],
            &spirv,
        ]
        .concat(),
    );
    assert_eq!(code, Some(1), "{d:?}");
    assert!(places.iter().all(|p| p.0 == "not-transpiled"), "{d:?}");
    assert!(d.iter().all(|d| d["severity"] == "error"), "{d:?}");
    // spirv-val is given glslang's SPIR-V (the fake prints its magic number) and its
    // rejection is quoted: then the shader is invalid.
    let bin = tools_folder(Some(
        "printf 'error: magic %s\\n' \"$(head -c 4 | od -An -tx1 | tr -d ' ')\"; exit 1",
    ));
    let path = bin.path().to_str().unwrap();
    let (code, _, d) = diagnose_with_path(
        "s.frag",
        text,
        &[&["--external", "require"][..], &spirv].concat(),
        Some(path),
    );
    assert_eq!(code, Some(1), "{d:?}");
    assert_eq!(
        d[0]["notes"][0],
        "naga rejects; glslang accepts, but spirv-val --target-env vulkan1.1 rejects \
         glslang's SPIR-V: error: magic 03022307",
        "{d:?}"
    );
    // A spirv-val that crashes gives no verdict: a failure of the tool, exit 2.
    let bin = tools_folder(Some("kill -SEGV $$"));
    let (code, places, d) = diagnose_with_path(
        "s.frag",
        text,
        &[&["--external", "require"][..], &spirv].concat(),
        Some(bin.path().to_str().unwrap()),
    );
    assert_eq!(code, Some(2), "{d:?}");
    assert!(places.iter().any(|p| p.0 == "tool"), "{d:?}");
    assert!(
        !d.iter()
            .any(|d| d["notes"].to_string().contains("naga rejects")),
        "{d:?}"
    );
    // `auto` without spirv-val on PATH: glslang's verdict alone, saying so; it accepts.
    let bin = tools_folder(None);
    let (code, _, d) = diagnose_with_path(
        "s.frag",
        text,
        &[&["--external", "auto"][..], &spirv].concat(),
        Some(bin.path().to_str().unwrap()),
    );
    assert_eq!(code, Some(0), "{d:?}");
    assert!(
        d[0]["notes"][0].as_str().unwrap().starts_with(
            "naga rejects; glslang accepts (spirv-val, not on PATH, was not run on its SPIR-V)"
        ),
        "{d:?}"
    );
    // `off`: neither is asked, and naga's rejection stands as an error, saying so.
    let (code, _, d) = diagnose(
        "s.frag",
        text,
        &[&["--external", "off"][..], &spirv].concat(),
    );
    assert_eq!(code, Some(1), "{d:?}");
    assert!(
        d[0]["notes"][0]
            .as_str()
            .unwrap()
            .starts_with("naga's verdict alone: no Khronos tool gave a second opinion"),
        "{d:?}"
    );
    let text = format!("{HEAD}void main() {{ fragColor = vec4(nope); }}\n");
    let (_, _, d) = diagnose("s.frag", &text, &["--external", "require"]);
    assert!(
        d[0]["notes"].to_string().contains("glslang rejects it too"),
        "{d:?}"
    );
}

/// When naga rejects a permutation the Khronos tools are still asked about it (the diagnostic's
/// note gives their verdict): the summary says so, beside what they checked of what naga accepted.
#[test]
fn the_summary_says_the_khronos_tools_were_asked_about_what_naga_rejected() {
    let dir = folder(&[("s.frag", NAGA_CANNOT_CARRY.as_bytes())]);
    let out = xtask(&[
        "validate",
        "--shaders",
        dir.path().to_str().unwrap(),
        "--external",
        "require",
        "--targets",
        "spirv",
    ]);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("all valid, 1 valid but not transpiled (1 to SPIR-V):")
            && text.contains("on the 1 naga accepted, and asked about the 1 it rejected"),
        "{text}"
    );
}

/// glslang 12 segfaults on an atomic whose first operand is an expression
/// (`tests/fixtures/tools/glslang-crash`). Linked in, it runs in a worker process: the crash
/// is a `tool` error of that file, exit 2, and the other file keeps its result; as a binary,
/// the same. The variable that marks a worker, left in the environment, makes no worker.
#[test]
fn a_crash_of_glslang_is_a_tool_error_of_its_file_in_either_form() {
    let dir = crate::common::root().join("tests/fixtures/tools/glslang-crash");
    for form in ["library", "binaries"] {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_xtask"))
            .args(["validate", "--shaders", dir.to_str().unwrap()])
            .args(["--external", "require", "--format", "json"])
            .current_dir(crate::common::root())
            .env("LUZ_KHRONOS", form)
            .env("LUZ_KHRONOS_WORKER", "1")
            .env_remove("CI")
            .output()
            .expect("xtask runs");
        let lines = crate::common::json_lines(&out);
        assert_eq!(out.status.code(), Some(2), "{form}: {lines:?}");
        let tools: Vec<_> = super::diagnostics(&lines)
            .into_iter()
            .filter(|d| d["code"] == "tool")
            .collect();
        assert_eq!(tools.len(), 1, "{form}: {lines:?}");
        assert_eq!(tools[0]["shader"], "particles/bin_count.comp", "{form}");
        let message = tools[0]["message"].as_str().unwrap();
        assert!(message.contains("killed by signal 11"), "{form}: {message}");
        assert!(
            lines.iter().any(|v| v["kind"] == "permutation"
                && v["shader"] == "particles/integrate.comp"
                && v["valid"] == true),
            "{form}: {lines:?}"
        );
    }
}

/// `LUZ_KHRONOS` chooses the form: `library`, `binaries`, or empty (as unset); another value,
/// or one that is not UTF-8, is refused with exit 2 and says what to write.
#[test]
fn luz_khronos_is_library_binaries_or_empty() {
    use std::os::unix::ffi::OsStrExt;
    let dir = folder(&[]);
    let run = |value: &std::ffi::OsStr| {
        std::process::Command::new(env!("CARGO_BIN_EXE_xtask"))
            .args(["validate", "--shaders", dir.path().to_str().unwrap()])
            .args(["--external", "require"])
            .current_dir(crate::common::root())
            .env("LUZ_KHRONOS", value)
            .env_remove("CI")
            .output()
            .expect("xtask runs")
    };
    for good in ["library", "binaries", "", " ", " binaries "] {
        let out = run(good.as_ref());
        assert_eq!(out.status.code(), Some(0), "{good:?}: {out:?}");
    }
    for bad in [&b"frog"[..], b"\xff"] {
        let out = run(std::ffi::OsStr::from_bytes(bad));
        assert_eq!(out.status.code(), Some(2), "{bad:?}: {out:?}");
        let said = String::from_utf8_lossy(&out.stderr);
        assert!(said.contains("say `library`"), "{bad:?}: {said}");
    }
    // Refused in a run that calls no tool too (it passed as if unset).
    let out = run_validate(&dir, &["--external", "off"], &[("LUZ_KHRONOS", "frog")]);
    assert_eq!(out.status.code(), Some(2), "{out:?}");
    assert!(String::from_utf8_lossy(&out.stderr).contains("LUZ_KHRONOS=\"frog\""));
}

/// `validate --shaders DIR` with `args` and `env`, in the repository, CI unset.
fn run_validate(
    dir: &tempfile::TempDir,
    args: &[&str],
    env: &[(&str, &str)],
) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(["validate", "--shaders", dir.path().to_str().unwrap()])
        .args(args)
        .current_dir(crate::common::root())
        .envs(env.iter().copied())
        .env_remove("CI")
        .output()
        .expect("xtask runs")
}

#[test]
fn a_tool_time_out_is_a_whole_number_of_seconds_from_one() {
    let dir = folder(&[]);
    for good in ["1", " 30 ", "", "  "] {
        let out = run_validate(
            &dir,
            &["--external", "require"],
            &[("LUZ_TOOL_TIMEOUT_SECS", good)],
        );
        assert_eq!(out.status.code(), Some(0), "{good:?}: {out:?}");
    }
    // 0 stopped every tool before it answered; a word was taken as unset. Either mode.
    for bad in ["0", "soon", "-1", "1.5"] {
        for mode in ["require", "off"] {
            let env = [("LUZ_TOOL_TIMEOUT_SECS", bad)];
            let out = run_validate(&dir, &["--external", mode], &env);
            assert_eq!(out.status.code(), Some(2), "{bad:?} {mode}: {out:?}");
            let said = String::from_utf8_lossy(&out.stderr);
            assert!(said.contains("LUZ_TOOL_TIMEOUT_SECS"), "{bad:?}: {said}");
        }
    }
    // A run that lists, and `snapshot`, which compiles the shaders too (it took 0 as 60 s).
    let env = [("LUZ_TOOL_TIMEOUT_SECS", "0")];
    let out = run_validate(&dir, &["--list"], &env);
    assert_eq!(out.status.code(), Some(2), "--list: {out:?}");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(["snapshot", "--check"])
        .current_dir(crate::common::root())
        .envs(env)
        .env_remove("CI")
        .output()
        .expect("xtask runs");
    assert_eq!(out.status.code(), Some(2), "snapshot: {out:?}");
    assert!(String::from_utf8_lossy(&out.stderr).contains("LUZ_TOOL_TIMEOUT_SECS"));
}
