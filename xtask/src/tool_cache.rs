//! Where `validate` keeps the Khronos tools' answers between runs
//! ([`luz_shader::tool::cache`]): `LUZ_CACHE_DIR`, else `luz-cache` in the Cargo target folder
//! (`CARGO_TARGET_DIR`, else the workspace's `target`), bounded by `LUZ_CACHE_MAX_MB`
//! megabytes (512 when not set).

use std::path::{Path, PathBuf};

use luz_shader::tool::cache;

/// The cache folder for a run in the workspace at `root`.
fn folder(root: &Path) -> PathBuf {
    if let Some(dir) = std::env::var_os("LUZ_CACHE_DIR").filter(|d| !d.is_empty()) {
        return PathBuf::from(dir);
    }
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .filter(|d| !d.is_empty())
        .map_or_else(|| root.join("target"), PathBuf::from);
    target.join("luz-cache")
}

/// The tool cache on (`enabled`) or off for this process.
pub fn configure(enabled: bool, root: &Path) {
    let max_bytes = std::env::var("LUZ_CACHE_MAX_MB")
        .ok()
        .and_then(|mb| mb.trim().parse::<u64>().ok())
        .map_or(cache::DEFAULT_MAX_BYTES, |mb| mb << 20);
    cache::configure(enabled.then(|| folder(root)), max_bytes);
}
