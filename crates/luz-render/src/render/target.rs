//! The render target: colour and depth textures of one size (multisampled ones beside a
//! single-sampled colour texture they resolve into, for the `msaa4` tier), and the readback of
//! the colour texture through a buffer whose rows are padded to wgpu's 256-byte alignment,
//! gathered back into tightly packed rows.

use super::checked::CheckedScene;
use super::format::ColorFormat;
use super::pipeline::DEPTH_FORMAT;
use super::scope::{map_for_reading, scoped};
use crate::error::RenderError;
use crate::gpu::Gpu;
use crate::pixels::Image;

/// Staging buffers for the readback are at most this large; larger images are read back in
/// bands of rows.
const MAX_READBACK_BYTES: u64 = 64 << 20;

/// The colour and depth textures of one size, format and sample count, and the readback
/// buffer.
#[derive(Debug)]
pub struct Target {
    width: u32,
    height: u32,
    pub(super) format: ColorFormat,
    pub(super) samples: u32,
    /// The single-sampled colour texture that is read back.
    color: wgpu::Texture,
    color_view: wgpu::TextureView,
    /// With more than one sample a pixel: the multisampled colour texture drawn into and
    /// resolved into `color`.
    multisampled: Option<(wgpu::Texture, wgpu::TextureView)>,
    _depth: wgpu::Texture,
    pub(super) depth_view: wgpu::TextureView,
    /// Bytes per row in the readback buffer: a multiple of 256.
    padded_row: u32,
    /// Rows per readback band.
    band_rows: u32,
    readback: wgpu::Buffer,
}

/// `n` rounded up to a multiple of wgpu's 256-byte row alignment for copies.
pub fn padded_bytes_per_row(n: u32) -> u32 {
    n.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT
}

impl Target {
    /// Creates the textures and the readback buffer for the image of a checked scene.
    pub fn new(
        gpu: &Gpu,
        scene: &CheckedScene<'_>,
        format: ColorFormat,
    ) -> Result<Target, RenderError> {
        Target::with_size(gpu, scene.width, scene.height, format)
    }

    /// Creates the textures and the readback buffer for a `width` × `height` image (a
    /// benchmark's own size); a size beyond the device's limits is an error.
    pub fn with_size(
        gpu: &Gpu,
        width: u32,
        height: u32,
        format: ColorFormat,
    ) -> Result<Target, RenderError> {
        Target::multisampled(gpu, width, height, format, 1)
    }

    /// As [`Target::with_size`], with `samples` a pixel (1, or what the renderer's tier draws:
    /// 4 for `msaa4`).
    pub fn multisampled(
        gpu: &Gpu,
        width: u32,
        height: u32,
        format: ColorFormat,
        samples: u32,
    ) -> Result<Target, RenderError> {
        let limits = gpu.device.limits();
        let max = limits.max_texture_dimension_2d;
        if width == 0 || height == 0 || width > max || height > max {
            return Err(RenderError::TargetSize { width, height, max });
        }
        let padded_row = padded_bytes_per_row(width * format.bytes_per_pixel());
        let buffer_cap = MAX_READBACK_BYTES.min(limits.max_buffer_size);
        let band_rows = u32::try_from(buffer_cap / u64::from(padded_row))
            .unwrap_or(u32::MAX)
            .clamp(1, height);
        let device = &gpu.device;
        scoped(gpu, "creating the render target", || {
            let size = wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            };
            let texture = |label: &str, format: wgpu::TextureFormat, usage, sample_count| {
                device.create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size,
                    mip_level_count: 1,
                    sample_count,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage,
                    view_formats: &[],
                })
            };
            let color = texture(
                "colour",
                format.wgpu(),
                wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
                1,
            );
            let multisampled = (samples > 1).then(|| {
                let t = texture(
                    "colour, multisampled",
                    format.wgpu(),
                    wgpu::TextureUsages::RENDER_ATTACHMENT,
                    samples,
                );
                let view = t.create_view(&Default::default());
                (t, view)
            });
            let depth = texture(
                "depth",
                DEPTH_FORMAT,
                wgpu::TextureUsages::RENDER_ATTACHMENT,
                samples,
            );
            let readback = device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("readback"),
                size: u64::from(padded_row) * u64::from(band_rows),
                usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
                mapped_at_creation: false,
            });
            Target {
                width,
                height,
                format,
                samples,
                color_view: color.create_view(&Default::default()),
                color,
                multisampled,
                depth_view: depth.create_view(&Default::default()),
                _depth: depth,
                padded_row,
                band_rows,
                readback,
            }
        })
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Samples a pixel.
    pub fn samples(&self) -> u32 {
        self.samples
    }

    /// The colour attachment drawn into: the multisampled texture when there is one.
    pub(super) fn attachment(&self) -> &wgpu::TextureView {
        self.multisampled
            .as_ref()
            .map_or(&self.color_view, |m| &m.1)
    }

    /// Where the multisampled texture resolves, when there is one.
    pub(super) fn resolve_target(&self) -> Option<&wgpu::TextureView> {
        self.multisampled.as_ref().map(|_| &self.color_view)
    }

    /// Submits `encoder` with copies of the colour texture to the readback buffer, a band of
    /// rows at a time, and gathers the rows without their padding.
    pub(super) fn read_back(
        &self,
        gpu: &Gpu,
        mut encoder: wgpu::CommandEncoder,
    ) -> Result<Image, RenderError> {
        let row = (self.width * self.format.bytes_per_pixel()) as usize;
        let mut bytes = Vec::with_capacity(row * self.height as usize);
        let mut y = 0;
        while y < self.height {
            let rows = self.band_rows.min(self.height - y);
            encoder.copy_texture_to_buffer(
                wgpu::TexelCopyTextureInfo {
                    texture: &self.color,
                    mip_level: 0,
                    origin: wgpu::Origin3d { x: 0, y, z: 0 },
                    aspect: wgpu::TextureAspect::All,
                },
                wgpu::TexelCopyBufferInfo {
                    buffer: &self.readback,
                    layout: wgpu::TexelCopyBufferLayout {
                        offset: 0,
                        bytes_per_row: Some(self.padded_row),
                        rows_per_image: Some(rows),
                    },
                },
                wgpu::Extent3d {
                    width: self.width,
                    height: rows,
                    depth_or_array_layers: 1,
                },
            );
            scoped(gpu, "drawing the frame", || {
                gpu.queue.submit([encoder.finish()]);
            })?;
            let used = u64::from(self.padded_row) * u64::from(rows);
            let slice = self.readback.slice(..used);
            map_for_reading(
                gpu,
                &slice,
                "waiting for the frame",
                "reading the frame back",
            )?;
            {
                let view = slice.get_mapped_range().map_err(|e| RenderError::Gpu {
                    stage: "reading the frame back",
                    source: e.into(),
                })?;
                for r in view.chunks_exact(self.padded_row as usize) {
                    bytes.extend_from_slice(&r[..row]);
                }
            }
            self.readback.unmap();
            y += rows;
            encoder = gpu
                .device
                .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                    label: Some("readback"),
                });
        }
        Ok(match self.format {
            ColorFormat::Rgba8Unorm => Image::rgba8(self.width, self.height, bytes),
            ColorFormat::Rgba32Float => Image::rgba32f(
                self.width,
                self.height,
                bytemuck::pod_collect_to_vec(&bytes),
            ),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_are_padded_to_256_bytes() {
        assert_eq!(padded_bytes_per_row(4), 256);
        assert_eq!(padded_bytes_per_row(256), 256);
        assert_eq!(padded_bytes_per_row(640 * 4), 2560);
        assert_eq!(padded_bytes_per_row(641 * 4), 2816);
        assert_eq!(padded_bytes_per_row(1920 * 16), 30720);
    }
}
