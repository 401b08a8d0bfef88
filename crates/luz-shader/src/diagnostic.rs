//! Diagnostics: what went wrong, where in the original files, and for which permutation.

use std::collections::BTreeMap;
use std::ops::Range;

use codespan_reporting::diagnostic::{Diagnostic as CsDiagnostic, Label};
use codespan_reporting::files::SimpleFiles;
use codespan_reporting::term;
use serde::Serialize;

use crate::code::Code;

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

/// One finding. `code` names the check that made it ([`Code`]: stable, documented in
/// docs/validate.md).
#[derive(Clone, Debug, Serialize)]
pub struct Diagnostic {
    pub severity: Severity,
    pub code: Code,
    pub message: String,
    pub location: Option<Location>,
    /// Further places, each with a message (naga's secondary spans).
    pub labels: Vec<(Location, String)>,
    pub notes: Vec<String>,
    /// The entry point (path relative to the shader root) and permutation it came from.
    pub shader: Option<String>,
    pub permutation: Option<String>,
    pub defines: Vec<(String, String)>,
}

impl Diagnostic {
    pub fn error(code: Code, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            severity: Severity::Error,
            code,
            message: message.into(),
            location: None,
            labels: Vec::new(),
            notes: Vec::new(),
            shader: None,
            permutation: None,
            defines: Vec::new(),
        }
    }

    pub fn at(mut self, location: Location) -> Diagnostic {
        self.location = Some(location);
        self
    }

    pub fn with_label(mut self, location: Location, message: impl Into<String>) -> Diagnostic {
        self.labels.push((location, message.into()));
        self
    }

    pub fn with_note(mut self, note: impl Into<String>) -> Diagnostic {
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
}

impl SourceDb {
    pub fn insert(&mut self, name: impl Into<String>, text: impl Into<String>) {
        self.texts.entry(name.into()).or_insert_with(|| text.into());
    }

    /// The emitted WGSL a failed read-back's diagnostic points into (named
    /// `… [permutation].wgsl (emitted)`), if one is held.
    pub fn emitted_wgsl(&self) -> Option<&str> {
        self.texts
            .iter()
            .find(|(name, _)| name.ends_with(".wgsl (emitted)"))
            .map(|(_, text)| text.as_str())
    }

    pub fn get(&self, name: &str) -> Option<&str> {
        self.texts.get(name).map(String::as_str)
    }

    pub fn extend(&mut self, other: SourceDb) {
        for (k, v) in other.texts {
            self.texts.entry(k).or_insert(v);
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
        let mut files = SimpleFiles::new();
        let mut ids = BTreeMap::new();
        let mut id_of = |loc: &Location, files: &mut SimpleFiles<String, String>| {
            let text = self.get(&loc.file)?;
            let id = *ids
                .entry(loc.file.clone())
                .or_insert_with(|| files.add(loc.file.clone(), text.to_string()));
            let len = text.len();
            let start = loc.range.start.min(len);
            Some((id, start..loc.range.end.clamp(start, len)))
        };
        let mut cs = match diagnostic.severity {
            Severity::Error => CsDiagnostic::error(),
            Severity::Warning => CsDiagnostic::warning(),
        }
        .with_code(diagnostic.code.as_str())
        .with_message(&diagnostic.message);
        let mut labels = Vec::new();
        let mut notes = Vec::new();
        if let Some(loc) = &diagnostic.location {
            match id_of(loc, &mut files) {
                Some((id, range)) => labels.push(Label::primary(id, range)),
                None => notes.push(format!("at {}:{}:{}", loc.file, loc.line, loc.column)),
            }
        }
        for (loc, message) in &diagnostic.labels {
            match id_of(loc, &mut files) {
                Some((id, range)) => labels.push(Label::secondary(id, range).with_message(message)),
                None => notes.push(format!(
                    "{message} at {}:{}:{}",
                    loc.file, loc.line, loc.column
                )),
            }
        }
        notes.extend(diagnostic.notes.iter().cloned());
        notes.extend(diagnostic.permutation_summary());
        cs = cs.with_labels(labels).with_notes(notes);
        term::emit_into_string(&term::Config::default(), &files, &cs).unwrap_or_else(|e| {
            format!("error[{}]: {} ({e})\n", diagnostic.code, diagnostic.message)
        })
    }
}
