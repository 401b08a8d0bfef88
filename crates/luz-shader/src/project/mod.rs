//! A project file, `luz.toml`: where a project's shaders are and how they are read (the root,
//! the entry points left out, include folders, the stage of a file by glob, defines), the
//! permutation axes of each shader, what they are validated for, the scenes whose permutations
//! are checked too, and the snapshots. docs/config.md is its reference, with a JSON Schema.
//!
//! ```
//! let text = r#"
//! [shaders]
//! root = "src/shaders"
//! stages = { "*.vs" = "vert", "*.fs" = "frag" }
//!
//! [[permutations]]
//! shaders = "*.fs"
//! axes = { USE_SHADOWS = "bool", QUALITY = { range = [0, 2] } }
//! skip = [{ USE_SHADOWS = 0, QUALITY = 2 }]
//! "#;
//! let project = luz_shader::project::Project::parse(text, "luz.toml".as_ref()).unwrap();
//! let axes = project.axes_for("lit.fs").unwrap();
//! assert_eq!(axes.combinations.len(), 2 * 3 - 1);
//! assert!(project.axes_for("lit.vs").unwrap().combinations == vec![vec![]]);
//! ```

pub mod axes;
mod check;
pub mod error;
mod raw;

use std::path::{Path, PathBuf};

pub use axes::{Axis, Rule, Skip};
pub use error::ProjectError;

use crate::source::{Layout, LoadError, ShaderSet};
use crate::target::{GlslVersion, Targets, VulkanEnv};

/// The project file's name, found by walking up from the current folder.
pub const FILE_NAME: &str = "luz.toml";

/// The nearest project file in `start` or a folder above it.
pub fn find(start: &Path) -> Option<PathBuf> {
    start
        .ancestors()
        .map(|dir| dir.join(FILE_NAME))
        .find(|file| file.is_file())
}

/// A project, checked: every path is relative to the folder of its file (`dir`).
#[derive(Clone, Debug)]
pub struct Project {
    /// The project file (`None` for the default project of a folder).
    pub file: Option<PathBuf>,
    /// The folder every path of the file is relative to.
    pub dir: PathBuf,
    /// The folder of shaders (`[shaders] root`, else `dir`): what a file's name is the path
    /// under.
    pub root: PathBuf,
    /// `[shaders] roots`, when there are several: each is read, and `root` is `dir`.
    pub roots: Vec<PathBuf>,
    /// The stage of a file by glob, and the entry points left out.
    pub layout: Layout,
    /// The include folders, searched in order.
    pub include: Vec<PathBuf>,
    /// Defines of every permutation of every shader.
    pub defines: Vec<(String, String)>,
    /// The `[[permutations]]` rules, in order.
    pub rules: Vec<Rule>,
    pub targets: Option<Targets>,
    pub target_env: Option<VulkanEnv>,
    /// The GLSL of the `glsl` target.
    pub glsl: Option<GlslVersion>,
    /// Scene files whose light configurations are checked too: globs under `dir`.
    pub scenes: Vec<String>,
    pub snapshots: Option<Snapshots>,
}

/// `[snapshots]`: where the snapshots are, and which permutations have one.
#[derive(Clone, Debug)]
pub struct Snapshots {
    pub dir: PathBuf,
    pub select: Vec<Select>,
}

/// The permutations of the shaders matching `shader`: `permutation` names one, else all.
#[derive(Clone, Debug)]
pub struct Select {
    pub shader: String,
    /// The line of the project file it is on.
    pub line: usize,
    pub(crate) matcher: globset::GlobMatcher,
    pub permutation: Option<String>,
}

impl Select {
    /// Whether the permutation `name` of `shader` is selected.
    pub fn selects(&self, shader: &str, name: &str) -> bool {
        self.matcher.is_match(shader) && self.permutation.as_deref().is_none_or(|p| p == name)
    }
}

impl Snapshots {
    /// Whether the permutation `name` of `shader` has a snapshot.
    pub fn selects(&self, shader: &str, name: &str) -> bool {
        self.select.iter().any(|s| s.selects(shader, name))
    }
}

/// The axes one shader is spanned by: the light counts up to `lights` (when a rule gives them),
/// and the combinations of its own axes.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ShaderAxes {
    pub lights: Option<u32>,
    pub combinations: Vec<Vec<(String, String)>>,
}

impl Project {
    /// The project of a folder of shaders with no project file: the folder is the root, and
    /// every shader is spanned by the light counts up to `max_lights`.
    pub fn of_folder(root: &Path, max_lights: u32) -> Project {
        Project {
            file: None,
            dir: root.to_path_buf(),
            root: root.to_path_buf(),
            roots: Vec::new(),
            layout: Layout::default(),
            include: Vec::new(),
            defines: Vec::new(),
            rules: vec![check::every_shader(max_lights)],
            targets: None,
            target_env: None,
            glsl: None,
            scenes: Vec::new(),
            snapshots: None,
        }
    }

    /// Reads and checks the project file at `file`.
    pub fn load(file: &Path) -> Result<Project, ProjectError> {
        let text = std::fs::read_to_string(file).map_err(|e| ProjectError::unread(file, &e))?;
        Project::parse(&text, file)
    }

    /// Checks the project file `text`; `file` names it in errors, and its folder is the one
    /// its paths are relative to.
    pub fn parse(text: &str, file: &Path) -> Result<Project, ProjectError> {
        check::project(text, file)
    }

    /// The rules for the shader at `path` (under the root).
    pub fn rules_for<'a>(&'a self, path: &'a str) -> impl Iterator<Item = &'a Rule> + 'a {
        self.rules.iter().filter(move |r| r.matches(path))
    }

    /// The axes of the shader at `path`: the light counts of the rules that give them (the
    /// largest), and the combinations of every matching rule's axes, crossed. An axis that
    /// two matching rules both span is refused.
    pub fn axes_for(&self, path: &str) -> Result<ShaderAxes, String> {
        let rules: Vec<&Rule> = self.rules_for(path).collect();
        let mut seen: Vec<(&str, usize)> = Vec::new();
        for rule in &rules {
            for axis in &rule.axes {
                if let Some((_, line)) = seen.iter().find(|(n, _)| *n == axis.name) {
                    return Err(format!(
                        "{path}: the axis `{}` is spanned twice, by the rules of lines {line} and {} of {FILE_NAME}: give it in one",
                        axis.name, rule.line
                    ));
                }
                seen.push((&axis.name, rule.line));
            }
        }
        let lights = rules
            .iter()
            .filter_map(|r| r.lights.map(|n| (n, r.line)))
            .max();
        if let Some((_, line)) = lights
            && let Some((name, axis_line)) = seen
                .iter()
                .find(|(n, _)| crate::permutation::light_defines().any(|d| d == *n))
        {
            return Err(format!(
                "{path}: the axis `{name}` (line {axis_line} of {FILE_NAME}) is a define the light counts set (`lights` of the rule of line {line}): rename it, or take the light counts away from this shader"
            ));
        }
        // The light counts multiply the axes: each kind's 0..=N, and fog.
        let light_span = lights.map_or(1, |(n, _)| {
            (u128::from(n) + 1).pow(luz_model::KINDS.len() as u32) * 2
        });
        let span: u128 = rules.iter().map(|r| r.span()).product::<u128>() * light_span;
        if span > crate::limits::MAX_AXIS_COMBINATIONS as u128 {
            let lines: Vec<String> = rules.iter().map(|r| r.line.to_string()).collect();
            return Err(format!(
                "{path}: the rules of lines {} of {FILE_NAME} span {span} permutations of it, more than luz builds ({}): narrow the axes or the light counts, or skip what never ships",
                lines.join(", "),
                crate::limits::MAX_AXIS_COMBINATIONS
            ));
        }
        if let Some(rule) = rules.iter().find(|r| r.combinations().is_empty()) {
            return Err(format!(
                "{path}: the skips of the rule of line {} of {FILE_NAME} leave none of its combinations: the shader would not be checked at all",
                rule.line
            ));
        }
        Ok(ShaderAxes {
            lights: lights.map(|(n, _)| n),
            combinations: axes::crossed(rules),
        })
    }

    /// The project's shaders, read from disk: the roots as its layout says, then its include
    /// folders. A project file's files are shown by their path under the file's folder
    /// (`shaders/a.frag`), a folder's without one as given.
    pub fn shader_set(&self) -> Result<ShaderSet, LoadError> {
        let set = if self.roots.is_empty() {
            ShaderSet::load_with(&self.root, self.layout.clone())?
        } else {
            ShaderSet::load_roots(&self.dir, &self.roots, self.layout.clone())?
        };
        let mut set = match (&self.file, self.root.strip_prefix(&self.dir)) {
            (Some(_), Ok(rel)) => set.shown_as(rel),
            _ => set,
        };
        for dir in &self.include {
            set.add_include_dir(dir)?;
        }
        Ok(set)
    }

    /// The folders whose shaders are read: the roots, or the one root.
    pub fn shader_folders(&self) -> Vec<&Path> {
        if self.roots.is_empty() {
            vec![&self.root]
        } else {
            self.roots.iter().map(PathBuf::as_path).collect()
        }
    }

    /// What of the file matches nothing among the entry points `paths`: a rule whose globs
    /// match none of them, a snapshot selection whose shader glob matches none. A typo there
    /// would leave shaders unspanned and snapshots untaken without a word.
    pub fn unmatched(&self, paths: &[&str]) -> Vec<String> {
        let mut out = Vec::new();
        let under = if self.roots.is_empty() {
            "the shader root"
        } else {
            "the folder of luz.toml (with `roots`)"
        };
        for rule in self.rules.iter().filter(|r| r.line > 0) {
            if !paths.iter().any(|p| rule.matches(p)) {
                out.push(format!(
                    "the rule of line {} of {FILE_NAME} (shaders = {:?}) matches no entry point: its globs are paths under {under}",
                    rule.line, rule.patterns
                ));
            }
        }
        for select in self.snapshots.iter().flat_map(|s| &s.select) {
            if !paths.iter().any(|p| select.matcher.is_match(p)) {
                out.push(format!(
                    "the snapshot selection of line {} of {FILE_NAME} (shader = {:?}) matches no entry point",
                    select.line, select.shader
                ));
            }
        }
        out
    }

    /// What the project's shaders are validated for: its targets (all by default), its SPIR-V
    /// for its Vulkan (1.1 by default), its GLSL in its version (ES 3.20 by default).
    pub fn run_targets(&self) -> Targets {
        self.targets
            .unwrap_or_default()
            .with_vulkan(self.target_env.unwrap_or_default())
            .with_glsl(self.glsl.unwrap_or_default())
    }

    /// The project with `--max-lights N` given: every rule's light counts go up to N.
    pub fn with_max_lights(mut self, n: u32) -> Project {
        for rule in &mut self.rules {
            if rule.lights.is_some() {
                rule.lights = Some(n);
            }
        }
        self
    }
}

#[cfg(test)]
mod tests;
