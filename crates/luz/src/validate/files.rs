//! `validate FILE…`: only the entry points that those files are or include, as a pre-commit
//! hook passes the staged files. A file that is not under the project's shader root or its
//! include folders (a script, a deleted file) selects nothing.

use std::path::PathBuf;

use luz_shader::source::expand;
use luz_shader::{Entry, ShaderSet};

/// The entries of `set` that `files` select: every entry when none is given; else each entry
/// point that is one of them or whose expansion includes one of them.
pub fn selected(set: &ShaderSet, entries: Vec<Entry>, files: &[PathBuf]) -> Vec<Entry> {
    if files.is_empty() {
        return entries;
    }
    let keys: Vec<String> = files
        .iter()
        .filter_map(|f| std::fs::canonicalize(f).ok())
        .flat_map(|real| set.keys_of_real(&real))
        .collect();
    entries
        .into_iter()
        .filter(|e| {
            keys.contains(&e.path)
                || expand(set, &e.path, &[])
                    .is_ok_and(|x| x.files().iter().any(|f| keys.contains(f)))
        })
        .collect()
}
