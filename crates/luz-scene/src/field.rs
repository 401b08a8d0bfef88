//! The field path (`mesh[0].material.kd`, `camera.up`) of a place in a scene's TOML text, from
//! the document's own spans: inline tables, dotted keys and arrays of tables are named as the
//! parser sees them, not guessed from the table headers above the line.

use std::ops::Range;

use toml::Spanned;
use toml::de::{DeTable, DeValue};

/// The path of the innermost key or value of `src` whose span holds `offset` (a value ending
/// exactly at `offset` counts, for errors placed just after it). `None` when `src` is not
/// valid TOML or `offset` is in no key or value (a comment, a blank line).
pub(crate) fn field_path(src: &str, offset: usize) -> Option<String> {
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
            let path = if prefix.is_empty() {
                key.get_ref().to_string()
            } else {
                format!("{prefix}.{}", key.get_ref())
            };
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

#[cfg(test)]
mod tests {
    use super::*;

    fn at(src: &str, needle: &str) -> Option<String> {
        field_path(src, src.find(needle).unwrap())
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
}
