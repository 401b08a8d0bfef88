//! Shader sources: a folder of GLSL files, `#include` resolution and the line map.
//!
//! naga's GLSL front end has no `#include`, so a shader is expanded here into one translation
//! unit before naga sees it. Every line of the expanded text remembers where it came from, so that
//! a diagnostic against the expanded text points at the original file, line and column.

use std::collections::BTreeMap;
use std::fmt;
use std::ops::Range;
use std::path::{Component, Path, PathBuf};
use std::sync::OnceLock;

use crate::code::Code;
use crate::diagnostic::{Diagnostic, Location};
use crate::scan;

/// The stage of an entry-point shader, from its extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Stage {
    Vertex,
    Fragment,
    Compute,
}

impl Stage {
    /// The stage of a file named `*.vert`, `*.frag` or `*.comp`; `None` for anything else
    /// (`*.glsl` files are only included).
    pub fn from_path(path: &str) -> Option<Stage> {
        match path.rsplit_once('.')?.1 {
            "vert" => Some(Stage::Vertex),
            "frag" => Some(Stage::Fragment),
            "comp" => Some(Stage::Compute),
            _ => None,
        }
    }

    pub fn naga(self) -> naga::ShaderStage {
        match self {
            Stage::Vertex => naga::ShaderStage::Vertex,
            Stage::Fragment => naga::ShaderStage::Fragment,
            Stage::Compute => naga::ShaderStage::Compute,
        }
    }

    /// The extension glslangValidator infers the stage from.
    pub fn extension(self) -> &'static str {
        match self {
            Stage::Vertex => "vert",
            Stage::Fragment => "frag",
            Stage::Compute => "comp",
        }
    }
}

impl fmt::Display for Stage {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Stage::Vertex => "vertex",
            Stage::Fragment => "fragment",
            Stage::Compute => "compute",
        })
    }
}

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
        &[$(($name, include_bytes!(concat!("../../../shaders/", $name)))),*]
    };
}

/// The extensions of the files [`ShaderSet::load`] reads: entry points, and what they include.
pub const SOURCE_EXTENSIONS: &[&str] = &[
    "vert", "frag", "comp", "glsl", "geom", "tesc", "tese", "inc", "h",
];

/// The repository's shaders, compiled into the crate so that a built binary needs no checkout.
const BUILTIN: &[(&str, &[u8])] = builtin_files![
    "gouraud.frag",
    "gouraud.vert",
    "lighting.glsl",
    "lights_block.glsl",
    "material.glsl",
    "object.glsl",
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
        let real_root = std::fs::canonicalize(dir).map_err(at(dir))?;
        let mut set = ShaderSet::from_files(dir, Vec::<(String, Vec<u8>)>::new());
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
                {
                    set.add_file(dir, &real_root, &path, kind.is_symlink())?;
                }
            }
        }
        Ok(set)
    }

    /// Adds the file at `path` (under `dir`, whose real path is `real_root`).
    fn add_file(
        &mut self,
        dir: &Path,
        real_root: &Path,
        path: &Path,
        is_link: bool,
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
        Diagnostic::error(
            Code::NotUtf8,
            format!(
                "the file name `{shown}` is not valid UTF-8: luz names every file in its reports, so it does not read this one; rename it"
            ),
        )
        .at(location)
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
        }
    }

    /// The same files, named under `label` in diagnostics (`shaders` rather than an absolute path).
    pub fn shown_as(mut self, label: impl Into<PathBuf>) -> ShaderSet {
        self.root = label.into();
        self
    }

    pub fn root(&self) -> &Path {
        &self.root
    }

    /// The entry points, sorted by path: every `.vert`, `.frag` and `.comp` file (those that
    /// link outside the root too: they are reported, not skipped).
    pub fn entry_points(&self) -> Vec<(String, Stage)> {
        let mut out: Vec<(String, Stage)> = self
            .files
            .keys()
            .chain(self.outside.keys())
            .filter_map(|p| Stage::from_path(p).map(|s| (p.clone(), s)))
            .collect();
        out.sort();
        out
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
        let root = self.root.to_string_lossy();
        if root.is_empty() || root == "." {
            rel.to_string()
        } else {
            format!("{}/{}", root.trim_end_matches('/'), rel)
        }
    }

    /// A file's text, as it is shown in diagnostics (invalid UTF-8 replaced).
    pub fn text_lossy(&self, rel: &str) -> Option<String> {
        self.file(rel)
            .map(|b| String::from_utf8_lossy(b).into_owned())
    }
}

/// Where one line of an expanded source came from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum LineOrigin {
    /// Line `line` (1-based) of a file of the set.
    File { file: String, line: u32 },
    /// A line the expansion wrote itself (a `#define` of the permutation).
    Define,
}

/// Lines of the expanded text that come one after the other from one file (or that the
/// expansion wrote): the line map holds one run per included stretch, not one entry per line.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Run {
    /// The run's first line, a 0-based index into the expanded text's lines.
    first: usize,
    /// Where that line came from: a file (its index in [`Expanded::files`]) and its 1-based
    /// line, the run's later lines following it; `None` for lines the expansion wrote.
    origin: Option<(u32, u32)>,
}

/// The expanded text of one shader, with the origin of each of its lines.
#[derive(Clone, Debug)]
pub struct Expanded {
    /// The entry point's path relative to the root.
    pub entry: String,
    pub text: String,
    /// The defines the expansion wrote after `#version`.
    pub defines: Vec<(String, String)>,
    /// The files the lines came from, each once.
    files: Vec<String>,
    /// The line map, in the order of the text: each line belongs to the last run that starts
    /// at or before it.
    runs: Vec<Run>,
    /// The byte offset of each line's start (the text is within a few times
    /// [`scan::MAX_EXPANDED_BYTES`], so an offset fits in 32 bits).
    line_starts: Vec<u32>,
    /// How many `#include` directives the expansion resolved.
    includes: usize,
    /// [`Expanded::text`] with comments blanked ([`scan::code_text`]), made once when a scan
    /// first asks for it.
    code: OnceLock<String>,
}

impl Expanded {
    /// Maps a byte range of the expanded text to a location in an original file, with the
    /// column and range counted in that file. `set` supplies the file's display path.
    pub fn locate(&self, set: &ShaderSet, range: Range<usize>) -> Location {
        let start = range.start.min(self.text.len());
        let line_index = match self.line_starts.binary_search(&(start as u32)) {
            Ok(i) => i,
            Err(0) => return Location::new(set.display_path(&self.entry), 1, 1, 0..0),
            Err(i) => i - 1,
        };
        let line_start = self.line_start(line_index);
        let line_text = self.line_text(line_index);
        let col_bytes = start - line_start;
        let len = range.end.saturating_sub(range.start).max(1);
        let len = len.min(line_text.len().saturating_sub(col_bytes).max(1));
        match self.origin(line_index) {
            Some((file, line)) => {
                let original = set.file(file).unwrap_or_default();
                let original_line_start = byte_line_offset(original, line);
                Location::new(
                    set.display_path(file),
                    line,
                    column_of(line_text, col_bytes),
                    original_line_start + col_bytes..original_line_start + col_bytes + len,
                )
            }
            // A line luz wrote: the place it was written at, the entry point's `#version`
            // line (or its first line), never a file that does not exist.
            None => {
                let run = self.run_of(line_index);
                let version = self.runs[..run]
                    .iter()
                    .rposition(|r| r.origin.is_some())
                    .map(|r| self.runs[r + 1].first - 1);
                match version {
                    Some(i) => {
                        let at = self.line_start(i);
                        self.locate(set, at..at + self.line_text(i).len())
                    }
                    None => Location::new(set.display_path(&self.entry), 1, 1, 0..0),
                }
            }
        }
    }

    /// The number of lines of the expanded text.
    fn line_count(&self) -> usize {
        self.line_starts.len()
    }

    /// The byte offset where line `index` (0-based) starts.
    fn line_start(&self, index: usize) -> usize {
        self.line_starts[index] as usize
    }

    /// The index of the run line `index` (0-based) belongs to.
    fn run_of(&self, index: usize) -> usize {
        self.runs.partition_point(|r| r.first <= index) - 1
    }

    /// Where line `index` (0-based) came from: its file and 1-based line, `None` for a line
    /// the expansion wrote.
    fn origin(&self, index: usize) -> Option<(&str, u32)> {
        let run = self.runs[self.run_of(index)];
        let (file, line) = run.origin?;
        Some((
            &self.files[file as usize],
            line + (index - run.first) as u32,
        ))
    }

    /// The text with comments blanked, byte for byte ([`scan::code_text`]).
    fn code(&self) -> &str {
        self.code.get_or_init(|| scan::code_text(&self.text))
    }

    /// The text naga parses: [`Expanded::text`] with each use of a define luz wrote replaced
    /// by its value in place ([`scan::substitute_defines`]), so that every byte keeps its
    /// offset and an error on a line that uses a light define is placed on that line.
    pub fn naga_text(&self) -> String {
        if self.defines.is_empty() {
            return self.text.clone();
        }
        let mut out = String::with_capacity(self.text.len());
        let mut run = 0;
        for (i, (line, code)) in scan::lines(&self.text)
            .zip(scan::lines(self.code()))
            .enumerate()
        {
            while self.runs.get(run + 1).is_some_and(|r| r.first <= i) {
                run += 1;
            }
            match self.runs[run].origin {
                None => out.push_str(line),
                Some(_) => out.push_str(&scan::substitute_defines(line, code, &self.defines)),
            }
            out.push('\n');
        }
        out
    }

    /// The first token of the code (comments left out) for which `is` holds.
    pub fn find_token(&self, set: &ShaderSet, is: impl Fn(&str) -> bool) -> Option<Location> {
        // No token spans a line end, so the text's tokens are its lines' tokens.
        let (start, t) = scan::token_iter(self.code()).find(|(_, t)| is(t))?;
        Some(self.locate(set, start..start + t.len()))
    }

    /// Where an error that names no place of its own is shown: the entry point's `main`
    /// (`void main(`), or else the entry point's first line.
    pub fn best_place(&self, set: &ShaderSet) -> Location {
        let mut line_start = 0;
        for line in self.code().split_inclusive('\n') {
            let toks = scan::tokens(line);
            let at_main = toks
                .windows(3)
                .find(|w| w[0].1 == "void" && w[1].1 == "main" && w[2].1 == "(");
            if let Some(w) = at_main {
                let start = line_start + w[1].0;
                return self.locate(set, start..start + 4);
            }
            line_start += line.len();
        }
        // `void` and `main` on lines of their own.
        self.find_token(set, |t| t == "main")
            .unwrap_or_else(|| Location::new(set.display_path(&self.entry), 1, 1, 0..0))
    }

    /// The light defines (of `names`) that the shader's own files set unconditionally, with
    /// their values ([`scan::fixed_defines`]).
    pub fn fixed_defines(&self, names: &[&str]) -> Vec<(String, String)> {
        scan::fixed_defines(self.code(), names)
    }

    /// The stated bounds of [`scan`]: nesting depth, operands of one expression, macro
    /// expansion. The first one exceeded, as an error at the place it was exceeded.
    pub fn check_bounds(&self, set: &ShaderSet) -> Result<(), Box<Diagnostic>> {
        let code = self.code();
        let at = |(line, col): (usize, usize)| {
            let start = self.line_start(line) + col;
            self.locate(set, start..start + 1)
        };
        let refuse = |message: String, place| {
            Err(Box::new(
                Diagnostic::error(Code::Limit, message).at(at(place)),
            ))
        };
        match scan::excess(code, scan::MAX_NESTING, scan::MAX_OPERANDS) {
            Some((scan::Excess::Nesting, place)) => {
                return refuse(
                    format!(
                        "brackets nest deeper than luz's limit of {} levels here (naga's parser recurses once per level): split the expression",
                        scan::MAX_NESTING
                    ),
                    place,
                );
            }
            Some((scan::Excess::Operands, place)) => {
                return refuse(
                    format!(
                        "this statement passes luz's limit of {} operands here (naga recurses once per operand): split it into several",
                        scan::MAX_OPERANDS
                    ),
                    place,
                );
            }
            Some((scan::Excess::Braces, place)) => {
                return refuse(
                    format!(
                        "this shader opens more than luz's limit of {} braces here (naga holds several hundred bytes for each block): split it",
                        scan::MAX_BRACES
                    ),
                    place,
                );
            }
            None => {}
        }
        if let Some(line) = scan::macro_bomb(code, scan::MAX_MACRO_TOKENS) {
            return refuse(
                format!(
                    "macro expansion adds more than luz's limit of {} tokens (beyond those written) by this line: a macro that uses another twice doubles with each level",
                    scan::MAX_MACRO_TOKENS
                ),
                (line, 0),
            );
        }
        Ok(())
    }

    /// The origin of a 1-based line of the expanded text (glslangValidator reports those).
    pub fn origin_of_line(&self, line: u32) -> Option<LineOrigin> {
        let index = (line as usize).checked_sub(1)?;
        if index >= self.line_count() {
            return None;
        }
        Some(match self.origin(index) {
            Some((file, line)) => LineOrigin::File {
                file: file.to_string(),
                line,
            },
            None => LineOrigin::Define,
        })
    }

    /// The byte range of a 1-based line of the expanded text, without its newline.
    pub fn line_range(&self, line: u32) -> Option<Range<usize>> {
        let i = (line as usize).checked_sub(1)?;
        let start = *self.line_starts.get(i)? as usize;
        Some(start..start + self.line_text(i).len())
    }

    fn line_text(&self, index: usize) -> &str {
        let start = self.line_start(index);
        let end = self
            .line_starts
            .get(index + 1)
            .map_or(self.text.len(), |&s| s as usize);
        self.text[start..end].trim_end_matches(['\n', '\r'])
    }

    /// Whether the expanded text (with any defines) names `identifier` as a whole word outside
    /// comments.
    pub fn mentions(&self, identifier: &str) -> bool {
        let code = self.code();
        let bytes = code.as_bytes();
        let is_ident = |b: u8| b.is_ascii_alphanumeric() || b == b'_';
        code.match_indices(identifier).any(|(i, m)| {
            let before = i.checked_sub(1).map(|j| bytes[j]);
            let after = bytes.get(i + m.len()).copied();
            !before.is_some_and(is_ident) && !after.is_some_and(is_ident)
        })
    }
}

/// The 1-based character column of byte offset `col_bytes` in `line`.
fn column_of(line: &str, col_bytes: usize) -> u32 {
    let col_bytes = col_bytes.min(line.len());
    let mut end = col_bytes;
    while !line.is_char_boundary(end) {
        end -= 1;
    }
    line[..end].chars().count() as u32 + 1
}

/// The byte offset where 1-based `line` starts in `bytes`.
fn byte_line_offset(bytes: &[u8], line: u32) -> usize {
    if line <= 1 {
        return 0;
    }
    bytes
        .iter()
        .enumerate()
        .filter(|&(_, &b)| b == b'\n')
        .nth(line as usize - 2)
        .map_or(bytes.len(), |(i, _)| i + 1)
}

/// Expands `entry`: resolves its includes and writes `defines` as `#define` lines right after
/// its `#version` line. Include paths are relative to the including file; a path that leaves
/// the shader root, a missing file, an include cycle, a file that is not UTF-8 and an empty
/// entry point are errors located at the offending line.
pub fn expand(
    set: &ShaderSet,
    entry: &str,
    defines: &[(String, String)],
) -> Result<Expanded, Box<Diagnostic>> {
    let mut out = Expanded::empty(entry, defines);
    if let Some(real) = set.outside_root(entry) {
        return Err(Box::new(outside_root(set, entry, real, None)));
    }
    let text = read_utf8(set, entry, None)?;
    // One line start per line of the entry point at least (its includes add theirs).
    out.line_starts
        .reserve(text.bytes().filter(|&b| b == b'\n').count() + 1);
    if text.trim().is_empty() {
        return Err(Box::new(
            Diagnostic::error(
                Code::EmptyFile,
                format!(
                    "`{}` is empty: a shader needs at least `#version 450` and a `main` function",
                    set.display_path(entry)
                ),
            )
            .at(Location::new(set.display_path(entry), 1, 1, 0..0)),
        ));
    }
    let mut stack = vec![entry.to_string()];
    let mut pending_defines = Some(defines);
    expand_into(set, entry, text, &mut stack, &mut pending_defines, &mut out)?;
    if let Some(defines) = pending_defines {
        // No `#version` line: put the defines first, naga reports the missing version.
        let mut with_defines = Expanded::empty(entry, defines);
        for (name, value) in defines {
            push_line(&mut with_defines, &format!("#define {name} {value}"), None);
        }
        let (bytes, lines) = (with_defines.text.len(), with_defines.line_count());
        with_defines.text.push_str(&out.text);
        with_defines
            .line_starts
            .extend(out.line_starts.iter().map(|&s| s + bytes as u32));
        with_defines.runs.extend(out.runs.iter().map(|r| Run {
            first: r.first + lines,
            ..*r
        }));
        with_defines.files = out.files;
        return Ok(with_defines);
    }
    Ok(out)
}

impl Expanded {
    fn empty(entry: &str, defines: &[(String, String)]) -> Expanded {
        Expanded {
            entry: entry.to_string(),
            text: String::new(),
            defines: defines.to_vec(),
            files: Vec::new(),
            runs: Vec::new(),
            line_starts: Vec::new(),
            includes: 0,
            code: OnceLock::new(),
        }
    }

    /// The index of `file` in [`Expanded::files`], added if it is not there yet.
    fn file_id(&mut self, file: &str) -> u32 {
        let id = match self.files.iter().position(|f| f == file) {
            Some(id) => id,
            None => {
                self.files.push(file.to_string());
                self.files.len() - 1
            }
        };
        id as u32
    }
}

/// Appends `line` (and a line end) to the text, from `origin` (a file's index and 1-based
/// line, or `None` for a line the expansion writes): the last run goes on when the line
/// follows it, else a new one starts.
fn push_line(out: &mut Expanded, line: &str, origin: Option<(u32, u32)>) {
    mark_line(out, out.text.len(), origin);
    out.text.push_str(line);
    out.text.push('\n');
}

/// Marks the next line of the expanded text, which starts at byte `start` (its text is pushed
/// by the caller), in the line map.
fn mark_line(out: &mut Expanded, start: usize, origin: Option<(u32, u32)>) {
    let index = out.line_count();
    // Within u32: a line longer than the expansion bound is refused before it is pushed.
    out.line_starts.push(start as u32);
    let goes_on = out.runs.last().is_some_and(|r| match (r.origin, origin) {
        (Some((file, first)), Some((f, l))) => {
            f == file && u64::from(l) == u64::from(first) + (index - r.first) as u64
        }
        (None, None) => true,
        _ => false,
    });
    if !goes_on {
        out.runs.push(Run {
            first: index,
            origin,
        });
    }
}

fn expand_into(
    set: &ShaderSet,
    file: &str,
    text: &str,
    stack: &mut Vec<String>,
    pending_defines: &mut Option<&[(String, String)]>,
    out: &mut Expanded,
) -> Result<(), Box<Diagnostic>> {
    let mut in_block = false;
    let file_id = out.file_id(file);
    out.text.reserve(text.len());
    // The lines of `text` from `copied_from` to the current one: marked in the line map, to
    // be copied into the expanded text at once (each ends in `\n`, as the expansion's lines do).
    let mut copied_from: Option<usize> = None;
    let flush = |out: &mut Expanded, copied_from: &mut Option<usize>, to: usize| {
        if let Some(from) = copied_from.take() {
            out.text.push_str(&text[from..to]);
        }
    };
    let mut lines = scan::lines_at(text);
    let mut line_no = 0u32;
    loop {
        if !in_block {
            let at = lines.offset();
            let next = mark_plain_lines(out, text, at, &mut copied_from, (file_id, &mut line_no));
            lines.skip_to(next);
        }
        let Some((line_start, line)) = lines.next() else {
            break;
        };
        line_no += 1;
        let here = |col_bytes: usize, len: usize| {
            let start = line_start + col_bytes;
            Location::new(
                set.display_path(file),
                line_no,
                column_of(line, col_bytes),
                start..start + len,
            )
        };
        let expanded_len = out.text.len() + copied_from.map_or(0, |from| line_start - from);
        if expanded_len > scan::MAX_EXPANDED_BYTES
            || line.len() > scan::MAX_EXPANDED_BYTES
            || out.includes > scan::MAX_INCLUDES
        {
            return Err(Box::new(too_large(set, stack, here(0, line.len()))));
        }
        // Comments blanked, so that an `#include` inside `/* */` is no directive.
        let code = scan::blank_comments(line, &mut in_block);
        let include = parse_include(&code);
        let line_end = line_start + line.len();
        if include.is_none() && text.as_bytes().get(line_end) == Some(&b'\n') {
            // A line as it is in the file: marked now, copied with its neighbours.
            let from = *copied_from.get_or_insert(line_start);
            mark_line(
                out,
                out.text.len() + line_start - from,
                Some((file_id, line_no)),
            );
        } else {
            flush(out, &mut copied_from, line_start);
        }
        match include {
            None => {
                if copied_from.is_none() {
                    push_line(out, line, Some((file_id, line_no)));
                }
                if pending_defines.is_some() && code.trim_start().starts_with("#version") {
                    flush(out, &mut copied_from, line_end + 1);
                    for (name, value) in pending_defines.take().unwrap_or_default() {
                        push_line(out, &format!("#define {name} {value}"), None);
                    }
                }
            }
            Some(Err(col)) => {
                return Err(Box::new(Diagnostic::error(
                    Code::Include,
                    "malformed `#include`: expected `#include \"file\"` (a path in double quotes, relative to the including file)",
                )
                .at(here(col, line.len() - col))));
            }
            Some(Ok(include)) => {
                let target = match resolve(file, include.path) {
                    Some(t) => t,
                    None => {
                        return Err(Box::new(Diagnostic::error(
                            Code::Include,
                            format!(
                                "`#include \"{}\"` leaves the shader root `{}`: includes must stay inside it",
                                include.path,
                                set.root().display()
                            ),
                        )
                        .at(here(include.column, include.path.len() + 2))));
                    }
                };
                if let Some(pos) = stack.iter().position(|f| *f == target) {
                    let mut chain: Vec<String> =
                        stack[pos..].iter().map(|f| set.display_path(f)).collect();
                    chain.push(set.display_path(&target));
                    return Err(Box::new(
                        Diagnostic::error(
                            Code::IncludeCycle,
                            format!("include cycle: {}", chain.join(" → ")),
                        )
                        .at(here(include.column, include.path.len() + 2)),
                    ));
                }
                out.includes += 1;
                let here_include = here(include.column, include.path.len() + 2);
                if let Some(real) = set.outside_root(&target) {
                    return Err(Box::new(outside_root(
                        set,
                        &target,
                        real,
                        Some(here_include),
                    )));
                }
                if set.file(&target).is_none() {
                    return Err(Box::new(
                        Diagnostic::error(
                            Code::Include,
                            format!(
                                "cannot find `{}` (included as \"{}\")",
                                set.display_path(&target),
                                include.path
                            ),
                        )
                        .at(here(include.column, include.path.len() + 2)),
                    ));
                }
                let included = read_utf8(
                    set,
                    &target,
                    Some(here(include.column, include.path.len() + 2)),
                )?;
                stack.push(target.clone());
                expand_into(set, &target, included, stack, pending_defines, out)?;
                stack.pop();
                if in_block {
                    // The include's line opens a comment that goes on: so does the expansion.
                    push_line(out, "/*", Some((file_id, line_no)));
                }
            }
        }
    }
    flush(out, &mut copied_from, text.len());
    Ok(())
}

/// Marks the lines of `text` from `at` on that can hold no directive and no comment (no `#`,
/// `/` or `\r`) and end in `\n`, while they are within the expansion's bounds: a shader of
/// millions of lines is mostly those, and they are copied later with their neighbours (from
/// `copied_from`). `line` is the file's index and its last line marked. Returns where the
/// first other line starts; that one takes the way of every line.
fn mark_plain_lines(
    out: &mut Expanded,
    text: &str,
    at: usize,
    copied_from: &mut Option<usize>,
    (file_id, line_no): (u32, &mut u32),
) -> usize {
    if out.includes > scan::MAX_INCLUDES {
        return at;
    }
    let b = text.as_bytes();
    let from = copied_from.unwrap_or(at);
    // A line starting at `p` is at `out.text.len() + p - from` in the expansion, within the
    // bound while `p <= last_start`.
    let last_start = (scan::MAX_EXPANDED_BYTES + from).saturating_sub(out.text.len());
    let (mut p, mut i) = (at, at);
    while p <= last_start && i < b.len() {
        match b[i] {
            b'\n' if i - p > scan::MAX_EXPANDED_BYTES => break,
            b'\n' => {
                let start = out.text.len() + p - from;
                *line_no += 1;
                if p == at {
                    mark_line(out, start, Some((file_id, *line_no)));
                } else {
                    // The line after the one marked before it, of the same file: its run goes on.
                    out.line_starts.push(start as u32);
                }
                i += 1;
                p = i;
            }
            b'#' | b'/' | b'\r' => break,
            _ => i += 1,
        }
    }
    if p > at {
        *copied_from = Some(from);
    }
    p
}

/// The error of an expansion past [`scan::MAX_EXPANDED_BYTES`], at the line it passed it on.
fn too_large(set: &ShaderSet, stack: &[String], at: Location) -> Diagnostic {
    let chain: Vec<String> = stack.iter().map(|f| set.display_path(f)).collect();
    Diagnostic::error(
        Code::Limit,
        format!(
            "the expansion of `{}` passes luz's limit of {} MiB or {} includes here: a file included again and again without a guard (`#ifndef`) repeats its text each time",
            chain[0],
            scan::MAX_EXPANDED_BYTES >> 20,
            scan::MAX_INCLUDES
        ),
    )
    .at(at)
    .with_note(format!("included as {}", chain.join(" → ")))
}

/// The error of a file that is a symbolic link out of the root: its text is not read, so that
/// it cannot be echoed into the diagnostics.
fn outside_root(
    set: &ShaderSet,
    file: &str,
    real: &Path,
    included_at: Option<Location>,
) -> Diagnostic {
    let message = format!(
        "`{}` is a symbolic link to `{}`, outside the shader root `{}`: files must stay inside it",
        set.display_path(file),
        real.display(),
        set.root().display()
    );
    let d = Diagnostic::error(Code::Include, message);
    match included_at {
        Some(at) => d.at(at),
        None => d.at(Location::new(set.display_path(file), 1, 1, 0..0)),
    }
}

struct Include<'a> {
    path: &'a str,
    /// Byte column of the opening quote.
    column: usize,
}

/// `None` if the line is no include directive; `Some(Err(byte column))` if it is a malformed one.
fn parse_include(line: &str) -> Option<Result<Include<'_>, usize>> {
    scan::directive(line)?;
    let trimmed = line.trim_start();
    let indent = line.len() - trimmed.len();
    let rest = trimmed.strip_prefix('#')?;
    let after_hash = rest.trim_start();
    let directive = after_hash.strip_prefix("include")?;
    if directive
        .chars()
        .next()
        .is_some_and(|c| c.is_ascii_alphanumeric() || c == '_')
    {
        return None;
    }
    let arg = directive.trim_start();
    let column = line.len() - arg.len();
    let Some(inner) = arg.strip_prefix('"') else {
        return Some(Err(if arg.is_empty() { indent } else { column }));
    };
    let Some(end) = inner.find('"') else {
        return Some(Err(column));
    };
    let tail = inner[end + 1..].trim();
    if inner[..end].is_empty() || !(tail.is_empty() || tail.starts_with("//")) {
        return Some(Err(column));
    }
    Some(Ok(Include {
        path: &inner[..end],
        column,
    }))
}

/// Resolves `include` relative to the folder of `from`; `None` if it leaves the root.
fn resolve(from: &str, include: &str) -> Option<String> {
    if include.starts_with('/') || Path::new(include).is_absolute() {
        return None;
    }
    let mut parts: Vec<&str> = from.split('/').collect();
    parts.pop();
    for component in Path::new(include).components() {
        match component {
            Component::Normal(c) => parts.push(c.to_str()?),
            Component::CurDir => {}
            Component::ParentDir => {
                parts.pop()?;
            }
            Component::RootDir | Component::Prefix(_) => return None,
        }
    }
    Some(parts.join("/"))
}

/// A file of the set as UTF-8, or an error at its first invalid byte.
fn read_utf8<'s>(
    set: &'s ShaderSet,
    file: &str,
    included_at: Option<Location>,
) -> Result<&'s str, Box<Diagnostic>> {
    let bytes = set.file(file).unwrap_or_default();
    match std::str::from_utf8(bytes) {
        Ok(text) => match scan::forbidden_character(text) {
            None => Ok(text),
            Some((offset, c)) => Err(Box::new(forbidden(set, file, text, offset, c, included_at))),
        },
        Err(e) => {
            let valid = &bytes[..e.valid_up_to()];
            let line = valid.iter().filter(|&&b| b == b'\n').count() as u32 + 1;
            let line_start = valid.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
            let prefix = std::str::from_utf8(&valid[line_start..]).unwrap_or_default();
            let column = prefix.chars().count() as u32 + 1;
            let mut d = Diagnostic::error(
                Code::NotUtf8,
                format!(
                    "`{}` is not valid UTF-8: byte 0x{:02x} at line {line}, column {column}; GLSL sources must be UTF-8 (or ASCII)",
                    set.display_path(file),
                    bytes[e.valid_up_to()],
                ),
            )
            .at(Location::new(
                set.display_path(file),
                line,
                column,
                e.valid_up_to()..e.valid_up_to() + 1,
            ));
            if let Some(at) = included_at {
                d = d.with_note(format!(
                    "included from {}:{}:{}",
                    at.file, at.line, at.column
                ));
            }
            Err(Box::new(d))
        }
    }
}

/// The error of a control character GLSL cannot contain (a NUL byte), at its place.
fn forbidden(
    set: &ShaderSet,
    file: &str,
    text: &str,
    offset: usize,
    c: char,
    included_at: Option<Location>,
) -> Diagnostic {
    let before = &text[..offset];
    let line = before.matches('\n').count() as u32 + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = before[line_start..].chars().count() as u32 + 1;
    let mut d = Diagnostic::error(
        Code::BadCharacter,
        format!(
            "`{}` contains the control character U+{:04X} at line {line}, column {column}: GLSL sources may hold no control characters but tab and line ends",
            set.display_path(file),
            u32::from(c)
        ),
    )
    .at(Location::new(set.display_path(file), line, column, offset..offset + c.len_utf8()));
    if let Some(at) = included_at {
        d = d.with_note(format!(
            "included from {}:{}:{}",
            at.file, at.line, at.column
        ));
    }
    d
}

#[cfg(test)]
mod tests {
    use super::*;

    fn set(files: &[(&str, &str)]) -> ShaderSet {
        ShaderSet::from_files("s", files.iter().map(|(a, b)| (*a, b.as_bytes())))
    }

    #[test]
    fn includes_are_spliced_and_lines_map_back() {
        let s = set(&[
            (
                "main.frag",
                "#version 450\n#include \"lib/a.glsl\"\nvoid main() {}\n",
            ),
            ("lib/a.glsl", "// a\nfloat a() { return 1.0; }\n"),
        ]);
        let defines = vec![("N".to_string(), "2".to_string())];
        let e = expand(&s, "main.frag", &defines).unwrap();
        assert_eq!(
            e.text,
            "#version 450\n#define N 2\n// a\nfloat a() { return 1.0; }\nvoid main() {}\n"
        );
        let at = e.text.find("return").unwrap();
        let loc = e.locate(&s, at..at + 6);
        assert_eq!(
            (loc.file.as_str(), loc.line, loc.column),
            ("s/lib/a.glsl", 2, 13)
        );
        assert_eq!(
            &s.text_lossy("lib/a.glsl").unwrap()[loc.range.clone()],
            "return"
        );
        let at = e.text.find("void").unwrap();
        let loc = e.locate(&s, at..at + 4);
        assert_eq!(
            (loc.file.as_str(), loc.line, loc.column),
            ("s/main.frag", 3, 1)
        );
        assert_eq!(e.origin_of_line(2), Some(LineOrigin::Define));
    }

    #[test]
    fn the_line_map_holds_runs_and_gives_each_line_its_origin() {
        let s = set(&[
            (
                "main.frag",
                "#version 450\r\nint a;\r\n#include \"lib.glsl\" /* open\n*/ int b;\n\n\nint c;",
            ),
            ("lib.glsl", "int l1;\n\n// l3\n"),
        ]);
        let defines = vec![("N".to_string(), "2".to_string())];
        let e = expand(&s, "main.frag", &defines).unwrap();
        assert_eq!(
            e.text,
            "#version 450\n#define N 2\nint a;\nint l1;\n\n// l3\n/*\n*/ int b;\n\n\nint c;\n"
        );
        let file = |f: &str, line| {
            Some(LineOrigin::File {
                file: f.to_string(),
                line,
            })
        };
        let origins: Vec<_> = (1..=12).map(|l| e.origin_of_line(l)).collect();
        assert_eq!(
            origins,
            [
                file("main.frag", 1),
                Some(LineOrigin::Define),
                file("main.frag", 2),
                file("lib.glsl", 1),
                file("lib.glsl", 2),
                file("lib.glsl", 3),
                file("main.frag", 3),
                file("main.frag", 4),
                file("main.frag", 5),
                file("main.frag", 6),
                file("main.frag", 7),
                None,
            ]
        );
        // One run per stretch: main 1, the define, main 2, lib 1-3, main 3-7.
        assert_eq!(e.runs.len(), 5);
        // The define line is shown at `#version`; `int c` where it is in its file.
        let at = e.text.find("#define").unwrap();
        let loc = e.locate(&s, at..at + 7);
        assert_eq!(
            (loc.file.as_str(), loc.line, loc.column),
            ("s/main.frag", 1, 1)
        );
        let at = e.text.find("c;").unwrap();
        let loc = e.locate(&s, at..at + 1);
        assert_eq!(
            (loc.file.as_str(), loc.line, loc.column),
            ("s/main.frag", 7, 5)
        );
        assert_eq!(&s.text_lossy("main.frag").unwrap()[loc.range.clone()], "c");
        // Without `#version`, the defines go first and the map moves down with the text.
        let s = set(&[
            ("v.frag", "int a;\n#include \"lib.glsl\"\nint z;\n"),
            ("lib.glsl", "int l;\n"),
        ]);
        let e = expand(&s, "v.frag", &defines).unwrap();
        assert_eq!(e.text, "#define N 2\nint a;\nint l;\nint z;\n");
        let origins: Vec<_> = (1..=4).map(|l| e.origin_of_line(l)).collect();
        assert_eq!(
            origins,
            [
                Some(LineOrigin::Define),
                file("v.frag", 1),
                file("lib.glsl", 1),
                file("v.frag", 3),
            ]
        );
    }

    #[test]
    fn a_line_longer_than_the_expansion_bound_is_refused_at_it() {
        let long = format!(
            "#version 450\nint a;\n{}\n",
            " ".repeat(scan::MAX_EXPANDED_BYTES + 1)
        );
        let s = set(&[("l.frag", long.as_str())]);
        let d = expand(&s, "l.frag", &[]).unwrap_err();
        assert_eq!(d.code, "limit");
        assert_eq!(d.location.unwrap().line, 3);
    }

    #[test]
    fn cycles_escapes_and_missing_files_are_refused() {
        let s = set(&[
            ("main.frag", "#version 450\n#include \"a.glsl\"\n"),
            ("a.glsl", "#include \"b.glsl\"\n"),
            ("b.glsl", "\n  #include \"a.glsl\"\n"),
            ("up.frag", "#version 450\n#include \"../x.glsl\"\n"),
            ("missing.frag", "#version 450\n#include \"nope.glsl\"\n"),
            ("bad.frag", "#version 450\n#include <x.glsl>\n"),
        ]);
        let d = expand(&s, "main.frag", &[]).unwrap_err();
        assert_eq!(d.code, "include-cycle");
        let loc = d.location.unwrap();
        assert_eq!(
            (loc.file.as_str(), loc.line, loc.column),
            ("s/b.glsl", 2, 12)
        );
        assert!(
            d.message.contains("s/a.glsl → s/b.glsl → s/a.glsl"),
            "{}",
            d.message
        );
        let d = expand(&s, "up.frag", &[]).unwrap_err();
        assert!(
            d.message.contains("leaves the shader root"),
            "{}",
            d.message
        );
        let d = expand(&s, "missing.frag", &[]).unwrap_err();
        assert!(
            d.message.contains("cannot find `s/nope.glsl`"),
            "{}",
            d.message
        );
        let d = expand(&s, "bad.frag", &[]).unwrap_err();
        assert_eq!(d.location.unwrap().column, 10);
    }

    #[test]
    fn non_utf8_and_empty_files_are_located() {
        let s = ShaderSet::from_files(
            "s",
            [
                ("x.frag", b"#version 450\n// caf\xe9\n".to_vec()),
                ("e.frag", b"  \n".to_vec()),
            ],
        );
        let d = expand(&s, "x.frag", &[]).unwrap_err();
        let loc = d.location.unwrap();
        assert_eq!((loc.line, loc.column), (2, 7));
        let d = expand(&s, "e.frag", &[]).unwrap_err();
        assert_eq!(d.code, "empty-file");
    }

    #[test]
    fn mentions_whole_words_only() {
        let s = set(&[(
            "m.frag",
            "#version 450\n#if NUM_PLIGHTS_X > 0\n#endif\n// FOG\n/* NUM_SLIGHTS */ int a;\n",
        )]);
        let e = expand(&s, "m.frag", &[]).unwrap();
        assert!(!e.mentions("NUM_PLIGHTS"));
        assert!(e.mentions("NUM_PLIGHTS_X"));
        assert!(!e.mentions("FOG"), "comments do not count");
        assert!(!e.mentions("NUM_SLIGHTS"), "comments do not count");
        assert!(e.mentions("int"));
    }
}
