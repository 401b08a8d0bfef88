//! The scenes shipped with luz (`scenes/*.toml`), compiled in: an installed luz renders and
//! measures them wherever it runs, with no checkout.

use std::path::{Path, PathBuf};

use crate::{Scene, SceneError, parse_scene};

/// Each built-in scene: its name (the file stem) and its text.
pub const SCENES: &[(&str, &str)] = &[
    ("highlight", include_str!("../../../scenes/highlight.toml")),
    (
        "many-lights",
        include_str!("../../../scenes/many-lights.toml"),
    ),
    ("practica2", include_str!("../../../scenes/practica2.toml")),
    ("spheres", include_str!("../../../scenes/spheres.toml")),
];

/// The scene `render` draws when it is given none.
pub const DEFAULT: &str = "practica2";

/// The path a built-in scene is named by in messages: `<built-in>/NAME.toml`.
pub fn path_of(name: &str) -> PathBuf {
    Path::new("<built-in>").join(format!("{name}.toml"))
}

/// The built-in scene `name`, parsed and checked; `None` if there is none of that name.
pub fn load(name: &str) -> Option<Result<Scene, SceneError>> {
    SCENES
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(n, text)| parse_scene(text, &path_of(n)))
}

#[cfg(test)]
mod tests {
    #[test]
    fn every_scene_of_the_repository_is_built_in_and_valid() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
        let mut on_disk: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .filter_map(|e| e.ok()?.path().file_stem()?.to_str().map(String::from))
            .collect();
        on_disk.sort();
        let built_in: Vec<&str> = super::SCENES.iter().map(|(n, _)| *n).collect();
        assert_eq!(on_disk, built_in);
        for name in built_in {
            super::load(name).unwrap().unwrap();
        }
    }
}
