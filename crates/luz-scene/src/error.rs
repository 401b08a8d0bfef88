//! [`SceneError`]: every way a scene file can be rejected, with the field, its value and its
//! place in the file.

use std::fmt;
use std::ops::Range;
use std::path::{Path, PathBuf};

/// What kind of problem a [`SceneError`] reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SceneErrorKind {
    /// The file could not be read (`line` and `column` are 0).
    Io,
    /// The text is not valid TOML.
    Syntax,
    /// Valid TOML that does not fit the scene format: an unknown or missing field, a value of
    /// the wrong type or length.
    Format,
    /// A value that the format accepts but the lighting model does not (the spec's
    /// "Bad parameters": a zero attenuation, a negative shininess, a non-finite number, ...).
    Invalid,
    /// A value beyond what the device can do, found by [`crate::Scene::check_limits`].
    Limit,
}

/// A scene file that was rejected.
///
/// `Display` prints
///
/// ```text
/// scenes/x.toml:12:15: point_light[0].attenuation = [0, 0, 0]: k0 must be > 0 (...)
///    |
/// 12 | attenuation = [0, 0, 0]
///    |               ^^^^^^^^^
/// ```
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}", self.render())]
pub struct SceneError {
    /// The kind of problem.
    pub kind: SceneErrorKind,
    /// The scene file, as given to [`crate::parse_scene`] or [`crate::load_scene`].
    pub path: PathBuf,
    /// 1-based line of the offending value (0 when there is no place, as for I/O errors).
    pub line: u32,
    /// 1-based column (in characters) of the offending value (0 when there is no place).
    pub column: u32,
    /// The field as a path: `point_light[1].attenuation`, `camera.up`, `ambient[0]`,
    /// `mesh[0].material.shininess`. Empty when the problem is not in one field (a TOML
    /// syntax error at top level, an I/O error).
    pub field: String,
    /// The value as written in the file (or formatted, for values that have no text of their
    /// own). May be empty.
    pub value: String,
    /// What is wrong, and why.
    pub message: String,
    /// The line of the file and what to underline in it, for the caret display (`None`
    /// when there is no place). Boxed to keep `Result<_, SceneError>` small.
    pub context: Option<Box<SourceContext>>,
}

/// The source line shown under a [`SceneError`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SourceContext {
    /// The text of line `SceneError::line`, without its line break.
    pub text: String,
    /// Number of characters to underline from `SceneError::column` on (at least 1).
    pub underline: usize,
}

impl SceneError {
    /// An error at the byte range `span` of `source`.
    pub fn at(
        kind: SceneErrorKind,
        path: &Path,
        source: &str,
        span: Range<usize>,
        field: impl Into<String>,
        value: impl Into<String>,
        message: impl Into<String>,
    ) -> SceneError {
        let (line, column) = line_column(source, span.start);
        let source_line = line_text(source, line).to_string();
        // Underline the span, but only up to the end of its first line.
        let start = span.start.min(source.len());
        let end = span.end.clamp(start, source.len());
        let spanned = floor_str(source, start, end);
        let first = spanned.split('\n').next().unwrap_or("");
        let underline = first.trim_end_matches('\r').chars().count().max(1);
        SceneError {
            kind,
            path: path.to_path_buf(),
            line: to_u32(line),
            column: to_u32(column),
            field: field.into(),
            value: value.into(),
            message: message.into(),
            context: Some(Box::new(SourceContext {
                text: source_line,
                underline,
            })),
        }
    }

    /// An error without a place in the file (I/O).
    pub fn io(path: &Path, err: &std::io::Error) -> SceneError {
        SceneError {
            kind: SceneErrorKind::Io,
            path: path.to_path_buf(),
            line: 0,
            column: 0,
            field: String::new(),
            value: String::new(),
            message: format!("cannot read the scene file: {err}"),
            context: None,
        }
    }

    /// The first line of the display: `path:line:col: field = value: message`.
    pub fn headline(&self) -> String {
        let mut s = self.path.display().to_string();
        if self.line > 0 {
            s += &format!(":{}:{}", self.line, self.column);
        }
        s += ": ";
        if !self.field.is_empty() {
            s += &self.field;
            if !self.value.is_empty() {
                s += " = ";
                s += &one_line(&self.value);
            }
            s += ": ";
        } else if !self.value.is_empty() {
            s += &format!("`{}`: ", one_line(&self.value));
        }
        s += &self.message;
        s
    }

    fn render(&self) -> String {
        let mut s = self.headline();
        if let Some(ctx) = self.context.as_deref().filter(|_| self.line > 0) {
            let num = self.line.to_string();
            let pad = " ".repeat(num.len());
            // Keep tabs so that the caret lines up under them.
            let lead: String = ctx
                .text
                .chars()
                .take((self.column as usize).saturating_sub(1))
                .map(|c| if c == '\t' { '\t' } else { ' ' })
                .collect();
            s += &format!(
                "\n{pad} |\n{num} | {}\n{pad} | {lead}{}",
                ctx.text,
                "^".repeat(ctx.underline.max(1))
            );
        }
        s
    }
}

fn to_u32(x: usize) -> u32 {
    u32::try_from(x).unwrap_or(u32::MAX)
}

/// A value shortened to one line for the headline.
fn one_line(value: &str) -> String {
    let mut lines = value.lines();
    let first = lines.next().unwrap_or("");
    if lines.next().is_some() {
        format!("{} …", first.trim_end())
    } else {
        first.to_string()
    }
}

/// The largest char-boundary-aligned slice of `source[start..end]`.
fn floor_str(source: &str, mut start: usize, mut end: usize) -> &str {
    while start > 0 && !source.is_char_boundary(start) {
        start -= 1;
    }
    while end > start && !source.is_char_boundary(end) {
        end -= 1;
    }
    &source[start..end]
}

/// 1-based line and column (in characters) of byte offset `offset` of `source`.
pub fn line_column(source: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(source.len());
    let before = floor_str(source, 0, offset);
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = before[line_start..].chars().count() + 1;
    (line, column)
}

/// The text of 1-based line `line` of `source`, without its line break.
pub fn line_text(source: &str, line: usize) -> &str {
    source
        .split('\n')
        .nth(line.saturating_sub(1))
        .unwrap_or("")
        .trim_end_matches('\r')
}

impl fmt::Display for SceneErrorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            SceneErrorKind::Io => "I/O error",
            SceneErrorKind::Syntax => "TOML syntax error",
            SceneErrorKind::Format => "scene format error",
            SceneErrorKind::Invalid => "invalid value",
            SceneErrorKind::Limit => "beyond the device's limits",
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn result_with_scene_error_stays_small() {
        // Below clippy's `result_large_err` threshold, for this crate and its users.
        assert!(std::mem::size_of::<SceneError>() < 128);
    }

    #[test]
    fn line_column_counts_from_one() {
        let s = "a = 1\nbb = 2\n";
        assert_eq!(line_column(s, 0), (1, 1));
        assert_eq!(line_column(s, 4), (1, 5));
        assert_eq!(line_column(s, 6), (2, 1));
        assert_eq!(line_column(s, 11), (2, 6));
        assert_eq!(line_text(s, 2), "bb = 2");
    }

    #[test]
    fn display_has_caret_under_the_column() {
        let src = "x = 1\n[[point_light]]\nattenuation = [0, 0, 0]\n";
        let start = src.find('[').unwrap();
        let start = src[start + 2..].find('[').unwrap() + start + 2;
        let e = SceneError::at(
            SceneErrorKind::Invalid,
            Path::new("scenes/x.toml"),
            src,
            start..start + 9,
            "point_light[0].attenuation",
            "[0, 0, 0]",
            "k0 must be > 0",
        );
        assert_eq!((e.line, e.column), (3, 15));
        let text = e.to_string();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(
            lines[0],
            "scenes/x.toml:3:15: point_light[0].attenuation = [0, 0, 0]: k0 must be > 0"
        );
        assert_eq!(lines[2], "3 | attenuation = [0, 0, 0]");
        assert_eq!(lines[3], "  |               ^^^^^^^^^");
    }
}
