//! What a run measures: scenes, tiers, sizes, and how many frames are timed.

use std::fmt;
use std::path::{Path, PathBuf};
use std::str::FromStr;

use luz_render::Tier;
use luz_scene::Scene;

/// An image size, `WxH` on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Size {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
}

impl Size {
    /// Width × height.
    pub fn pixels(self) -> u64 {
        u64::from(self.width) * u64::from(self.height)
    }
}

impl fmt::Display for Size {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}x{}", self.width, self.height)
    }
}

impl FromStr for Size {
    type Err = String;
    fn from_str(s: &str) -> Result<Size, String> {
        let bad = || format!("{s:?} is not a size: expected WxH, e.g. 640x480");
        let (w, h) = s.split_once(['x', 'X', '×']).ok_or_else(bad)?;
        let side = |t: &str| t.trim().parse::<u32>().ok().filter(|&v| v > 0);
        match (side(w), side(h)) {
            (Some(width), Some(height)) => Ok(Size { width, height }),
            _ => Err(bad()),
        }
    }
}

/// One scene of a run: its name (the file stem) and the scene.
#[derive(Debug, Clone)]
pub struct PlannedScene {
    /// The file stem, `practica2`.
    pub name: String,
    /// The scene as read.
    pub scene: Scene,
}

impl PlannedScene {
    /// The scene at `size`.
    pub fn at(&self, size: Size) -> Scene {
        let mut scene = self.scene.clone();
        scene.width = size.width;
        scene.height = size.height;
        scene
    }

    /// The scene's own size.
    pub fn size(&self) -> Size {
        Size {
            width: self.scene.width,
            height: self.scene.height,
        }
    }
}

/// What to measure.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The scenes, in the order given.
    pub scenes: Vec<PlannedScene>,
    /// The tiers, each measured on every scene.
    pub tiers: Vec<Tier>,
    /// The sizes; empty = each scene's own.
    pub sizes: Vec<Size>,
    /// Frames timed after the warm-up (the median is reported).
    pub frames: usize,
    /// Frames drawn and not timed first.
    pub warm_up: usize,
    /// Whether the scaling studies run (on the first scene for the pixel counts).
    pub scaling: bool,
    /// The sequence study's length, when it runs (on every scene within the uber-shader's
    /// maxima); longer than the 64 configurations means all of them.
    pub sequence: Option<usize>,
}

impl Plan {
    /// The sizes `scene` is measured at.
    pub fn sizes_of(&self, scene: &PlannedScene) -> Vec<Size> {
        if self.sizes.is_empty() {
            vec![scene.size()]
        } else {
            self.sizes.clone()
        }
    }
}

/// The scene files under `dir` (`*.toml`), sorted by name.
pub fn scenes_in(dir: &Path) -> std::io::Result<Vec<PathBuf>> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "toml") && p.is_file())
        .collect();
    out.sort();
    Ok(out)
}

/// The name a scene's rows and files get: its file stem.
pub fn scene_name(path: &Path) -> String {
    path.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "scene".into())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_and_bad_ones_say_the_form() {
        assert_eq!(
            "320x240".parse::<Size>(),
            Ok(Size {
                width: 320,
                height: 240
            })
        );
        assert_eq!("1920×1080".parse::<Size>().unwrap().pixels(), 2_073_600);
        for bad in ["", "640", "0x10", "10x", "axb", "-1x4"] {
            let e = bad.parse::<Size>().unwrap_err();
            assert!(e.contains("expected WxH"), "{bad}: {e}");
        }
    }
}
