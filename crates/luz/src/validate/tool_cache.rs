//! Where `validate` keeps the Khronos tools' answers between runs
//! ([`luz_shader::tool::cache`]): `LUZ_CACHE_DIR`, else `luz-cache` in the Cargo target folder
//! (`CARGO_TARGET_DIR`, else the workspace's `target`), bounded by `LUZ_CACHE_MAX_MB`
//! megabytes (512 when not set or blank). A blank `LUZ_CACHE_DIR` is as unset; the bound is
//! not read under `--no-cache`.

use std::path::{Path, PathBuf};

use luz_shader::tool::cache;

/// The cache folder for a run in the workspace at `root`.
fn folder(root: &Path) -> PathBuf {
    if let Some(dir) = luz_shader::tool::setting("LUZ_CACHE_DIR") {
        return PathBuf::from(dir);
    }
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .filter(|d| !d.is_empty())
        .map_or_else(|| root.join("target"), PathBuf::from);
    target.join("luz-cache")
}

/// The cache pruned to its bound when it is dropped, as the run ends however it ends
/// ([`cache::settle`]: only when the run wrote to it).
#[must_use = "the cache is pruned when this is dropped"]
pub struct Settle;

impl Drop for Settle {
    fn drop(&mut self) {
        cache::settle();
    }
}

/// The tool cache on (`enabled`) or off for this process, until the [`Settle`] returned is
/// dropped. A folder that cannot be made, or a bound that is no number, is said on stderr,
/// and the run goes on without the cache or with the default bound.
pub fn configure(enabled: bool, root: &Path) -> Settle {
    let max_bytes = match luz_shader::tool::setting("LUZ_CACHE_MAX_MB").filter(|_| enabled) {
        None => cache::DEFAULT_MAX_BYTES,
        Some(mb) => match mb.to_str().map(|mb| mb.trim().parse::<u64>()) {
            Some(Ok(mb)) => mb.saturating_mul(1 << 20),
            _ => {
                eprintln!(
                    "luz: LUZ_CACHE_MAX_MB={mb:?} is not a number of megabytes luz can use (a whole number, at most 2^64 - 1); the cache is bounded by {} MB",
                    cache::DEFAULT_MAX_BYTES >> 20
                );
                cache::DEFAULT_MAX_BYTES
            }
        },
    };
    let dir = enabled.then(|| folder(root)).filter(|dir| {
        let made = std::fs::create_dir_all(dir);
        if let Err(e) = &made {
            eprintln!(
                "luz: the cache folder {} cannot be used ({e}); running without the cache",
                dir.display()
            );
        }
        made.is_ok()
    });
    cache::configure(dir, max_bytes);
    Settle
}
