//! What the tests of a user's project share: a fixture project of `tests/fixtures/projects`
//! (`lantern` most of all) and the built `luz` binary, copied into a folder outside any checkout.

use std::path::PathBuf;
use std::process::{Command, Output};

use serde_json::Value;

/// The fixture and the binary, copied outside the repository.
pub struct Copy {
    _dir: tempfile::TempDir,
    pub luz: PathBuf,
    pub project: PathBuf,
}

pub fn lantern() -> Copy {
    project("lantern")
}

/// The fixture project `tests/fixtures/projects/NAME` and the binary, copied.
pub fn project(name: &str) -> Copy {
    let dir = tempfile::tempdir().unwrap();
    let project = dir.path().join(name);
    luz_test_support::copy_tree(
        &luz_test_support::root()
            .join("tests/fixtures/projects")
            .join(name),
        &project,
    );
    let luz = dir.path().join("bin/luz");
    std::fs::create_dir_all(luz.parent().unwrap()).unwrap();
    std::fs::copy(env!("CARGO_BIN_EXE_luz"), &luz).unwrap();
    Copy {
        _dir: dir,
        luz,
        project,
    }
}

impl Copy {
    /// `luz ARGS` in `dir` (relative to the project), with the cache off and CI unset.
    pub fn run_in(&self, dir: &str, args: &[&str]) -> Output {
        Command::new(&self.luz)
            .args(args)
            .current_dir(self.project.join(dir))
            .env_remove("CI")
            .env("LUZ_CACHE_DIR", self.project.join("target/cache"))
            .output()
            .expect("luz runs")
    }

    pub fn run(&self, args: &[&str]) -> Output {
        self.run_in(".", args)
    }

    pub fn edit(&self, file: &str, from: &str, to: &str) {
        let path = self.project.join(file);
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.contains(from), "{file} has no `{from}`");
        std::fs::write(&path, text.replacen(from, to, 1)).unwrap();
    }
}

pub fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

pub fn json_lines(o: &Output) -> Vec<Value> {
    String::from_utf8_lossy(&o.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("not JSON ({e}): {l}")))
        .collect()
}
