//! Lexical scans of a shader's text that luz makes before naga sees it: comments, directives,
//! nesting depth, macro expansion size, and the light defines a file fixes itself. They are
//! what keep hostile input (a NUL byte, 20,000 parentheses, a macro that doubles 30 times) from
//! reaching naga, whose parser recurses and whose preprocessor has no bound.
//!
//! The bounds are [`crate::limits`]'s, explained in docs/robustness.md.

use std::borrow::Cow;
use std::collections::HashMap;

use crate::limits::MAX_BRACES;

/// `line` with its comments replaced by spaces (byte for byte, so columns do not move).
/// `in_block` carries a `/* */` comment from one line to the next. A line with no comment is
/// returned as it is, without a copy.
pub fn blank_comments<'a>(line: &'a str, in_block: &mut bool) -> Cow<'a, str> {
    if !*in_block && !line.as_bytes().contains(&b'/') {
        return Cow::Borrowed(line);
    }
    let mut out = line.as_bytes().to_vec();
    *in_block = blank(&mut out, *in_block);
    Cow::Owned(utf8(out))
}

/// `text` with its comments replaced by spaces, byte for byte: its line ends are kept (those
/// inside a `/* */` comment too), so every line, column and offset is where it was. Its
/// [`str::lines`] are the lines of `text` with comments blanked.
pub fn code_text(text: &str) -> String {
    let mut out = text.as_bytes().to_vec();
    blank(&mut out, false);
    utf8(out)
}

/// Whole characters were replaced by ASCII spaces, so the text is still UTF-8.
fn utf8(bytes: Vec<u8>) -> String {
    String::from_utf8(bytes).unwrap_or_else(|e| String::from_utf8_lossy(e.as_bytes()).into_owned())
}

/// Blanks the comments of `b` in place, keeping line ends; `in_block` says whether it starts
/// inside a `/* */` comment. Whether it ends inside one.
fn blank(b: &mut [u8], mut in_block: bool) -> bool {
    let blank_keeping_line_ends = |s: &mut [u8]| {
        for c in s.iter_mut().filter(|c| !matches!(c, b'\n' | b'\r')) {
            *c = b' ';
        }
    };
    let mut i = 0;
    while i < b.len() {
        if in_block {
            match find_close(&b[i..]) {
                Some(k) => {
                    blank_keeping_line_ends(&mut b[i..i + k + 2]);
                    i += k + 2;
                    in_block = false;
                }
                None => {
                    blank_keeping_line_ends(&mut b[i..]);
                    break;
                }
            }
            continue;
        }
        let Some(k) = b[i..].iter().position(|&c| c == b'/') else {
            break;
        };
        i += k;
        match b.get(i + 1) {
            Some(b'/') => {
                let end = b[i..]
                    .iter()
                    .position(|&c| c == b'\n')
                    .map_or(b.len(), |k| i + k);
                // A `\r` before the `\n` is the line's end, not the comment's.
                let end = if end > i && b[end - 1] == b'\r' {
                    end - 1
                } else {
                    end
                };
                b[i..end].fill(b' ');
                i = end;
            }
            Some(b'*') => {
                b[i..i + 2].fill(b' ');
                i += 2;
                in_block = true;
            }
            _ => i += 1,
        }
    }
    in_block
}

/// The offset of the first `*/` in `b`.
fn find_close(b: &[u8]) -> Option<usize> {
    let mut i = 0;
    while let Some(k) = b[i..].iter().position(|&c| c == b'*') {
        i += k;
        if b.get(i + 1) == Some(&b'/') {
            return Some(i);
        }
        i += 1;
    }
    None
}

/// The lines of `text`, as [`str::lines`] gives them (a line ends at `\n` or `\r\n`), with
/// less work a line: the scans here go through every line of a shader of millions.
pub fn lines(text: &str) -> impl Iterator<Item = &str> + Clone {
    lines_at(text).map(|(_, line)| line)
}

/// [`lines`] with the byte offset where each starts.
pub fn lines_at(text: &str) -> LinesAt<'_> {
    LinesAt { text, at: 0 }
}

/// The lines of `text` ([`lines`]) that hold more than ASCII whitespace, with their 0-based
/// index: a scan that has nothing to do on a blank line steps over them byte by byte.
pub fn nonblank_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    let b = text.as_bytes();
    let mut i = 0;
    let mut index = 0;
    std::iter::from_fn(move || {
        loop {
            let start = i;
            while i < b.len() && b[i] != b'\n' && b[i].is_ascii_whitespace() {
                i += 1;
            }
            if i == b.len() {
                return None;
            }
            if b[i] == b'\n' {
                i += 1;
                index += 1;
                continue;
            }
            let end = b[i..]
                .iter()
                .position(|&c| c == b'\n')
                .map_or(b.len(), |k| i + k);
            let text_end = if end < b.len() && b[end - 1] == b'\r' {
                end - 1
            } else {
                end
            };
            i = (end + 1).min(b.len());
            index += 1;
            return Some((index - 1, &text[start..text_end]));
        }
    })
}

/// The iterator of [`lines_at`].
#[derive(Clone, Debug)]
pub struct LinesAt<'a> {
    text: &'a str,
    /// Where the next line starts.
    at: usize,
}

impl LinesAt<'_> {
    /// Where the next line starts.
    pub fn offset(&self) -> usize {
        self.at
    }

    /// Goes on from byte `at`, the start of a line.
    pub fn skip_to(&mut self, at: usize) {
        self.at = at;
    }
}

impl<'a> Iterator for LinesAt<'a> {
    type Item = (usize, &'a str);

    fn next(&mut self) -> Option<(usize, &'a str)> {
        let start = self.at;
        let rest = self.text.get(start..).filter(|r| !r.is_empty())?;
        let b = rest.as_bytes();
        let (line, next) = match b.iter().position(|&c| c == b'\n') {
            Some(end) if end > 0 && b[end - 1] == b'\r' => (&rest[..end - 1], end + 1),
            Some(end) => (&rest[..end], end + 1),
            None => (rest, rest.len()),
        };
        self.at += next;
        Some((start, line))
    }
}

/// The first character GLSL cannot contain: a control character other than tab, newline,
/// carriage return, vertical tab and form feed (a NUL byte, say). Its byte offset and itself.
pub fn forbidden_character(text: &str) -> Option<(usize, char)> {
    // The control characters are U+0000–U+001F, U+007F (one byte each) and U+0080–U+009F
    // (0xC2 then 0x80–0x9F): a scan of the bytes finds them without decoding the text.
    let b = text.as_bytes();
    let at = b.iter().enumerate().position(|(i, &c)| match c {
        b'\t' | b'\n' | b'\r' | 0x0B | 0x0C => false,
        0..0x20 | 0x7F => true,
        0xC2 => b.get(i + 1).is_some_and(|n| (0x80..0xA0).contains(n)),
        _ => false,
    })?;
    text[at..].chars().next().map(|c| (at, c))
}

/// A preprocessor directive: its name and the rest of the line (`#define A 1` → `define`,
/// ` A 1`).
pub fn directive(code_line: &str) -> Option<(&str, &str)> {
    // Most lines are no directive: their first byte that is no ASCII space says so, without
    // the Unicode whitespace `trim_start` looks for.
    let first = code_line.bytes().find(|b| !b.is_ascii_whitespace())?;
    if first != b'#' && first.is_ascii() {
        return None;
    }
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
    token_iter(code).collect()
}

/// [`tokens`], one at a time.
pub fn token_iter(code: &str) -> impl Iterator<Item = (usize, &str)> + '_ {
    let b = code.as_bytes();
    let mut i = 0;
    std::iter::from_fn(move || {
        while i < b.len() && b[i].is_ascii_whitespace() {
            i += 1;
        }
        if i == b.len() {
            return None;
        }
        let start = i;
        if is_ident_start(b[i]) || b[i].is_ascii_digit() {
            while i < b.len() && (is_ident(b[i]) || b[i] == b'.') {
                i += 1;
            }
        } else {
            i += code[i..].chars().next().map_or(1, char::len_utf8);
        }
        Some((start, &code[start..i]))
    })
}

/// A GLSL integer literal's value (`3`, `0x1F`, `2u`).
pub fn number(t: &str) -> Option<u32> {
    match t.strip_prefix("0x").or_else(|| t.strip_prefix("0X")) {
        Some(hex) => u32::from_str_radix(hex.trim_end_matches(['u', 'U']), 16).ok(),
        None => t.trim_end_matches(['u', 'U']).parse().ok(),
    }
}

/// The `(set, binding)` of each `layout(…)` qualifier of `code` (comments blanked) that gives
/// `binding = N`, with `set = M` or set 0; a value that is no number is looked up with
/// `resolve` (a macro's), and a qualifier whose value neither gives is not read.
pub fn layout_bindings(code: &str, resolve: &dyn Fn(&str) -> Option<u32>) -> Vec<(u32, u32)> {
    let tokens: Vec<&str> = token_iter(code).map(|(_, t)| t).collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i + 1 < tokens.len() {
        if tokens[i] != "layout" || tokens[i + 1] != "(" {
            i += 1;
            continue;
        }
        let end = (i..tokens.len())
            .find(|&k| tokens[k] == ")")
            .unwrap_or(tokens.len());
        let qualifiers = &tokens[i + 2..end];
        // `name = value` before `,` or `)`: a number or a name, or a sum or product of them.
        let value = |name: &str| {
            let at = qualifiers.iter().position(|t| *t == name)?;
            if qualifiers.get(at + 1) != Some(&"=") {
                return None;
            }
            let rest = &qualifiers[at + 2..];
            let end = rest.iter().position(|t| *t == ",").unwrap_or(rest.len());
            Some(evaluate(&rest[..end], resolve))
        };
        match (value("binding"), value("set")) {
            (Some(Some(binding)), None) => out.push((0, binding)),
            (Some(Some(binding)), Some(Some(group))) => out.push((group, binding)),
            _ => {}
        }
        i = end;
    }
    out
}

/// The value of `tokens`, numbers and names (`resolve`d) joined by `+`, `-` and `*` (a sum of
/// products); `None` for anything else, a parenthesis, a value out of `u32`'s range.
fn evaluate(tokens: &[&str], resolve: &dyn Fn(&str) -> Option<u32>) -> Option<u32> {
    let mut sum: i64 = 0;
    let (mut product, mut sign): (i64, i64) = (1, 1);
    let mut expect_value = true;
    for t in tokens {
        if expect_value {
            let v = number(t).or_else(|| resolve(t))?;
            product = product.checked_mul(i64::from(v))?;
        } else {
            match *t {
                "*" => {}
                "+" | "-" => {
                    sum = sum.checked_add(sign * product)?;
                    (product, sign) = (1, if *t == "-" { -1 } else { 1 });
                }
                _ => return None,
            }
        }
        expect_value = !expect_value;
    }
    if expect_value {
        return None;
    }
    u32::try_from(sum.checked_add(sign * product)?).ok()
}

/// Which bound of the code's shape a shader passes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Excess {
    /// Brackets nest deeper than [`MAX_NESTING`].
    Nesting,
    /// One statement has more than [`MAX_OPERANDS`] operands.
    Operands,
    /// The code opens more than [`MAX_BRACES`] braces.
    Braces,
}

/// The first place (0-based line, byte column) where the lines of `code` (a [`code_text`]:
/// comments blanked; directives are skipped) pass `max_nesting` levels of `(`, `[`, `{`, or `max_operands`
/// operands (identifiers and numbers) between two `;`, `{` or `}`.
pub fn excess(
    code: &str,
    max_nesting: usize,
    max_operands: usize,
) -> Option<(Excess, (usize, usize))> {
    let mut depth = 0usize;
    let mut operands = 0usize;
    let mut braces = 0usize;
    // Inside `#if 0` (to its `#else`, `#elif` or `#endif`) the code is dropped by the
    // preprocessor: it is not counted. `skipping` is the `#if` depth of the region, nested
    // `#if`s inside it counted so that their `#endif` does not end it.
    let mut skipping: Option<usize> = None;
    let mut if_depth = 0usize;
    for (n, line) in nonblank_lines(code) {
        if let Some((name, rest)) = directive(line) {
            match name {
                "if" | "ifdef" | "ifndef" => {
                    if_depth += 1;
                    if skipping.is_none() && name == "if" && rest.trim() == "0" {
                        skipping = Some(if_depth);
                    }
                }
                "else" | "elif" if skipping == Some(if_depth) => skipping = None,
                "endif" => {
                    if skipping == Some(if_depth) {
                        skipping = None;
                    }
                    if_depth = if_depth.saturating_sub(1);
                }
                _ => {}
            }
            continue;
        }
        if skipping.is_some() {
            continue;
        }
        for (col, t) in token_iter(line) {
            match t {
                "(" | "[" | "{" => {
                    depth += 1;
                    if depth > max_nesting {
                        return Some((Excess::Nesting, (n, col)));
                    }
                    if t == "{" {
                        operands = 0;
                        braces += 1;
                        if braces > MAX_BRACES {
                            return Some((Excess::Braces, (n, col)));
                        }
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

/// The macros defined so far, by name. Every token of a line that follows a `#define` is
/// looked up, so the hash is foldhash's, several times faster than SipHash on short names and
/// seeded at random as SipHash is.
type Macros = HashMap<String, Macro, foldhash::fast::RandomState>;

/// A macro as `#define` writes it: its parameters (none for an object-like macro) and body.
#[derive(Clone, Debug)]
struct Macro {
    params: Option<Vec<String>>,
    body: Vec<String>,
}

/// How many tokens the macros of `code` (a [`code_text`]) add when they are expanded, all
/// their uses together, as a preprocessor would expand them: what each line of code expands
/// to beyond the tokens written on it (a line without a macro adds none). Returns the
/// (0-based) line where the count passed `limit`, if it did.
pub fn macro_bomb(code: &str, limit: u64) -> Option<usize> {
    let mut macros = Macros::default();
    let mut added = 0u64;
    for (n, line) in nonblank_lines(code) {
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
        if macros.is_empty() {
            continue;
        }
        // Most lines use no macro: asked token by token before the line's tokens are kept.
        if !token_iter(line).any(|(_, t)| macros.contains_key(t)) {
            continue;
        }
        let toks: Vec<&str> = token_iter(line).map(|(_, t)| t).collect();
        let written = toks.len() as u64;
        // Sizes are exact up to the cap and past it once they pass it, so whether the line
        // adds more than `limit` is decided exactly.
        let mut sizer = Sizer {
            macros: &macros,
            limit: limit.saturating_add(written),
            active: Vec::new(),
        };
        added = added.saturating_add(sizer.size(&toks).saturating_sub(written));
        if added > limit {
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
    // A macro's name is an identifier: `#define 2 …` defines none (the preprocessor refuses
    // it), and a number is never expanded.
    if !name.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_') {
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
    macros: &'a Macros,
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

/// The defines among `names` that `code` (a [`code_text`]) sets unconditionally: a `#define NAME value`
/// outside every `#if`, `#ifdef` and `#ifndef` (an include guard, `#ifndef X` then a bare
/// `#define X`, does not count as a condition). A define guarded by `#ifndef NAME` (a default)
/// is left open. In the order they appear, with their values.
pub fn fixed_defines(code: &str, names: &[&str]) -> Vec<(String, String)> {
    // One entry per open conditional: whether it is a real condition (not an include guard).
    let mut open: Vec<bool> = Vec::new();
    let mut last_ifndef: Option<String> = None;
    let mut out: Vec<(String, String)> = Vec::new();
    for (_, line) in nonblank_lines(code) {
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
/// value longer than its name is left to the preprocessor. [`Expanded::naga_text`] asks only of
/// the lines that hold a define's name (it finds them by one search of the text).
///
/// [`Expanded::naga_text`]: crate::source::Expanded::naga_text
pub fn substitute_defines<'a>(
    line: &'a str,
    code: &str,
    defines: &[(String, String)],
) -> Cow<'a, str> {
    if defines.is_empty()
        || matches!(
            directive(code),
            Some(("ifdef" | "ifndef" | "define" | "undef", _))
        )
    {
        return Cow::Borrowed(line);
    }
    let toks = tokens(code);
    if !toks
        .iter()
        .any(|(_, t)| defines.iter().any(|(n, _)| n == t))
    {
        return Cow::Borrowed(line);
    }
    let mut out = line.as_bytes().to_vec();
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
    String::from_utf8(out).map_or(Cow::Borrowed(line), Cow::Owned)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layout_bindings_are_read_with_their_set() {
        let code = "layout(set = 1, binding = 3) uniform sampler2D a;\nlayout(binding=0x2, std140) uniform B { vec4 x; } b;\nlayout(std430, set = 2, binding = N) buffer C { float c[]; };\nlayout(set = S, binding = 1) uniform sampler2D d;\nlayout(binding = 0 + 4) uniform sampler2D e;\nlayout(binding = N * 2 - 1, set = 3) uniform sampler2D f;\nlayout(binding = (2)) uniform sampler2D g;\nlayout(binding = 1 - 2) uniform sampler2D h;\nlayout(location = 0) in vec2 uv;\n";
        let none = |_: &str| None;
        assert_eq!(layout_bindings(code, &none), [(1, 3), (0, 2), (0, 4)]);
        let n = |name: &str| (name == "N").then_some(5);
        assert_eq!(
            layout_bindings(code, &n),
            [(1, 3), (0, 2), (2, 5), (0, 4), (3, 9)]
        );
    }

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
        let lines = code_text("#if ((1))\nfloat x = ((a + b));\n{ c; }\n");
        assert_eq!(excess(&lines, 2, 4), None);
        assert_eq!(excess(&lines, 1, 4), Some((Excess::Nesting, (1, 11))));
        assert_eq!(excess(&lines, 2, 3), Some((Excess::Operands, (1, 16))));
        // What `#if 0` drops is not counted (braces and brackets
        // in it were); a nested `#if` inside does not end the region, its `#else` does.
        let dropped =
            code_text("#if 0\n((((\n#ifdef X\n#endif\n((((\n#else\n(a);\n#endif\n((b));\n");
        assert_eq!(excess(&dropped, 2, 4), None);
        assert_eq!(excess(&dropped, 1, 4), Some((Excess::Nesting, (8, 1))));
    }

    #[test]
    fn a_doubling_macro_chain_is_a_bomb_and_a_plain_macro_is_not() {
        let mut text = String::from("#define A0 1.0\n");
        for i in 1..=30 {
            text.push_str(&format!("#define A{i} A{} A{}\n", i - 1, i - 1));
        }
        text.push_str("float x = A30;\n");
        let lines = code_text(&text);
        assert_eq!(macro_bomb(&lines, 1 << 20), Some(31));
        let lines = code_text("#define N 3\n#define F(x) (x + N)\nfloat y = F(F(2));\n");
        assert_eq!(macro_bomb(&lines, 1 << 20), None);
        let lines = code_text(
            "#define D(x) x x\nfloat y = D(D(D(D(D(D(D(D(D(D(D(D(D(D(D(D(D(D(D(D(D(1)))))))))))))))))))));\n",
        );
        assert_eq!(macro_bomb(&lines, 1 << 20), Some(1));
    }

    #[test]
    fn only_what_macros_add_counts_so_a_large_file_without_macros_is_no_bomb() {
        // 300,000 statements (3 MB, 1.8 million tokens) and 2,000,000 `;`: no macro, so
        // nothing is added however many tokens there are.
        let statements = "x += 1.0;\n".repeat(300_000);
        assert_eq!(macro_bomb(&code_text(&statements), 1 << 20), None);
        let semicolons = format!("void main() {{{}}}\n", ";".repeat(2_000_000));
        assert_eq!(macro_bomb(&code_text(&semicolons), 1 << 20), None);
        // A macro used 300,000 times that expands to one token adds none either; one that
        // expands to five adds four a use, past the limit at the 262,145th use.
        let uses = format!("#define ONE 1.0\n{}", "x += ONE;\n".repeat(300_000));
        assert_eq!(macro_bomb(&code_text(&uses), 1 << 20), None);
        let uses = format!("#define TWO (1.0 + 1.0)\n{}", "x += TWO;\n".repeat(300_000));
        assert_eq!(macro_bomb(&code_text(&uses), 1 << 20), Some(262_145));
        // A bomb after 1.5 million plain tokens on its line is still found.
        let mut text = String::from("#define A0 1.0\n");
        for i in 1..=30 {
            text.push_str(&format!("#define A{i} A{} A{}\n", i - 1, i - 1));
        }
        text.push_str(&format!("float x = {}A30;\n", "a + ".repeat(750_000)));
        assert_eq!(macro_bomb(&code_text(&text), 1 << 20), Some(31));
    }

    #[test]
    fn lines_are_those_of_str_lines() {
        for text in [
            "",
            "\n",
            "a",
            "a\n",
            "a\r\nb\r\n",
            "a\r",
            "\r\n\r\n",
            "a\rb\n\nc",
        ] {
            assert_eq!(
                lines(text).collect::<Vec<_>>(),
                text.lines().collect::<Vec<_>>(),
                "{text:?}"
            );
        }
    }

    #[test]
    fn nonblank_lines_are_the_lines_with_more_than_spaces() {
        let text = "a\n\n  \t\n \r\n b \r\n\u{a0}\n  \nc\r";
        let expected: Vec<(usize, &str)> = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.bytes().all(|b| b.is_ascii_whitespace()))
            .collect();
        assert_eq!(nonblank_lines(text).collect::<Vec<_>>(), expected);
        assert_eq!(expected.len(), 4);
    }

    #[test]
    fn the_code_text_is_the_lines_with_comments_blanked() {
        let text = "a /* b\r\n c */ d // e\r\n/* f\n\ng */ h\n// i\nj/k / * /**/\n";
        let mut in_block = false;
        let per_line: Vec<String> = text
            .lines()
            .map(|l| blank_comments(l, &mut in_block).into_owned())
            .collect();
        let code = code_text(text);
        assert_eq!(code.len(), text.len());
        assert_eq!(code.lines().collect::<Vec<_>>(), per_line);
        assert_eq!(
            code,
            "a     \r\n      d     \r\n    \n\n     h\n    \nj/k / *     \n"
        );
    }

    #[test]
    fn unconditional_defines_are_fixed_and_guarded_ones_are_open() {
        let text = "#ifndef LIB_H\n#define LIB_H\n#define NUM_PLIGHTS 2\n#ifndef FOG\n#define FOG 1\n#endif\n#if X\n#define NUM_SLIGHTS 1\n#endif\n#endif\n";
        let fixed = fixed_defines(&code_text(text), &["NUM_PLIGHTS", "FOG", "NUM_SLIGHTS"]);
        assert_eq!(fixed, [("NUM_PLIGHTS".to_string(), "2".to_string())]);
    }

    #[test]
    fn defines_are_substituted_in_place_except_where_definedness_is_asked() {
        let d = [("NUM_PLIGHTS".to_string(), "2".to_string())];
        let s = |l: &str| substitute_defines(l, l, &d).into_owned();
        assert_eq!(s("a[NUM_PLIGHTS];"), "a[2          ];");
        assert_eq!(s("#ifdef NUM_PLIGHTS"), "#ifdef NUM_PLIGHTS");
        assert_eq!(s("#if defined(NUM_PLIGHTS)"), "#if defined(NUM_PLIGHTS)");
        assert_eq!(s("NUM_PLIGHTS_X"), "NUM_PLIGHTS_X");
    }

    #[test]
    fn a_nul_byte_is_forbidden_and_a_tab_is_not() {
        assert_eq!(forbidden_character("a\tb\0c"), Some((3, '\0')));
        assert_eq!(forbidden_character("a\r\n\x0c"), None);
        assert_eq!(forbidden_character("é\u{85}\x7f"), Some((2, '\u{85}')));
        assert_eq!(forbidden_character("\u{a0}\u{100}\x7f"), Some((4, '\x7f')));
    }
}
