//! `validate FILE…`: only the entry points that those files are or include, as a pre-commit
//! hook passes the staged files. A folder selects the entry points under it; the project file
//! selects every one; a file that is not under the project's shader root or its include
//! folders (a script) selects nothing, and one that does not exist is refused.

use std::path::{Path, PathBuf};

use luz_shader::source::expand;
use luz_shader::{Entry, ShaderSet};

use crate::error::CommandError;

/// The entries of `set` that `files` select: every entry when none is given.
pub fn selected(
    set: &ShaderSet,
    entries: Vec<Entry>,
    files: &[PathBuf],
    project_file: Option<&Path>,
) -> Result<Vec<Entry>, CommandError> {
    if files.is_empty() {
        return Ok(entries);
    }
    let project_file = project_file.and_then(|f| std::fs::canonicalize(f).ok());
    let mut keys = Vec::new();
    let mut folders = Vec::new();
    for file in files {
        let real = std::fs::canonicalize(file)
            .map_err(|e| CommandError::usage(format!("{}: cannot read it: {e}", file.display())))?;
        if Some(&real) == project_file.as_ref() {
            return Ok(entries);
        }
        if real.is_dir() {
            folders.extend(set.keys_of_real(&real));
        } else {
            keys.extend(set.keys_of_real(&real));
        }
    }
    let under = |path: &str| {
        folders
            .iter()
            .any(|f: &String| f.is_empty() || path.starts_with(&format!("{f}/")))
    };
    Ok(entries
        .into_iter()
        .filter(|e| {
            keys.contains(&e.path)
                || under(&e.path)
                || expand(set, &e.path, &[])
                    .is_ok_and(|x| x.files().iter().any(|f| keys.contains(f)))
        })
        .collect())
}
