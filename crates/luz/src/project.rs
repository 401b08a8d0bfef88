//! The project a command works on: `--config FILE`, else the nearest `luz.toml` above the
//! current folder (as rustfmt.toml and deny.toml are found), else, with `--shaders DIR`, a
//! folder of shaders with the default rules. Its folder is where default outputs go
//! (`target/luz/`) and what its paths are relative to.

use std::path::{Path, PathBuf};

use luz_shader::project::{self, Project};
use luz_shader::{DEFAULT_MAX_LIGHTS, LightConfig, ShaderSet};

use crate::error::CommandError;

/// The current folder (`.` if it cannot be read).
pub fn current_dir() -> PathBuf {
    std::env::current_dir().unwrap_or_else(|_| PathBuf::from("."))
}

/// The project's folder: that of the nearest `luz.toml` above the current folder, else the
/// current folder.
pub fn root() -> PathBuf {
    let cwd = current_dir();
    match project::find(&cwd) {
        Some(file) => file.parent().map(Path::to_path_buf).unwrap_or(cwd),
        None => cwd,
    }
}

/// `path` as a message shows it: relative to the current folder when it is inside it.
pub fn shown(path: &Path) -> PathBuf {
    let cwd = current_dir();
    path.strip_prefix(&cwd)
        .map(|p| {
            if p.as_os_str().is_empty() {
                PathBuf::from(".")
            } else {
                p.to_path_buf()
            }
        })
        .unwrap_or_else(|_| path.to_path_buf())
}

/// Where a command's shaders come from.
pub struct Source<'a> {
    /// `--config FILE`.
    pub config: Option<&'a Path>,
    /// `--shaders DIR`: a folder with the default rules, no project file read.
    pub shaders: Option<&'a Path>,
    /// `--max-lights N`.
    pub max_lights: Option<u32>,
}

/// The project `source` names, checked; a project file refused is a usage error (exit 2)
/// with its line and field. `--max-lights` is not applied ([`spanned`] does).
pub fn load(source: &Source) -> Result<Project, CommandError> {
    let project = match (source.shaders, source.config) {
        (Some(dir), _) => {
            return Ok(Project::of_folder(
                dir,
                source.max_lights.unwrap_or(DEFAULT_MAX_LIGHTS),
            ));
        }
        (None, Some(file)) => file.to_path_buf(),
        (None, None) => project::find(&current_dir()).ok_or_else(|| {
            CommandError::usage(format!(
                "no {} in {} or a folder above it: describe the project in one (docs/config.md), or give --shaders DIR",
                project::FILE_NAME,
                current_dir().display()
            ))
        })?,
    };
    Project::load(&project).map_err(|e| CommandError::usage(e.to_string()))
}

/// The project as a run spans it: with `--max-lights N`, every rule's light counts go up to
/// N (the snapshots are planned from the project as its file says).
pub fn spanned(project: &Project, max_lights: Option<u32>) -> Project {
    match max_lights {
        Some(n) => project.clone().with_max_lights(n),
        None => project.clone(),
    }
}

/// The project's shaders read, with its include folders and then `include_dirs` (`-I`).
pub fn shader_set(project: &Project, include_dirs: &[PathBuf]) -> Result<ShaderSet, CommandError> {
    let mut set = project.shader_set().map_err(|e| {
        let what = match &project.file {
            Some(file) => format!(
                "a shader root or an include folder of {} ([shaders] root or roots, include)",
                file.display()
            ),
            None => format!("the shader folder {}", project.root.display()),
        };
        CommandError::usage(format!("{e} (in {what})"))
    })?;
    for dir in include_dirs {
        set.add_include_dir(dir).map_err(|e| {
            CommandError::usage(format!("{e} (in the include folder {})", dir.display()))
        })?;
    }
    if set.entry_points().is_empty() {
        return Err(CommandError::usage(format!(
            "no shaders in {}: entry points are files named *.vert, *.frag, *.comp, … or matched by a stage glob of [shaders] stages",
            set.root_shown()
        )));
    }
    Ok(set)
}

/// The scene files the project names (`scenes`: globs under its folder), sorted.
pub fn scene_files(project: &Project) -> Result<Vec<PathBuf>, CommandError> {
    let mut out = Vec::new();
    for pattern in &project.scenes {
        let glob = globset::Glob::new(pattern)
            .map_err(|e| CommandError::usage(e.to_string()))?
            .compile_matcher();
        let mut stack = vec![project.dir.clone()];
        while let Some(dir) = stack.pop() {
            let Ok(entries) = std::fs::read_dir(&dir) else {
                continue;
            };
            for entry in entries.flatten() {
                let path = entry.path();
                let name = entry.file_name();
                let hidden = name.to_string_lossy().starts_with('.') || name == "target";
                // A link to a folder is not followed: links to `..` would make the walk
                // endless.
                let folder = entry.file_type().is_ok_and(|t| t.is_dir());
                if folder && !hidden {
                    stack.push(path);
                } else if let Ok(rel) = path.strip_prefix(&project.dir)
                    && glob.is_match(rel)
                    && project.file.as_deref() != Some(path.as_path())
                    && !folder
                    && !out.contains(&path)
                {
                    out.push(path);
                }
            }
        }
    }
    out.sort();
    Ok(out)
}

/// Refuses what of the project file matches no entry point of `set` (exit 2): a rule or a
/// snapshot selection with a glob that names nothing.
pub fn check_matches(project: &Project, set: &ShaderSet) -> Result<(), CommandError> {
    let entries = set.entry_points();
    let paths: Vec<&str> = entries.iter().map(|(p, _)| p.as_str()).collect();
    let unmatched = project.unmatched(&paths);
    if unmatched.is_empty() {
        return Ok(());
    }
    let file = project.file.as_deref().unwrap_or(project.dir.as_path());
    Err(CommandError::usage(format!(
        "{}: {}",
        file.display(),
        unmatched.join("; ")
    )))
}

/// The light configurations that the project's scenes need.
pub fn scene_configs(project: &Project) -> Result<Vec<LightConfig>, CommandError> {
    let mut configs = Vec::new();
    for path in scene_files(project)? {
        let scene =
            luz_scene::load_scene(&path).map_err(|e| CommandError::invalid(e.to_string()))?;
        configs.push(scene.light_config());
    }
    Ok(configs)
}
