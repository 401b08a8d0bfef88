//! What the tests of luz's crates share: where the repository is ([`root`], [`path`]) and the
//! shader fixtures with their expectations ([`expect`], [`fixtures`], [`fixture`]).
//!
//! A dev-dependency only: the tidy test (`xtask/tests/tidy.rs`) fails if a crate depends on it
//! otherwise.

pub mod expect;

use std::path::{Path, PathBuf};

use expect::Fixture;

/// The repository root (the workspace's folder), absolute.
pub fn root() -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    root.canonicalize()
        .unwrap_or_else(|e| panic!("{}: {e}", root.display()))
}

/// `relative` (written with `/`) under the repository root: `path("scenes/practica2.toml")`.
pub fn path(relative: &str) -> PathBuf {
    root().join(relative)
}

/// The folder `from` copied to `to`, recursively (panics on any failure).
pub fn copy_tree(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_tree(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), &target).unwrap();
        }
    }
}

/// The fixtures of `tests/fixtures/<kind>/`, each with its `expect.toml`, sorted by name
/// ([`expect::fixtures`]).
pub fn fixtures(kind: &str) -> Vec<Fixture> {
    expect::fixtures(&root(), kind)
}

/// The fixture `name` of `tests/fixtures/<kind>/`.
pub fn fixture(kind: &str, name: &str) -> Fixture {
    fixtures(kind)
        .into_iter()
        .find(|f| f.name == name)
        .unwrap_or_else(|| panic!("no fixture tests/fixtures/{kind}/{name}"))
}
