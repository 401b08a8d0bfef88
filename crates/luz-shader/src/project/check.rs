//! `luz.toml` from TOML ([`super::raw`]) to a checked [`Project`]: each value refused with
//! its place and field.

use std::ops::Range;
use std::path::{Path, PathBuf};

use globset::{GlobBuilder, GlobSetBuilder};
use toml::Spanned;

use super::raw::{Ordered, RawProject, RawRule, RawShaders, RawSnapshots};
use super::{Axis, Project, ProjectError, Rule, Select, Skip, Snapshots};
use crate::limits::{MAX_AXIS_VALUES, MAX_LIGHTS_AXIS};
use crate::paths::lexical;
use crate::permutation::parse_define;
use crate::source::{Layout, Stage};
use crate::target::{GlslVersion, Targets, VulkanEnv};

/// What the checks of one file share: the file and its text, for the places of errors.
struct Checker<'a> {
    file: &'a Path,
    text: &'a str,
}

impl Checker<'_> {
    fn error(&self, span: Range<usize>, message: impl Into<String>) -> ProjectError {
        ProjectError::at(self.file, self.text, span, message)
    }

    fn glob(&self, field: &str, pattern: &Spanned<String>) -> Result<globset::Glob, ProjectError> {
        GlobBuilder::new(pattern.get_ref())
            .backslash_escape(true)
            .build()
            .map_err(|e| {
                self.error(
                    pattern.span(),
                    format!(
                        "{field}: `{}` is not a glob: {}",
                        pattern.get_ref(),
                        e.kind()
                    ),
                )
            })
    }
}

/// The rule of a folder without a project file: every shader, with the light counts.
pub(super) fn every_shader(max_lights: u32) -> Rule {
    let mut set = GlobSetBuilder::new();
    set.add(globset::Glob::new("**").expect("a glob"));
    Rule {
        patterns: vec!["**".into()],
        matcher: set.build().expect("a glob set"),
        lights: Some(max_lights),
        axes: Vec::new(),
        skip: Vec::new(),
        line: 0,
    }
}

pub(super) fn project(text: &str, file: &Path) -> Result<Project, ProjectError> {
    let c = Checker { file, text };
    let raw: RawProject = toml::from_str(text).map_err(|e| {
        let span = e.span().unwrap_or(0..0);
        c.error(span, e.message().trim_end().to_string())
    })?;
    let dir = match file.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let (roots, layout, include, defines) = shaders(&c, &dir, &raw.shaders)?;
    // `roots`: names are paths under the project's folder.
    let named_under_dir = raw.shaders.roots.is_some();
    let root = if named_under_dir {
        dir.clone()
    } else {
        roots[0].clone()
    };
    let rules = raw
        .permutations
        .iter()
        .map(|r| rule(&c, r))
        .collect::<Result<Vec<_>, _>>()?;
    let targets = match &raw.targets {
        None => None,
        Some(list) => {
            let names: Vec<&str> = list
                .get_ref()
                .iter()
                .map(|t| t.get_ref().as_str())
                .collect();
            if names.is_empty() {
                return Err(c.error(
                    list.span(),
                    "targets: name at least one of spirv, wgsl, glsl",
                ));
            }
            Some(
                Targets::parse(&names.join(","))
                    .map_err(|e| c.error(list.span(), format!("targets: {e}")))?,
            )
        }
    };
    let target_env = match &raw.target_env {
        None => None,
        Some(env) => Some(
            VulkanEnv::parse(env.get_ref())
                .map_err(|e| c.error(env.span(), format!("target_env: {e}")))?,
        ),
    };
    let glsl = match &raw.glsl {
        None => None,
        Some(v) => Some(
            GlslVersion::parse(v.get_ref()).map_err(|e| c.error(v.span(), format!("glsl: {e}")))?,
        ),
    };
    for scene in &raw.scenes {
        c.glob("scenes", scene)?;
    }
    let snapshots = match &raw.snapshots {
        None => None,
        Some(s) => Some(snapshots(&c, &dir, &roots, s.get_ref())?),
    };
    Ok(Project {
        file: Some(file.to_path_buf()),
        root,
        roots: if named_under_dir { roots } else { Vec::new() },
        layout,
        include,
        defines,
        rules,
        targets,
        target_env,
        glsl,
        scenes: raw.scenes.iter().map(|s| s.get_ref().clone()).collect(),
        snapshots,
        dir,
    })
}

type ShaderParts = (Vec<PathBuf>, Layout, Vec<PathBuf>, Vec<(String, String)>);

/// `[shaders]`: the roots, the layout, the include folders and the defines.
fn shaders(c: &Checker, dir: &Path, raw: &RawShaders) -> Result<ShaderParts, ProjectError> {
    let roots = match (&raw.root, &raw.roots) {
        (Some(_), Some(roots)) => {
            return Err(c.error(
                roots.span(),
                "[shaders] roots: give `root` (one folder) or `roots` (several), not both",
            ));
        }
        (Some(root), None) => vec![dir.join(root.get_ref())],
        (None, Some(roots)) => several_roots(c, dir, roots)?,
        (None, None) => vec![dir.to_path_buf()],
    };
    let mut layout = Layout::default();
    for (pattern, stage) in &raw.stages.0 {
        let Some(s) = stage_named(stage.get_ref()) else {
            let names: Vec<&str> = Stage::ALL.iter().map(|s| s.extension()).collect();
            return Err(c.error(
                stage.span(),
                format!(
                    "[shaders] stages: `{}` is no stage: one of {} (or its name: vertex, fragment, …)",
                    stage.get_ref(),
                    names.join(", ")
                ),
            ));
        };
        c.glob("[shaders] stages", pattern)?;
        layout
            .add_stage(pattern.get_ref(), s)
            .map_err(|e| c.error(pattern.span(), format!("[shaders] stages: {e}")))?;
    }
    for pattern in &raw.exclude {
        c.glob("[shaders] exclude", pattern)?;
        layout
            .add_exclude(pattern.get_ref())
            .map_err(|e| c.error(pattern.span(), format!("[shaders] exclude: {e}")))?;
    }
    let include = raw.include.iter().map(|i| dir.join(i.get_ref())).collect();
    let mut defines = Vec::new();
    for (name, value) in &raw.defines.0 {
        let value = define_value(c, &format!("[shaders] defines.{}", name.get_ref()), value)?;
        let define = parse_define(&format!("{}={value}", name.get_ref()))
            .map_err(|e| c.error(name.span(), format!("[shaders] defines: {e}")))?;
        defines.push(define);
    }
    Ok((roots, layout, include, defines))
}

/// `[shaders] roots`: folders under the project's, none inside another (its files would be
/// read twice), as written and as the links among them resolve.
fn several_roots(
    c: &Checker,
    dir: &Path,
    roots: &Spanned<Vec<Spanned<String>>>,
) -> Result<Vec<PathBuf>, ProjectError> {
    if roots.get_ref().is_empty() {
        return Err(c.error(roots.span(), "[shaders] roots: name at least one folder"));
    }
    let not_under = |root: &Spanned<String>, is: String| {
        c.error(
            root.span(),
            format!(
                "[shaders] roots: `{}`{is} is not a folder under the project's: with several roots, files are named by their path under the folder of luz.toml",
                root.get_ref()
            ),
        )
    };
    let overlap = |root: &Spanned<String>, other: &Spanned<String>, how: &str| {
        c.error(
            root.span(),
            format!(
                "[shaders] roots: `{}` and `{}` overlap{how}: name each folder of shaders once",
                root.get_ref(),
                other.get_ref()
            ),
        )
    };
    /// The root of `seen` whose folder `path` is inside or holds.
    fn overlapping<'r>(
        seen: &[(PathBuf, &'r Spanned<String>)],
        path: &Path,
    ) -> Option<&'r Spanned<String>> {
        seen.iter()
            .find(|(o, _)| o.starts_with(path) || path.starts_with(o))
            .map(|(_, root)| *root)
    }
    let real_dir = std::fs::canonicalize(dir).ok();
    let mut written: Vec<(PathBuf, &Spanned<String>)> = Vec::new();
    let mut reals: Vec<(PathBuf, &Spanned<String>)> = Vec::new();
    for root in roots.get_ref() {
        let rel = lexical(Path::new(root.get_ref()));
        if rel.as_os_str().is_empty()
            || rel.is_absolute()
            || rel.components().next() == Some(std::path::Component::ParentDir)
        {
            return Err(not_under(root, String::new()));
        }
        if let Some(other) = overlapping(&written, &rel) {
            return Err(overlap(root, other, ""));
        }
        // A link stands for its folder: one outside the project's folder, the folder itself,
        // or one another root reaches too.
        if let (Some(real_dir), Ok(real)) = (&real_dir, std::fs::canonicalize(dir.join(&rel))) {
            if !real.starts_with(real_dir) || &real == real_dir {
                return Err(not_under(root, format!(" ({})", real.display())));
            }
            if let Some(other) = overlapping(&reals, &real) {
                return Err(overlap(root, other, " (through a symbolic link)"));
            }
            reals.push((real, root));
        }
        written.push((rel, root));
    }
    Ok(written.into_iter().map(|(rel, _)| dir.join(rel)).collect())
}

/// A stage by its extension (`vert`) or its name (`vertex`, `tess-control`).
fn stage_named(name: &str) -> Option<Stage> {
    Stage::ALL.into_iter().find(|s| {
        s.extension() == name
            || serde_json::to_value(s)
                .ok()
                .and_then(|v| v.as_str().map(|n| n == name))
                == Some(true)
    })
}

/// A define's value as the shader gets it: a string as written, a number in decimal, a bool
/// as 1 or 0.
fn define_value(
    c: &Checker,
    field: &str,
    value: &Spanned<toml::Value>,
) -> Result<String, ProjectError> {
    match value.get_ref() {
        toml::Value::String(s) => Ok(s.clone()),
        toml::Value::Integer(i) => Ok(i.to_string()),
        toml::Value::Float(f) if f.is_finite() => Ok(format!("{f:?}")),
        toml::Value::Boolean(b) => Ok(if *b { "1" } else { "0" }.to_string()),
        _ => Err(c.error(
            value.span(),
            format!("{field}: a define's value is a string, a number or a bool"),
        )),
    }
}

/// The 1-based line of byte `at`.
fn line_of(c: &Checker, at: usize) -> usize {
    c.text[..at.min(c.text.len())].matches('\n').count() + 1
}

/// One `[[permutations]]`.
fn rule(c: &Checker, raw: &Spanned<RawRule>) -> Result<Rule, ProjectError> {
    let r = raw.get_ref();
    let mut set = GlobSetBuilder::new();
    let patterns: Vec<String> = r
        .shaders
        .get_ref()
        .items()
        .iter()
        .map(|s| s.to_string())
        .collect();
    if patterns.is_empty() {
        return Err(c.error(
            r.shaders.span(),
            "[[permutations]] shaders: name at least one glob",
        ));
    }
    for p in &patterns {
        set.add(c.glob(
            "[[permutations]] shaders",
            &Spanned::new(r.shaders.span(), p.clone()),
        )?);
    }
    let lights = match &r.lights {
        None => None,
        Some(n) => Some(
            u32::try_from(*n.get_ref())
                .ok()
                .filter(|n| *n <= MAX_LIGHTS_AXIS)
                .ok_or_else(|| {
                    c.error(
                        n.span(),
                        format!("[[permutations]] lights: {} is not a light count 0..={MAX_LIGHTS_AXIS}", n.get_ref()),
                    )
                })?,
        ),
    };
    let axes = r
        .axes
        .0
        .iter()
        .map(|(name, value)| axis(c, name, value))
        .collect::<Result<Vec<_>, _>>()?;
    for (i, a) in axes.iter().enumerate() {
        if axes[..i].iter().any(|b| b.name == a.name) {
            return Err(c.error(
                r.axes.0[i].0.span(),
                format!("[[permutations]] axes: `{}` is given twice", a.name),
            ));
        }
    }
    let skip = r
        .skip
        .iter()
        .map(|s| skip_rule(c, &axes, s))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Rule {
        patterns,
        matcher: set
            .build()
            .map_err(|e| c.error(r.shaders.span(), e.to_string()))?,
        lights,
        axes,
        skip,
        line: line_of(c, raw.span().start),
    })
}

/// One axis: `"bool"`, a list of values, or `{ range = [FIRST, LAST] }`.
fn axis(
    c: &Checker,
    name: &Spanned<String>,
    value: &Spanned<toml::Value>,
) -> Result<Axis, ProjectError> {
    let field = format!("[[permutations]] axes.{}", name.get_ref());
    parse_define(name.get_ref()).map_err(|e| c.error(name.span(), format!("{field}: {e}")))?;
    let wrong = || {
        c.error(
            value.span(),
            format!(
                "{field}: an axis is \"bool\", a list of values, or {{ range = [FIRST, LAST] }}"
            ),
        )
    };
    let values: Vec<String> = match value.get_ref() {
        toml::Value::String(s) if s == "bool" => vec!["0".into(), "1".into()],
        toml::Value::Array(items) => items
            .iter()
            .map(|v| define_value(c, &field, &Spanned::new(value.span(), v.clone())))
            .collect::<Result<_, _>>()?,
        toml::Value::Table(t) if t.len() == 1 && t.contains_key("range") => {
            let bounds = t["range"]
                .as_array()
                .filter(|a| a.len() == 2)
                .ok_or_else(wrong)?;
            let (Some(first), Some(last)) = (bounds[0].as_integer(), bounds[1].as_integer()) else {
                return Err(wrong());
            };
            let count = (i128::from(last) - i128::from(first) + 1).max(0);
            match count {
                n if (1..=MAX_AXIS_VALUES as i128).contains(&n) => {
                    (first..=last).map(|i| i.to_string()).collect()
                }
                _ => {
                    return Err(c.error(
                        value.span(),
                        format!("{field}: the range {first}..={last} is not 1 to {MAX_AXIS_VALUES} values"),
                    ));
                }
            }
        }
        _ => return Err(wrong()),
    };
    if values.is_empty() || values.len() > MAX_AXIS_VALUES {
        return Err(c.error(
            value.span(),
            format!("{field}: an axis has 1 to {MAX_AXIS_VALUES} values"),
        ));
    }
    for (i, v) in values.iter().enumerate() {
        if values[..i].contains(v) {
            return Err(c.error(
                value.span(),
                format!("{field}: the value {v} is given twice"),
            ));
        }
        if !v
            .chars()
            .all(|ch| ch.is_ascii_alphanumeric() || "_.+-".contains(ch))
            || v.contains("..")
        {
            return Err(c.error(
                value.span(),
                format!("{field}: the value `{v}` is not one token of letters, digits, `_`, `.`, `+` and `-` (a permutation's name and its snapshots' files are made of its values)"),
            ));
        }
    }
    Ok(Axis {
        name: name.get_ref().clone(),
        values,
    })
}

/// One `skip` entry: axes of its rule, each at values the axis has.
fn skip_rule(
    c: &Checker,
    axes: &[Axis],
    raw: &Spanned<Ordered<Spanned<toml::Value>>>,
) -> Result<Skip, ProjectError> {
    if raw.get_ref().0.is_empty() {
        return Err(c.error(
            raw.span(),
            "[[permutations]] skip: an empty entry would skip every combination",
        ));
    }
    let mut out = Vec::new();
    for (name, value) in &raw.get_ref().0 {
        let field = format!("[[permutations]] skip.{}", name.get_ref());
        let Some(axis) = axes.iter().find(|a| &a.name == name.get_ref()) else {
            let names: Vec<&str> = axes.iter().map(|a| a.name.as_str()).collect();
            return Err(c.error(
                name.span(),
                format!(
                    "{field}: not an axis of this rule (its axes: {})",
                    names.join(", ")
                ),
            ));
        };
        let items = match value.get_ref() {
            toml::Value::Array(items) => items.clone(),
            v => vec![v.clone()],
        };
        let mut values = Vec::new();
        for item in items {
            let v = define_value(c, &field, &Spanned::new(value.span(), item))?;
            if !axis.values.contains(&v) {
                return Err(c.error(
                    value.span(),
                    format!(
                        "{field}: {v} is not one of the axis's values ({})",
                        axis.values.join(", ")
                    ),
                ));
            }
            values.push(v);
        }
        out.push((axis.name.clone(), values));
    }
    Ok(Skip(out))
}

/// `[snapshots]`.
fn snapshots(
    c: &Checker,
    dir: &Path,
    roots: &[PathBuf],
    raw: &RawSnapshots,
) -> Result<Snapshots, ProjectError> {
    // `luz snapshot --accept` removes the snapshot files no permutation refers to: the folder
    // is one of the snapshots' own, never the project's or one that holds its shaders.
    let folder = lexical(&dir.join(raw.dir.get_ref()));
    if folder == lexical(dir) || roots.iter().any(|r| lexical(r).starts_with(&folder)) {
        return Err(c.error(
            raw.dir.span(),
            "[snapshots] dir: the snapshot folder may not be the project's folder nor hold its shaders: give the snapshots a folder of their own",
        ));
    }
    let select = raw
        .select
        .iter()
        .map(|spanned| {
            let s = spanned.get_ref();
            Ok(Select {
                line: line_of(c, spanned.span().start),
                shader: s.shader.get_ref().clone(),
                matcher: c
                    .glob("[[snapshots.select]] shader", &s.shader)?
                    .compile_matcher(),
                permutation: s.permutation.as_ref().map(|p| p.get_ref().clone()),
            })
        })
        .collect::<Result<Vec<_>, ProjectError>>()?;
    Ok(Snapshots {
        dir: dir.join(raw.dir.get_ref()),
        select,
    })
}
