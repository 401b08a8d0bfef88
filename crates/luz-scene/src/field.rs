//! The field path (`mesh[0].material.kd`, `camera.up`) of the place in a scene's TOML text
//! where TOML reports an error: one answer, [`error_field`], for syntax and format errors
//! alike. It is read from the document's own spans, so that inline tables, dotted keys and
//! arrays of tables are named as the parser sees them; where there are no spans to read (the
//! text of a syntax error, a place in no key or value), from the table headers above the line
//! and the key on it, best effort.

use std::collections::HashMap;
use std::ops::Range;

use toml::Spanned;
use toml::de::{DeTable, DeValue};

use crate::error::{line_column, line_text};

/// How TOML's message for an unknown field begins (the field follows, in backquotes).
const UNKNOWN: &str = "unknown field `";
/// How TOML's message for a missing field begins.
const MISSING: &str = "missing field `";

/// The field path of an error TOML reports at `offset` of `src` with `message`: the key or
/// value there; for a missing field, the table it is missing from with the field's name; for
/// an unknown field, that field. `valid_toml` is whether `src` is a TOML document (a format
/// error): only then are its spans read, and every syntax error is named from the headers,
/// even one whose text the span parser would take (a float that overflows).
pub(crate) fn error_field(src: &str, offset: usize, message: &str, valid_toml: bool) -> String {
    match valid_toml.then(|| from_spans(src, offset)).flatten() {
        Some(path) => with_named_field(path, message),
        None => from_headers(src, offset, message),
    }
}

/// `table.key`, or `key` at the top level.
fn join(table: &str, key: &str) -> String {
    if table.is_empty() {
        key.to_string()
    } else {
        format!("{table}.{key}")
    }
}

/// The field named in backquotes in `message` after `prefix` (`` unknown field `kx` ``).
fn quoted<'m>(message: &'m str, prefix: &str) -> Option<&'m str> {
    let rest = message.strip_prefix(prefix)?;
    Some(&rest[..rest.find('`')?])
}

/// The path the spans give, with the field a missing- or unknown-field message names: a
/// missing field's span is its table's, and an unknown field's may be its table's too.
fn with_named_field(path: String, message: &str) -> String {
    if let Some(missing) = quoted(message, MISSING) {
        return join(&path, missing);
    }
    if let Some(unknown) = quoted(message, UNKNOWN)
        && !(path == unknown || path.ends_with(&format!(".{unknown}")))
    {
        return format!("{path}.{unknown}");
    }
    path
}

/// The path of the innermost key or value of `src` whose span holds `offset` (a value ending
/// exactly at `offset` counts, for errors placed just after it). `None` when `src` is not
/// valid TOML or `offset` is in no key or value (a comment, a blank line).
fn from_spans(src: &str, offset: usize) -> Option<String> {
    let doc = DeTable::parse(src).ok()?;
    let mut best = Best {
        offset,
        found: None,
    };
    best.table(doc.get_ref(), "");
    best.found.map(|(_, path)| path)
}

/// The smallest span found so far that holds the offset, and its path.
struct Best {
    offset: usize,
    found: Option<(usize, String)>,
}

impl Best {
    fn consider(&mut self, span: Range<usize>, path: &str) {
        let holds = span.start <= self.offset && self.offset < span.end.max(span.start + 1);
        let len = span.end - span.start;
        if holds && self.found.as_ref().is_none_or(|(l, _)| len <= *l) {
            self.found = Some((len, path.to_string()));
        }
    }

    fn table(&mut self, table: &DeTable<'_>, prefix: &str) {
        for (key, value) in table {
            let path = join(prefix, key.get_ref());
            self.consider(key.span(), &path);
            self.value(value, &path);
        }
    }

    fn value(&mut self, value: &Spanned<DeValue<'_>>, path: &str) {
        self.consider(value.span(), path);
        match value.get_ref() {
            DeValue::Table(t) => self.table(t, path),
            DeValue::Array(a) => {
                for (i, v) in a.iter().enumerate() {
                    self.value(v, &format!("{path}[{i}]"));
                }
            }
            _ => {}
        }
    }
}

/// The field path (`point_light[1].position`) of the place `offset` in `src`, worked out from
/// the table headers above it and the key on its line. Best effort: it is used for messages.
fn from_headers(src: &str, offset: usize, message: &str) -> String {
    let (line, column) = line_column(src, offset);
    let mut counts: HashMap<String, usize> = HashMap::new();
    let mut table = String::new();
    for text in src.split('\n').take(line) {
        let Some((name, array)) = table_header(text) else {
            continue;
        };
        if array {
            *counts.entry(name.join(".")).or_insert(0) += 1;
        }
        let mut path = String::new();
        for i in 0..name.len() {
            if i > 0 {
                path.push('.');
            }
            path += &name[i];
            if let Some(seen) = counts.get(&name[..=i].join(".")) {
                path += &format!("[{}]", seen.saturating_sub(1));
            }
        }
        table = path;
    }
    let on_header = table_header(line_text(src, line)).is_some();
    if on_header && message.starts_with(UNKNOWN) {
        // `[fogg]`: the unknown key is the header itself.
        return table;
    }
    if let Some(name) = quoted(message, UNKNOWN).or_else(|| quoted(message, MISSING)) {
        return join(&table, name);
    }
    let text = line_text(src, line);
    if !on_header {
        // The key before the `=` that precedes the place, or, for an error on the key itself
        // (a duplicate key), the key of the line.
        let before: String = text.chars().take(column.saturating_sub(1)).collect();
        let key = match before.find('=') {
            Some(eq) => &before[..eq],
            None => text
                .split('=')
                .next()
                .filter(|_| text.contains('='))
                .unwrap_or(""),
        };
        let key = key.trim().trim_matches('"').trim_matches('\'');
        if !key.is_empty() {
            return join(&table, key);
        }
    }
    table
}

/// A table header line `[a.b]` or `[[a.b]]`: its dotted name and whether it is an array.
pub(crate) fn table_header(line: &str) -> Option<(Vec<String>, bool)> {
    let text = line.trim();
    let text = match text.find('#') {
        Some(comment) => text[..comment].trim_end(),
        None => text,
    };
    let (inner, array) = if let Some(rest) = text.strip_prefix("[[") {
        (rest.strip_suffix("]]")?, true)
    } else {
        (text.strip_prefix('[')?.strip_suffix(']')?, false)
    };
    let parts: Vec<String> = inner
        .split('.')
        .map(|part| part.trim().trim_matches('"').trim_matches('\'').to_string())
        .collect();
    if parts.iter().any(|part| {
        part.is_empty()
            || !part
                .chars()
                .all(|c| c.is_alphanumeric() || c == '_' || c == '-' || c == ' ')
    }) {
        return None;
    }
    Some((parts, array))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(src: &str, needle: &str) -> Option<String> {
        from_spans(src, src.find(needle).unwrap())
    }

    #[test]
    fn inline_tables_and_dotted_keys_keep_every_part() {
        let src = "[[mesh]]\nshape = \"cube\"\nmaterial = { kd = [1, 1] }\n";
        assert_eq!(at(src, "[1, 1]").as_deref(), Some("mesh[0].material.kd"));
        let src = "[camera]\nup.x = 1\n";
        assert_eq!(at(src, "up").as_deref(), Some("camera.up"));
        assert_eq!(at(src, "x").as_deref(), Some("camera.up.x"));
        assert_eq!(at(src, "1").as_deref(), Some("camera.up.x"));
    }

    #[test]
    fn arrays_of_tables_and_elements_are_numbered() {
        let src = "[[mesh]]\nshape = \"cube\"\n[[mesh]]\nshape = \"plane\"\n\
                   [mesh.material]\nkd = [0, \"a\", 0]\n";
        assert_eq!(at(src, "\"plane\"").as_deref(), Some("mesh[1].shape"));
        assert_eq!(at(src, "\"a\"").as_deref(), Some("mesh[1].material.kd[1]"));
    }

    #[test]
    fn field_paths_from_headers() {
        let src = "a = 1\n[[mesh]]\nshape = \"cube\"\n[mesh.material]\nkd = 1\n[[mesh]]\n\
                   [mesh.material]\nkx = 2\n";
        let at = |s: &str| src.rfind(s).unwrap();
        assert_eq!(from_headers(src, 4, ""), "a");
        assert_eq!(
            from_headers(src, at("kd = 1") + 5, ""),
            "mesh[0].material.kd"
        );
        assert_eq!(
            from_headers(src, at("kx"), "unknown field `kx`, expected ..."),
            "mesh[1].material.kx"
        );
        assert_eq!(from_headers(src, at("[[mesh]]"), ""), "mesh[1]");
    }
}
