//! Image outputs, written atomically with `luz_io::write_atomic` (a temporary file beside the
//! target, then a rename): a failed or interrupted write never leaves a half-written file.
//!
//! Images are encoded to memory first ([`encode`]), so that an encoder failure writes nothing
//! either; [`save`] does both.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use luz_io::write_atomic;

use crate::error::RenderError;
use crate::pixels::Image;

/// The kinds of output file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum OutputKind {
    /// 8-bit RGBA PNG, the spec's `Rgba8Unorm` result.
    Png,
    /// 32-bit float RGBA OpenEXR, the shader's exact f32 output.
    Exr,
}

impl OutputKind {
    /// The kind a path asks for by its extension (`.png` or `.exr`, any case).
    pub fn from_path(path: &Path) -> Result<OutputKind, RenderError> {
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .as_deref()
        {
            Some("png") => Ok(OutputKind::Png),
            Some("exr") => Ok(OutputKind::Exr),
            _ => Err(RenderError::UnsupportedOutput(path.to_path_buf())),
        }
    }

    /// `PNG` or `EXR`.
    pub fn name(self) -> &'static str {
        match self {
            OutputKind::Png => "PNG",
            OutputKind::Exr => "EXR",
        }
    }
}

/// Encodes `image` as a PNG (8-bit RGBA; f32 images are quantized) or an EXR (f32 RGBA; 8-bit
/// images are divided by 255), in memory.
pub fn encode(image: &Image, kind: OutputKind) -> Result<Vec<u8>, RenderError> {
    use luz_io::image::{Channels, encode_exr, encode_png};
    let encoded = match kind {
        OutputKind::Png => encode_png(image.width, image.height, Channels::Rgba, &image.to_rgba8()),
        OutputKind::Exr => encode_exr(image.width, image.height, &image.to_rgba32f()),
    };
    encoded.map_err(|source| RenderError::Encode {
        format: kind.name(),
        source,
    })
}

/// What [`save`] did.
#[derive(Debug, Clone, PartialEq)]
pub struct Saved {
    /// The file written.
    pub path: PathBuf,
    /// Its kind.
    pub kind: OutputKind,
    /// Its size in bytes.
    pub bytes: usize,
    /// The time encoding took.
    pub encode: Duration,
    /// The time writing took (temporary file, sync, rename).
    pub write: Duration,
}

/// Encodes `image` as `path`'s extension asks and writes it atomically. Nothing is written when
/// the extension is unknown or encoding fails.
pub fn save(image: &Image, path: &Path) -> Result<Saved, RenderError> {
    let kind = OutputKind::from_path(path)?;
    let start = Instant::now();
    let bytes = encode(image, kind)?;
    let encode_time = start.elapsed();
    let start = Instant::now();
    write_atomic(path, &bytes).map_err(|source| RenderError::Write {
        path: path.to_path_buf(),
        source,
    })?;
    Ok(Saved {
        path: path.to_path_buf(),
        kind,
        bytes: bytes.len(),
        encode: encode_time,
        write: start.elapsed(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_extension_chooses_the_kind() {
        assert_eq!(
            OutputKind::from_path(Path::new("a/b.png")).unwrap(),
            OutputKind::Png
        );
        assert_eq!(
            OutputKind::from_path(Path::new("b.EXR")).unwrap(),
            OutputKind::Exr
        );
        let err = OutputKind::from_path(Path::new("b.jpg")).unwrap_err();
        assert!(err.to_string().contains(".png"), "{err}");
        assert_eq!(err.exit_code(), 2);
    }

    #[test]
    fn png_and_exr_round_trip() {
        let dir = tempfile::tempdir().unwrap();
        let values = vec![0.25f32, 0.5, 0.125, 1.0, 0.1, 0.2, 0.3, 1.0];
        let img = Image::rgba32f(2, 1, values.clone());
        let exr = dir.path().join("a.exr");
        let saved = save(&img, &exr).unwrap();
        assert_eq!(saved.kind, OutputKind::Exr);
        let back = luz_io::image::read_exr(&exr).unwrap();
        assert_eq!(back.pixels, values);
        let png = dir.path().join("a.png");
        save(&img, &png).unwrap();
        let back = luz_io::image::read_png(&png).unwrap();
        assert_eq!(back.pixels, img.to_rgba8());
    }

    #[test]
    fn nothing_is_written_for_an_unknown_extension() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.bmp");
        assert!(save(&Image::rgba8(1, 1, vec![0; 4]), &path).is_err());
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }
}
