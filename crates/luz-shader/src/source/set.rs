//! A folder of shader files read into memory.

use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};

use super::layout::Layout;
use super::memo::Memo;
use super::stage::Stage;
use crate::diagnostic::{Diagnostic, Location};
use crate::message::Message;

/// A folder of shader files, read into memory: entry points (`.vert`, `.frag`, `.comp`) and the
/// files they include (`.glsl`, or any other file an include names).
#[derive(Clone, Debug)]
pub struct ShaderSet {
    /// How the folder is shown in diagnostics (`shaders`, or the path a user gave).
    root: PathBuf,
    /// Files by path relative to the root, `/`-separated; their bytes as [`normalized`].
    files: BTreeMap<String, Vec<u8>>,
    /// Files that are symbolic links to a place outside the root, with their real path: not
    /// read, and refused where they are included.
    outside: BTreeMap<String, PathBuf>,
    /// What the set could not take, as diagnostics (a file name that is not UTF-8).
    problems: Vec<Diagnostic>,
    /// The include folders (`-I DIR`), as shown: their files are in `files` under
    /// [`include_key`]s, and only included, never entry points.
    include_dirs: Vec<PathBuf>,
    /// The real path of the shader root and of each include folder after it, when read from
    /// disk: where a `..` that leaves one root lands in another.
    /// With several roots, each one's real path and the name its files are keyed under, ahead
    /// of the folder that holds them (the key of a file a root links to is under the root).
    real_roots: Vec<(Option<usize>, PathBuf)>,
    real_named_roots: Vec<(PathBuf, String)>,
    /// The highest binding of each descriptor set in the shaders, by the defines they were
    /// expanded with ([`Self::cached_ceilings`]).
    ceilings: CeilingCache,
    /// The checks a run makes once rather than per permutation.
    memo: Memo,
    /// The stage of a file by glob, and the entry points left out.
    layout: Layout,
}

/// What starts the key of a file of an include folder: no file name under a root holds it.
const INCLUDE_MARK: char = '\0';

/// The highest binding of each descriptor set, by the defines the shaders were expanded with.
type Ceilings = std::collections::HashMap<Vec<(String, String)>, BTreeMap<u32, u32>>;

/// [`Ceilings`] shared by the threads of a run; a clone of the set gets a copy of its own.
#[derive(Debug, Default)]
struct CeilingCache(std::sync::Mutex<Ceilings>);

impl CeilingCache {
    fn lock(&self) -> std::sync::MutexGuard<'_, Ceilings> {
        self.0.lock().unwrap_or_else(|e| e.into_inner())
    }
}

impl Clone for CeilingCache {
    fn clone(&self) -> Self {
        CeilingCache(std::sync::Mutex::new(self.lock().clone()))
    }
}

/// The key of `rel` in the `i`th include folder.
pub fn include_key(i: usize, rel: &str) -> String {
    format!("{INCLUDE_MARK}{i}/{rel}")
}

/// A key as the root it is under (`None`: the shader root; `Some(i)`: the `i`th include
/// folder) and its path there.
pub fn split_key(key: &str) -> (Option<usize>, &str) {
    key.strip_prefix(INCLUDE_MARK)
        .and_then(|rest| rest.split_once('/'))
        .and_then(|(i, rel)| Some((Some(i.parse().ok()?), rel)))
        .unwrap_or((None, key))
}

/// Why [`ShaderSet::load`] failed: the file or folder, and the error.
#[derive(Debug)]
pub struct LoadError {
    pub path: PathBuf,
    pub error: std::io::Error,
}

impl fmt::Display for LoadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "cannot read {}: {}", self.path.display(), self.error)
    }
}

impl std::error::Error for LoadError {}

fn at(path: &Path) -> impl FnOnce(std::io::Error) -> LoadError + '_ {
    move |error| LoadError {
        path: path.to_path_buf(),
        error,
    }
}

/// A file's bytes as luz reads them: a leading UTF-8 byte-order mark dropped (as glslang does),
/// and a lone carriage return (old Mac line ends) made a line feed, which keeps every byte
/// offset and makes each such line a line for naga, glslang and the diagnostics alike.
pub fn normalized(mut bytes: Vec<u8>) -> Vec<u8> {
    if bytes.starts_with(b"\xEF\xBB\xBF") {
        bytes.drain(..3);
    }
    for i in 0..bytes.len() {
        if bytes[i] == b'\r' && bytes.get(i + 1) != Some(&b'\n') {
            bytes[i] = b'\n';
        }
    }
    bytes
}

/// `bytes` as text, each byte that is not UTF-8 written `\xNN` (a file name as shown).
fn escaped(bytes: &[u8]) -> String {
    let mut out = String::new();
    for chunk in bytes.utf8_chunks() {
        out.push_str(chunk.valid());
        for b in chunk.invalid() {
            out.push_str(&format!("\\x{b:02x}"));
        }
    }
    out
}

macro_rules! builtin_files {
    ($($name:literal),* $(,)?) => {
        &[$(($name, include_bytes!(concat!("../../../../shaders/", $name)))),*]
    };
}

/// The extensions of the files [`ShaderSet::load`] reads: entry points, and what they include.
pub const SOURCE_EXTENSIONS: &[&str] = &[
    "vert", "frag", "comp", "geom", "tesc", "tese", "task", "mesh", "rgen", "rint", "rahit",
    "rchit", "rmiss", "rcall", "glsl", "inc", "h",
];

/// The repository's shaders, compiled into the crate so that a built binary needs no checkout.
const BUILTIN: &[(&str, &[u8])] = builtin_files![
    "gouraud.frag",
    "gouraud.vert",
    "lighting.glsl",
    "lights_block.glsl",
    "material.glsl",
    "object.glsl",
    "override.frag",
    "phong.frag",
    "phong.vert",
    "phong_blinn.frag",
    "phong_cull.frag",
    "phong_half.frag",
    "phong_main.glsl",
    "probe.comp",
    "shade.glsl",
    "uber.frag",
];

impl ShaderSet {
    /// Reads the GLSL files under `dir` (recursively): entry points and the files they can
    /// include, by extension ([`SOURCE_EXTENSIONS`]). Hidden folders and `target/` are skipped,
    /// so that pointing at a project root does not read its build output. Symbolic links are
    /// resolved: one whose real path is outside `dir` is not read, and one to a folder is not
    /// followed. An error names the file or folder it happened on.
    pub fn load(dir: &Path) -> Result<ShaderSet, LoadError> {
        ShaderSet::load_with(dir, Layout::default())
    }

    /// [`ShaderSet::load`], with a project's `layout`: a file a stage glob matches is read and
    /// is an entry point whatever its extension; an excluded file is no entry point.
    pub fn load_with(dir: &Path, layout: Layout) -> Result<ShaderSet, LoadError> {
        let mut set = ShaderSet::from_files(dir, Vec::<(String, Vec<u8>)>::new());
        set.layout = layout;
        set.read_folder(dir, &|rel| rel.to_string())?;
        let real = std::fs::canonicalize(dir).map_err(at(dir))?;
        set.real_roots.push((None, real));
        Ok(set)
    }

    /// [`ShaderSet::load_with`] for several shader roots, each a folder under `base`: the files
    /// of each, keyed (and matched by the layout's globs) by their path under `base`
    /// (`shaders/a.frag`, `assets/glsl/b.frag`), and nothing else of `base`.
    pub fn load_roots(
        base: &Path,
        roots: &[PathBuf],
        layout: Layout,
    ) -> Result<ShaderSet, LoadError> {
        let mut set = ShaderSet::from_files(base, Vec::<(String, Vec<u8>)>::new());
        set.layout = layout;
        for root in roots {
            let prefix = root
                .strip_prefix(base)
                .ok()
                .and_then(|rel| {
                    rel.components()
                        .map(|c| c.as_os_str().to_str())
                        .collect::<Option<Vec<_>>>()
                })
                .map(|parts| parts.join("/"))
                .filter(|prefix| !prefix.is_empty())
                .ok_or_else(|| LoadError {
                    path: root.clone(),
                    error: std::io::Error::other(format!(
                        "a shader root is a folder under {}",
                        base.display()
                    )),
                })?;
            set.read_folder(root, &|rel| format!("{prefix}/{rel}"))?;
            let real = std::fs::canonicalize(root).map_err(at(root))?;
            set.real_named_roots.push((real, prefix));
        }
        let real = std::fs::canonicalize(base).map_err(at(base))?;
        set.real_roots.push((None, real));
        Ok(set)
    }

    /// Adds an include folder (`-I DIR`): its GLSL files, read as [`ShaderSet::load`] reads
    /// the root's, are what `#include <file>` finds, and what `#include "file"` finds when the
    /// including file's folder has no such file. Folders are searched in the order added.
    pub fn add_include_dir(&mut self, dir: &Path) -> Result<(), LoadError> {
        let i = self.include_dirs.len();
        self.include_dirs.push(dir.to_path_buf());
        self.read_folder(dir, &|rel| include_key(i, rel))?;
        let real = std::fs::canonicalize(dir).map_err(at(dir))?;
        self.real_roots.push((Some(i), real));
        Ok(())
    }

    /// The key of the file at the real path `real` (`..` resolved), under the first root it is
    /// in (the shader root first), if any is.
    pub fn key_of_real(&self, real: &Path) -> Option<String> {
        self.keys_of_real(real).into_iter().next()
    }

    /// Every key the file at the real path `real` has: one per root it is under (a file of an
    /// include folder inside the shader root has two).
    pub fn keys_of_real(&self, real: &Path) -> Vec<String> {
        let named = self.real_named_roots.iter().filter_map(|(dir, prefix)| {
            let rel = real.strip_prefix(dir).ok()?;
            let rel: Vec<&str> = std::iter::once(Some(prefix.as_str()))
                .chain(rel.components().map(|c| c.as_os_str().to_str()))
                .collect::<Option<_>>()?;
            Some(rel.join("/"))
        });
        named.chain(self.keys_under_roots(real)).collect()
    }

    /// [`ShaderSet::keys_of_real`] by the shader root's and include folders' real paths.
    fn keys_under_roots(&self, real: &Path) -> Vec<String> {
        self.real_roots
            .iter()
            .filter_map(|(root, dir)| {
                let rel = real.strip_prefix(dir).ok()?;
                let rel: Vec<&str> = rel
                    .components()
                    .map(|c| c.as_os_str().to_str())
                    .collect::<Option<_>>()?;
                let rel = rel.join("/");
                Some(root.map_or(rel.clone(), |i| include_key(i, &rel)))
            })
            .collect()
    }

    /// The real path of the root a key is under, when the set was read from disk.
    pub fn real_root_of(&self, root: Option<usize>) -> Option<&Path> {
        self.real_roots
            .iter()
            .find(|(r, _)| *r == root)
            .map(|(_, dir)| dir.as_path())
    }

    /// The include folders, as shown, in search order.
    pub fn include_dirs(&self) -> &[PathBuf] {
        &self.include_dirs
    }

    /// Reads the GLSL files under `dir` into the set, each under `key` of its path there.
    fn read_folder(&mut self, dir: &Path, key: &dyn Fn(&str) -> String) -> Result<(), LoadError> {
        let real_root = std::fs::canonicalize(dir).map_err(at(dir))?;
        let mut stack = vec![dir.to_path_buf()];
        while let Some(d) = stack.pop() {
            for entry in std::fs::read_dir(&d).map_err(at(&d))? {
                let entry = entry.map_err(at(&d))?;
                let path = entry.path();
                let kind = entry.file_type().map_err(at(&path))?;
                let name = entry.file_name().to_string_lossy().into_owned();
                if kind.is_dir() {
                    if !name.starts_with('.') && name != "target" {
                        stack.push(path);
                    }
                } else if name
                    .rsplit_once('.')
                    .is_some_and(|(_, ext)| SOURCE_EXTENSIONS.contains(&ext))
                    || self.staged_by_glob(dir, &path, key)
                {
                    self.add_file(dir, &real_root, &path, kind.is_symlink(), key)?;
                }
            }
        }
        Ok(())
    }

    /// Whether a stage glob of the layout names the file at `path` of the root `dir`, whose
    /// files are keyed by `key` (a file of an include folder: by its path there).
    fn staged_by_glob(&self, dir: &Path, path: &Path, key: &dyn Fn(&str) -> String) -> bool {
        !self.layout.is_default()
            && path
                .strip_prefix(dir)
                .ok()
                .and_then(|rel| rel.to_str())
                .is_some_and(|rel| {
                    let rel = rel.replace('\\', "/");
                    let name = match split_key(&key(&rel)) {
                        (None, name) => name.to_string(),
                        (Some(_), _) => rel,
                    };
                    self.layout.stage_by_glob(&name).is_some()
                })
    }

    /// Adds the file at `path` (under `dir`, whose real path is `real_root`).
    fn add_file(
        &mut self,
        dir: &Path,
        real_root: &Path,
        path: &Path,
        is_link: bool,
        key: &dyn Fn(&str) -> String,
    ) -> Result<(), LoadError> {
        let rel_path = path.strip_prefix(dir).expect("entry under its folder");
        let Some(rel) = rel_path
            .components()
            .map(|c| c.as_os_str().to_str())
            .collect::<Option<Vec<_>>>()
            .map(|parts| parts.join("/"))
        else {
            self.problems.push(self.bad_name(dir, rel_path));
            return Ok(());
        };
        let rel = key(&rel);
        if is_link {
            let real = std::fs::canonicalize(path).map_err(at(path))?;
            if !real.starts_with(real_root) {
                self.outside.insert(rel, real);
                return Ok(());
            }
            if real.is_dir() {
                return Ok(());
            }
        }
        let bytes = std::fs::read(path).map_err(at(path))?;
        self.files.insert(rel, normalized(bytes));
        Ok(())
    }

    /// A file whose name is not UTF-8, as a diagnostic: shown with its bytes escaped, and with
    /// its real path for SARIF's URI.
    fn bad_name(&self, dir: &Path, rel: &Path) -> Diagnostic {
        let shown = self.display_path(&escaped(rel.as_os_str().as_encoded_bytes()));
        let mut location = Location::new(shown.clone(), 1, 1, 0..0);
        location.os_path = Some(dir.join(rel));
        Diagnostic::error(Message::FileNameNotUtf8 { shown }).at(location)
    }

    /// What the set could not take, as diagnostics for the report (a file name that is not
    /// UTF-8: it is not read, and reported rather than skipped).
    pub fn problems(&self) -> &[Diagnostic] {
        &self.problems
    }

    /// The repository's own shaders (`shaders/`), as compiled into this crate.
    pub fn builtin() -> ShaderSet {
        ShaderSet {
            root: PathBuf::from("shaders"),
            files: BUILTIN
                .iter()
                .map(|(name, bytes)| (name.to_string(), normalized(bytes.to_vec())))
                .collect(),
            outside: BTreeMap::new(),
            problems: Vec::new(),
            include_dirs: Vec::new(),
            real_roots: Vec::new(),
            real_named_roots: Vec::new(),
            ceilings: Default::default(),
            memo: Memo::default(),
            layout: Layout::default(),
        }
    }

    /// A set made from in-memory files (for tests and tools).
    pub fn from_files<I, S, B>(root: impl Into<PathBuf>, files: I) -> ShaderSet
    where
        I: IntoIterator<Item = (S, B)>,
        S: Into<String>,
        B: Into<Vec<u8>>,
    {
        ShaderSet {
            root: root.into(),
            files: files
                .into_iter()
                .map(|(s, b)| (s.into(), normalized(b.into())))
                .collect(),
            outside: BTreeMap::new(),
            problems: Vec::new(),
            include_dirs: Vec::new(),
            real_roots: Vec::new(),
            real_named_roots: Vec::new(),
            ceilings: Default::default(),
            memo: Memo::default(),
            layout: Layout::default(),
        }
    }

    /// What the run has checked once ([`Memo`]).
    pub(super) fn memo(&self) -> &Memo {
        &self.memo
    }

    /// The highest binding of each descriptor set in the set's shaders expanded with `defines`
    /// ([`crate::source::bindings::ceilings`]), computed by `compute` the first time.
    pub fn cached_ceilings(
        &self,
        defines: &[(String, String)],
        compute: impl FnOnce() -> BTreeMap<u32, u32>,
    ) -> BTreeMap<u32, u32> {
        let cached = |c: &Ceilings| c.get(defines).cloned();
        if let Some(c) = cached(&self.ceilings.lock()) {
            return c;
        }
        // Computed outside the lock: two threads may both compute it, to the same value.
        let computed = compute();
        self.ceilings
            .lock()
            .insert(defines.to_vec(), computed.clone());
        computed
    }

    /// Every file of the set, by its key (a path under the root, or an include folder's), with
    /// its bytes; in key order.
    pub fn files(&self) -> impl Iterator<Item = (&str, &[u8])> {
        self.files.iter().map(|(k, v)| (k.as_str(), v.as_slice()))
    }

    /// The same files, named under `label` in diagnostics (`shaders` rather than an absolute path).
    pub fn shown_as(mut self, label: impl Into<PathBuf>) -> ShaderSet {
        self.root = label.into();
        self
    }

    /// The same files, the include folders named under `labels` in diagnostics (in order).
    pub fn shown_include_dirs_as(mut self, labels: &[&str]) -> ShaderSet {
        for (dir, label) in self.include_dirs.iter_mut().zip(labels) {
            *dir = PathBuf::from(label);
        }
        self
    }

    pub fn root(&self) -> &Path {
        &self.root
    }

    /// The shader root as messages name it: "the shader root `shaders`", or with several,
    /// "the shader roots `engine/shaders`, `game/shaders`".
    pub fn root_shown(&self) -> String {
        if self.real_named_roots.is_empty() {
            return format!("the shader root `{}`", self.root.display());
        }
        let roots: Vec<String> = self
            .real_named_roots
            .iter()
            .map(|(_, prefix)| format!("`{}`", self.display_path(prefix)))
            .collect();
        format!("the shader roots {}", roots.join(", "))
    }

    /// The entry points, sorted by path: every file whose extension or stage glob names a
    /// stage, and that is not excluded (those that link outside the root too: they are
    /// reported, not skipped).
    pub fn entry_points(&self) -> Vec<(String, Stage)> {
        let mut out: Vec<(String, Stage)> = self
            .files
            .keys()
            .chain(self.outside.keys())
            .filter(|p| split_key(p).0.is_none())
            .filter_map(|p| self.layout.stage_of(p).map(|s| (p.clone(), s)))
            .collect();
        out.sort();
        out
    }

    /// The stage of the entry point at `path` (relative to the root): by the layout's globs,
    /// else by its extension; `None` for a file that is no entry point.
    pub fn stage_of(&self, path: &str) -> Option<Stage> {
        self.layout.stage_of(path)
    }

    /// The real path of a file that is a symbolic link to a place outside the root.
    pub fn outside_root(&self, rel: &str) -> Option<&Path> {
        self.outside.get(rel).map(PathBuf::as_path)
    }

    /// A file's bytes by its path relative to the root.
    pub fn file(&self, rel: &str) -> Option<&[u8]> {
        self.files.get(rel).map(Vec::as_slice)
    }

    /// How a file of the set is named in diagnostics: the root joined with its relative path.
    pub fn display_path(&self, rel: &str) -> String {
        let (root, rel) = match split_key(rel) {
            (Some(i), rel) => (self.include_dirs.get(i).unwrap_or(&self.root), rel),
            (None, rel) => (&self.root, rel),
        };
        let root = root.to_string_lossy();
        if root.is_empty() || root == "." {
            rel.to_string()
        } else {
            format!("{}/{}", root.trim_end_matches('/'), rel)
        }
    }

    /// The key of the file shown as `shown` ([`ShaderSet::display_path`]), if it is one of the
    /// set's.
    pub fn key_of_shown(&self, shown: &str) -> Option<String> {
        let under = |root: &Path, key: &dyn Fn(&str) -> String| {
            let root = root.to_string_lossy();
            let rel = if root.is_empty() || root == "." {
                Some(shown)
            } else {
                shown
                    .strip_prefix(root.trim_end_matches('/'))
                    .and_then(|r| r.strip_prefix('/'))
            }?;
            let key = key(rel);
            self.files.contains_key(&key).then_some(key)
        };
        under(&self.root, &|rel| rel.to_string()).or_else(|| {
            (0..self.include_dirs.len())
                .find_map(|i| under(&self.include_dirs[i], &|rel| include_key(i, rel)))
        })
    }

    /// A file's text, as it is shown in diagnostics (invalid UTF-8 replaced).
    pub fn text_lossy(&self, rel: &str) -> Option<String> {
        self.file(rel)
            .map(|b| String::from_utf8_lossy(b).into_owned())
    }
}
