//! A project file refused: the file, the line and column of the value, what is wrong with it,
//! and the line itself.

use std::fmt;
use std::ops::Range;
use std::path::{Path, PathBuf};

/// Why a project file was refused.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ProjectError {
    /// The file, as given.
    pub file: PathBuf,
    /// 1-based line and column of the refused value (or key); 0 when the file was not read.
    pub line: usize,
    pub column: usize,
    /// What is wrong, naming the field (`[shaders] root: …`).
    pub message: String,
    /// The line of the file the value is on.
    pub source_line: String,
}

impl ProjectError {
    /// The error `message` at the byte range `span` of `text`.
    pub fn at(file: &Path, text: &str, span: Range<usize>, message: impl Into<String>) -> Self {
        let start = span.start.min(text.len());
        let line_start = text[..start].rfind('\n').map_or(0, |i| i + 1);
        let line_end = text[start..].find('\n').map_or(text.len(), |i| start + i);
        ProjectError {
            file: file.to_path_buf(),
            line: text[..start].matches('\n').count() + 1,
            column: text[line_start..start].chars().count() + 1,
            message: message.into(),
            source_line: text[line_start..line_end]
                .trim_end_matches('\r')
                .to_string(),
        }
    }

    /// The file could not be read.
    pub fn unread(file: &Path, e: &std::io::Error) -> Self {
        ProjectError {
            file: file.to_path_buf(),
            line: 0,
            column: 0,
            message: format!("cannot read it: {e}"),
            source_line: String::new(),
        }
    }
}

impl fmt::Display for ProjectError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.line == 0 {
            return write!(f, "{}: {}", self.file.display(), self.message);
        }
        write!(
            f,
            "{}:{}:{}: {}\n{:>5} | {}",
            self.file.display(),
            self.line,
            self.column,
            self.message,
            self.line,
            self.source_line
        )
    }
}

impl std::error::Error for ProjectError {}
