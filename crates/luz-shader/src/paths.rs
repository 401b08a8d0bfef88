//! Paths compared as written, without the file system: the one lexical normalization that
//! the project file's checks and SARIF's relative URIs share.

use std::path::{Component, Path, PathBuf};

/// `path` with each `.` dropped and each `name/..` folded, the file system untouched: a
/// leading `..` is kept (`../a` is not `a`), and a `..` at the root is the root.
pub fn lexical(path: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for part in path.components() {
        match part {
            Component::CurDir => {}
            Component::ParentDir => match out.components().next_back() {
                Some(Component::Normal(_)) => {
                    out.pop();
                }
                Some(Component::RootDir | Component::Prefix(_)) => {}
                Some(Component::ParentDir | Component::CurDir) | None => out.push(".."),
            },
            other => out.push(other),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_fold_their_parent_and_a_leading_parent_stays() {
        for (path, folded) in [
            ("a/./b/../c", "a/c"),
            ("./a", "a"),
            ("a/..", ""),
            ("../a", "../a"),
            ("a/../../b", "../b"),
            ("../../a/..", "../.."),
            ("/a/../..", "/"),
            ("/../a", "/a"),
        ] {
            assert_eq!(lexical(Path::new(path)), PathBuf::from(folded), "{path}");
        }
    }
}
