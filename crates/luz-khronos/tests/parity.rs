//! The libraries in process against glslangValidator and spirv-val on the same sources: the
//! same verdict, the same log and the same SPIR-V, for every rule set luz uses.

use std::io::Write;
use std::path::Path;
use std::process::{Command, Stdio};

use luz_khronos::{Answer, Room, Rules};

const STACK: Room = Room {
    stack_bytes: 64 << 20,
    timeout: std::time::Duration::from_secs(60),
};

/// `program args` with `input` on stdin: success, and stdout then stderr.
fn run(program: &str, args: &[&str], input: &[u8]) -> (bool, String) {
    let mut child = Command::new(program)
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("{program} (`.ci/run` installs it): {e}"));
    child.stdin.take().unwrap().write_all(input).unwrap();
    let out = child.wait_with_output().unwrap();
    let mut text = String::from_utf8_lossy(&out.stdout).into_owned();
    text.push_str(&String::from_utf8_lossy(&out.stderr));
    (out.status.success(), text)
}

/// glslangValidator's answer: `ARGS --stdin -S STAGE`, with `-o` under Vulkan rules.
fn binary(stage: &str, rules: Rules, source: &str) -> Answer {
    let scratch = tempfile::tempdir().unwrap();
    let spv = scratch.path().join("out.spv");
    let mut args = rules.args();
    args.extend(["--stdin", "-S", stage]);
    let spv_arg = spv.to_str().unwrap().to_string();
    if rules.vulkan.is_some() {
        args.extend(["-o", spv_arg.as_str()]);
    }
    let (ok, log) = run("glslangValidator", &args, source.as_bytes());
    Answer {
        ok,
        log,
        spirv: std::fs::read(&spv).unwrap_or_default(),
    }
}

fn sources() -> Vec<(String, String, String)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/sources");
    let mut out: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .map(|p| {
            let stage = p.extension().unwrap().to_str().unwrap().to_string();
            let name = p.file_name().unwrap().to_str().unwrap().to_string();
            (name, stage, std::fs::read_to_string(&p).unwrap())
        })
        .collect();
    out.sort();
    assert!(out.len() >= 9, "the sources: {out:?}");
    out
}

#[test]
fn the_libraries_are_linked_in() {
    // CI installs glslang-dev: a build that fell back to the binaries fails here.
    let versions = luz_khronos::linked().expect("linked");
    assert!(
        versions.glslang.starts_with(char::is_numeric),
        "{versions:?}"
    );
    assert!(
        versions.spirv_tools.starts_with("SPIRV-Tools v"),
        "{versions:?}"
    );
}

#[test]
fn glslang_in_process_answers_as_glslang_validator_does() {
    let rule_sets = [
        Rules::vulkan("vulkan1.1"),
        Rules::vulkan("vulkan1.2"),
        Rules::own_version(),
        Rules {
            vulkan: Some("vulkan1.1"),
            relaxed: true,
            auto_map: true,
        },
    ];
    let mut failures = 0;
    let mut successes = 0;
    for (name, stage, source) in sources() {
        for rules in rule_sets {
            let ours = luz_khronos::glslang(&stage, rules, &source, STACK).unwrap();
            let theirs = binary(&stage, rules, &source);
            assert_eq!(ours, theirs, "{name} under {:?}", rules.args());
            if ours.ok {
                successes += 1
            } else {
                failures += 1
            }
        }
    }
    // The sources exercise both verdicts, and SPIR-V was compared where there is some.
    assert!(
        failures >= 8 && successes >= 8,
        "{failures} failures, {successes} successes"
    );
}

#[test]
fn spirv_val_in_process_answers_as_spirv_val_does() {
    let mut rejected = 0;
    for (name, stage, source) in sources() {
        let compiled =
            luz_khronos::glslang(&stage, Rules::vulkan("vulkan1.2"), &source, STACK).unwrap();
        if !compiled.ok {
            continue;
        }
        // The module as glslang made it, and with its result-id bound cut to 1, which no
        // module with an instruction result passes.
        let mut broken = compiled.spirv.clone();
        broken[12..16].copy_from_slice(&1u32.to_le_bytes());
        for (env, bytes) in [
            ("vulkan1.2", &compiled.spirv),
            ("vulkan1.0", &compiled.spirv),
            ("vulkan1.2", &broken),
        ] {
            let ours = luz_khronos::spirv_val(env, bytes, STACK).unwrap();
            let (ok, log) = run("spirv-val", &["--target-env", env, "-"], bytes);
            assert_eq!(
                (ours.ok, ours.log.as_str()),
                (ok, log.as_str()),
                "{name} for {env}"
            );
            rejected += usize::from(!ok);
        }
    }
    assert!(rejected >= 5, "{rejected}");
}

#[test]
fn what_the_tools_do_not_know_is_said_not_guessed() {
    let e = luz_khronos::glslang("frog", Rules::own_version(), "", STACK).unwrap_err();
    assert!(e.0.contains("frog"), "{e}");
    let e = luz_khronos::spirv_val("vulkan9.9", &[0; 20], STACK).unwrap_err();
    assert!(e.0.contains("vulkan9.9"), "{e}");
    let short = luz_khronos::spirv_val("vulkan1.1", &[3, 2, 0x23, 7, 1], STACK).unwrap();
    assert!(
        !short.ok && short.log.contains("multiple of 4"),
        "{short:?}"
    );
}
