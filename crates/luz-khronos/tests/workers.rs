//! The worker processes' lives, seen from outside: a test binary of its own (no libtest
//! harness), because the worker is this binary started again, answering on its standard output,
//! and because the checks make this process a child subreaper (Linux's `PR_SET_CHILD_SUBREAPER`)
//! so that a worker left behind by the program that started it becomes a child of this one,
//! whose end it can wait for and whose exit status it can read.
//!
//! Run as `cargo test -p luz-khronos --test workers`. The same binary plays the program that
//! calls glslang (`LUZ_WORKERS_TEST_ROLE`), the workers, and the test.

use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use luz_khronos::{Room, Rules};

const ROLE: &str = "LUZ_WORKERS_TEST_ROLE";

/// The exit code of a worker that stopped itself at its call's deadline (worker.rs).
const STOPPED: i32 = 124;

fn main() {
    let workers = luz_khronos::serve_if_asked();
    match std::env::var(ROLE).as_deref() {
        // One quick call, then the end of `main`: the worker is waited for as `workers` drops.
        Ok("quick") => {
            glslang(&quick_source(), Duration::from_secs(60)).expect("a quick call");
            drop(workers);
        }
        // A call longer than its time-out, from a program that is killed during it.
        Ok("killed") => {
            println!("calling");
            let _ = glslang(&statements(20), Duration::from_secs(1));
            unreachable!("killed during its call");
        }
        Ok(role) => panic!("no role {role}"),
        Err(_) => {
            assert!(
                luz_khronos::linked().is_ok(),
                "the libraries are not linked in: {:?}",
                luz_khronos::linked()
            );
            become_subreaper();
            a_program_that_returns_waits_for_its_idle_workers();
            a_worker_whose_program_was_killed_stops_itself_at_the_deadline();
            a_worker_that_grew_large_ends_after_answering_and_is_replaced();
            println!("workers: 3 checks passed");
        }
    }
}

fn glslang(source: &str, timeout: Duration) -> Result<luz_khronos::Answer, String> {
    let room = Room {
        stack_bytes: 64 << 20,
        timeout,
    };
    luz_khronos::glslang("frag", Rules::vulkan("vulkan1.1"), source, room).map_err(|e| e.0)
}

fn quick_source() -> String {
    "#version 450\nlayout(location = 0) out vec4 o;\nvoid main() { o = vec4(1.0); }\n".into()
}

/// A fragment shader of 2^`doublings` statements, written with macros that double: glslang
/// takes about 3 s and 0.7 GB for 18 on the 2-core machine, four times that for 20. (A worker
/// of this binary keeps much of it resident after the call; the luz binary's workers were
/// back at 34–116 MB after calls that peaked at 330–730 MB, so there the bound is a safety
/// net.)
fn statements(doublings: u32) -> String {
    let mut s = String::from("#version 450\n#define S0 x = x * 1.5 + 0.25;\n");
    for i in 1..=doublings {
        s += &format!("#define S{i} S{} S{}\n", i - 1, i - 1);
    }
    s + &format!(
        "layout(location = 0) out vec4 o;\nvoid main() {{ float x = 1.0; S{doublings} o = vec4(x); }}\n"
    )
}

fn me(role: &str) -> Command {
    let mut command = Command::new(std::env::current_exe().expect("this test's path"));
    command.env(ROLE, role);
    command
}

fn become_subreaper() {
    // SAFETY: prctl with an integer option and argument changes no memory of this process.
    let r = unsafe { libc::prctl(libc::PR_SET_CHILD_SUBREAPER, 1, 0, 0, 0) };
    assert_eq!(
        r,
        0,
        "PR_SET_CHILD_SUBREAPER: {}",
        std::io::Error::last_os_error()
    );
}

/// A child of this process that has ended, with its exit code (`None`: killed by a signal),
/// waiting up to `patience` for one; `Err` when this process has no child at all.
fn any_child_ended(patience: Duration) -> Result<Option<(i32, Option<i32>)>, ()> {
    let start = Instant::now();
    loop {
        let mut status = 0;
        // SAFETY: waitpid writes the status into the integer it is given.
        let pid = unsafe { libc::waitpid(-1, &mut status, libc::WNOHANG) };
        if pid < 0 {
            return Err(());
        }
        if pid > 0 {
            let code = libc::WIFEXITED(status).then(|| libc::WEXITSTATUS(status));
            return Ok(Some((pid, code)));
        }
        if start.elapsed() > patience {
            return Ok(None);
        }
        std::thread::sleep(Duration::from_millis(10));
    }
}

/// The processes this one started (every thread's children, from /proc).
fn children() -> Vec<u32> {
    let mut out = Vec::new();
    for task in std::fs::read_dir("/proc/self/task").expect("/proc/self/task") {
        let listed = std::fs::read_to_string(task.unwrap().path().join("children")).unwrap();
        out.extend(listed.split_whitespace().map(|p| p.parse::<u32>().unwrap()));
    }
    out
}

fn a_program_that_returns_waits_for_its_idle_workers() {
    let status = me("quick").status().expect("the quick program runs");
    assert!(status.success(), "{status}");
    // A worker it left running would have become this process's child as it ended.
    assert_eq!(
        any_child_ended(Duration::ZERO),
        Err(()),
        "a worker outlived the program that started it"
    );
}

fn a_worker_whose_program_was_killed_stops_itself_at_the_deadline() {
    let mut program = me("killed")
        .stdout(Stdio::piped())
        .spawn()
        .expect("the program runs");
    let mut line = String::new();
    BufReader::new(program.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    assert_eq!(line, "calling\n");
    // The worker is started and given the call (which glslang takes 13 s over), then the
    // program is killed: nothing is left to kill the worker at the call's 1 s time-out.
    std::thread::sleep(Duration::from_millis(300));
    let start = Instant::now();
    program.kill().unwrap();
    program.wait().unwrap();
    let ended = any_child_ended(Duration::from_secs(30)).expect("the orphaned worker");
    let (_, code) = ended.expect("the worker ended within 30 s");
    assert_eq!(code, Some(STOPPED), "not stopped at its deadline");
    assert!(
        start.elapsed() < Duration::from_secs(5),
        "stopped after {:?}",
        start.elapsed()
    );
}

fn a_worker_that_grew_large_ends_after_answering_and_is_replaced() {
    assert!(children().is_empty(), "{:?}", children());
    glslang(&quick_source(), Duration::from_secs(60)).expect("a quick call");
    let first = children();
    assert_eq!(first.len(), 1, "one idle worker: {first:?}");
    // Named after the program that started it (it runs as /proc/self/exe, `exe`).
    let cmdline = std::fs::read(format!("/proc/{}/cmdline", first[0])).unwrap();
    let cmdline = String::from_utf8_lossy(&cmdline);
    assert!(cmdline.starts_with("workers-"), "{cmdline:?}");
    assert!(cmdline.contains(" (khronos worker)"), "{cmdline:?}");
    // About 1.5 s and past RETIRE_BYTES (0.7 GB for 18 doublings, half that here).
    let big = glslang(&statements(17), Duration::from_secs(60)).expect("a large call");
    assert!(big.ok, "{}", big.log);
    assert!(
        children().is_empty(),
        "the large worker is kept: {:?}",
        children()
    );
    glslang(&quick_source(), Duration::from_secs(60)).expect("a quick call");
    let next = children();
    assert_eq!(next.len(), 1, "{next:?}");
    assert_ne!(next, first);
}
