//! The picture formats luz writes and reads (feature `images`): 8-bit PNG through the `png`
//! crate and 32-bit float RGBA OpenEXR through `exr`, in memory. Writing a file goes through
//! [`crate::write_atomic`] as any other output.

use std::fmt;
use std::io::Cursor;
use std::path::Path;

/// A picture decoded to 8-bit RGBA, row by row from the top.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Rgba8 {
    pub width: u32,
    pub height: u32,
    /// `width × height × 4` bytes.
    pub pixels: Vec<u8>,
}

impl Rgba8 {
    pub fn dimensions(&self) -> (u32, u32) {
        (self.width, self.height)
    }

    /// The pixel in column `x` and row `y` (from the top left).
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 4] {
        let i = (y as usize * self.width as usize + x as usize) * 4;
        [
            self.pixels[i],
            self.pixels[i + 1],
            self.pixels[i + 2],
            self.pixels[i + 3],
        ]
    }
}

/// A picture decoded to 32-bit float RGBA, row by row from the top.
#[derive(Clone, Debug, PartialEq)]
pub struct Rgba32F {
    pub width: u32,
    pub height: u32,
    /// `width × height × 4` values.
    pub pixels: Vec<f32>,
}

impl Rgba32F {
    pub fn dimensions(&self) -> (u32, u32) {
        (self.width, self.height)
    }
}

/// The channels of the 8-bit data given to [`encode_png`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Channels {
    Rgb,
    Rgba,
}

impl Channels {
    fn count(self) -> usize {
        match self {
            Channels::Rgb => 3,
            Channels::Rgba => 4,
        }
    }
}

/// Why a picture could not be encoded or decoded.
#[derive(Debug)]
pub enum ImageError {
    /// The data does not hold `width × height` pixels of the channels given.
    Size {
        width: u32,
        height: u32,
        expected: usize,
        got: usize,
    },
    PngEncode(png::EncodingError),
    PngDecode(png::DecodingError),
    Exr(exr::error::Error),
    Read(std::io::Error),
}

impl fmt::Display for ImageError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ImageError::Size {
                width,
                height,
                expected,
                got,
            } => write!(
                f,
                "a {width}×{height} picture needs {expected} values, and {got} were given"
            ),
            ImageError::PngEncode(e) => write!(f, "PNG: {e}"),
            ImageError::PngDecode(e) => write!(f, "not a PNG that can be read: {e}"),
            ImageError::Exr(e) => write!(f, "OpenEXR: {e}"),
            ImageError::Read(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for ImageError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            ImageError::Size { .. } => None,
            ImageError::PngEncode(e) => Some(e),
            ImageError::PngDecode(e) => Some(e),
            ImageError::Exr(e) => Some(e),
            ImageError::Read(e) => Some(e),
        }
    }
}

fn check_size(width: u32, height: u32, per_pixel: usize, got: usize) -> Result<(), ImageError> {
    let expected = (width as usize)
        .checked_mul(height as usize)
        .and_then(|n| n.checked_mul(per_pixel));
    if expected == Some(got) {
        return Ok(());
    }
    Err(ImageError::Size {
        width,
        height,
        expected: expected.unwrap_or(usize::MAX),
        got,
    })
}

/// An 8-bit PNG of `data` (`Rgb` or `Rgba`, rows from the top), in memory.
pub fn encode_png(
    width: u32,
    height: u32,
    channels: Channels,
    data: &[u8],
) -> Result<Vec<u8>, ImageError> {
    check_size(width, height, channels.count(), data.len())?;
    let mut out = Vec::new();
    let mut encoder = png::Encoder::new(&mut out, width, height);
    encoder.set_color(match channels {
        Channels::Rgb => png::ColorType::Rgb,
        Channels::Rgba => png::ColorType::Rgba,
    });
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().map_err(ImageError::PngEncode)?;
    writer
        .write_image_data(data)
        .map_err(ImageError::PngEncode)?;
    writer.finish().map_err(ImageError::PngEncode)?;
    Ok(out)
}

/// Any PNG (grey, palette, RGB, with or without alpha, 1 to 16 bits) as 8-bit RGBA.
pub fn decode_png(bytes: &[u8]) -> Result<Rgba8, ImageError> {
    let mut decoder = png::Decoder::new(Cursor::new(bytes));
    decoder.set_transformations(png::Transformations::normalize_to_color8());
    let mut reader = decoder.read_info().map_err(ImageError::PngDecode)?;
    let size = reader
        .output_buffer_size()
        .ok_or(ImageError::PngDecode(png::DecodingError::LimitsExceeded))?;
    let mut buffer = vec![0; size];
    let frame = reader
        .next_frame(&mut buffer)
        .map_err(ImageError::PngDecode)?;
    buffer.truncate(frame.buffer_size());
    let pixels = match frame.color_type {
        png::ColorType::Rgba => buffer,
        png::ColorType::Rgb => buffer
            .chunks_exact(3)
            .flat_map(|p| [p[0], p[1], p[2], 255])
            .collect(),
        png::ColorType::GrayscaleAlpha => buffer
            .chunks_exact(2)
            .flat_map(|p| [p[0], p[0], p[0], p[1]])
            .collect(),
        // Grey; a palette is expanded to RGB or RGBA by the transformations above.
        png::ColorType::Grayscale | png::ColorType::Indexed => {
            buffer.iter().flat_map(|&g| [g, g, g, 255]).collect()
        }
    };
    Ok(Rgba8 {
        width: frame.width,
        height: frame.height,
        pixels,
    })
}

/// The PNG file at `path` as 8-bit RGBA.
pub fn read_png(path: &Path) -> Result<Rgba8, ImageError> {
    decode_png(&std::fs::read(path).map_err(ImageError::Read)?)
}

/// A 32-bit float RGBA OpenEXR of `rgba` (rows from the top), in memory.
pub fn encode_exr(width: u32, height: u32, rgba: &[f32]) -> Result<Vec<u8>, ImageError> {
    use exr::prelude::{Image, SpecificChannels, Vec2, WritableImage};
    check_size(width, height, 4, rgba.len())?;
    let size = (width as usize, height as usize);
    let channels = SpecificChannels::rgba(|Vec2(x, y): Vec2<usize>| {
        let i = (y * size.0 + x) * 4;
        (rgba[i], rgba[i + 1], rgba[i + 2], rgba[i + 3])
    });
    let mut out = Cursor::new(Vec::new());
    Image::from_channels(size, channels)
        .write()
        .to_buffered(&mut out)
        .map_err(ImageError::Exr)?;
    Ok(out.into_inner())
}

/// The first RGBA layer of the OpenEXR file at `path` (a missing alpha reads as 1).
pub fn read_exr(path: &Path) -> Result<Rgba32F, ImageError> {
    let image = exr::prelude::read_first_rgba_layer_from_file(
        path,
        |resolution, _| Rgba32F {
            width: resolution.width() as u32,
            height: resolution.height() as u32,
            pixels: vec![0.0; resolution.area() * 4],
        },
        |picture: &mut Rgba32F, position, (r, g, b, a): (f32, f32, f32, f32)| {
            let i = (position.y() * picture.width as usize + position.x()) * 4;
            picture.pixels[i..i + 4].copy_from_slice(&[r, g, b, a]);
        },
    )
    .map_err(ImageError::Exr)?;
    Ok(image.layer_data.channel_data.pixels)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rgba_and_rgb_pngs_read_back_as_rgba() {
        let rgba = [1, 2, 3, 4, 250, 251, 252, 253];
        let back = decode_png(&encode_png(2, 1, Channels::Rgba, &rgba).unwrap()).unwrap();
        assert_eq!((back.width, back.height), (2, 1));
        assert_eq!(back.pixels, rgba);
        let rgb = [9, 8, 7, 6, 5, 4];
        let back = decode_png(&encode_png(1, 2, Channels::Rgb, &rgb).unwrap()).unwrap();
        assert_eq!(back.pixels, [9, 8, 7, 255, 6, 5, 4, 255]);
    }

    #[test]
    fn a_grey_png_of_16_bits_reads_as_8_bit_rgba() {
        let mut out = Vec::new();
        let mut encoder = png::Encoder::new(&mut out, 2, 1);
        encoder.set_color(png::ColorType::Grayscale);
        encoder.set_depth(png::BitDepth::Sixteen);
        let mut writer = encoder.write_header().unwrap();
        writer.write_image_data(&[0x80, 0x00, 0xff, 0xff]).unwrap();
        writer.finish().unwrap();
        let back = decode_png(&out).unwrap();
        assert_eq!(back.pixels, [0x80, 0x80, 0x80, 255, 255, 255, 255, 255]);
    }

    #[test]
    fn data_of_the_wrong_size_and_bytes_that_are_no_png_are_errors() {
        let err = encode_png(2, 2, Channels::Rgba, &[0; 15]).unwrap_err();
        assert_eq!(
            err.to_string(),
            "a 2×2 picture needs 16 values, and 15 were given"
        );
        assert!(encode_exr(1, 1, &[0.0; 3]).is_err());
        let err = decode_png(b"GIF89a").unwrap_err();
        assert!(err.to_string().starts_with("not a PNG"), "{err}");
    }

    #[test]
    fn exr_keeps_every_float() {
        let values = [0.25f32, 0.5, 0.125, 1.0, 1e-8, 65504.0, 3.0e38, 0.0];
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.exr");
        std::fs::write(&path, encode_exr(2, 1, &values).unwrap()).unwrap();
        let back = read_exr(&path).unwrap();
        assert_eq!((back.width, back.height), (2, 1));
        assert_eq!(back.pixels, values);
    }
}
