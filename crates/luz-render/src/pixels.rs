//! [`Image`]: tightly packed RGBA pixels, top row first, as 8-bit or as f32.

/// The pixels of an [`Image`].
#[derive(Debug, Clone, PartialEq)]
pub enum ImageData {
    /// RGBA8, as an `Rgba8Unorm` target stores the shader's colour (round(c·255)).
    Rgba8(Vec<u8>),
    /// RGBA f32, the shader's exact output (an `Rgba32Float` target).
    Rgba32F(Vec<f32>),
}

/// An RGBA image, row-major, y = 0 at the top.
#[derive(Debug, Clone, PartialEq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// The pixels: `4 · width · height` values.
    pub data: ImageData,
}

/// round(clamp(x, 0, 1) · 255): the spec's quantization.
pub fn quantize(x: f32) -> u8 {
    (x.clamp(0.0, 1.0) * 255.0).round() as u8
}

impl Image {
    /// An RGBA8 image; panics if `data` is not `4 · width · height` bytes.
    pub fn rgba8(width: u32, height: u32, data: Vec<u8>) -> Image {
        assert_eq!(
            data.len(),
            4 * width as usize * height as usize,
            "RGBA8 size"
        );
        Image {
            width,
            height,
            data: ImageData::Rgba8(data),
        }
    }

    /// An RGBA f32 image; panics if `data` is not `4 · width · height` values.
    pub fn rgba32f(width: u32, height: u32, data: Vec<f32>) -> Image {
        assert_eq!(
            data.len(),
            4 * width as usize * height as usize,
            "RGBA f32 size"
        );
        Image {
            width,
            height,
            data: ImageData::Rgba32F(data),
        }
    }

    /// The pixels as RGBA8: as they are, or quantized as the spec says.
    pub fn to_rgba8(&self) -> Vec<u8> {
        match &self.data {
            ImageData::Rgba8(d) => d.clone(),
            ImageData::Rgba32F(d) => d.iter().map(|&x| quantize(x)).collect(),
        }
    }

    /// The pixels as RGBA f32: as they are, or 8-bit values / 255.
    pub fn to_rgba32f(&self) -> Vec<f32> {
        match &self.data {
            ImageData::Rgba8(d) => d.iter().map(|&x| f32::from(x) / 255.0).collect(),
            ImageData::Rgba32F(d) => d.clone(),
        }
    }

    /// The RGBA8 bytes, when the image is 8-bit.
    pub fn as_rgba8(&self) -> Option<&[u8]> {
        match &self.data {
            ImageData::Rgba8(d) => Some(d),
            ImageData::Rgba32F(_) => None,
        }
    }

    /// The f32 values, when the image is f32.
    pub fn as_rgba32f(&self) -> Option<&[f32]> {
        match &self.data {
            ImageData::Rgba8(_) => None,
            ImageData::Rgba32F(d) => Some(d),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantization_rounds_and_clamps() {
        assert_eq!(quantize(0.0), 0);
        assert_eq!(quantize(1.0), 255);
        assert_eq!(quantize(2.0), 255);
        assert_eq!(quantize(-1.0), 0);
        assert_eq!(quantize(0.5), 128);
        assert_eq!(quantize(100.4 / 255.0), 100);
        let img = Image::rgba32f(1, 1, vec![0.2, 0.4, 0.6, 1.0]);
        assert_eq!(img.to_rgba8(), vec![51, 102, 153, 255]);
    }
}
