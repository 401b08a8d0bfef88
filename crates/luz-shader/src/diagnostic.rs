//! Diagnostics: what went wrong, where in the original files, and for which permutation.

use std::collections::BTreeMap;
use std::ops::Range;

use codespan_reporting::diagnostic::{Diagnostic as CsDiagnostic, Label};
use codespan_reporting::files::{Files, SimpleFile};
use codespan_reporting::term;
use serde::Serialize;

use crate::code::Code;
use crate::limits::SHOWN_LINE_BYTES;
use crate::message::Message;
use crate::note::Note;
use crate::target::Target;

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Severity {
    Error,
    Warning,
}

/// A place in a file: 1-based line and column (in characters), and the byte range in the file.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Location {
    pub file: String,
    pub line: u32,
    pub column: u32,
    #[serde(skip)]
    pub range: Range<usize>,
    /// The file's path as the operating system names it, when `file` cannot (a name that is
    /// not UTF-8, shown escaped): SARIF's URI is made from it.
    #[serde(skip)]
    pub os_path: Option<std::path::PathBuf>,
}

impl Location {
    pub fn new(file: impl Into<String>, line: u32, column: u32, range: Range<usize>) -> Location {
        Location {
            file: file.into(),
            line,
            column,
            range,
            os_path: None,
        }
    }
}

/// One finding: what it says ([`Message`], a value put into words where it is shown), where,
/// and of which permutation. Its [`Diagnostic::code`] names the check that made it ([`Code`]:
/// stable, documented in docs/validate.md).
#[derive(Clone, Debug)]
pub struct Diagnostic {
    pub severity: Severity,
    pub message: Message,
    pub location: Option<Location>,
    /// Further places, each with a message (naga's secondary spans).
    pub labels: Vec<(Location, String)>,
    pub notes: Vec<Note>,
    /// The entry point (path relative to the shader root) and permutation it came from.
    pub shader: Option<String>,
    pub permutation: Option<String>,
    pub defines: Vec<(String, String)>,
    /// What the pipeline acts on beyond the code, classified where a tool's output is read.
    pub cause: Option<Cause>,
    /// The target the finding is of, when it is one target's (it cannot express the shader).
    pub target: Option<Target>,
}

/// A finding's cause, as a value: classified once, where another tool's error is read (its
/// type where it has one, its text where text is all it gives), so that no later step reads a
/// message to decide what to do.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Cause {
    /// glslangValidator: the shader has no `main` (its link step's "Missing entry point").
    MissingEntryPoint,
    /// glslangValidator: an error of the `#version` directive itself (a version without a
    /// path to SPIR-V), after which its other errors are follow-ons.
    VersionDirective,
    /// naga's GLSL front end: a resource without the `layout(binding = N)` Vulkan GLSL requires.
    MissingBinding,
    /// A target's writer: a built-in the target lacks, by its GLSL name (`gl_PrimitiveID`).
    UnsupportedBuiltin(String),
    /// naga's validator: two inputs or outputs of a stage at one location.
    LocationCollision,
    /// glslangValidator's OpenGL rules: a construct only Vulkan GLSL has (a push constant,
    /// `gl_VertexIndex`): the shader is Vulkan GLSL at an OpenGL version.
    VulkanOnly,
}

impl Diagnostic {
    /// An error that says `message`.
    pub fn error(message: Message) -> Diagnostic {
        Diagnostic {
            severity: Severity::Error,
            message,
            location: None,
            labels: Vec::new(),
            notes: Vec::new(),
            shader: None,
            permutation: None,
            defines: Vec::new(),
            cause: None,
            target: None,
        }
    }

    /// The check that made the finding (its message's).
    pub fn code(&self) -> Code {
        self.message.code()
    }

    /// The finding with its message wrapped by `wrap` (naga's refusal of a shader the Khronos
    /// tools accept, read as the shader valid and not transpiled).
    pub fn wrap(&mut self, wrap: impl FnOnce(Message) -> Message) {
        self.message = wrap(self.message.clone());
    }

    /// The same finding as a warning: it does not fail the run.
    pub fn as_warning(mut self) -> Diagnostic {
        self.severity = Severity::Warning;
        self
    }

    pub fn because(mut self, cause: Cause) -> Diagnostic {
        self.cause = Some(cause);
        self
    }

    pub fn at(mut self, location: Location) -> Diagnostic {
        self.location = Some(location);
        self
    }

    pub fn with_label(mut self, location: Location, message: impl Into<String>) -> Diagnostic {
        self.labels.push((location, message.into()));
        self
    }

    pub fn with_note(mut self, note: impl Into<Note>) -> Diagnostic {
        self.notes.push(note.into());
        self
    }

    /// Tags the diagnostic with the shader and permutation it was found in.
    pub fn in_permutation(
        mut self,
        shader: &str,
        permutation: &str,
        defines: &[(String, String)],
    ) -> Diagnostic {
        self.shader = Some(shader.to_string());
        self.permutation = Some(permutation.to_string());
        self.defines = defines.to_vec();
        self
    }

    /// `file:line:column` of the primary location, if any.
    pub fn position(&self) -> Option<String> {
        self.location
            .as_ref()
            .map(|l| format!("{}:{}:{}", l.file, l.line, l.column))
    }

    /// The permutation as `name (A=1 B=0)`, for notes.
    pub fn permutation_summary(&self) -> Option<String> {
        let name = self.permutation.as_ref()?;
        let shader = self.shader.as_deref().unwrap_or("?");
        if self.defines.is_empty() {
            return Some(format!("in {shader}, permutation {name} (no defines)"));
        }
        let defines: Vec<String> = self
            .defines
            .iter()
            .map(|(k, v)| format!("{k}={v}"))
            .collect();
        Some(format!(
            "in {shader}, permutation {name} ({})",
            defines.join(" ")
        ))
    }
}

/// The texts that diagnostics point into: shader files, and generated WGSL or SPIR-V text.
#[derive(Clone, Debug, Default)]
pub struct SourceDb {
    texts: BTreeMap<String, String>,
    /// The name of each target's emitted text among `texts`.
    emitted: BTreeMap<Target, String>,
}

impl SourceDb {
    pub fn insert(&mut self, name: impl Into<String>, text: impl Into<String>) {
        self.texts.entry(name.into()).or_insert_with(|| text.into());
    }

    /// Holds a target's emitted text that a failed read-back's diagnostic points into.
    pub fn insert_emitted(&mut self, target: Target, name: impl Into<String>, text: &str) {
        let name = name.into();
        self.insert(name.clone(), text);
        self.emitted.entry(target).or_insert(name);
    }

    /// The emitted text of `target` a failed read-back's diagnostic points into, if one is held.
    pub fn emitted(&self, target: Target) -> Option<&str> {
        self.emitted.get(&target).and_then(|name| self.get(name))
    }

    pub fn get(&self, name: &str) -> Option<&str> {
        self.texts.get(name).map(String::as_str)
    }

    pub fn extend(&mut self, other: SourceDb) {
        for (k, v) in other.texts {
            self.texts.entry(k).or_insert(v);
        }
        for (target, name) in other.emitted {
            self.emitted.entry(target).or_insert(name);
        }
    }

    /// The text of the line a location points at, without its newline.
    pub fn source_line(&self, location: &Location) -> Option<&str> {
        let text = self.get(&location.file)?;
        text.lines().nth((location.line as usize).checked_sub(1)?)
    }

    /// Renders a diagnostic as codespan-reporting does: the message, `file:line:column`, the
    /// source line with a caret under the span, labels and notes (plain text, no colour).
    pub fn render(&self, diagnostic: &Diagnostic) -> String {
        let mut files = ShownFiles::default();
        let mut ids: BTreeMap<String, usize> = BTreeMap::new();
        // Where each file is pointed at, so that a long line is shown around those places.
        let anchors = |file: &str| -> Vec<usize> {
            diagnostic
                .location
                .iter()
                .chain(diagnostic.labels.iter().map(|(l, _)| l))
                .filter(|l| l.file == file)
                .map(|l| l.range.start)
                .collect()
        };
        let mut id_of = |loc: &Location| {
            let text = self.get(&loc.file)?;
            let id = *ids.entry(loc.file.clone()).or_insert_with(|| {
                files.add(loc.file.clone(), text, Shown::of(text, &anchors(&loc.file)))
            });
            let len = text.len();
            let start = loc.range.start.min(len);
            let end = loc.range.end.clamp(start, len);
            let shown = &files.entries[id].2;
            let (start, end) = (shown.map(start), shown.map(end));
            Some((id, start..end.max(start)))
        };
        let mut cs = match diagnostic.severity {
            Severity::Error => CsDiagnostic::error(),
            Severity::Warning => CsDiagnostic::warning(),
        }
        .with_code(diagnostic.code().as_str())
        .with_message(diagnostic.message.to_string());
        let mut labels = Vec::new();
        let mut notes = Vec::new();
        if let Some(loc) = &diagnostic.location {
            match id_of(loc) {
                Some((id, range)) => labels.push(Label::primary(id, range)),
                None => notes.push(format!("at {}:{}:{}", loc.file, loc.line, loc.column)),
            }
        }
        for (loc, message) in &diagnostic.labels {
            match id_of(loc) {
                Some((id, range)) => labels.push(Label::secondary(id, range).with_message(message)),
                None => notes.push(format!(
                    "{message} at {}:{}:{}",
                    loc.file, loc.line, loc.column
                )),
            }
        }
        notes.extend(diagnostic.notes.iter().map(Note::to_string));
        notes.extend(diagnostic.permutation_summary());
        cs = cs.with_labels(labels).with_notes(notes);
        term::emit_into_string(&term::Config::default(), &files, &cs).unwrap_or_else(|e| {
            format!(
                "error[{}]: {} ({e})\n",
                diagnostic.code(),
                diagnostic.message
            )
        })
    }
}

/// A location in a generated text (1-based line and column from a byte range).
pub fn locate_in(name: &str, text: &str, range: Range<usize>) -> Location {
    let start = range.start.min(text.len());
    let before = &text[..start];
    let line = before.matches('\n').count() as u32 + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = text[line_start..start].chars().count() as u32 + 1;
    Location::new(name, line, column, start..range.end.max(start))
}

/// The causes of an error, outermost first (its own message not included).
pub fn error_chain(e: &dyn std::error::Error) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = e.source();
    while let Some(c) = cur {
        out.push(c.to_string());
        cur = c.source();
    }
    out
}

/// An error's message followed by its innermost cause.
pub fn error_with_cause(e: &dyn std::error::Error) -> String {
    let mut message = e.to_string();
    let mut cur = e.source();
    while let Some(c) = cur {
        if c.source().is_none() {
            message.push_str(&format!(": {c}"));
        }
        cur = c.source();
    }
    message
}

/// A file's text as a diagnostic shows it: each line longer than [`SHOWN_LINE_BYTES`] cut to a
/// window around the first place pointed into it, marked `…` where it was cut; with the map
/// of the file's offsets into the shown text.
struct Shown {
    text: String,
    /// (line start, line end, kept start, kept end, kept text's start in `text`, the shift
    /// of every offset after the line), in order.
    cuts: Vec<(usize, usize, usize, usize, usize, isize)>,
}

impl Shown {
    fn of(text: &str, anchors: &[usize]) -> Shown {
        if !text.lines().any(|l| l.len() > SHOWN_LINE_BYTES) {
            return Shown {
                text: text.to_string(),
                cuts: Vec::new(),
            };
        }
        let floor = |mut i: usize| {
            while !text.is_char_boundary(i) {
                i -= 1;
            }
            i
        };
        let mut out = String::with_capacity(text.len().min(1 << 20));
        let mut cuts = Vec::new();
        let mut start = 0;
        while start < text.len() {
            let end = text[start..].find('\n').map_or(text.len(), |i| start + i);
            if end - start > SHOWN_LINE_BYTES {
                // The first anchor on the line: the primary location comes first.
                let anchor = anchors
                    .iter()
                    .copied()
                    .find(|&a| a >= start && a <= end)
                    .unwrap_or(start);
                let keep_start = floor(anchor.saturating_sub(SHOWN_LINE_BYTES / 2).max(start));
                let keep_end = floor((keep_start + SHOWN_LINE_BYTES).min(end));
                if keep_start > start {
                    out.push('…');
                }
                let kept_at = out.len();
                out.push_str(&text[keep_start..keep_end]);
                if keep_end < end {
                    out.push('…');
                }
                let shift = out.len() as isize - end as isize;
                cuts.push((start, end, keep_start, keep_end, kept_at, shift));
            } else {
                out.push_str(&text[start..end]);
            }
            if end < text.len() {
                out.push('\n');
            }
            start = end + 1;
        }
        Shown { text: out, cuts }
    }

    /// Where offset `o` of the shown text is in the file.
    fn unmap(&self, o: usize) -> usize {
        let mut shift = 0isize;
        for &(line_start, line_end, keep_start, keep_end, kept_at, after) in &self.cuts {
            let shown_start = (line_start as isize + shift) as usize;
            if o < shown_start {
                break;
            }
            let shown_end = (line_end as isize + after) as usize;
            if o <= shown_end {
                return (keep_start + o.saturating_sub(kept_at)).clamp(keep_start, keep_end);
            }
            shift = after;
        }
        (o as isize - shift) as usize
    }

    /// Where offset `o` of the file is in the shown text (clamped into a cut line's window).
    fn map(&self, o: usize) -> usize {
        let mut shift = 0isize;
        for &(line_start, line_end, keep_start, keep_end, kept_at, after) in &self.cuts {
            if o < line_start {
                break;
            }
            if o <= line_end {
                return kept_at + o.clamp(keep_start, keep_end) - keep_start;
            }
            shift = after;
        }
        (o as isize + shift) as usize
    }
}

/// The files of one rendered diagnostic, as [`Shown`]: codespan reads the shown text, and the
/// column it prints is the original line's.
#[derive(Default)]
struct ShownFiles<'t> {
    /// (the file as codespan reads it, its original text, what was cut).
    entries: Vec<(SimpleFile<String, String>, &'t str, Shown)>,
}

impl<'t> ShownFiles<'t> {
    fn add(&mut self, name: String, original: &'t str, shown: Shown) -> usize {
        let file = SimpleFile::new(name, shown.text.clone());
        self.entries.push((file, original, shown));
        self.entries.len() - 1
    }

    fn entry(
        &self,
        id: usize,
    ) -> Result<&(SimpleFile<String, String>, &'t str, Shown), codespan_reporting::files::Error>
    {
        self.entries
            .get(id)
            .ok_or(codespan_reporting::files::Error::FileMissing)
    }
}

impl<'a> Files<'a> for ShownFiles<'_> {
    type FileId = usize;
    type Name = String;
    type Source = &'a str;

    fn name(&'a self, id: usize) -> Result<String, codespan_reporting::files::Error> {
        Ok(self.entry(id)?.0.name().clone())
    }

    fn source(&'a self, id: usize) -> Result<&'a str, codespan_reporting::files::Error> {
        Ok(self.entry(id)?.0.source())
    }

    fn line_index(
        &'a self,
        id: usize,
        byte: usize,
    ) -> Result<usize, codespan_reporting::files::Error> {
        self.entry(id)?.0.line_index((), byte)
    }

    fn line_range(
        &'a self,
        id: usize,
        line: usize,
    ) -> Result<Range<usize>, codespan_reporting::files::Error> {
        self.entry(id)?.0.line_range((), line)
    }

    /// The column in the original line, not in the window shown of it.
    fn column_number(
        &'a self,
        id: usize,
        _line: usize,
        byte: usize,
    ) -> Result<usize, codespan_reporting::files::Error> {
        let (_, original, shown) = self.entry(id)?;
        let at = shown.unmap(byte).min(original.len());
        let line_start = original[..at].rfind('\n').map_or(0, |i| i + 1);
        Ok(original[line_start..at].chars().count() + 1)
    }
}

#[cfg(test)]
mod shown_tests {
    use super::*;

    #[test]
    fn locations_in_generated_text_count_lines_and_characters() {
        let text = "fn a() {}\n// é é\nlet x = 1;\n";
        let at = |s: &str| text.find(s).unwrap();
        let l = locate_in("out.wgsl", text, at("x")..at("x") + 1);
        assert_eq!((l.file.as_str(), l.line, l.column), ("out.wgsl", 3, 5));
        // Columns are characters, not bytes.
        let second = text.rfind('é').unwrap();
        let l = locate_in("out.wgsl", text, second..second + 2);
        assert_eq!((l.line, l.column, l.range), (2, 6, second..second + 2));
        // Past the end: clamped to the end of the text.
        let l = locate_in("out.wgsl", text, 1000..1001);
        assert_eq!((l.line, l.column, l.range), (4, 1, text.len()..1001));
    }

    #[test]
    fn a_long_line_is_shown_around_the_place_and_other_offsets_follow() {
        let long = format!("{}X{}", "a".repeat(10_000), "b".repeat(10_000));
        let text = format!("first\n{long}\nlast\n");
        let x = text.find('X').unwrap();
        let shown = Shown::of(&text, &[x]);
        let line = shown.text.lines().nth(1).unwrap();
        assert!(line.len() < SHOWN_LINE_BYTES + 8, "{}", line.len());
        assert!(line.starts_with('…') && line.ends_with('…'));
        assert_eq!(&shown.text[shown.map(x)..shown.map(x) + 1], "X");
        assert_eq!(shown.unmap(shown.map(x)), x);
        let last = text.find("last").unwrap();
        assert_eq!(&shown.text[shown.map(last)..shown.map(last) + 4], "last");
        assert_eq!(shown.unmap(shown.map(last)), last);
        assert_eq!(shown.map(0), 0);
        // The window is around the first anchor given (the primary location), not the
        // leftmost (a label before it moved the window away).
        let y = text.rfind('b').unwrap();
        let shown = Shown::of(&text, &[y, x]);
        assert_eq!(shown.unmap(shown.map(y)), y);
        // Short lines are shown whole.
        assert_eq!(Shown::of("a\nb\n", &[0]).text, "a\nb\n");
    }
}

#[cfg(test)]
mod cause_tests {
    use std::path::Path;

    /// The Rust files under `dir`, recursively.
    fn sources(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                sources(&path, out);
            } else if path.extension().is_some_and(|e| e == "rs") {
                out.push(path);
            }
        }
    }

    /// What a step decides from a finding, it decides from its message's variant, its code and
    /// its cause: no code outside tests reads a diagnostic's words (`d.message.to_string()
    /// .contains(…)` and the like; a [`crate::message::Message`] is no string). Another tool's
    /// words are read where its output is parsed, into a [`super::Cause`].
    #[test]
    fn no_step_reads_a_diagnostics_message_to_decide() {
        let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
        let mut files = Vec::new();
        sources(&src, &mut files);
        let readers = [
            "contains(",
            "starts_with(",
            "ends_with(",
            "split(",
            "split_once(",
            "find(",
            "strip_prefix(",
            "strip_suffix(",
            "trim_start_matches(",
            "trim_end_matches(",
            "matches(",
        ];
        let mut found = Vec::new();
        for file in &files {
            let text = std::fs::read_to_string(file).unwrap();
            // The code before the file's tests.
            let code = text.split("#[cfg(test)]").next().unwrap_or_default();
            // Without white space: rustfmt splits `d.message.contains(…)` over lines.
            let squashed: String = code.chars().filter(|c| !c.is_whitespace()).collect();
            for (at, m) in squashed.match_indices(".message.") {
                let after = &squashed[at + m.len()..];
                let after = after.strip_prefix("to_string().").unwrap_or(after);
                if readers.iter().any(|r| after.starts_with(r)) {
                    let end = after.char_indices().nth(40).map_or(after.len(), |(i, _)| i);
                    found.push(format!("{}: …{m}{}", file.display(), &after[..end]));
                }
            }
        }
        assert!(
            found.is_empty(),
            "a message read to decide:\n{}",
            found.join("\n")
        );
    }

    /// A finding is put into words at the edge only: the rendering here and the reports
    /// (text, JSON lines, SARIF). Every other step passes the [`super::Message`] on as a value.
    #[test]
    fn messages_are_put_into_words_only_where_they_are_shown() {
        let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
        let mut files = Vec::new();
        sources(&src, &mut files);
        let edge =
            |file: &Path| file.starts_with(src.join("report")) || file.ends_with("diagnostic.rs");
        let mut found = Vec::new();
        for file in files.iter().filter(|f| !edge(f)) {
            let text = std::fs::read_to_string(file).unwrap();
            let code = text.split("#[cfg(test)]").next().unwrap_or_default();
            let squashed: String = code.chars().filter(|c| !c.is_whitespace()).collect();
            if squashed.contains(".message.to_string()") {
                found.push(file.display().to_string());
            }
        }
        assert!(
            found.is_empty(),
            "a message put into words:\n{}",
            found.join("\n")
        );
    }
}
