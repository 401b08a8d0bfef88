//! glslang's OpenGL and OpenGL ES rules (no `-V`) on many sources: linked in, a call each on
//! both cores; else glslangValidator, many sources in one process.
//!
//! Most of a glslangValidator run is its start-up (it builds the built-in symbols of a version
//! and stage first), so one process per source is most of what `validate --external` costs.
//! Given several files and neither `-V` nor `-l`, glslangValidator compiles and links each one
//! on its own and prints each one's log under the file's name. [`check_many`] splits that log
//! back into one answer per source, the answer [`check_one`] gives for it, kept in the
//! [tool cache](crate::tool::cache) under the same key. A batch that crashes, times out,
//! writes to its standard error, or prints what does not split into one log per file (in
//! order; each log a failure's, with an `ERROR` line, or warnings only; a failure among them
//! exactly when the exit status is one) is run again one source at a time.

use std::io;
use std::path::Path;
use std::process::Command;

use luz_khronos::Rules;

use crate::source::Stage;
use crate::tool::cache::{self, Answer};
use crate::tool::glslang::compile_to_spirv;
use crate::tool::khronos::Tool;
use crate::tool::process::{cache_key, run_uncached, run_uncached_apart, run_with_input};

/// glslang, with the rules of the source's `#version`, on one source of `stage`: its success
/// and output.
pub fn check_one(tool: &Tool, stage: Stage, source: &str) -> io::Result<(bool, String)> {
    match tool {
        // The source's own rules make no SPIR-V: the compile's success and log are the answer.
        Tool::Linked(_) => {
            let answer = compile_to_spirv(tool, Rules::own_version(), stage, source)?;
            Ok((answer.ok, answer.output))
        }
        Tool::Binary(path) => run_with_input(one(path, stage), source.as_bytes()),
    }
}

/// [`check_one`] of each source, in order: linked in, on both cores; else with as few
/// processes as the batch allows.
pub fn check_many(tool: &Tool, sources: &[(Stage, &str)]) -> Vec<io::Result<(bool, String)>> {
    let path = match tool {
        Tool::Linked(_) => {
            use rayon::prelude::*;
            return sources
                .par_iter()
                .map(|(stage, source)| check_one(tool, *stage, source))
                .collect();
        }
        Tool::Binary(path) => path,
    };
    let keys: Vec<Vec<Vec<u8>>> = sources
        .iter()
        .map(|(stage, source)| cache_key(&one(path, *stage), source.as_bytes()))
        .collect();
    let keys: Vec<Vec<&[u8]>> = keys
        .iter()
        .map(|k| k.iter().map(Vec::as_slice).collect())
        .collect();
    let answers = cache::through_many(&keys, |missing| {
        let wanted: Vec<(Stage, &str)> = missing.iter().map(|&i| sources[i]).collect();
        if wanted.len() > 1
            && let Some(answers) = batch(path, &wanted)
        {
            return answers.into_iter().map(Ok).collect();
        }
        wanted
            .iter()
            .map(|(stage, source)| {
                let (ok, output) = run_uncached(one(path, *stage), source.as_bytes())?;
                Ok(Answer {
                    ok,
                    output,
                    data: Vec::new(),
                })
            })
            .collect()
    });
    answers
        .into_iter()
        .map(|a| a.map(|a| (a.ok, a.output)))
        .collect()
}

/// The command of [`check_one`]: the source on standard input.
fn one(tool: &Path, stage: Stage) -> Command {
    let mut command = Command::new(tool);
    command.args(["--stdin", "-S", stage.extension()]);
    command
}

/// The header line glslangValidator prints before the log of a source it read from stdin.
const STDIN: &str = "stdin";

/// One glslangValidator process on every source (files in a scratch folder, named by index
/// and stage); `None` when it cannot be run or its log does not split (see the module).
fn batch(tool: &Path, sources: &[(Stage, &str)]) -> Option<Vec<Answer>> {
    let scratch = luz_io::Scratch::new("luz-glslang-many-", "unused").ok()?;
    let names: Vec<String> = sources
        .iter()
        .enumerate()
        .map(|(i, (stage, _))| format!("luz-{i}.{}", stage.extension()))
        .collect();
    for (name, (_, source)) in names.iter().zip(sources) {
        std::fs::write(scratch.path().join(name), source).ok()?;
    }
    let mut command = Command::new(tool);
    command.args(&names).current_dir(scratch.path());
    let (ok, output, errors) = run_uncached_apart(command, b"").ok()?;
    // glslangValidator writes every log to its standard output.
    if !errors.trim().is_empty() {
        return None;
    }
    let logs = split(&output, &names)?;
    // A log is a failure's (an `ERROR` line) or only warnings: anything else is not a log
    // this split can judge.
    if logs.iter().any(|log| {
        !log.lines().any(|l| l.starts_with("ERROR"))
            && log
                .lines()
                .any(|l| !l.trim().is_empty() && !l.starts_with("WARNING: "))
    }) {
        return None;
    }
    let answers: Vec<Answer> = logs
        .into_iter()
        .map(|log| Answer {
            ok: !log.lines().any(|l| l.starts_with("ERROR")),
            // Alone, glslangValidator prints a header only before a log.
            output: if log.trim().is_empty() {
                String::new()
            } else {
                format!("{STDIN}\n{log}")
            },
            data: Vec::new(),
        })
        .collect();
    // The exit status is a failure exactly when some source failed: else the split is wrong.
    (ok == answers.iter().all(|a| a.ok)).then_some(answers)
}

/// `output` cut at the lines that are exactly each name, in order: the log after each name.
fn split<'a>(output: &'a str, names: &[String]) -> Option<Vec<&'a str>> {
    let mut starts = Vec::with_capacity(names.len());
    let mut offset = 0;
    for line in output.split_inclusive('\n') {
        if starts.len() < names.len() && line.trim_end() == names[starts.len()] {
            starts.push((offset, offset + line.len()));
        }
        offset += line.len();
    }
    if starts.len() != names.len() || starts.first().is_some_and(|&(at, _)| at != 0) {
        return None;
    }
    Some(
        (0..starts.len())
            .map(|k| {
                let end = starts.get(k + 1).map_or(output.len(), |&(at, _)| at);
                &output[starts[k].1..end]
            })
            .collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tool::process::find_on_path;

    fn glslang() -> std::path::PathBuf {
        find_on_path("glslangValidator").expect(
            "glslangValidator on PATH (Debian package glslang-tools; `.ci/run` installs it)",
        )
    }

    fn binary(path: &Path) -> Tool {
        Tool::Binary(path.to_path_buf())
    }

    const GOOD: &str = "#version 320 es\nprecision highp float;\nlayout(location = 0) out vec4 c;\nvoid main() { c = vec4(1.0); }\n";
    const BAD: &str = "#version 320 es\nprecision highp float;\nlayout(location = 0) out vec4 c;\nvoid main() { c = vec4(x); }\n";
    const WARNS: &str = "#version 320 es\n#extension GL_LUZ_NONE : warn\nprecision highp float;\nlayout(location = 0) out vec4 c;\nvoid main() { c = vec4(1.0); }\n";
    const VERTEX: &str = "#version 300 es\nvoid main() { gl_Position = vec4(0.0); }\n";

    #[test]
    fn a_batch_answers_each_source_as_a_process_of_its_own_would() {
        let tool = glslang();
        let sources = [
            (Stage::Fragment, GOOD),
            (Stage::Fragment, BAD),
            (Stage::Fragment, WARNS),
            (Stage::Vertex, VERTEX),
            (Stage::Fragment, BAD),
        ];
        let batched = batch(&tool, &sources).expect("the batch splits");
        for ((stage, source), answer) in sources.iter().zip(&batched) {
            let (ok, output) = check_one(&binary(&tool), *stage, source).unwrap();
            assert_eq!(answer.ok, ok, "{source}");
            assert_eq!(answer.output.trim(), output.trim(), "{source}");
        }
        assert_eq!(
            batched.iter().map(|a| a.ok).collect::<Vec<_>>(),
            [true, false, true, true, false]
        );
        assert!(batched[1].output.contains("0:4:"), "{}", batched[1].output);
    }

    #[test]
    fn check_many_keeps_the_order_of_its_sources() {
        let tool = binary(&glslang());
        let answers = check_many(&tool, &[(Stage::Fragment, BAD), (Stage::Fragment, GOOD)]);
        assert!(!answers[0].as_ref().unwrap().0);
        assert!(answers[1].as_ref().unwrap().0);
    }

    #[test]
    fn the_linked_glslang_answers_as_the_binary_does() {
        let linked =
            crate::tool::khronos::glslang().expect("glslang linked in (CI installs glslang-dev)");
        assert!(matches!(linked, Tool::Linked(_)), "{linked}");
        let sources = [
            (Stage::Fragment, GOOD),
            (Stage::Fragment, BAD),
            (Stage::Fragment, WARNS),
            (Stage::Vertex, VERTEX),
        ];
        let ours: Vec<_> = check_many(linked, &sources)
            .into_iter()
            .map(Result::unwrap)
            .collect();
        let theirs: Vec<_> = sources
            .iter()
            .map(|(stage, source)| {
                run_uncached(one(&glslang(), *stage), source.as_bytes()).unwrap()
            })
            .collect();
        assert_eq!(ours, theirs);
        assert_eq!(
            ours.iter().map(|a| a.0).collect::<Vec<_>>(),
            [true, false, true, true]
        );
    }

    #[test]
    fn a_log_that_does_not_split_by_name_is_no_answer() {
        let names = ["luz-0.frag".to_string(), "luz-1.frag".to_string()];
        assert_eq!(
            split("luz-0.frag\nluz-1.frag\nERROR: 0:1: x\n", &names),
            Some(vec!["", "ERROR: 0:1: x\n"])
        );
        // A name missing, out of order, or output before the first name.
        assert_eq!(split("luz-0.frag\n", &names), None);
        assert_eq!(split("luz-1.frag\nluz-0.frag\n", &names), None);
        assert_eq!(split("oops\nluz-0.frag\nluz-1.frag\n", &names), None);
    }

    /// A fake glslangValidator: `script` run by /bin/sh, in a folder that lives as long as
    /// the returned guard.
    fn fake(script: &str) -> (tempfile::TempDir, std::path::PathBuf) {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let tool = dir.path().join("glslangValidator");
        std::fs::write(&tool, format!("#!/bin/sh\n{script}\n")).unwrap();
        std::fs::set_permissions(&tool, std::fs::Permissions::from_mode(0o755)).unwrap();
        (dir, tool)
    }

    #[test]
    fn a_log_in_words_glslang_does_not_write_or_on_standard_error_is_no_batch() {
        let real = glslang();
        let sources = [
            (Stage::Fragment, GOOD),
            (Stage::Fragment, BAD),
            (Stage::Fragment, BAD),
        ];
        // The real tool, the second file's `ERROR` lines written in lower case: its log, with
        // no `ERROR` line, must not pass for a success (the third fails as glslang says).
        let lowered = format!(
            "out=$({} \"$@\"); rc=$?; printf '%s\\n' \"$out\" | awk '/^luz-[0-9]+[.]frag$/ {{ cur = $0 }} cur == \"luz-1.frag\" {{ sub(/^ERROR/, \"error\") }} {{ print }}'; exit $rc",
            real.display()
        );
        let (_keep, tool) = fake(&lowered);
        assert!(batch(&tool, &sources).is_none());
        // The real tool, its output on standard error.
        let (_keep2, tool) = fake(&format!("{} \"$@\" 1>&2", real.display()));
        assert!(batch(&tool, &sources).is_none());
        // One process a source then: the second fails.
        let answers = check_many(&binary(&tool), &sources);
        assert!(answers[0].as_ref().unwrap().0);
        assert!(!answers[1].as_ref().unwrap().0);
    }

    #[test]
    fn a_tool_that_is_not_glslang_falls_back_to_one_process_a_source() {
        // `true` accepts anything and prints nothing: the batch's log does not split.
        let tool = find_on_path("true").expect("true on PATH");
        assert!(batch(&tool, &[(Stage::Fragment, GOOD), (Stage::Fragment, BAD)]).is_none());
        let answers = check_many(
            &binary(&tool),
            &[(Stage::Fragment, GOOD), (Stage::Fragment, BAD)],
        );
        assert!(answers.iter().all(|a| a.as_ref().unwrap().0));
    }
}
