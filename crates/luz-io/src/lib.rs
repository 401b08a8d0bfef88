//! luz-io: writing outputs atomically, for every command (images, `--emit` files, reports).
//!
//! A temporary file beside the target, then a rename, so that a failed or interrupted write
//! never leaves a half-written file (or destroys the old one). It depends on no crate of ours
//! and on no GPU crate (only on signal-hook, on Unix), so that `validate` writes its files
//! without pulling in wgpu and every crate can use it.
//!
//! The temporary of `out.png` is `.out.png.tmp-PID`, PID being the writing process. A process
//! stopped by SIGTERM, SIGINT or SIGHUP between the create and the rename removes it on the
//! spot: the first write installs a handler (signal-hook) that removes the temporaries being
//! written and then lets the signal end the process as it would have. A process killed by
//! SIGKILL cannot; the first [`write_atomic`] of a later process into the same folder removes
//! every such temporary whose process is gone (on Linux, where `/proc` says which processes
//! run; other systems keep them). Each folder is listed once per process, so that writing many
//! files into one folder (`validate --emit`) stays linear.

#[cfg(feature = "images")]
pub mod image;

use std::collections::BTreeSet;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Writes `bytes` to `path` through a temporary file in the same folder and a rename.
/// Temporaries left in that folder by processes that died mid-write are removed first (once
/// per folder and process).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    write_atomic_with(path, |file| file.write_all(bytes))
}

/// As [`write_atomic`], the contents written by `write` into the temporary file (an encoder
/// that streams its output).
pub fn write_atomic_with(
    path: &Path,
    write: impl FnOnce(&mut std::fs::File) -> std::io::Result<()>,
) -> std::io::Result<()> {
    let (dir, name) = dir_and_name(path);
    if first_write_into(dir) {
        remove_stale_temporaries(dir);
    }
    let tmp = temporary(dir, &name, std::process::id());
    // Registered before it exists, so that a signal at any point of the write removes it.
    in_flight::add(&tmp);
    let result = (|| {
        let mut file = std::fs::File::create(&tmp)?;
        write(&mut file)?;
        file.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    in_flight::remove(&tmp);
    result
}

/// A scratch folder of this process's own, for intermediates that are not outputs (the SPIR-V
/// glslangValidator writes for luz to read): created empty in the system's temporary folder,
/// removed with what it holds when dropped, and by the same signal handler as
/// [`write_atomic`]'s temporaries when SIGTERM, SIGINT or SIGHUP ends the process.
///
/// A folder rather than a file: a child process that outlives a signalled luz (a glslang still
/// writing) cannot create its file in a folder that is gone, where it would re-create a removed
/// file. Write into [`Scratch::file`].
#[derive(Debug)]
pub struct Scratch {
    path: PathBuf,
    file: PathBuf,
}

impl Scratch {
    /// A new empty folder `PREFIX<pid>-<n>` in [`std::env::temp_dir`]; `name` is the file
    /// [`Scratch::file`] names in it.
    pub fn new(prefix: &str, name: &str) -> std::io::Result<Scratch> {
        use std::sync::atomic::{AtomicU64, Ordering};
        static NEXT: AtomicU64 = AtomicU64::new(0);
        let dir = std::env::temp_dir();
        loop {
            let n = NEXT.fetch_add(1, Ordering::Relaxed);
            let path = dir.join(format!("{prefix}{}-{n}", std::process::id()));
            // Registered before it exists, so that a signal at any point removes it.
            in_flight::add(&path);
            match std::fs::create_dir(&path) {
                Ok(()) => {
                    return Ok(Scratch {
                        file: path.join(name),
                        path,
                    });
                }
                Err(e) => {
                    in_flight::remove(&path);
                    if e.kind() != std::io::ErrorKind::AlreadyExists {
                        return Err(e);
                    }
                }
            }
        }
    }

    /// The folder.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The file of the folder to write into.
    pub fn file(&self) -> &Path {
        &self.file
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        remove(&self.path);
        in_flight::remove(&self.path);
    }
}

/// Removes a temporary file, or a scratch folder with what it holds. A child still writing
/// into the folder can add a file between the listing and the removal: tried again then.
fn remove(path: &Path) {
    if std::fs::remove_file(path).is_ok() {
        return;
    }
    for _ in 0..5 {
        if std::fs::remove_dir_all(path).is_ok() || !path.exists() {
            return;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
}

/// The temporaries this process is writing, removed by a handler of SIGTERM, SIGINT and SIGHUP
/// before the signal ends the process.
mod in_flight {
    use std::path::{Path, PathBuf};
    use std::sync::Mutex;

    static TEMPORARIES: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

    fn temporaries() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
        TEMPORARIES.lock().unwrap_or_else(|e| e.into_inner())
    }

    pub(super) fn add(tmp: &Path) {
        install_handler();
        temporaries().push(tmp.to_path_buf());
    }

    pub(super) fn remove(tmp: &Path) {
        let mut all = temporaries();
        if let Some(i) = all.iter().position(|t| t == tmp) {
            all.swap_remove(i);
        }
    }

    /// Once per process: a thread that waits for the signals (signal-hook's self-pipe, so
    /// that the work is not done in the handler itself), removes the temporaries, and then
    /// ends the process with the signal's default action, as if there were no handler.
    #[cfg(unix)]
    fn install_handler() {
        use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
        static ONCE: std::sync::Once = std::sync::Once::new();
        ONCE.call_once(|| {
            let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGTERM, SIGINT, SIGHUP])
            else {
                return;
            };
            let spawned = std::thread::Builder::new()
                .name("luz-io signals".into())
                .spawn(move || {
                    if let Some(signal) = signals.forever().next() {
                        for tmp in temporaries().drain(..) {
                            super::remove(&tmp);
                        }
                        let _ = signal_hook::low_level::emulate_default_handler(signal);
                        std::process::exit(128 + signal);
                    }
                });
            drop(spawned);
        });
    }

    #[cfg(not(unix))]
    fn install_handler() {}
}

/// The folder of `path` (`.` for a bare name) and its file name.
fn dir_and_name(path: &Path) -> (&Path, String) {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".into());
    (dir, name)
}

/// The temporary that process `pid` writes for the file `name` of `dir`.
pub fn temporary(dir: &Path, name: &str, pid: u32) -> PathBuf {
    dir.join(format!(".{name}.tmp-{pid}"))
}

/// Whether this process writes into `dir` for the first time (and remembers that it has).
fn first_write_into(dir: &Path) -> bool {
    static SEEN: Mutex<BTreeSet<PathBuf>> = Mutex::new(BTreeSet::new());
    let dir = dir.canonicalize().unwrap_or_else(|_| dir.to_path_buf());
    SEEN.lock().map_or(true, |mut seen| seen.insert(dir))
}

/// The process id of a temporary's file name `.NAME.tmp-PID` (NAME not empty).
fn temporary_pid(file: &str) -> Option<u32> {
    let (name, pid) = file.strip_prefix('.')?.rsplit_once(".tmp-")?;
    if name.is_empty() {
        return None;
    }
    pid.parse().ok()
}

/// Removes the temporaries `.NAME.tmp-PID` of `dir` whose process `PID` no longer runs.
/// Best effort: a folder that cannot be listed, or a file that cannot be removed, is left.
fn remove_stale_temporaries(dir: &Path) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let Some(pid) = entry.file_name().to_str().and_then(temporary_pid) else {
            continue;
        };
        if pid != std::process::id() && process_is_gone(pid) == Some(true) {
            let _ = std::fs::remove_file(entry.path());
        }
    }
}

/// Whether process `pid` has ended: `Some` on Linux (from `/proc`), `None` elsewhere.
fn process_is_gone(pid: u32) -> Option<bool> {
    let proc = Path::new("/proc");
    if cfg!(target_os = "linux") && proc.join("self").exists() {
        Some(!proc.join(pid.to_string()).exists())
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replaces_the_file_and_leaves_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.txt");
        write_atomic(&path, b"old").unwrap();
        write_atomic(&path, b"new").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"new");
        let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(names.len(), 1, "a temporary file was left behind");
        assert!(write_atomic(&dir.path().join("missing/b.txt"), b"x").is_err());
    }

    #[test]
    fn only_names_of_temporaries_give_a_pid() {
        assert_eq!(temporary_pid(".out.png.tmp-42"), Some(42));
        assert_eq!(temporary_pid(".a.tmp-b.tmp-7"), Some(7));
        for name in [
            "out.png.tmp-42",
            "..tmp-42",
            ".out.png.tmp-",
            ".out.png.tmp-x",
            ".out",
        ] {
            assert_eq!(temporary_pid(name), None, "{name}");
        }
    }

    #[test]
    fn a_failed_write_keeps_the_old_file() {
        let dir = tempfile::tempdir().unwrap();
        // A folder where the file should be: the rename fails, nothing is lost.
        let path = dir.path().join("taken");
        std::fs::create_dir(&path).unwrap();
        std::fs::write(path.join("inside"), b"keep").unwrap();
        assert!(write_atomic(&path, b"x").is_err());
        assert_eq!(std::fs::read(path.join("inside")).unwrap(), b"keep");
        let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(names.len(), 1, "a temporary file was left behind");
    }

    /// The id of a process that has ended (and been reaped).
    fn ended_pid() -> u32 {
        let mut child = std::process::Command::new("true").spawn().unwrap();
        let pid = child.id();
        child.wait().unwrap();
        pid
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn a_temporary_left_by_a_killed_writer_is_removed_by_the_next_write() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.png");
        // What a writer killed by SIGTERM between the create and the rename leaves.
        let dead = temporary(dir.path(), "out.png", ended_pid());
        std::fs::write(&dead, b"half").unwrap();
        // Another target's, of a dead writer too, goes; a writer that still runs keeps its
        // temporary; a file that only looks like one is left.
        let other = temporary(dir.path(), "other.png", ended_pid());
        std::fs::write(&other, b"other").unwrap();
        let mut alive = std::process::Command::new("sleep")
            .arg("30")
            .spawn()
            .unwrap();
        let running = temporary(dir.path(), "out.png", alive.id());
        std::fs::write(&running, b"busy").unwrap();
        let lookalike = dir.path().join("notes.tmp-12");
        std::fs::write(&lookalike, b"mine").unwrap();

        write_atomic(&path, b"new").unwrap();
        let still = (running.exists(), lookalike.exists());
        alive.kill().unwrap();
        alive.wait().unwrap();
        assert!(!dead.exists(), "the dead writer's temporary is still there");
        assert!(
            !other.exists(),
            "another dead writer's temporary is still there"
        );
        assert_eq!(still, (true, true));
        assert_eq!(std::fs::read(&path).unwrap(), b"new");
        // The folder is listed once per process: a temporary left now stays until the next
        // process writes there.
        let later = temporary(dir.path(), "out.png", ended_pid());
        std::fs::write(&later, b"half").unwrap();
        write_atomic(&path, b"newer").unwrap();
        assert!(later.exists());
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn a_writer_that_could_not_clean_up_leaves_a_temporary_that_the_next_write_removes() {
        // A writer that is not luz (no handler): a shell that creates the temporary as
        // write_atomic names it, then is killed by SIGTERM before its rename.
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("scene.exr");
        let mut child = std::process::Command::new("sh")
            .arg("-c")
            .arg("printf half > \"$1/.scene.exr.tmp-$$\"; exec sleep 30")
            .arg("sh")
            .arg(dir.path())
            .spawn()
            .unwrap();
        let left = temporary(dir.path(), "scene.exr", child.id());
        let deadline = std::time::Instant::now() + std::time::Duration::from_secs(10);
        while !left.exists() && std::time::Instant::now() < deadline {
            std::thread::sleep(std::time::Duration::from_millis(10));
        }
        let term = std::process::Command::new("kill")
            .args(["-TERM", &child.id().to_string()])
            .status()
            .unwrap();
        assert!(term.success());
        child.wait().unwrap();
        assert!(
            left.exists(),
            "the killed writer left no temporary to test with"
        );
        write_atomic(&path, b"whole").unwrap();
        assert!(!left.exists());
        let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(names.len(), 1);
    }

    /// The slow writer of the test below, run in a child process (this test binary, again):
    /// it starts writing `LUZ_IO_SLOW_WRITE` and never finishes.
    #[test]
    #[ignore = "run by a_luz_writer_stopped_by_a_signal_removes_its_temporary_on_the_spot"]
    fn slow_writer() {
        let Some(path) = std::env::var_os("LUZ_IO_SLOW_WRITE") else {
            return;
        };
        let _ = write_atomic_with(Path::new(&path), |file| {
            file.write_all(b"half")?;
            std::thread::sleep(std::time::Duration::from_secs(30));
            file.write_all(b" and the rest")
        });
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn a_luz_writer_stopped_by_a_signal_removes_its_temporary_on_the_spot() {
        use std::os::unix::process::ExitStatusExt;
        for (signal, number) in [("TERM", 15), ("INT", 2)] {
            let dir = tempfile::tempdir().unwrap();
            let path = dir.path().join("scene.png");
            std::fs::write(&path, b"old").unwrap();
            let mut child = std::process::Command::new(std::env::current_exe().unwrap())
                .args([
                    "tests::slow_writer",
                    "--exact",
                    "--ignored",
                    "--test-threads=1",
                ])
                .env("LUZ_IO_SLOW_WRITE", &path)
                .stdout(std::process::Stdio::null())
                .spawn()
                .unwrap();
            let tmp = temporary(dir.path(), "scene.png", child.id());
            let deadline = std::time::Instant::now() + std::time::Duration::from_secs(20);
            while std::fs::read(&tmp).map_or(true, |b| b != b"half")
                && std::time::Instant::now() < deadline
            {
                std::thread::sleep(std::time::Duration::from_millis(10));
            }
            assert!(
                tmp.exists(),
                "SIG{signal}: the writer never started its write"
            );
            let sent = std::process::Command::new("kill")
                .args([&format!("-{signal}"), &child.id().to_string()])
                .status()
                .unwrap();
            assert!(sent.success());
            let status = child.wait().unwrap();
            assert_eq!(status.signal(), Some(number), "SIG{signal}: {status:?}");
            assert!(!tmp.exists(), "SIG{signal}: the temporary was left behind");
            assert_eq!(std::fs::read(&path).unwrap(), b"old");
            let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
            assert_eq!(names.len(), 1, "SIG{signal}: {names:?}");
        }
    }

    #[test]
    fn a_scratch_file_is_new_each_time_and_removed_when_dropped() {
        let a = Scratch::new("luz-io-test-", "out.spv").unwrap();
        let b = Scratch::new("luz-io-test-", "out.spv").unwrap();
        assert_ne!(a.path(), b.path());
        assert!(a.path().is_dir() && b.path().is_dir());
        assert_eq!(a.file(), a.path().join("out.spv"));
        std::fs::write(a.file(), b"spir-v").unwrap();
        let path = a.path().to_path_buf();
        drop(a);
        assert!(!path.exists());
        assert!(b.path().exists());
    }

    /// The scratch holder of the test below, in a child process: it makes a scratch folder in
    /// `TMPDIR` with a file, starts a child of its own that writes the file again later, says
    /// where in `LUZ_IO_SCRATCH_READY`, and waits.
    #[test]
    #[ignore = "run by a_process_stopped_by_a_signal_removes_its_scratch_files"]
    fn scratch_holder() {
        let Some(ready) = std::env::var_os("LUZ_IO_SCRATCH_READY") else {
            return;
        };
        let scratch = Scratch::new("luz-io-held-", "out.spv").unwrap();
        std::fs::write(scratch.file(), b"spir-v").unwrap();
        // A child that outlives this process and writes its output late, as a glslang still
        // compiling when luz is signalled does.
        let late = format!("sleep 0.5; echo spirv > '{}'", scratch.file().display());
        #[allow(clippy::zombie_processes)] // it is meant to outlive this process
        std::process::Command::new("sh")
            .args(["-c", &late])
            .spawn()
            .unwrap();
        std::fs::write(ready, scratch.path().as_os_str().as_encoded_bytes()).unwrap();
        std::thread::sleep(std::time::Duration::from_secs(30));
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn a_process_stopped_by_a_signal_removes_its_scratch_files() {
        use std::os::unix::process::ExitStatusExt;
        let dir = tempfile::tempdir().unwrap();
        let ready = dir.path().join("ready");
        let mut child = std::process::Command::new(std::env::current_exe().unwrap())
            .args([
                "tests::scratch_holder",
                "--exact",
                "--ignored",
                "--test-threads=1",
            ])
            .env("LUZ_IO_SCRATCH_READY", &ready)
            .env("TMPDIR", dir.path())
            .stdout(std::process::Stdio::null())
            .spawn()
            .unwrap();
        let deadline = std::time::Instant::now() + std::time::Duration::from_secs(20);
        while !ready.exists() && std::time::Instant::now() < deadline {
            std::thread::sleep(std::time::Duration::from_millis(10));
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
        let held = std::path::PathBuf::from(std::fs::read_to_string(&ready).unwrap());
        assert!(held.starts_with(dir.path()) && held.exists(), "{held:?}");
        let sent = std::process::Command::new("kill")
            .args(["-TERM", &child.id().to_string()])
            .status()
            .unwrap();
        assert!(sent.success());
        let status = child.wait().unwrap();
        assert_eq!(status.signal(), Some(15), "{status:?}");
        assert!(!held.exists(), "the scratch folder was left behind");
        // The late writer cannot re-create its file in a folder that is gone.
        std::thread::sleep(std::time::Duration::from_millis(1000));
        assert!(
            !held.exists(),
            "the late child re-created the scratch folder's file"
        );
    }
}
