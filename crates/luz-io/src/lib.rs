//! luz-io: writing outputs atomically, for every command (images, `--emit` files, reports).
//!
//! A temporary file beside the target, then a rename, so that a failed or interrupted write
//! never leaves a half-written file (or destroys the old one). It depends on nothing, so that
//! `validate` writes its files without pulling in wgpu and every crate can use it.
//!
//! The temporary of `out.png` is `.out.png.tmp-PID`, PID being the writing process. A process
//! killed between the create and the rename (SIGKILL, or SIGTERM, which runs no destructor)
//! cannot remove it; the first [`write_atomic`] of a later process into the same folder removes
//! every such temporary whose process is gone (on Linux, where `/proc` says which processes
//! run; other systems keep them). Each folder is listed once per process, so that writing many
//! files into one folder (`validate --emit`) stays linear.

use std::collections::BTreeSet;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Writes `bytes` to `path` through a temporary file in the same folder and a rename.
/// Temporaries left in that folder by processes that died mid-write are removed first (once
/// per folder and process).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let (dir, name) = dir_and_name(path);
    if first_write_into(dir) {
        remove_stale_temporaries(dir);
    }
    let tmp = temporary(dir, &name, std::process::id());
    let result = (|| {
        let mut file = std::fs::File::create(&tmp)?;
        file.write_all(bytes)?;
        file.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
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
    fn a_writer_killed_by_sigterm_mid_write_leaves_a_temporary_that_the_next_write_removes() {
        // A real writer: a shell that creates the temporary as write_atomic names it, then is
        // killed by SIGTERM before its rename.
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
}
