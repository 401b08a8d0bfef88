//! One frame: the parts of a frame recorded in one render pass, submitted, and read back
//! ([`Frame`]) or timed ([`FrameTime`], with GPU timestamps by a [`FrameTimer`]).

use std::time::{Duration, Instant};

use super::buffers::SceneBuffers;
use super::pipeline::Renderer;
use super::scope::{map_for_reading, scoped};
use super::target::Target;
use crate::error::RenderError;
use crate::gpu::Gpu;
use crate::pixels::Image;

/// One frame drawn and read back.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// The pixels, tightly packed, top row first.
    pub image: Image,
    /// From command encoding to the pixels read back (submit, the GPU's work, the map).
    pub time: Duration,
}

impl Renderer {
    /// Draws one frame of `scene` into `target` and reads it back.
    pub fn draw(
        &self,
        gpu: &Gpu,
        scene: &SceneBuffers,
        target: &Target,
    ) -> Result<Frame, RenderError> {
        draw_parts(gpu, &[(self, scene)], target)
    }

    /// Draws one frame of `scene` into `target` without reading it back, and measures it: the
    /// wall time from the submit to the GPU's work done, and with `timer` the GPU's own
    /// timestamps around the render pass.
    pub fn time_frame(
        &self,
        gpu: &Gpu,
        scene: &SceneBuffers,
        target: &Target,
        timer: Option<&FrameTimer>,
    ) -> Result<FrameTime, RenderError> {
        time_parts(gpu, &[(self, scene)], target, timer)
    }

    /// Checks that this pipeline draws `scene` into `target`.
    fn check_part(&self, scene: &SceneBuffers, target: &Target) -> Result<(), RenderError> {
        if target.format != self.format || target.samples != self.tier.samples {
            return Err(RenderError::FormatMismatch {
                pipeline: (self.format, self.tier.samples),
                target: (target.format, target.samples),
            });
        }
        if scene.config != self.config {
            return Err(RenderError::PermutationMismatch {
                scene: scene.config.name(),
                pipeline: self.config.name(),
            });
        }
        Ok(())
    }
}

/// One part of a frame: a pipeline and the buffers it draws (a whole scene, or the meshes
/// that share a permutation under culling per object).
pub(super) type Part<'a> = (&'a Renderer, &'a SceneBuffers);

/// Draws one frame of `parts` (in one render pass, cleared to the first part's background)
/// into `target` and reads it back.
pub(super) fn draw_parts(
    gpu: &Gpu,
    parts: &[Part<'_>],
    target: &Target,
) -> Result<Frame, RenderError> {
    let start = Instant::now();
    let encoder = encode(gpu, parts, target, None)?;
    let pixels = target.read_back(gpu, encoder)?;
    Ok(Frame {
        image: pixels,
        time: start.elapsed(),
    })
}

/// As [`Renderer::time_frame`] for a frame of `parts`.
pub(super) fn time_parts(
    gpu: &Gpu,
    parts: &[Part<'_>],
    target: &Target,
    timer: Option<&FrameTimer>,
) -> Result<FrameTime, RenderError> {
    let mut encoder = encode(gpu, parts, target, timer)?;
    if let Some(t) = timer {
        t.resolve(&mut encoder);
    }
    let start = Instant::now();
    scoped(gpu, "drawing the frame", || {
        gpu.queue.submit([encoder.finish()]);
    })?;
    gpu.device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| RenderError::gpu("waiting for the frame", e))?;
    let wall = start.elapsed();
    let gpu_time = match timer {
        Some(t) => Some(t.read(gpu)?),
        None => None,
    };
    Ok(FrameTime {
        wall,
        gpu: gpu_time,
    })
}

/// The command encoder with one frame's render pass recorded: each part's meshes with its
/// pipeline and set 0 (timestamps written around the pass when `timer` is given).
fn encode(
    gpu: &Gpu,
    parts: &[Part<'_>],
    target: &Target,
    timer: Option<&FrameTimer>,
) -> Result<wgpu::CommandEncoder, RenderError> {
    for (renderer, scene) in parts {
        renderer.check_part(scene, target)?;
    }
    let clear = parts.first().map_or(wgpu::Color::BLACK, |(_, s)| s.clear);
    let device = &gpu.device;
    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
        label: Some("frame"),
    });
    {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("lighting"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: target.attachment(),
                depth_slice: None,
                resolve_target: target.resolve_target(),
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(clear),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &target.depth_view,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: timer.map(FrameTimer::pass_writes),
            occlusion_query_set: None,
            multiview_mask: None,
        });
        for (renderer, scene) in parts {
            pass.set_pipeline(&renderer.pipeline);
            pass.set_bind_group(0, &scene.frame_group, &[]);
            for mesh in &scene.meshes {
                pass.set_bind_group(1, &mesh.group, &[]);
                pass.set_vertex_buffer(0, mesh.vertices.slice(..));
                pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..mesh.index_count, 0, 0..1);
            }
        }
    }
    Ok(encoder)
}

/// The time of one frame drawn by [`Renderer::time_frame`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameTime {
    /// From the submit to the GPU's work done (the frame's work, and the driver's overhead).
    pub wall: Duration,
    /// Between the GPU's timestamps at the start and the end of the render pass, when the
    /// frame was timed with a [`FrameTimer`].
    pub gpu: Option<Duration>,
}

/// GPU timestamps around a render pass: a query set of two, resolved into a buffer and read
/// back. Only on devices with `TIMESTAMP_QUERY` ([`FrameTimer::new`] says `None` otherwise).
#[derive(Debug)]
pub struct FrameTimer {
    queries: wgpu::QuerySet,
    resolved: wgpu::Buffer,
    readback: wgpu::Buffer,
    period_ns: f32,
}

impl FrameTimer {
    /// A timer, if the device can write timestamps.
    pub fn new(gpu: &Gpu) -> Option<FrameTimer> {
        if !gpu
            .device
            .features()
            .contains(wgpu::Features::TIMESTAMP_QUERY)
        {
            return None;
        }
        let device = &gpu.device;
        let buffer = |label, usage| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: 16,
                usage,
                mapped_at_creation: false,
            })
        };
        Some(FrameTimer {
            queries: device.create_query_set(&wgpu::QuerySetDescriptor {
                label: Some("frame timestamps"),
                ty: wgpu::QueryType::Timestamp,
                count: 2,
            }),
            resolved: buffer(
                "timestamps",
                wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
            ),
            readback: buffer(
                "timestamps, read back",
                wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            ),
            period_ns: gpu.queue.get_timestamp_period(),
        })
    }

    fn pass_writes(&self) -> wgpu::RenderPassTimestampWrites<'_> {
        wgpu::RenderPassTimestampWrites {
            query_set: &self.queries,
            beginning_of_pass_write_index: Some(0),
            end_of_pass_write_index: Some(1),
        }
    }

    fn resolve(&self, encoder: &mut wgpu::CommandEncoder) {
        encoder.resolve_query_set(&self.queries, 0..2, &self.resolved, 0);
        encoder.copy_buffer_to_buffer(&self.resolved, 0, &self.readback, 0, 16);
    }

    fn read(&self, gpu: &Gpu) -> Result<Duration, RenderError> {
        let slice = self.readback.slice(..);
        map_for_reading(
            gpu,
            &slice,
            "waiting for the timestamps",
            "reading the timestamps",
        )?;
        let ticks: [u64; 2] = {
            let view = slice
                .get_mapped_range()
                .map_err(|e| RenderError::gpu("reading the timestamps", e))?;
            bytemuck::pod_read_unaligned(&view[..16])
        };
        self.readback.unmap();
        let ns = ticks[1].saturating_sub(ticks[0]) as f64 * f64::from(self.period_ns);
        Ok(Duration::from_secs_f64(ns * 1e-9))
    }
}
