//! What the Khronos tools said, remembered between runs ([`through`]): each run of a tool is
//! keyed on everything its answer depends on (the tool's file — its path, size and
//! modification time —, its arguments, environment and folder, its input bytes, luz's version
//! and this cache's format) and its answer (success, output, the SPIR-V it wrote) is kept in a
//! file named by the SHA-256 of the key. A changed input, an edited include (the expanded
//! source changes), another tool or another version of one is another key: a changed input
//! never meets a stale answer. A run that could not be made (a crash, a time-out) is not kept.
//!
//! The folder is the run's to choose ([`configure`]); with none, nothing is kept. Entries are
//! written to a temporary file and renamed into place, so two runs sharing the folder each
//! see a whole entry or none; an entry that cannot be read is a miss. The folder is bounded:
//! when a run that wrote to it ends ([`settle`]) and it is past its limit, the entries used
//! longest ago go first. A run that only read it does not walk it (a walk of 75,000 entries
//! took 0.3–0.4 s, and one that removed 45,000 of them 3.7 s).

use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};

use sha2::{Digest, Sha256};

/// Bumped when what an entry holds, or how a key is made, changes.
const FORMAT: &str = "luz tool cache 1";

/// The first bytes of an entry.
const MAGIC: &[u8] = b"LUZC1\n";

/// The cache's bound, in bytes, unless `LUZ_CACHE_MAX_MB` says otherwise.
pub const DEFAULT_MAX_BYTES: u64 = 512 << 20;

/// One tool run's answer.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Answer {
    pub ok: bool,
    /// Its standard output and error.
    pub output: String,
    /// The file it wrote (glslang's SPIR-V), empty when none.
    pub data: Vec<u8>,
}

/// The cache's folder, once [`configure`]d; `None`: nothing is kept.
static FOLDER: OnceLock<Option<PathBuf>> = OnceLock::new();
/// The folder's bound, once [`configure`]d.
static MAX_BYTES: OnceLock<u64> = OnceLock::new();
/// The bytes of the entries this process wrote.
static WRITTEN: AtomicU64 = AtomicU64::new(0);
static HITS: AtomicUsize = AtomicUsize::new(0);
static MISSES: AtomicUsize = AtomicUsize::new(0);

/// Keep the tools' answers in `folder` for this process (`None`: keep none), bounded by
/// `max_bytes` ([`settle`]). The first call decides; later ones change nothing.
pub fn configure(folder: Option<PathBuf>, max_bytes: u64) {
    let _ = MAX_BYTES.set(max_bytes);
    let _ = FOLDER.set(folder);
}

/// The folder pruned to its bound, when this process wrote to it: what a run calls as it
/// ends. A run that only read the folder leaves it as it is.
pub fn settle() {
    if WRITTEN.swap(0, Ordering::Relaxed) == 0 {
        return;
    }
    if let (Some(dir), Some(&max_bytes)) = (folder(), MAX_BYTES.get()) {
        prune(dir, max_bytes);
    }
}

/// The cache's folder, when there is one.
pub fn folder() -> Option<&'static Path> {
    FOLDER.get().and_then(|f| f.as_deref())
}

/// How many tool runs this process took from the cache, and how many it made.
pub fn counts() -> (usize, usize) {
    (HITS.load(Ordering::Relaxed), MISSES.load(Ordering::Relaxed))
}

/// The answer kept for the key made of `parts`, else `run`'s, then kept (when it ran).
pub fn through(parts: &[&[u8]], run: impl FnOnce() -> io::Result<Answer>) -> io::Result<Answer> {
    if folder().is_none() {
        return run();
    }
    if let Some(answer) = lookup(parts) {
        HITS.fetch_add(1, Ordering::Relaxed);
        return Ok(answer);
    }
    MISSES.fetch_add(1, Ordering::Relaxed);
    let answer = run()?;
    keep(parts, &answer);
    Ok(answer)
}

/// [`through`] for many keys at once: the kept answers, and for the others `run`'s, given
/// their indices in `keys` and answering each of them in that order (each kept when it ran).
pub fn through_many(
    keys: &[Vec<&[u8]>],
    run: impl FnOnce(&[usize]) -> Vec<io::Result<Answer>>,
) -> Vec<io::Result<Answer>> {
    let mut answers: Vec<Option<io::Result<Answer>>> = keys
        .iter()
        .map(|parts| folder().and_then(|_| lookup(parts)).map(Ok))
        .collect();
    let missing: Vec<usize> = (0..keys.len()).filter(|&i| answers[i].is_none()).collect();
    let cached = keys.len() - missing.len();
    if folder().is_some() {
        HITS.fetch_add(cached, Ordering::Relaxed);
        MISSES.fetch_add(missing.len(), Ordering::Relaxed);
    }
    let ran = run(&missing);
    assert_eq!(ran.len(), missing.len(), "one answer per missing key");
    for (i, answer) in missing.into_iter().zip(ran) {
        if let Ok(answer) = &answer {
            keep(&keys[i], answer);
        }
        answers[i] = Some(answer);
    }
    answers.into_iter().map(|a| a.expect("answered")).collect()
}

/// The answer kept for the key made of `parts`, if any (not counted: a command's own use).
pub fn lookup(parts: &[&[u8]]) -> Option<Answer> {
    let file = entry_path(folder()?, parts);
    let answer = read_entry(&file)?;
    // Used now: the last to be pruned.
    if let Ok(f) = std::fs::File::options().append(true).open(&file) {
        let _ = f.set_modified(std::time::SystemTime::now());
    }
    Some(answer)
}

/// `answer` kept for the key made of `parts`. A cache that cannot be written is no cache:
/// nothing is said.
pub fn keep(parts: &[&[u8]], answer: &Answer) {
    if let Some(dir) = folder()
        && let Ok(bytes) = write_entry(&entry_path(dir, parts), answer)
    {
        WRITTEN.fetch_add(bytes, Ordering::Relaxed);
    }
}

/// What a tool inherits from this process and could answer by: the environment (luz's own
/// `LUZ_` settings aside, which change no answer) and the current folder. Read once; part of
/// every tool run's key.
pub fn inherited() -> &'static [u8] {
    static CONTEXT: OnceLock<Vec<u8>> = OnceLock::new();
    CONTEXT.get_or_init(|| {
        let mut env: Vec<_> = std::env::vars_os()
            .filter(|(k, _)| !k.to_string_lossy().starts_with("LUZ_"))
            .collect();
        env.sort();
        let mut out = Vec::new();
        for (k, v) in env {
            out.extend(k.as_encoded_bytes());
            out.push(b'=');
            out.extend(v.as_encoded_bytes());
            out.push(0);
        }
        let cwd = std::env::current_dir().unwrap_or_default();
        out.extend(cwd.as_os_str().as_encoded_bytes());
        out
    })
}

/// What identifies the tool at `path`: its canonical path, size and modification time.
pub fn identity(path: &Path) -> Vec<u8> {
    let real = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
    let mut out = real.to_string_lossy().into_owned().into_bytes();
    if let Ok(m) = std::fs::metadata(&real) {
        let modified = m
            .modified()
            .ok()
            .and_then(|t| t.duration_since(std::time::UNIX_EPOCH).ok())
            .map_or(0, |d| d.as_nanos());
        out.extend(format!("\0{}\0{modified}", m.len()).bytes());
    }
    out
}

/// The file of the key made of `parts` (each length-prefixed, so no two lists of parts make
/// one key), with luz's version and the format.
fn entry_path(dir: &Path, parts: &[&[u8]]) -> PathBuf {
    let mut hash = Sha256::new();
    for part in [FORMAT.as_bytes(), env!("CARGO_PKG_VERSION").as_bytes()]
        .iter()
        .chain(parts)
    {
        hash.update((part.len() as u64).to_le_bytes());
        hash.update(part);
    }
    let hex: String = hash.finalize().iter().map(|b| format!("{b:02x}")).collect();
    dir.join(&hex[..2]).join(&hex[2..])
}

/// The answer in `file`, when it holds a whole one.
fn read_entry(file: &Path) -> Option<Answer> {
    let bytes = std::fs::read(file).ok()?;
    let rest = bytes.strip_prefix(MAGIC)?;
    let (&ok, rest) = rest.split_first()?;
    let (output, rest) = take(rest)?;
    let (data, rest) = take(rest)?;
    (rest.is_empty() && ok <= 1).then(|| Answer {
        ok: ok == 1,
        output: String::from_utf8_lossy(output).into_owned(),
        data: data.to_vec(),
    })
}

/// A length-prefixed field of `bytes`, and what follows it.
fn take(bytes: &[u8]) -> Option<(&[u8], &[u8])> {
    let (len, rest) = bytes.split_first_chunk::<8>()?;
    let len = usize::try_from(u64::from_le_bytes(*len)).ok()?;
    (rest.len() >= len).then(|| rest.split_at(len))
}

/// `answer` written to `file` atomically: a temporary file beside it, renamed into place.
/// The bytes written.
fn write_entry(file: &Path, answer: &Answer) -> io::Result<u64> {
    let dir = file.parent().ok_or_else(|| io::Error::other("no folder"))?;
    std::fs::create_dir_all(dir)?;
    let mut bytes = MAGIC.to_vec();
    bytes.push(u8::from(answer.ok));
    for field in [answer.output.as_bytes(), &answer.data] {
        bytes.extend((field.len() as u64).to_le_bytes());
        bytes.extend(field);
    }
    let mut tmp = tempfile::Builder::new()
        .prefix(TEMPORARY)
        .tempfile_in(dir)?;
    tmp.write_all(&bytes)?;
    // Readable by the others sharing the folder (tempfile makes it the owner's only).
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        tmp.as_file()
            .set_permissions(std::fs::Permissions::from_mode(0o644))?;
    }
    tmp.persist(file).map_err(|e| e.error)?;
    Ok(bytes.len() as u64)
}

/// Whether `name` is `len` lowercase hexadecimal digits (an entry's folder, 2, or file, 62).
fn is_hex(name: &str, len: usize) -> bool {
    name.len() == len
        && name
            .bytes()
            .all(|b| b.is_ascii_digit() || (b'a'..=b'f').contains(&b))
}

/// The first characters of an entry's temporary file.
const TEMPORARY: &str = ".luz-tmp";

/// The entries of `dir` (files shaped as this cache names them; any other file is left alone)
/// removed, those used longest ago first, until they take at most three
/// quarters of `max_bytes`, when they take more than `max_bytes`.
fn prune(dir: &Path, max_bytes: u64) {
    let mut entries: Vec<(std::time::SystemTime, u64, PathBuf)> = Vec::new();
    let Ok(shards) = std::fs::read_dir(dir) else {
        return;
    };
    for shard in shards.flatten() {
        if !is_hex(&shard.file_name().to_string_lossy(), 2) {
            continue;
        }
        let Ok(files) = std::fs::read_dir(shard.path()) else {
            continue;
        };
        for f in files.flatten() {
            // Only what this cache writes: entries, and the temporaries of writes cut short.
            let name = f.file_name().to_string_lossy().into_owned();
            if !(is_hex(&name, 62) || name.starts_with(TEMPORARY)) {
                continue;
            }
            if let Ok(m) = f.metadata()
                && m.is_file()
            {
                let used = m.modified().unwrap_or(std::time::UNIX_EPOCH);
                entries.push((used, m.len(), f.path()));
            }
        }
    }
    let mut total: u64 = entries.iter().map(|e| e.1).sum();
    if total <= max_bytes {
        return;
    }
    entries.sort();
    for (_, len, path) in entries {
        if total <= max_bytes / 4 * 3 {
            break;
        }
        if std::fs::remove_file(&path).is_ok() {
            total -= len;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_entry_reads_back_as_written_and_a_damaged_one_is_a_miss() {
        let dir = tempfile::tempdir().unwrap();
        let file = entry_path(dir.path(), &[b"glslangValidator", b"-V"]);
        let answer = Answer {
            ok: true,
            output: "warning: x\n".to_string(),
            data: vec![3, 2, 0x23, 7],
        };
        write_entry(&file, &answer).unwrap();
        assert_eq!(read_entry(&file), Some(answer));
        let bytes = std::fs::read(&file).unwrap();
        std::fs::write(&file, &bytes[..bytes.len() - 1]).unwrap();
        assert_eq!(read_entry(&file), None);
    }

    #[test]
    fn the_parts_of_a_key_cannot_run_into_each_other() {
        let dir = Path::new("d");
        assert_ne!(
            entry_path(dir, &[b"ab", b"c"]),
            entry_path(dir, &[b"a", b"bc"])
        );
        assert_eq!(entry_path(dir, &[b"ab"]), entry_path(dir, &[b"ab"]));
    }

    #[test]
    fn pruning_removes_the_entries_used_longest_ago_down_to_three_quarters() {
        let dir = tempfile::tempdir().unwrap();
        let base = std::time::SystemTime::now() - std::time::Duration::from_secs(100);
        for i in 0..8u64 {
            let file = entry_path(dir.path(), &[&i.to_le_bytes()]);
            let answer = Answer {
                ok: true,
                output: String::new(),
                data: vec![0; 1000],
            };
            write_entry(&file, &answer).unwrap();
            let f = std::fs::File::options().append(true).open(&file).unwrap();
            f.set_modified(base + std::time::Duration::from_secs(i))
                .unwrap();
        }
        let size = std::fs::metadata(entry_path(dir.path(), &[&0u64.to_le_bytes()]))
            .unwrap()
            .len();
        prune(dir.path(), size * 6);
        let kept: Vec<u64> = (0..8u64)
            .filter(|i| entry_path(dir.path(), &[&i.to_le_bytes()]).exists())
            .collect();
        // 8 entries past a bound of 6: down to 4 (three quarters of 6, rounded down), the
        // newest.
        assert_eq!(kept, [4, 5, 6, 7]);
        // A folder that is not only the cache's: what it did not write is left, however old.
        let theirs = [
            dir.path().join("photos/holiday.jpg"),
            dir.path().join("ab/notes.txt"),
        ];
        for f in &theirs {
            std::fs::create_dir_all(f.parent().unwrap()).unwrap();
            std::fs::write(f, vec![0; 100_000]).unwrap();
            let f = std::fs::File::options().append(true).open(f).unwrap();
            f.set_modified(base).unwrap();
        }
        prune(dir.path(), size);
        assert!(theirs.iter().all(|f| f.exists()));
    }
}
