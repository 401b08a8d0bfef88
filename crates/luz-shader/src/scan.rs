//! Lexical scans of a shader's text that luz makes before naga sees it: comments, directives,
//! nesting depth, macro expansion size, and the light defines a file fixes itself. They are
//! what keep hostile input (a NUL byte, 20,000 parentheses, a macro that doubles 30 times) from
//! reaching naga, whose parser recurses and whose preprocessor has no bound.
//!
//! The bounds are stated here and in docs/robustness.md.

use std::collections::HashMap;

/// The largest expanded source luz hands to naga, in bytes (includes resolved).
pub const MAX_EXPANDED_BYTES: usize = 4 << 20;

/// The most `#include` directives one expansion resolves (a file included twice by each of 30
/// levels of files would be 2^30).
pub const MAX_INCLUDES: usize = 10_000;

/// The deepest nesting of `(`, `[` and `{` luz hands to naga.
pub const MAX_NESTING: usize = 256;

/// The most operands of one expression luz hands to naga: between two `;`, `{` or `}` (a sum
/// of 100,000 terms is within it; naga's parser and writers recurse once per operand).
pub const MAX_OPERANDS: usize = 200_000;

/// The most tokens macros may expand to in one shader, all uses together.
pub const MAX_MACRO_TOKENS: u64 = 1 << 20;

/// `line` with its comments replaced by spaces (byte for byte, so columns do not move).
/// `in_block` carries a `/* */` comment from one line to the next.
pub fn blank_comments(line: &str, in_block: &mut bool) -> String {
    let b = line.as_bytes();
    let mut out = b.to_vec();
    let mut i = 0;
    while i < b.len() {
        if *in_block {
            if b[i..].starts_with(b"*/") {
                out[i..i + 2].fill(b' ');
                i += 2;
                *in_block = false;
            } else {
                out[i] = b' ';
                i += 1;
            }
        } else if b[i..].starts_with(b"//") {
            out[i..].fill(b' ');
            break;
        } else if b[i..].starts_with(b"/*") {
            out[i..i + 2].fill(b' ');
            i += 2;
            *in_block = true;
        } else {
            i += 1;
        }
    }
    // Whole characters were replaced by ASCII spaces, so the text is still UTF-8.
    String::from_utf8(out).unwrap_or_else(|e| String::from_utf8_lossy(e.as_bytes()).into_owned())
}

/// The lines of `text` with comments blanked (byte lengths kept).
pub fn code_lines(text: &str) -> Vec<String> {
    let mut in_block = false;
    text.lines()
        .map(|l| blank_comments(l, &mut in_block))
        .collect()
}

/// The first character GLSL cannot contain: a control character other than tab, newline,
/// carriage return, vertical tab and form feed (a NUL byte, say). Its byte offset and itself.
pub fn forbidden_character(text: &str) -> Option<(usize, char)> {
    text.char_indices()
        .find(|&(_, c)| c.is_control() && !matches!(c, '\t' | '\n' | '\r' | '\x0B' | '\x0C'))
}

/// A preprocessor directive: its name and the rest of the line (`#define A 1` → `define`,
/// ` A 1`).
pub fn directive(code_line: &str) -> Option<(&str, &str)> {
    let rest = code_line.trim_start().strip_prefix('#')?.trim_start();
    let end = rest
        .find(|c: char| !c.is_ascii_alphanumeric() && c != '_')
        .unwrap_or(rest.len());
    Some((&rest[..end], &rest[end..]))
}

fn is_ident_start(b: u8) -> bool {
    b.is_ascii_alphabetic() || b == b'_'
}

fn is_ident(b: u8) -> bool {
    b.is_ascii_alphanumeric() || b == b'_'
}

/// The tokens of a line of code, roughly as a preprocessor sees them: identifiers, numbers
/// and single punctuation characters, with their byte offsets.
pub fn tokens(code: &str) -> Vec<(usize, &str)> {
    let b = code.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let start = i;
        if b[i].is_ascii_whitespace() {
            i += 1;
            continue;
        }
        if is_ident_start(b[i]) || b[i].is_ascii_digit() {
            while i < b.len() && (is_ident(b[i]) || b[i] == b'.') {
                i += 1;
            }
        } else {
            i += code[i..].chars().next().map_or(1, char::len_utf8);
        }
        out.push((start, &code[start..i]));
    }
    out
}

/// Which bound of the code's shape a shader passes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Excess {
    /// Brackets nest deeper than [`MAX_NESTING`].
    Nesting,
    /// One statement has more than [`MAX_OPERANDS`] operands.
    Operands,
}

/// The first place (0-based line, byte column) where the code lines (comments blanked,
/// directives skipped) pass `max_nesting` levels of `(`, `[`, `{`, or `max_operands`
/// operands (identifiers and numbers) between two `;`, `{` or `}`.
pub fn excess(
    lines: &[String],
    max_nesting: usize,
    max_operands: usize,
) -> Option<(Excess, (usize, usize))> {
    let mut depth = 0usize;
    let mut operands = 0usize;
    for (n, line) in lines.iter().enumerate() {
        if directive(line).is_some() {
            continue;
        }
        for (col, t) in tokens(line) {
            match t {
                "(" | "[" | "{" => {
                    depth += 1;
                    if depth > max_nesting {
                        return Some((Excess::Nesting, (n, col)));
                    }
                    if t == "{" {
                        operands = 0;
                    }
                }
                ")" | "]" | "}" => {
                    depth = depth.saturating_sub(1);
                    if t == "}" {
                        operands = 0;
                    }
                }
                ";" => operands = 0,
                _ if t.as_bytes()[0].is_ascii_alphanumeric() || t.starts_with('_') => {
                    operands += 1;
                    if operands > max_operands {
                        return Some((Excess::Operands, (n, col)));
                    }
                }
                _ => {}
            }
        }
    }
    None
}

/// A macro as `#define` writes it: its parameters (none for an object-like macro) and body.
#[derive(Clone, Debug)]
struct Macro {
    params: Option<Vec<String>>,
    body: Vec<String>,
}

/// How many tokens the macros of `lines` expand to, all their uses together, counted as a
/// preprocessor would expand them (saturating, and stopping once past `limit`). Returns the
/// (0-based) line where the count passed `limit`, if it did.
pub fn macro_bomb(lines: &[String], limit: u64) -> Option<usize> {
    let mut macros: HashMap<String, Macro> = HashMap::new();
    let mut total = 0u64;
    for (n, line) in lines.iter().enumerate() {
        if let Some((name, rest)) = directive(line) {
            if name == "define"
                && let Some((macro_name, m)) = parse_define(rest)
            {
                macros.insert(macro_name, m);
            } else if name == "undef" {
                macros.remove(rest.trim());
            }
            continue;
        }
        let toks: Vec<&str> = tokens(line).into_iter().map(|(_, t)| t).collect();
        let mut sizer = Sizer {
            macros: &macros,
            limit,
            active: Vec::new(),
        };
        total = total.saturating_add(sizer.size(&toks));
        if total > limit {
            return Some(n);
        }
    }
    None
}

fn parse_define(rest: &str) -> Option<(String, Macro)> {
    let rest = rest.trim_start();
    let end = rest
        .find(|c: char| !c.is_ascii_alphanumeric() && c != '_')
        .unwrap_or(rest.len());
    let name = rest[..end].to_string();
    if name.is_empty() {
        return None;
    }
    let after = &rest[end..];
    let (params, body) = match after.strip_prefix('(') {
        Some(p) => {
            let close = p.find(')')?;
            let params = p[..close]
                .split(',')
                .map(|s| s.trim().to_string())
                .filter(|s| !s.is_empty())
                .collect();
            (Some(params), &p[close + 1..])
        }
        None => (None, after),
    };
    let body = tokens(body)
        .into_iter()
        .map(|(_, t)| t.to_string())
        .collect();
    Some((name, Macro { params, body }))
}

struct Sizer<'a> {
    macros: &'a HashMap<String, Macro>,
    limit: u64,
    /// The macros being expanded (a macro does not expand inside itself).
    active: Vec<&'a str>,
}

impl<'a> Sizer<'a> {
    /// The expanded size of `toks`, saturating once past the limit.
    fn size(&mut self, toks: &[&str]) -> u64 {
        let mut total = 0u64;
        let mut i = 0;
        while i < toks.len() && total <= self.limit {
            let t = toks[i];
            i += 1;
            let Some((name, m)) = self.macros.get_key_value(t) else {
                total += 1;
                continue;
            };
            if self.active.contains(&name.as_str()) {
                total += 1;
                continue;
            }
            let args = match &m.params {
                None => Vec::new(),
                Some(_) if toks.get(i) != Some(&"(") => {
                    total += 1;
                    continue;
                }
                Some(_) => {
                    let (args, next) = split_args(toks, i);
                    i = next;
                    args
                }
            };
            total = total.saturating_add(self.expand(name, m, &args));
        }
        total
    }

    fn expand(&mut self, name: &'a str, m: &'a Macro, args: &[Vec<&str>]) -> u64 {
        let params = m.params.as_deref().unwrap_or_default();
        let arg_sizes: Vec<u64> = args.iter().map(|a| self.size(a)).collect();
        self.active.push(name);
        let mut total = 0u64;
        let mut plain: Vec<&str> = Vec::new();
        for t in &m.body {
            match params.iter().position(|p| p == t) {
                Some(k) => total = total.saturating_add(arg_sizes.get(k).copied().unwrap_or(0)),
                None => plain.push(t),
            }
        }
        total = total.saturating_add(self.size(&plain));
        self.active.pop();
        total
    }
}

/// The arguments of a macro call whose `(` is at `open`, and the index after its `)`.
fn split_args<'t>(toks: &[&'t str], open: usize) -> (Vec<Vec<&'t str>>, usize) {
    let mut args = vec![Vec::new()];
    let mut depth = 0usize;
    let mut i = open;
    while i < toks.len() {
        let t = toks[i];
        i += 1;
        match t {
            "(" => {
                depth += 1;
                if depth == 1 {
                    continue;
                }
            }
            ")" => {
                depth -= 1;
                if depth == 0 {
                    break;
                }
            }
            "," if depth == 1 => {
                args.push(Vec::new());
                continue;
            }
            _ => {}
        }
        if let Some(last) = args.last_mut() {
            last.push(t);
        }
    }
    (args, i)
}

/// The defines among `names` that the file sets unconditionally: a `#define NAME value`
/// outside every `#if`, `#ifdef` and `#ifndef` (an include guard, `#ifndef X` then a bare
/// `#define X`, does not count as a condition). A define guarded by `#ifndef NAME` (a default)
/// is left open. In the order they appear, with their values.
pub fn fixed_defines(lines: &[String], names: &[&str]) -> Vec<(String, String)> {
    // One entry per open conditional: whether it is a real condition (not an include guard).
    let mut open: Vec<bool> = Vec::new();
    let mut last_ifndef: Option<String> = None;
    let mut out: Vec<(String, String)> = Vec::new();
    for line in lines {
        let Some((name, rest)) = directive(line) else {
            continue;
        };
        let rest = rest.trim();
        let (first, value) = rest.split_once(char::is_whitespace).unwrap_or((rest, ""));
        let after_ifndef = last_ifndef.take();
        match name {
            "if" | "ifdef" => open.push(true),
            "ifndef" => {
                open.push(true);
                last_ifndef = Some(first.to_string());
            }
            "endif" => {
                open.pop();
            }
            "define" if value.trim().is_empty() && after_ifndef.as_deref() == Some(first) => {
                if let Some(level) = open.last_mut() {
                    *level = false;
                }
            }
            "define"
                if !open.contains(&true)
                    && names.contains(&first)
                    && !out.iter().any(|(d, _)| d == first) =>
            {
                out.push((first.to_string(), value.trim().to_string()));
            }
            "undef" if !open.contains(&true) => out.retain(|(d, _)| d != first),
            _ => {}
        }
    }
    out
}

/// `line` with each use of a define of `defines` replaced by its value, padded with spaces to
/// the name's length so that every column stays where it was: naga then places an error on the
/// user's line, not on the `#define` line luz wrote. Names in `#ifdef`, `#ifndef`, `#define`,
/// `#undef` lines and after `defined` are left alone (they ask whether a name is defined). A
/// value longer than its name is left to the preprocessor.
pub fn substitute_defines(line: &str, code: &str, defines: &[(String, String)]) -> String {
    if defines.is_empty()
        || matches!(
            directive(code),
            Some(("ifdef" | "ifndef" | "define" | "undef", _))
        )
    {
        return line.to_string();
    }
    let mut out = line.as_bytes().to_vec();
    let toks = tokens(code);
    for (k, &(at, t)) in toks.iter().enumerate() {
        let Some((name, value)) = defines.iter().find(|(n, _)| n == t) else {
            continue;
        };
        let after_defined = toks[..k]
            .iter()
            .rev()
            .find(|(_, p)| *p != "(")
            .is_some_and(|(_, p)| *p == "defined");
        if after_defined || value.len() > name.len() {
            continue;
        }
        out[at..at + name.len()].fill(b' ');
        out[at..at + value.len()].copy_from_slice(value.as_bytes());
    }
    String::from_utf8(out).unwrap_or_else(|_| line.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn comments_are_blanked_byte_for_byte_across_lines() {
        let mut in_block = false;
        assert_eq!(blank_comments("a /* b", &mut in_block), "a     ");
        assert!(in_block);
        assert_eq!(blank_comments("é */ c // d", &mut in_block), "      c     ");
        assert!(!in_block);
    }

    #[test]
    fn nesting_and_operands_are_measured_outside_directives() {
        let lines = code_lines("#if ((1))\nfloat x = ((a + b));\n{ c; }\n");
        assert_eq!(excess(&lines, 2, 4), None);
        assert_eq!(excess(&lines, 1, 4), Some((Excess::Nesting, (1, 11))));
        assert_eq!(excess(&lines, 2, 3), Some((Excess::Operands, (1, 16))));
    }

    #[test]
    fn a_doubling_macro_chain_is_a_bomb_and_a_plain_macro_is_not() {
        let mut text = String::from("#define A0 1.0\n");
        for i in 1..=30 {
            text.push_str(&format!("#define A{i} A{} A{}\n", i - 1, i - 1));
        }
        text.push_str("float x = A30;\n");
        let lines = code_lines(&text);
        assert_eq!(macro_bomb(&lines, 1 << 20), Some(31));
        let lines = code_lines("#define N 3\n#define F(x) (x + N)\nfloat y = F(F(2));\n");
        assert_eq!(macro_bomb(&lines, 1 << 20), None);
        let lines = code_lines(
            "#define D(x) x x\nfloat y = D(D(D(D(D(D(D(D(D(D(D(D(D(D(D(D(D(D(D(D(D(1)))))))))))))))))))));\n",
        );
        assert_eq!(macro_bomb(&lines, 1 << 20), Some(1));
    }

    #[test]
    fn unconditional_defines_are_fixed_and_guarded_ones_are_open() {
        let text = "#ifndef LIB_H\n#define LIB_H\n#define NUM_PLIGHTS 2\n#ifndef FOG\n#define FOG 1\n#endif\n#if X\n#define NUM_SLIGHTS 1\n#endif\n#endif\n";
        let fixed = fixed_defines(&code_lines(text), &["NUM_PLIGHTS", "FOG", "NUM_SLIGHTS"]);
        assert_eq!(fixed, [("NUM_PLIGHTS".to_string(), "2".to_string())]);
    }

    #[test]
    fn defines_are_substituted_in_place_except_where_definedness_is_asked() {
        let d = [("NUM_PLIGHTS".to_string(), "2".to_string())];
        let s = |l: &str| substitute_defines(l, l, &d);
        assert_eq!(s("a[NUM_PLIGHTS];"), "a[2          ];");
        assert_eq!(s("#ifdef NUM_PLIGHTS"), "#ifdef NUM_PLIGHTS");
        assert_eq!(s("#if defined(NUM_PLIGHTS)"), "#if defined(NUM_PLIGHTS)");
        assert_eq!(s("NUM_PLIGHTS_X"), "NUM_PLIGHTS_X");
    }

    #[test]
    fn a_nul_byte_is_forbidden_and_a_tab_is_not() {
        assert_eq!(forbidden_character("a\tb\0c"), Some((3, '\0')));
        assert_eq!(forbidden_character("a\r\n\x0c"), None);
    }
}
