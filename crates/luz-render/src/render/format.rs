//! The colour target's format.

/// The colour target's format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ColorFormat {
    /// `Rgba8Unorm`: the spec's quantized result (PNG).
    Rgba8Unorm,
    /// `Rgba32Float`: the shader's exact f32 output (EXR).
    Rgba32Float,
}

impl ColorFormat {
    /// The wgpu format.
    pub fn wgpu(self) -> wgpu::TextureFormat {
        match self {
            ColorFormat::Rgba8Unorm => wgpu::TextureFormat::Rgba8Unorm,
            ColorFormat::Rgba32Float => wgpu::TextureFormat::Rgba32Float,
        }
    }

    /// Bytes per pixel.
    pub fn bytes_per_pixel(self) -> u32 {
        match self {
            ColorFormat::Rgba8Unorm => 4,
            ColorFormat::Rgba32Float => 16,
        }
    }
}
