//! An expanded shader: its text, and the line map back to the files its lines came from.

use std::ops::Range;
use std::sync::OnceLock;

use crate::diagnostic::{Diagnostic, Location};
use crate::limits::{MAX_MACRO_TOKENS, MAX_NESTING, MAX_OPERANDS};
use crate::message::{Limit, Message};
use crate::source::scan;
use crate::source::set::ShaderSet;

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
pub(super) struct Run {
    /// The run's first line, a 0-based index into the expanded text's lines.
    pub(super) first: usize,
    /// Where that line came from: a file (its index in [`Expanded::files`]) and its 1-based
    /// line, the run's later lines following it; `None` for lines the expansion wrote.
    pub(super) origin: Option<(u32, u32)>,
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
    pub(super) files: Vec<String>,
    /// The line map, in the order of the text: each line belongs to the last run that starts
    /// at or before it.
    pub(super) runs: Vec<Run>,
    /// The byte offset of each line's start (the text is within a few times
    /// [`crate::limits::MAX_EXPANDED_BYTES`], so an offset fits in 32 bits).
    pub(super) line_starts: Vec<u32>,
    /// How many `#include` directives the expansion resolved.
    pub(super) includes: usize,
    /// [`Expanded::text`] with comments blanked ([`scan::code_text`]), made once when a scan
    /// first asks for it.
    pub(super) code: OnceLock<String>,
}

impl Expanded {
    /// The keys of the files its lines came from (the entry point and what it includes),
    /// each once.
    pub fn files(&self) -> &[String] {
        &self.files
    }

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
    pub(super) fn line_count(&self) -> usize {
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
    pub(crate) fn code(&self) -> &str {
        self.code.get_or_init(|| scan::code_text(&self.text))
    }

    /// The text naga parses: [`Expanded::text`] with each use of a define luz wrote replaced
    /// by its value in place ([`scan::substitute_defines`]), so that every byte keeps its
    /// offset and an error on a line that uses a light define is placed on that line.
    pub fn naga_text(&self) -> String {
        if self.defines.is_empty() {
            return self.text.clone();
        }
        let code = self.code();
        // Where a define's name is written: one search of the text per define, so that only
        // the lines holding one are looked at token by token.
        let mut named: Vec<usize> = self
            .defines
            .iter()
            .flat_map(|(name, _)| code.match_indices(name.as_str()).map(|(at, _)| at))
            .collect();
        named.sort_unstable();
        let mut named = named.into_iter().peekable();
        let mut out = String::with_capacity(self.text.len());
        let mut run = 0;
        for (i, ((start, line), code_line)) in scan::lines_at(&self.text)
            .zip(scan::lines(code))
            .enumerate()
        {
            while self.runs.get(run + 1).is_some_and(|r| r.first <= i) {
                run += 1;
            }
            let end = start + line.len();
            while named.next_if(|&at| at < start).is_some() {}
            let names_one = named.peek().is_some_and(|&at| at < end);
            match self.runs[run].origin {
                Some(_) if names_one => {
                    out.push_str(&scan::substitute_defines(line, code_line, &self.defines))
                }
                _ => out.push_str(line),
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
    /// A text whose [`Expanded::bounds_key`] passed before passes without a scan.
    pub fn check_bounds(&self, set: &ShaderSet) -> Result<(), Box<Diagnostic>> {
        let key = self.bounds_key();
        if set.memo().is_in_bounds(&key) {
            return Ok(());
        }
        self.scan_bounds(set)?;
        set.memo().in_bounds(key);
        Ok(())
    }

    /// [`Expanded::code`] with the value of each `#define` luz wrote that is a decimal number
    /// written as `0`: permutations that differ only in their light counts have one key. The
    /// bounds' scans read a number as one token whatever its digits (and a number is no
    /// macro's name), and the rest of the key is the text itself, so texts of one key pass or
    /// fail the bounds alike.
    pub(crate) fn bounds_key(&self) -> String {
        let code = self.code();
        let mut key = String::with_capacity(code.len());
        let mut copied = 0;
        for (r, run) in self.runs.iter().enumerate() {
            if run.origin.is_some() {
                continue;
            }
            let end = self.runs.get(r + 1).map_or(self.line_count(), |n| n.first);
            for i in run.first..end {
                let (start, line) = (self.line_start(i), self.line_text(i));
                let digits = line.len() - line.trim_end_matches(|c: char| c.is_ascii_digit()).len();
                let value_at = start + line.len() - digits;
                if line.starts_with("#define ") && digits > 0 && code[..value_at].ends_with(' ') {
                    key.push_str(&code[copied..value_at]);
                    key.push('0');
                    copied = value_at + digits;
                }
            }
        }
        key.push_str(&code[copied..]);
        key
    }

    /// The scans of [`Expanded::check_bounds`].
    fn scan_bounds(&self, set: &ShaderSet) -> Result<(), Box<Diagnostic>> {
        let code = self.code();
        let at = |(line, col): (usize, usize)| {
            let start = self.line_start(line) + col;
            self.locate(set, start..start + 1)
        };
        let refuse = |limit: Limit, place| {
            Err(Box::new(
                Diagnostic::error(Message::Limit(limit)).at(at(place)),
            ))
        };
        match scan::excess(code, MAX_NESTING, MAX_OPERANDS) {
            Some((scan::Excess::Nesting, place)) => return refuse(Limit::Nesting, place),
            Some((scan::Excess::Operands, place)) => return refuse(Limit::Operands, place),
            Some((scan::Excess::Braces, place)) => return refuse(Limit::Braces, place),
            None => {}
        }
        if let Some(line) = scan::macro_bomb(code, MAX_MACRO_TOKENS) {
            return refuse(Limit::MacroTokens, (line, 0));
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
pub(super) fn column_of(line: &str, col_bytes: usize) -> u32 {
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

impl Expanded {
    pub(super) fn empty(entry: &str, defines: &[(String, String)]) -> Expanded {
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
    pub(super) fn file_id(&mut self, file: &str) -> u32 {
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
pub(super) fn push_line(out: &mut Expanded, line: &str, origin: Option<(u32, u32)>) {
    mark_line(out, out.text.len(), origin);
    out.text.push_str(line);
    out.text.push('\n');
}

/// Marks the next line of the expanded text, which starts at byte `start` (its text is pushed
/// by the caller), in the line map.
pub(super) fn mark_line(out: &mut Expanded, start: usize, origin: Option<(u32, u32)>) {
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

impl Expanded {
    /// The `#version` line of the entry point, from its `#` to the end of the line: where a
    /// finding about the path (not about a line of the shader) is shown. Line 1 when there is none.
    pub fn version_line(&self, set: &ShaderSet) -> Location {
        let file = set.display_path(&self.entry);
        let text = set.text_lossy(&self.entry).unwrap_or_default();
        let mut in_block = false;
        let mut start = 0;
        for (index, line) in text.split_inclusive('\n').enumerate() {
            let code = scan::blank_comments(line, &mut in_block);
            if matches!(scan::directive(&code), Some(("version", _))) {
                let indent = code.len() - code.trim_start().len();
                let content = line.trim_end_matches(['\n', '\r']);
                return Location::new(
                    file,
                    index as u32 + 1,
                    content[..indent].chars().count() as u32 + 1,
                    start + indent..start + content.len(),
                );
            }
            start += line.len();
        }
        Location::new(file, 1, 1, 0..0)
    }
}
