//! glslang and SPIRV-Tools in worker processes: a crash (glslang segfaults on some inputs) or a
//! hang in them ends a worker, not the program, and becomes an [`Unavailable`] that says what
//! happened, as a crashed or stopped glslangValidator process does.
//!
//! A worker is the program itself, started again (from `/proc/self/exe` on Linux, which is
//! there even when the file was replaced since) with `LUZ_KHRONOS_WORKER` holding the starting
//! program's process id; past the call's time-out it stops itself. A program that
//! calls [`serve_if_asked`] first thing in `main` serves calls on its standard input and
//! output when started so, and otherwise has its calls go to such workers. A program that
//! does not call it (a library user's) calls the libraries in its own process. Workers are
//! kept and reused, one per thread calling at a time; one that crashed or was stopped is
//! replaced, and one that grew past [`RETIRE_BYTES`] on a call says so in its answer and ends,
//! so that an idle worker does not keep a large source's memory. The [`Workers`] that
//! [`serve_if_asked`] returns closes the idle workers' input and waits for them when dropped.
//!
//! A worker is not given `PR_SET_PDEATHSIG`: Linux sends that signal when the *thread* that
//! started the worker ends, and workers are started from compiling threads that end after a
//! permutation. A worker whose program died sees its input end between calls, and stops itself
//! at its call's deadline during one.

use std::io::{BufReader, Read, Write};
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex, OnceLock};
use std::time::{Duration, Instant};

use crate::{Answer, Room, Rules, Unavailable};

/// The variable that makes a program started by [`call`] a worker: it holds the starting
/// program's process id, so that the variable left in a shell makes no program a worker.
const WORKER_VAR: &str = "LUZ_KHRONOS_WORKER";

/// The exit code of a worker that stopped itself at its call's deadline.
const STOPPED: i32 = 124;

/// Whether this program's calls go to workers: set by [`serve_if_asked`].
static ISOLATING: AtomicBool = AtomicBool::new(false);

/// The resident memory past which a worker ends after answering (it says so in the answer):
/// what a large source took may stay resident (it does in a program on the system's
/// allocator alone), and a worker is idle most of its life.
pub const RETIRE_BYTES: u64 = 256 << 20;

/// In a program started as a worker, serves calls until its input ends and exits; otherwise
/// has this program's calls go to workers from now on. Call it first thing in `main`, and
/// keep what it returns until `main` returns.
pub fn serve_if_asked() -> Workers {
    if std::env::var_os(WORKER_VAR).is_some_and(|v| v == parent_id().as_str()) {
        let code = match serve(&mut std::io::stdin().lock(), &mut std::io::stdout().lock()) {
            Ok(()) => 0,
            Err(_) => 3,
        };
        std::process::exit(code);
    }
    ISOLATING.store(true, Ordering::Relaxed);
    Workers(())
}

/// The program's workers: when dropped, the idle ones are sent the end of their input and
/// waited for, so that none outlives the program (a call still being made is not waited for).
#[must_use = "the workers are waited for when this is dropped"]
pub struct Workers(());

impl Drop for Workers {
    fn drop(&mut self) {
        let idle = IDLE.lock().map(|mut w| std::mem::take(&mut *w));
        for worker in idle.unwrap_or_default() {
            let _ = worker.close();
        }
    }
}

/// This process's parent's id (on Unix; elsewhere a constant).
fn parent_id() -> String {
    #[cfg(unix)]
    return std::os::unix::process::parent_id().to_string();
    #[cfg(not(unix))]
    return "1".to_string();
}

/// Whether calls go to workers.
pub(crate) fn isolating() -> bool {
    ISOLATING.load(Ordering::Relaxed)
}

/// One call, as a worker receives it.
pub(crate) enum Call<'a> {
    Glslang {
        stage: &'a str,
        rules: Rules,
        source: &'a str,
    },
    SpirvVal {
        env: &'a str,
        bytes: &'a [u8],
    },
}

impl Call<'_> {
    fn encode(&self, room: Room) -> Vec<u8> {
        let stack_bytes = room.stack_bytes;
        let millis = u64::try_from(room.timeout.as_millis()).unwrap_or(u64::MAX);
        let mut out = millis.to_le_bytes().to_vec();
        match self {
            Call::Glslang {
                stage,
                rules,
                source,
            } => {
                out.push(1);
                out.extend((stack_bytes as u64).to_le_bytes());
                field(&mut out, stage.as_bytes());
                field(&mut out, rules.vulkan.unwrap_or("").as_bytes());
                out.extend([u8::from(rules.relaxed), u8::from(rules.auto_map)]);
                field(&mut out, source.as_bytes());
            }
            Call::SpirvVal { env, bytes } => {
                out.push(2);
                out.extend((stack_bytes as u64).to_le_bytes());
                field(&mut out, env.as_bytes());
                field(&mut out, bytes);
            }
        }
        let mut framed = (out.len() as u64).to_le_bytes().to_vec();
        framed.extend(out);
        framed
    }
}

fn field(out: &mut Vec<u8>, bytes: &[u8]) {
    out.extend((bytes.len() as u64).to_le_bytes());
    out.extend(bytes);
}

/// A frame's fields, read in order.
struct Fields<'a>(&'a [u8]);

impl<'a> Fields<'a> {
    fn take(&mut self, n: usize) -> std::io::Result<&'a [u8]> {
        if self.0.len() < n {
            return Err(std::io::Error::other("a frame shorter than its fields"));
        }
        let (head, rest) = self.0.split_at(n);
        self.0 = rest;
        Ok(head)
    }

    fn u64(&mut self) -> std::io::Result<u64> {
        let bytes = self.take(8)?;
        Ok(u64::from_le_bytes(bytes.try_into().expect("8 bytes")))
    }

    fn u8(&mut self) -> std::io::Result<u8> {
        Ok(self.take(1)?[0])
    }

    fn bytes(&mut self) -> std::io::Result<&'a [u8]> {
        let n = self.u64()?;
        self.take(usize::try_from(n).map_err(std::io::Error::other)?)
    }

    fn text(&mut self) -> std::io::Result<&'a str> {
        std::str::from_utf8(self.bytes()?).map_err(std::io::Error::other)
    }
}

fn read_frame(input: &mut impl Read) -> std::io::Result<Option<Vec<u8>>> {
    let mut len = [0; 8];
    // The input's end between frames ends the worker; anywhere else it is an error.
    if input.read(&mut len[..1])? == 0 {
        return Ok(None);
    }
    input.read_exact(&mut len[1..])?;
    let len = usize::try_from(u64::from_le_bytes(len)).map_err(std::io::Error::other)?;
    let mut frame = vec![0; len];
    input.read_exact(&mut frame)?;
    Ok(Some(frame))
}

/// In a worker: the deadline of the call it is making, if any. A worker whose starting
/// program died (killed, so that it could not stop it) stops itself there.
static DEADLINE: Mutex<Option<Instant>> = Mutex::new(None);

/// In a worker: stop the process `after` from now (`None`: no call is being made).
fn stop_after(after: Option<Duration>) {
    static CLOCK: OnceLock<()> = OnceLock::new();
    CLOCK.get_or_init(|| {
        let _ = std::thread::Builder::new()
            .name("luz-khronos-deadline".into())
            .spawn(|| {
                loop {
                    std::thread::sleep(Duration::from_millis(50));
                    let past = DEADLINE
                        .lock()
                        .map(|d| d.is_some_and(|d| Instant::now() >= d))
                        .unwrap_or(true);
                    if past {
                        std::process::exit(STOPPED);
                    }
                }
            });
    });
    let deadline = after.map(later);
    if let Ok(mut d) = DEADLINE.lock() {
        *d = deadline;
    }
}

/// `after` from now, or a time too far to come when that is past what a clock holds.
fn later(after: Duration) -> Instant {
    let now = Instant::now();
    now.checked_add(after)
        .unwrap_or_else(|| now + Duration::from_secs(1 << 32))
}

/// The worker's loop: a call in, its answer out, until the input ends.
fn serve(input: &mut impl Read, output: &mut impl Write) -> std::io::Result<()> {
    while let Some(frame) = read_frame(input)? {
        let answer = answer(&frame)?;
        stop_after(None);
        let retiring = resident_bytes().is_some_and(|b| b > RETIRE_BYTES);
        let mut out = vec![u8::from(retiring)];
        match answer {
            Ok(answer) => {
                out.extend([0, u8::from(answer.ok)]);
                field(&mut out, answer.log.as_bytes());
                field(&mut out, &answer.spirv);
            }
            Err(Unavailable(why)) => {
                out.push(1);
                field(&mut out, why.as_bytes());
            }
        }
        output.write_all(&(out.len() as u64).to_le_bytes())?;
        output.write_all(&out)?;
        output.flush()?;
        if retiring {
            break;
        }
    }
    Ok(())
}

/// This process's resident memory (`VmRSS` of `/proc/self/status`; `None` elsewhere).
fn resident_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find_map(|l| l.strip_prefix("VmRSS:"))?;
    let kib: u64 = line.trim().strip_suffix("kB")?.trim().parse().ok()?;
    Some(kib << 10)
}

/// The answer to one frame, computed in this process.
fn answer(frame: &[u8]) -> std::io::Result<Result<Answer, Unavailable>> {
    let mut fields = Fields(frame);
    let millis = fields.u64()?;
    stop_after(Some(Duration::from_millis(millis)));
    let kind = fields.u8()?;
    let stack_bytes = usize::try_from(fields.u64()?).map_err(std::io::Error::other)?;
    Ok(match kind {
        1 => {
            let stage = fields.text()?;
            let env = fields.text()?;
            let (relaxed, auto_map) = (fields.u8()? != 0, fields.u8()? != 0);
            let source = fields.text()?;
            crate::known_env(env).and_then(|vulkan| {
                let rules = Rules {
                    vulkan,
                    relaxed,
                    auto_map,
                };
                crate::glslang_here(stage, rules, source, stack_bytes)
            })
        }
        2 => {
            let env = fields.text()?;
            let bytes = fields.bytes()?;
            crate::spirv_val_here(env, bytes, stack_bytes)
        }
        _ => return Err(std::io::Error::other("a frame of no known kind")),
    })
}

/// A worker process and its pipes.
struct Worker {
    child: Arc<Mutex<Child>>,
    stdin: ChildStdin,
    stdout: BufReader<ChildStdout>,
    stopped: Arc<AtomicBool>,
}

impl Worker {
    /// This program, started as a worker.
    fn start() -> std::io::Result<Worker> {
        // On Linux the running program's file even when it was replaced or deleted since it
        // started (a rebuild, an upgrade); `current_exe` names the path, which may be gone.
        #[cfg(target_os = "linux")]
        let program = std::path::PathBuf::from("/proc/self/exe");
        #[cfg(not(target_os = "linux"))]
        let program = std::env::current_exe()?;
        let mut command = Command::new(program);
        command.env(WORKER_VAR, std::process::id().to_string());
        // Named after this program (`luz (khronos worker)`), so that `ps` and `pgrep -f` find
        // it by the name the user ran; started as `/proc/self/exe`, it would show as `exe`.
        #[cfg(unix)]
        {
            use std::os::unix::process::CommandExt;
            let me = std::env::args_os().next().unwrap_or_default();
            let mut name = std::path::Path::new(&me)
                .file_name()
                .unwrap_or_default()
                .to_os_string();
            name.push(" (khronos worker)");
            command.arg0(name);
        }
        Worker::start_as(command)
    }

    fn start_as(mut command: Command) -> std::io::Result<Worker> {
        let mut child = command
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            // What a crashing library prints (Rust's note of a stack overflow) is not the
            // program's output; what happened is said in the answer.
            .stderr(Stdio::null())
            .spawn()?;
        let stdin = child.stdin.take().expect("piped stdin");
        let stdout = BufReader::new(child.stdout.take().expect("piped stdout"));
        Ok(Worker {
            child: Arc::new(Mutex::new(child)),
            stdin,
            stdout,
            stopped: Arc::new(AtomicBool::new(false)),
        })
    }

    /// The answer to `request`; `Err(true)` when the request could not even be sent (the
    /// worker had ended before), `Err(false)` when the worker ended on it.
    fn exchange(&mut self, request: &[u8]) -> Result<Vec<u8>, bool> {
        self.stdin
            .write_all(request)
            .and_then(|()| self.stdin.flush())
            .map_err(|_| true)?;
        match read_frame(&mut self.stdout) {
            Ok(Some(frame)) => Ok(frame),
            _ => Err(false),
        }
    }

    /// Closes the worker's input and waits for it to end: an idle worker ends at once.
    fn close(self) -> std::io::Result<std::process::ExitStatus> {
        drop(self.stdin);
        let mut child = self
            .child
            .lock()
            .map_err(|_| std::io::Error::other("its lock was poisoned"))?;
        child.wait()
    }

    /// What ended the worker, as glslangValidator's crashes and time-outs are told.
    fn what_ended_it(self, timeout: Duration) -> Unavailable {
        let stopped = self.stopped.load(Ordering::Relaxed);
        let status = self.close();
        let stopped_itself = status.as_ref().is_ok_and(|s| s.code() == Some(STOPPED));
        if stopped || stopped_itself {
            return Unavailable(format!(
                "it ran for more than {} s and was stopped (the tool hangs)",
                timeout.as_secs()
            ));
        }
        match status {
            #[cfg(unix)]
            Ok(status) if std::os::unix::process::ExitStatusExt::signal(&status).is_some() => {
                let signal = std::os::unix::process::ExitStatusExt::signal(&status);
                Unavailable(format!(
                    "it crashed in its worker process (killed by signal {})",
                    signal.unwrap_or_default()
                ))
            }
            Ok(status) => Unavailable(format!("its worker process ended ({status})")),
            Err(e) => Unavailable(format!("its worker process was lost: {e}")),
        }
    }
}

/// Workers waiting for a call.
static IDLE: Mutex<Vec<Worker>> = Mutex::new(Vec::new());

/// `call` in a worker. One that cannot be started is an [`Unavailable`]: the call is never
/// made in this process instead, where a crash would end the program.
pub(crate) fn call(call: &Call, room: Room) -> Result<Answer, Unavailable> {
    let request = call.encode(room);
    let start = || {
        Worker::start()
            .map_err(|e| Unavailable(format!("its worker process could not be started: {e}")))
    };
    // A worker that waited may have been ended meanwhile (by the system, out of memory): one
    // that cannot be sent the call is replaced and the call sent to a new one. A worker that
    // ends on the call ended because of it: the call is not made again.
    let waited = IDLE.lock().expect("idle workers").pop();
    let mut fresh = waited.is_none();
    let mut worker = match waited {
        Some(w) => w,
        None => start()?,
    };
    loop {
        let watch = watch(&worker, room.timeout);
        let result = worker.exchange(&request);
        drop(watch);
        match result {
            Ok(frame) => {
                // Its time ran out as it answered, or it grew too large and ends: the answer
                // stands, the worker is gone.
                let retiring = frame.first() == Some(&1);
                if retiring || worker.stopped.load(Ordering::Relaxed) {
                    let _ = worker.what_ended_it(room.timeout);
                } else {
                    IDLE.lock().expect("idle workers").push(worker);
                }
                return decode(&frame);
            }
            Err(true) if !fresh => {
                let _ = worker.what_ended_it(room.timeout);
                worker = start()?;
                fresh = true;
            }
            Err(_) => return Err(worker.what_ended_it(room.timeout)),
        }
    }
}

fn decode(frame: &[u8]) -> Result<Answer, Unavailable> {
    let bad = |e: std::io::Error| Unavailable(format!("its worker answered badly: {e}"));
    let mut fields = Fields(frame);
    let _retiring = fields.u8().map_err(bad)?;
    match fields.u8().map_err(bad)? {
        0 => Ok(Answer {
            ok: fields.u8().map_err(bad)? != 0,
            log: String::from_utf8_lossy(fields.bytes().map_err(bad)?).into_owned(),
            spirv: fields.bytes().map_err(bad)?.to_vec(),
        }),
        _ => Err(Unavailable(
            String::from_utf8_lossy(fields.bytes().map_err(bad)?).into_owned(),
        )),
    }
}

/// A call being watched: when its time is up, its worker is killed.
struct Watched {
    id: u64,
    deadline: Instant,
    child: Arc<Mutex<Child>>,
    stopped: Arc<AtomicBool>,
}

static WATCHED: Mutex<Vec<Watched>> = Mutex::new(Vec::new());

/// Stops watching when dropped.
struct Watch(u64);

impl Drop for Watch {
    fn drop(&mut self) {
        WATCHED
            .lock()
            .expect("watched calls")
            .retain(|w| w.id != self.0);
    }
}

fn watch(worker: &Worker, timeout: Duration) -> Watch {
    static NEXT: AtomicU64 = AtomicU64::new(0);
    static WATCHDOG: OnceLock<()> = OnceLock::new();
    WATCHDOG.get_or_init(|| {
        std::thread::Builder::new()
            .name("luz-khronos-watchdog".into())
            .spawn(watchdog)
            .expect("the watchdog thread starts");
    });
    let id = NEXT.fetch_add(1, Ordering::Relaxed);
    WATCHED.lock().expect("watched calls").push(Watched {
        id,
        deadline: later(timeout),
        child: Arc::clone(&worker.child),
        stopped: Arc::clone(&worker.stopped),
    });
    Watch(id)
}

/// Kills the workers of the calls past their deadline, checking every 50 ms.
fn watchdog() {
    loop {
        std::thread::sleep(Duration::from_millis(50));
        let now = Instant::now();
        for w in WATCHED.lock().expect("watched calls").iter() {
            if now >= w.deadline && !w.stopped.swap(true, Ordering::Relaxed) {
                let _ = w.child.lock().expect("worker lock").kill();
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_call_survives_its_frame_and_a_short_frame_is_an_error() {
        let call = Call::SpirvVal {
            env: "vulkan1.1",
            bytes: &[1, 2, 3, 4],
        };
        let framed = call.encode(Room {
            stack_bytes: 4096,
            timeout: Duration::from_secs(u64::MAX),
        });
        let frame = read_frame(&mut &framed[..]).unwrap().unwrap();
        let mut fields = Fields(&frame);
        assert_eq!(fields.u64().unwrap(), u64::MAX);
        assert_eq!(fields.u8().unwrap(), 2);
        assert_eq!(fields.u64().unwrap(), 4096);
        assert_eq!(fields.text().unwrap(), "vulkan1.1");
        assert_eq!(fields.bytes().unwrap(), [1, 2, 3, 4]);
        assert!(fields.u8().is_err());
        assert!(read_frame(&mut &framed[..framed.len() - 1]).is_err());
        assert!(read_frame(&mut &[][..]).unwrap().is_none());
    }

    /// `script` run by sh as a worker, and what ended it after one call with `timeout`.
    fn ended(script: &str, timeout: Duration) -> Unavailable {
        let mut command = Command::new("sh");
        command.args(["-c", script]);
        let mut worker = Worker::start_as(command).unwrap();
        let request = Call::SpirvVal {
            env: "vulkan1.1",
            bytes: &[],
        }
        .encode(Room {
            stack_bytes: 1 << 20,
            timeout,
        });
        let watch = watch(&worker, timeout);
        let result = worker.exchange(&request);
        drop(watch);
        assert!(result.is_err());
        worker.what_ended_it(timeout)
    }

    #[test]
    fn a_worker_that_crashes_or_hangs_is_told_apart() {
        let crashed = ended("kill -SEGV $$", Duration::from_secs(60));
        assert_eq!(
            crashed.0,
            "it crashed in its worker process (killed by signal 11)"
        );
        let start = Instant::now();
        let hung = ended("exec sleep 30", Duration::from_millis(200));
        assert!(start.elapsed() < Duration::from_secs(10));
        assert_eq!(
            hung.0,
            "it ran for more than 0 s and was stopped (the tool hangs)"
        );
        let quit = ended("exit 4", Duration::from_secs(60));
        assert_eq!(quit.0, "its worker process ended (exit status: 4)");
    }

    #[test]
    fn an_unavailable_answer_comes_back_as_one() {
        let mut out = vec![0, 1];
        field(&mut out, b"no such stage");
        assert_eq!(decode(&out), Err(Unavailable("no such stage".into())));
        assert!(decode(&[0, 0]).is_err());
    }
}
