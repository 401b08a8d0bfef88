//! Expansion: an entry point with its includes resolved and the permutation's defines written
//! after `#version`, one translation unit, with the line map back to the original files.

use std::path::{Component, Path};

use crate::diagnostic::{Diagnostic, Location, locate_in};
use crate::limits::{MAX_EXPANDED_BYTES, MAX_INCLUDES};
use crate::message::{IncludeProblem, Limit, Message};
use crate::note::Note;
use crate::source::expanded::{Expanded, Run, column_of, mark_line, push_line};
use crate::source::scan;
use crate::source::set::{ShaderSet, include_key, split_key};

/// Expands `entry`: resolves its includes and writes `defines` as `#define` lines right after
/// its `#version` line. Include paths are relative to the including file; a path that leaves
/// the shader root, a missing file, an include cycle, a file that is not UTF-8 and an empty
/// entry point are errors located at the offending line.
pub fn expand(
    set: &ShaderSet,
    entry: &str,
    defines: &[(String, String)],
) -> Result<Expanded, Box<Diagnostic>> {
    let mut out = Expanded::empty(entry, defines);
    if let Some(real) = set.outside_root(entry) {
        return Err(Box::new(outside_root(set, entry, real, None)));
    }
    let text = read_utf8(set, entry, None)?;
    // One line start per line of the entry point at least (its includes add theirs).
    out.line_starts
        .reserve(text.bytes().filter(|&b| b == b'\n').count() + 1);
    if text.trim().is_empty() {
        return Err(Box::new(
            Diagnostic::error(Message::EmptyFile {
                file: set.display_path(entry),
            })
            .at(Location::new(set.display_path(entry), 1, 1, 0..0)),
        ));
    }
    let mut stack = vec![entry.to_string()];
    let mut pending_defines = Some(defines);
    expand_into(set, entry, text, &mut stack, &mut pending_defines, &mut out)?;
    if let Some(defines) = pending_defines {
        // No `#version` line: put the defines first, naga reports the missing version.
        let mut with_defines = Expanded::empty(entry, defines);
        for (name, value) in defines {
            push_line(&mut with_defines, &format!("#define {name} {value}"), None);
        }
        let (bytes, lines) = (with_defines.text.len(), with_defines.line_count());
        with_defines.text.push_str(&out.text);
        with_defines
            .line_starts
            .extend(out.line_starts.iter().map(|&s| s + bytes as u32));
        with_defines.runs.extend(out.runs.iter().map(|r| Run {
            first: r.first + lines,
            ..*r
        }));
        with_defines.files = out.files;
        return Ok(with_defines);
    }
    Ok(out)
}

// Long: one pass over a file's lines that marks, copies and splices them in place; split, its
// state (the stretch being copied, the line map, the pending defines) would be handed around.
fn expand_into(
    set: &ShaderSet,
    file: &str,
    text: &str,
    stack: &mut Vec<String>,
    pending_defines: &mut Option<&[(String, String)]>,
    out: &mut Expanded,
) -> Result<(), Box<Diagnostic>> {
    let mut in_block = false;
    let file_id = out.file_id(file);
    out.text.reserve(text.len());
    // The lines of `text` from `copied_from` to the current one: marked in the line map, to
    // be copied into the expanded text at once (each ends in `\n`, as the expansion's lines do).
    let mut copied_from: Option<usize> = None;
    let flush = |out: &mut Expanded, copied_from: &mut Option<usize>, to: usize| {
        if let Some(from) = copied_from.take() {
            out.text.push_str(&text[from..to]);
        }
    };
    let mut lines = scan::lines_at(text);
    let mut line_no = 0u32;
    loop {
        if !in_block {
            let at = lines.offset();
            let next = mark_plain_lines(out, text, at, &mut copied_from, (file_id, &mut line_no));
            lines.skip_to(next);
        }
        let Some((line_start, line)) = lines.next() else {
            break;
        };
        line_no += 1;
        let here = |col_bytes: usize, len: usize| {
            let start = line_start + col_bytes;
            Location::new(
                set.display_path(file),
                line_no,
                column_of(line, col_bytes),
                start..start + len,
            )
        };
        let expanded_len = out.text.len() + copied_from.map_or(0, |from| line_start - from);
        if expanded_len > MAX_EXPANDED_BYTES
            || line.len() > MAX_EXPANDED_BYTES
            || out.includes > MAX_INCLUDES
        {
            return Err(Box::new(too_large(set, stack, here(0, line.len()))));
        }
        // Comments blanked, so that an `#include` inside `/* */` is no directive.
        let code = scan::blank_comments(line, &mut in_block);
        let include = parse_include(&code);
        let line_end = line_start + line.len();
        if include.is_none() && text.as_bytes().get(line_end) == Some(&b'\n') {
            // A line as it is in the file: marked now, copied with its neighbours.
            let from = *copied_from.get_or_insert(line_start);
            mark_line(
                out,
                out.text.len() + line_start - from,
                Some((file_id, line_no)),
            );
        } else {
            flush(out, &mut copied_from, line_start);
        }
        match include {
            None => {
                if copied_from.is_none() {
                    push_line(out, line, Some((file_id, line_no)));
                }
                if pending_defines.is_some() && code.trim_start().starts_with("#version") {
                    flush(out, &mut copied_from, line_end + 1);
                    for (name, value) in pending_defines.take().unwrap_or_default() {
                        push_line(out, &format!("#define {name} {value}"), None);
                    }
                }
            }
            Some(Err(col)) => {
                return Err(Box::new(
                    Diagnostic::error(Message::Include(IncludeProblem::Malformed))
                        .at(here(col, line.len() - col)),
                ));
            }
            Some(Ok(include)) => {
                let at = here(include.column, include.path.len() + 2);
                let (target, included) = open_include(set, file, &include, stack, at)?;
                out.includes += 1;
                stack.push(target.clone());
                expand_into(set, &target, included, stack, pending_defines, out)?;
                stack.pop();
                if in_block {
                    // The include's line opens a comment that goes on: so does the expansion.
                    push_line(out, "/*", Some((file_id, line_no)));
                }
            }
        }
    }
    flush(out, &mut copied_from, text.len());
    Ok(())
}

/// The file an `#include` names (found at `at`) and its text: refused when its path leaves the
/// root, it is already being expanded (a cycle, shown as its chain), it links outside the root,
/// it does not exist or it is not UTF-8.
fn open_include<'s>(
    set: &'s ShaderSet,
    file: &str,
    include: &Include<'_>,
    stack: &[String],
    at: Location,
) -> Result<(String, &'s str), Box<Diagnostic>> {
    let places = places(set, file, include);
    let found = places
        .iter()
        .find(|p| set.file(p).is_some() || set.outside_root(p).is_some());
    let Some(target) = found.or(places.first()).cloned() else {
        let problem = if include.angled && set.include_dirs().is_empty() {
            IncludeProblem::NoIncludeFolders {
                written: include.written(),
            }
        } else {
            // The root the include left: the include folders for `<…>`, else the including
            // file's.
            let left = match (include.angled, split_key(file).0) {
                (true, _) => "the include folders".to_string(),
                (false, Some(i)) => {
                    format!("the include folder `{}`", set.include_dirs()[i].display())
                }
                (false, None) => set.root_shown(),
            };
            IncludeProblem::Leaves {
                written: include.written(),
                left,
                include_folders: !set.include_dirs().is_empty(),
            }
        };
        return Err(Box::new(
            Diagnostic::error(Message::Include(problem)).at(at),
        ));
    };
    if let Some(pos) = stack.iter().position(|f| *f == target) {
        let mut chain: Vec<String> = stack[pos..].iter().map(|f| set.display_path(f)).collect();
        chain.push(set.display_path(&target));
        return Err(Box::new(
            Diagnostic::error(Message::IncludeCycle { chain }).at(at),
        ));
    }
    if let Some(real) = set.outside_root(&target) {
        return Err(Box::new(outside_root(set, &target, real, Some(at))));
    }
    if set.file(&target).is_none() {
        let mut d = Diagnostic::error(Message::Include(IncludeProblem::NotFound {
            file: set.display_path(&target),
            written: include.written(),
        }))
        .at(at);
        let mut looked: Vec<String> = Vec::new();
        for shown in places.iter().map(|p| set.display_path(p)) {
            if !looked.contains(&shown) {
                looked.push(shown);
            }
        }
        if looked.len() > 1 {
            d = d.with_note(Note::LookedFor { places: looked });
        }
        return Err(Box::new(d));
    }
    let included = read_utf8(set, &target, Some(at))?;
    Ok((target, included))
}

/// Marks the lines of `text` from `at` on that can hold no directive and no comment (no `#`,
/// `/` or `\r`) and end in `\n`, while they are within the expansion's bounds: a shader of
/// millions of lines is mostly those, and they are copied later with their neighbours (from
/// `copied_from`). `line` is the file's index and its last line marked. Returns where the
/// first other line starts; that one takes the way of every line.
fn mark_plain_lines(
    out: &mut Expanded,
    text: &str,
    at: usize,
    copied_from: &mut Option<usize>,
    (file_id, line_no): (u32, &mut u32),
) -> usize {
    if out.includes > MAX_INCLUDES {
        return at;
    }
    let b = text.as_bytes();
    let from = copied_from.unwrap_or(at);
    // A line starting at `p` is at `out.text.len() + p - from` in the expansion, within the
    // bound while `p <= last_start`.
    let last_start = (MAX_EXPANDED_BYTES + from).saturating_sub(out.text.len());
    let (mut p, mut i) = (at, at);
    while p <= last_start && i < b.len() {
        match b[i] {
            b'\n' if i - p > MAX_EXPANDED_BYTES => break,
            b'\n' => {
                let start = out.text.len() + p - from;
                *line_no += 1;
                if p == at {
                    mark_line(out, start, Some((file_id, *line_no)));
                } else {
                    // The line after the one marked before it, of the same file: its run goes on.
                    out.line_starts.push(start as u32);
                }
                i += 1;
                p = i;
            }
            b'#' | b'/' | b'\r' => break,
            _ => i += 1,
        }
    }
    if p > at {
        *copied_from = Some(from);
    }
    p
}

/// The error of an expansion past [`MAX_EXPANDED_BYTES`], at the line it passed it on.
fn too_large(set: &ShaderSet, stack: &[String], at: Location) -> Diagnostic {
    let chain: Vec<String> = stack.iter().map(|f| set.display_path(f)).collect();
    Diagnostic::error(Message::Limit(Limit::Expansion {
        entry: chain[0].clone(),
    }))
    .at(at)
    .with_note(Note::IncludedAs { chain })
}

/// The error of a file that is a symbolic link out of the root: its text is not read, so that
/// it cannot be echoed into the diagnostics.
fn outside_root(
    set: &ShaderSet,
    file: &str,
    real: &Path,
    included_at: Option<Location>,
) -> Diagnostic {
    let d = Diagnostic::error(Message::Include(IncludeProblem::OutsideRoot {
        file: set.display_path(file),
        real: real.display().to_string(),
        root: set.root_shown(),
    }));
    match included_at {
        Some(at) => d.at(at),
        None => d.at(Location::new(set.display_path(file), 1, 1, 0..0)),
    }
}

struct Include<'a> {
    path: &'a str,
    /// `#include <file>`: looked for in the include folders only.
    angled: bool,
    /// Byte column of the opening quote.
    column: usize,
}

impl Include<'_> {
    /// As written: `"file"` or `<file>`.
    fn written(&self) -> String {
        if self.angled {
            format!("<{}>", self.path)
        } else {
            format!("\"{}\"", self.path)
        }
    }
}

/// `None` if the line is no include directive; `Some(Err(byte column))` if it is a malformed one.
fn parse_include(line: &str) -> Option<Result<Include<'_>, usize>> {
    scan::directive(line)?;
    let trimmed = line.trim_start();
    let indent = line.len() - trimmed.len();
    let rest = trimmed.strip_prefix('#')?;
    let after_hash = rest.trim_start();
    let directive = after_hash.strip_prefix("include")?;
    if directive
        .chars()
        .next()
        .is_some_and(|c| c.is_ascii_alphanumeric() || c == '_')
    {
        return None;
    }
    let arg = directive.trim_start();
    let column = line.len() - arg.len();
    let (angled, close) = match arg.chars().next() {
        Some('"') => (false, '"'),
        Some('<') => (true, '>'),
        _ => return Some(Err(if arg.is_empty() { indent } else { column })),
    };
    let inner = &arg[1..];
    let Some(end) = inner.find(close) else {
        return Some(Err(column));
    };
    let tail = inner[end + 1..].trim();
    if inner[..end].is_empty() || !(tail.is_empty() || tail.starts_with("//")) {
        return Some(Err(column));
    }
    Some(Ok(Include {
        path: &inner[..end],
        angled,
        column,
    }))
}

/// Where `include`, named in `from`, may be, in search order: for `"file"` next to `from`
/// (within `from`'s root), then in each include folder; for `<file>` in the include folders
/// only. A path that leaves a root is no place.
fn places(set: &ShaderSet, from: &str, include: &Include<'_>) -> Vec<String> {
    let (root, from_rel) = split_key(from);
    let mut out = Vec::new();
    if !include.angled {
        match resolve(from_rel, include.path) {
            Some(rel) => out.push(root.map_or(rel.clone(), |i| include_key(i, &rel))),
            // Out of its own root, a `..` may land in another (a header of an include folder
            // inside the shader folder that includes a file beside it).
            None => out.extend(elsewhere(set, root, from_rel, include.path)),
        }
    }
    for i in 0..set.include_dirs().len() {
        match resolve("", include.path) {
            Some(rel) => out.push(include_key(i, &rel)),
            None => out.extend(elsewhere(set, Some(i), "", include.path)),
        }
    }
    out
}

/// The key of `include`, named in `from_rel` under `root`, when the path it names on disk
/// (`..` taken lexically, as the shader root's own includes are) is in another root.
fn elsewhere(
    set: &ShaderSet,
    root: Option<usize>,
    from_rel: &str,
    include: &str,
) -> Option<String> {
    if Path::new(include).is_absolute() {
        return None;
    }
    let mut path = set.real_root_of(root)?.to_path_buf();
    for part in from_rel
        .split('/')
        .rev()
        .skip(1)
        .collect::<Vec<_>>()
        .into_iter()
        .rev()
    {
        path.push(part);
    }
    for component in Path::new(include).components() {
        match component {
            Component::Normal(c) => path.push(c),
            Component::ParentDir => {
                path.pop();
            }
            Component::CurDir => {}
            Component::RootDir | Component::Prefix(_) => return None,
        }
    }
    set.key_of_real(&path)
}

/// Resolves `include` relative to the folder of `from` (both within one root); `None` if it
/// leaves the root.
fn resolve(from: &str, include: &str) -> Option<String> {
    if include.starts_with('/') || Path::new(include).is_absolute() {
        return None;
    }
    let mut parts: Vec<&str> = from.split('/').collect();
    parts.pop();
    for component in Path::new(include).components() {
        match component {
            Component::Normal(c) => parts.push(c.to_str()?),
            Component::CurDir => {}
            Component::ParentDir => {
                parts.pop()?;
            }
            Component::RootDir | Component::Prefix(_) => return None,
        }
    }
    Some(parts.join("/"))
}

/// A file of the set as UTF-8, or an error at its first invalid byte.
fn read_utf8<'s>(
    set: &'s ShaderSet,
    file: &str,
    included_at: Option<Location>,
) -> Result<&'s str, Box<Diagnostic>> {
    let bytes = set.file(file).unwrap_or_default();
    match std::str::from_utf8(bytes) {
        Ok(text) if set.memo().is_clean(file) => Ok(text),
        Ok(text) => match scan::forbidden_character(text) {
            None => {
                set.memo().clean(file);
                Ok(text)
            }
            Some((offset, c)) => Err(Box::new(forbidden(set, file, text, offset, c, included_at))),
        },
        Err(e) => {
            let at = e.valid_up_to();
            // The bytes before the first bad one are UTF-8.
            let valid = std::str::from_utf8(&bytes[..at]).unwrap_or_default();
            let place = locate_in(&set.display_path(file), valid, at..at + 1);
            let mut d = Diagnostic::error(Message::NotUtf8 {
                file: set.display_path(file),
                byte: bytes[at],
                line: place.line,
                column: place.column,
            })
            .at(place);
            d.notes.extend(included_from(included_at));
            Err(Box::new(d))
        }
    }
}

/// The note of a file read through the include at `at`, if it was.
fn included_from(at: Option<Location>) -> Option<Note> {
    at.map(|at| Note::IncludedFrom {
        file: at.file,
        line: at.line,
        column: at.column,
    })
}

/// The error of a control character GLSL cannot contain (a NUL byte), at its place.
fn forbidden(
    set: &ShaderSet,
    file: &str,
    text: &str,
    offset: usize,
    c: char,
    included_at: Option<Location>,
) -> Diagnostic {
    let place = locate_in(&set.display_path(file), text, offset..offset + c.len_utf8());
    let mut d = Diagnostic::error(Message::ControlCharacter {
        file: set.display_path(file),
        character: u32::from(c),
        line: place.line,
        column: place.column,
    })
    .at(place);
    d.notes.extend(included_from(included_at));
    d
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::source::expanded::LineOrigin;

    fn set(files: &[(&str, &str)]) -> ShaderSet {
        ShaderSet::from_files("s", files.iter().map(|(a, b)| (*a, b.as_bytes())))
    }

    #[test]
    fn includes_are_spliced_and_lines_map_back() {
        let s = set(&[
            (
                "main.frag",
                "#version 450\n#include \"lib/a.glsl\"\nvoid main() {}\n",
            ),
            ("lib/a.glsl", "// a\nfloat a() { return 1.0; }\n"),
        ]);
        let defines = vec![("N".to_string(), "2".to_string())];
        let e = expand(&s, "main.frag", &defines).unwrap();
        assert_eq!(
            e.text,
            "#version 450\n#define N 2\n// a\nfloat a() { return 1.0; }\nvoid main() {}\n"
        );
        let at = e.text.find("return").unwrap();
        let loc = e.locate(&s, at..at + 6);
        assert_eq!(
            (loc.file.as_str(), loc.line, loc.column),
            ("s/lib/a.glsl", 2, 13)
        );
        assert_eq!(
            &s.text_lossy("lib/a.glsl").unwrap()[loc.range.clone()],
            "return"
        );
        let at = e.text.find("void").unwrap();
        let loc = e.locate(&s, at..at + 4);
        assert_eq!(
            (loc.file.as_str(), loc.line, loc.column),
            ("s/main.frag", 3, 1)
        );
        assert_eq!(e.origin_of_line(2), Some(LineOrigin::Define));
    }

    #[test]
    fn the_line_map_holds_runs_and_gives_each_line_its_origin() {
        let s = set(&[
            (
                "main.frag",
                "#version 450\r\nint a;\r\n#include \"lib.glsl\" /* open\n*/ int b;\n\n\nint c;",
            ),
            ("lib.glsl", "int l1;\n\n// l3\n"),
        ]);
        let defines = vec![("N".to_string(), "2".to_string())];
        let e = expand(&s, "main.frag", &defines).unwrap();
        assert_eq!(
            e.text,
            "#version 450\n#define N 2\nint a;\nint l1;\n\n// l3\n/*\n*/ int b;\n\n\nint c;\n"
        );
        let file = |f: &str, line| {
            Some(LineOrigin::File {
                file: f.to_string(),
                line,
            })
        };
        let origins: Vec<_> = (1..=12).map(|l| e.origin_of_line(l)).collect();
        assert_eq!(
            origins,
            [
                file("main.frag", 1),
                Some(LineOrigin::Define),
                file("main.frag", 2),
                file("lib.glsl", 1),
                file("lib.glsl", 2),
                file("lib.glsl", 3),
                file("main.frag", 3),
                file("main.frag", 4),
                file("main.frag", 5),
                file("main.frag", 6),
                file("main.frag", 7),
                None,
            ]
        );
        // One run per stretch: main 1, the define, main 2, lib 1-3, main 3-7.
        assert_eq!(e.runs.len(), 5);
        // The define line is shown at `#version`; `int c` where it is in its file.
        let at = e.text.find("#define").unwrap();
        let loc = e.locate(&s, at..at + 7);
        assert_eq!(
            (loc.file.as_str(), loc.line, loc.column),
            ("s/main.frag", 1, 1)
        );
        let at = e.text.find("c;").unwrap();
        let loc = e.locate(&s, at..at + 1);
        assert_eq!(
            (loc.file.as_str(), loc.line, loc.column),
            ("s/main.frag", 7, 5)
        );
        assert_eq!(&s.text_lossy("main.frag").unwrap()[loc.range.clone()], "c");
        // Without `#version`, the defines go first and the map moves down with the text.
        let s = set(&[
            ("v.frag", "int a;\n#include \"lib.glsl\"\nint z;\n"),
            ("lib.glsl", "int l;\n"),
        ]);
        let e = expand(&s, "v.frag", &defines).unwrap();
        assert_eq!(e.text, "#define N 2\nint a;\nint l;\nint z;\n");
        let origins: Vec<_> = (1..=4).map(|l| e.origin_of_line(l)).collect();
        assert_eq!(
            origins,
            [
                Some(LineOrigin::Define),
                file("v.frag", 1),
                file("lib.glsl", 1),
                file("v.frag", 3),
            ]
        );
    }

    #[test]
    fn a_line_longer_than_the_expansion_bound_is_refused_at_it() {
        let long = format!(
            "#version 450\nint a;\n{}\n",
            " ".repeat(MAX_EXPANDED_BYTES + 1)
        );
        let s = set(&[("l.frag", long.as_str())]);
        let d = expand(&s, "l.frag", &[]).unwrap_err();
        assert_eq!(d.code(), "limit");
        assert_eq!(d.location.unwrap().line, 3);
    }

    #[test]
    fn cycles_escapes_and_missing_files_are_refused() {
        let s = set(&[
            ("main.frag", "#version 450\n#include \"a.glsl\"\n"),
            ("a.glsl", "#include \"b.glsl\"\n"),
            ("b.glsl", "\n  #include \"a.glsl\"\n"),
            ("up.frag", "#version 450\n#include \"../x.glsl\"\n"),
            ("missing.frag", "#version 450\n#include \"nope.glsl\"\n"),
            ("bad.frag", "#version 450\n#include x.glsl\n"),
            ("angled.frag", "#version 450\n#include <x.glsl>\n"),
        ]);
        let d = expand(&s, "main.frag", &[]).unwrap_err();
        assert_eq!(d.code(), "include-cycle");
        let loc = d.location.unwrap();
        assert_eq!(
            (loc.file.as_str(), loc.line, loc.column),
            ("s/b.glsl", 2, 12)
        );
        let chain = ["s/a.glsl", "s/b.glsl", "s/a.glsl"]
            .map(String::from)
            .to_vec();
        assert_eq!(d.message, Message::IncludeCycle { chain });
        let d = expand(&s, "up.frag", &[]).unwrap_err();
        assert!(
            matches!(&d.message, Message::Include(IncludeProblem::Leaves { left, .. }) if left == "the shader root `s`"),
            "{:?}",
            d.message
        );
        let d = expand(&s, "missing.frag", &[]).unwrap_err();
        assert_eq!(
            d.message,
            Message::Include(IncludeProblem::NotFound {
                file: "s/nope.glsl".to_string(),
                written: "\"nope.glsl\"".to_string(),
            })
        );
        let d = expand(&s, "bad.frag", &[]).unwrap_err();
        assert_eq!(d.message, Message::Include(IncludeProblem::Malformed));
        assert_eq!(d.location.unwrap().column, 10);
        let d = expand(&s, "angled.frag", &[]).unwrap_err();
        assert_eq!(
            d.message,
            Message::Include(IncludeProblem::NoIncludeFolders {
                written: "<x.glsl>".to_string(),
            })
        );
        assert!(d.message.to_string().contains("name one with `-I DIR`"));
        assert_eq!(d.location.unwrap().column, 10);
    }

    /// A project's shaders beside an include folder of shared headers (`-I include`).
    /// A folder on disk holding `files` (path, text).
    fn folder(files: &[(&str, &str)]) -> tempfile::TempDir {
        let dir = tempfile::tempdir().unwrap();
        for (rel, text) in files {
            let path = dir.path().join(rel);
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            std::fs::write(path, text).unwrap();
        }
        dir
    }

    fn project() -> (tempfile::TempDir, ShaderSet) {
        let dir = folder(&[
            (
                "shaders/mesh.frag",
                "#version 450\n#include <common/brdf.glsl>\n#include \"local.glsl\"\nvoid main() {}\n",
            ),
            ("shaders/local.glsl", "// next to mesh.frag\n"),
            (
                "shaders/shared.frag",
                "#version 450\n#include \"camera.glsl\"\n",
            ),
            ("shaders/loop.frag", "#version 450\n#include <cycle.glsl>\n"),
            ("shaders/gone.frag", "#version 450\n#include <nope.glsl>\n"),
            (
                "include/common/brdf.glsl",
                "#include \"consts.glsl\"\nfloat brdf();\n",
            ),
            ("include/common/consts.glsl", "const float PI = 3.14159;\n"),
            (
                "include/camera.glsl",
                "layout(binding = 0) uniform Camera { mat4 vp; };\n",
            ),
            ("include/cycle.glsl", "#include <cycle.glsl>\n"),
            ("include/stage.vert", "#version 450\nvoid main() {}\n"),
        ]);
        let mut set = ShaderSet::load(&dir.path().join("shaders"))
            .unwrap()
            .shown_as("shaders");
        set.add_include_dir(&dir.path().join("include")).unwrap();
        (dir, set.shown_include_dirs_as(&["include"]))
    }

    #[test]
    fn angled_includes_come_from_the_include_folders_and_quoted_ones_from_beside_first() {
        let (_dir, s) = project();
        let e = expand(&s, "mesh.frag", &[]).unwrap();
        assert!(e.text.contains("const float PI"), "{}", e.text);
        assert!(e.text.contains("// next to mesh.frag"), "{}", e.text);
        // A line of the include folder's file is shown at its own path.
        let at = e.text.find("float brdf").unwrap();
        let loc = e.locate(&s, at..at + 5);
        assert_eq!(
            (loc.file.as_str(), loc.line),
            ("include/common/brdf.glsl", 2)
        );
        // `"camera.glsl"` is not beside shared.frag: the include folder has it.
        let e = expand(&s, "shared.frag", &[]).unwrap();
        assert!(e.text.contains("uniform Camera"), "{}", e.text);
        // A file of an include folder is no entry point.
        let entries: Vec<String> = s.entry_points().into_iter().map(|(p, _)| p).collect();
        assert_eq!(
            entries,
            ["gone.frag", "loop.frag", "mesh.frag", "shared.frag"]
        );
    }

    #[test]
    fn a_header_of_an_include_folder_inside_the_root_may_include_beside_it_with_dot_dot() {
        let dir = folder(&[
            (
                "a.frag",
                "#version 450\n#include <h2.glsl>\nvoid main() {}\n",
            ),
            ("escape.glsl", "#define F 2.0\n"),
            ("sub/h2.glsl", "#include \"../escape.glsl\"\n"),
            ("sub/up.glsl", "#include \"../../outside.glsl\"\n"),
            (
                "b.frag",
                "#version 450\n#include <up.glsl>\nvoid main() {}\n",
            ),
            ("c.frag", "#version 450\n#include <../escape.glsl>\n"),
        ]);
        let mut s = ShaderSet::load(dir.path()).unwrap();
        s.add_include_dir(&dir.path().join("sub")).unwrap();
        let e = expand(&s, "a.frag", &[]).unwrap();
        assert!(e.text.contains("#define F 2.0"), "{}", e.text);
        // `<../escape.glsl>`, from the include folder, lands in the shader root too.
        let e = expand(&s, "c.frag", &[]).unwrap();
        assert!(e.text.contains("#define F 2.0"), "{}", e.text);
        // Out of every root, it is still refused, naming the root it left.
        let d = expand(&s, "b.frag", &[]).unwrap_err();
        let left = format!(
            "leaves the include folder `{}`",
            dir.path().join("sub").display()
        );
        assert!(d.message.to_string().contains(&left), "{}", d.message);
    }

    #[test]
    fn include_folders_keep_the_refusals_of_cycles_and_missing_files() {
        let (_dir, s) = project();
        let d = expand(&s, "loop.frag", &[]).unwrap_err();
        assert_eq!(d.code(), "include-cycle");
        let chain = ["include/cycle.glsl", "include/cycle.glsl"].map(String::from);
        assert_eq!(
            d.message,
            Message::IncludeCycle {
                chain: chain.to_vec()
            }
        );
        let d = expand(&s, "gone.frag", &[]).unwrap_err();
        assert_eq!(
            d.message,
            Message::Include(IncludeProblem::NotFound {
                file: "include/nope.glsl".to_string(),
                written: "<nope.glsl>".to_string(),
            })
        );
        assert_eq!(d.position().as_deref(), Some("shaders/gone.frag:2:10"));
    }

    #[test]
    fn a_bad_byte_in_an_included_file_notes_the_include() {
        let s = ShaderSet::from_files(
            "s",
            [
                ("x.frag", b"#version 450\n#include \"h.glsl\"\n".to_vec()),
                ("h.glsl", b"// caf\xe9\n".to_vec()),
                (
                    "n.frag",
                    b"#version 450\n  #include \"nul.glsl\"\n".to_vec(),
                ),
                ("nul.glsl", b"int a;\0\n".to_vec()),
            ],
        );
        let d = expand(&s, "x.frag", &[]).unwrap_err();
        assert_eq!(d.code(), "not-utf8");
        let from = |file: &str, column| Note::IncludedFrom {
            file: file.to_string(),
            line: 2,
            column,
        };
        assert_eq!(d.notes, [from("s/x.frag", 10)]);
        let d = expand(&s, "n.frag", &[]).unwrap_err();
        assert_eq!(d.code(), "bad-character");
        assert_eq!(d.notes, [from("s/n.frag", 12)]);
    }

    #[test]
    fn non_utf8_and_empty_files_are_located() {
        let s = ShaderSet::from_files(
            "s",
            [
                ("x.frag", b"#version 450\n// caf\xe9\n".to_vec()),
                ("e.frag", b"  \n".to_vec()),
            ],
        );
        let d = expand(&s, "x.frag", &[]).unwrap_err();
        let loc = d.location.unwrap();
        assert_eq!((loc.line, loc.column), (2, 7));
        let d = expand(&s, "e.frag", &[]).unwrap_err();
        assert_eq!(d.code(), "empty-file");
    }

    #[test]
    fn mentions_whole_words_only() {
        let s = set(&[(
            "m.frag",
            "#version 450\n#if NUM_PLIGHTS_X > 0\n#endif\n// FOG\n/* NUM_SLIGHTS */ int a;\n",
        )]);
        let e = expand(&s, "m.frag", &[]).unwrap();
        assert!(!e.mentions("NUM_PLIGHTS"));
        assert!(e.mentions("NUM_PLIGHTS_X"));
        assert!(!e.mentions("FOG"), "comments do not count");
        assert!(!e.mentions("NUM_SLIGHTS"), "comments do not count");
        assert!(e.mentions("int"));
    }

    #[test]
    fn the_version_line_is_found_after_comments_and_indentation() {
        let text = "/* a\n#version 120 */\n  #version 330 core\nvoid main() {}\n";
        let set = ShaderSet::from_files("s", [("a.frag", text)]);
        let e = expand(&set, "a.frag", &[]).unwrap();
        let l = e.version_line(&set);
        assert_eq!((l.line, l.column), (3, 3));
        assert_eq!(&text[l.range], "#version 330 core");
    }
}
