//! A TOML error (syntax, unknown field, missing field, wrong type) as a [`SceneError`]: at the
//! place TOML gives, except a value left open, and named by [`field::error_field`].

use std::path::Path;

use crate::error::{SceneError, SceneErrorKind, line_column, line_text};
use crate::field::{self, table_header};

/// Maps a TOML error (syntax, unknown field, missing field, wrong type) to a [`SceneError`].
pub(crate) fn toml_error(
    e: &toml::de::Error,
    src: &str,
    path: &Path,
    kind: SceneErrorKind,
) -> SceneError {
    let mut span = e.span().unwrap_or(0..0);
    if kind == SceneErrorKind::Syntax
        && let Some(open) = unclosed_before(src, span.start)
    {
        span = open..open + 1;
    }
    let message = e.message().trim().to_string();
    let field = field::error_field(src, span.start, &message, kind != SceneErrorKind::Syntax);
    let named = message.starts_with("unknown field") || message.starts_with("missing field");
    let value = if named || kind == SceneErrorKind::Syntax {
        String::new()
    } else {
        src.get(span.clone()).unwrap_or("").to_string()
    };
    SceneError::at(kind, path, src, span, field, value, message)
}

/// A syntax error that TOML reports at a table header, because the value on the line before
/// it was left open (`kd = [1, 1, 1` then `[[point_light]]`), belongs to that value: the offset
/// of its unclosed `[` or `{`. `None` when the error is not on a header line or the line before
/// closes what it opens.
fn unclosed_before(src: &str, offset: usize) -> Option<usize> {
    let (line, _) = line_column(src, offset);
    table_header(line_text(src, line))?;
    let previous = (1..line).rev().find(|&l| {
        let t = line_text(src, l).trim();
        !t.is_empty() && !t.starts_with('#')
    })?;
    let text = line_text(src, previous);
    let start = src
        .split('\n')
        .take(previous - 1)
        .map(|l| l.len() + 1)
        .sum::<usize>();
    let mut open = Vec::new();
    let mut quote = None;
    for (i, c) in text.char_indices() {
        match (quote, c) {
            (Some(q), c) if c == q => quote = None,
            (Some(_), _) => {}
            (None, '"' | '\'') => quote = Some(c),
            (None, '#') => break,
            (None, '[' | '{') => open.push(i),
            (None, ']' | '}') => {
                open.pop();
            }
            _ => {}
        }
    }
    // Only a value's bracket (after the `=`), not a header's.
    let eq = text.find('=')?;
    open.into_iter().find(|&i| i > eq).map(|i| start + i)
}
