//! A whole `validate` report kept between runs: when nothing it depends on has changed, the
//! report is the one printed before, and no shader is compiled again. Its key is everything a
//! run reads ([`key`]): the luz binary itself, the command line, the current folder and the git
//! repository that holds it, the whole environment, the Khronos tools on PATH, every file of the shader set and its include folders
//! with its bytes, and the project file with its scenes and snapshots. A changed byte anywhere
//! is another key; the run is then made (its tool runs still taken from the tool cache). It
//! lives beside the tool cache ([`luz_shader::tool::cache`]), bounded and shared as it is.

use std::path::Path;

use luz_shader::ShaderSet;
use luz_shader::project::Project;
use luz_shader::tool::cache;

/// Bumped when what a kept report holds, or how its key is made, changes.
const FORMAT: &[u8] = b"luz validate report 1";

/// A report kept: the text printed and the exit code.
pub struct Kept {
    pub text: String,
    pub code: u8,
}

/// The key of a run on `set` (with `repository`: of luz's own repository at `root`).
pub fn key(set: &ShaderSet, project: &Project) -> Vec<Vec<u8>> {
    let exe = std::env::current_exe().unwrap_or_default();
    let mut parts: Vec<Vec<u8>> = vec![FORMAT.to_vec(), cache::identity(&exe)];
    let cwd = std::env::current_dir().unwrap_or_default();
    parts.push(cwd.to_string_lossy().into_owned().into_bytes());
    // SARIF names files from the repository that holds the current folder.
    let git = luz_shader::report::sarif::repository_root(&cwd).unwrap_or_default();
    parts.push(git.to_string_lossy().into_owned().into_bytes());
    parts.push(b"args".to_vec());
    parts.extend(
        std::env::args_os()
            .skip(1)
            .map(|a| a.to_string_lossy().into_owned().into_bytes()),
    );
    parts.push(b"env".to_vec());
    let mut env: Vec<_> = std::env::vars_os().collect();
    env.sort();
    for (k, v) in env {
        parts.push(format!("{}={}", k.to_string_lossy(), v.to_string_lossy()).into_bytes());
    }
    parts.push(b"tools".to_vec());
    for tool in ["glslangValidator", "spirv-val"] {
        let found = luz_shader::tool::process::find_on_path(tool);
        parts.push(found.map(|p| cache::identity(&p)).unwrap_or_default());
    }
    parts.push(b"shaders".to_vec());
    parts.push(set.root().to_string_lossy().into_owned().into_bytes());
    for dir in set.include_dirs() {
        parts.push(dir.to_string_lossy().into_owned().into_bytes());
    }
    for (name, bytes) in set.files() {
        parts.push(name.as_bytes().to_vec());
        parts.push(bytes.to_vec());
    }
    parts.push(format!("{:?}", set.problems()).into_bytes());
    // The project file, its scenes and its snapshots.
    parts.push(b"project".to_vec());
    if let Some(file) = &project.file {
        parts.push(file.to_string_lossy().into_owned().into_bytes());
        parts.push(std::fs::read(file).unwrap_or_default());
    }
    for scene in crate::project::scene_files(project).unwrap_or_default() {
        parts.push(scene.to_string_lossy().into_owned().into_bytes());
        parts.push(std::fs::read(&scene).unwrap_or_default());
    }
    if let Some(snapshots) = &project.snapshots {
        folder_parts(&snapshots.dir, &mut parts);
    }
    parts
}

/// Each file under `dir` (its path and bytes), in name order, folders included.
fn folder_parts(dir: &Path, parts: &mut Vec<Vec<u8>>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut paths: Vec<_> = entries.flatten().map(|e| e.path()).collect();
    paths.sort();
    for path in paths {
        if path.is_dir() {
            folder_parts(&path, parts);
        } else {
            parts.push(path.to_string_lossy().into_owned().into_bytes());
            parts.push(std::fs::read(&path).unwrap_or_default());
        }
    }
}

/// The report kept for `key`, if any.
pub fn lookup(key: &[Vec<u8>]) -> Option<Kept> {
    let parts: Vec<&[u8]> = key.iter().map(Vec::as_slice).collect();
    let answer = cache::lookup(&parts)?;
    Some(Kept {
        text: answer.output,
        code: *answer.data.first()?,
    })
}

/// `kept` kept for `key`.
pub fn keep(key: &[Vec<u8>], kept: &Kept) {
    let parts: Vec<&[u8]> = key.iter().map(Vec::as_slice).collect();
    let answer = cache::Answer {
        ok: kept.code == 0,
        output: kept.text.clone(),
        data: vec![kept.code],
    };
    cache::keep(&parts, &answer);
}
