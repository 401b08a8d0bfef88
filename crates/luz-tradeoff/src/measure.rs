//! The tiers timed: a GPU tier through the normal render path (the permutation the scene
//! needs, its pipeline, its buffers, a target), drawn and read back once for its image, then
//! warmed up and timed frame by frame; the reference tier timed as one CPU render.

use std::time::{Duration, Instant};

use luz_reference::{ReferenceImage, ReferenceOptions, Shading, render};
use luz_render::{
    ColorFormat, FrameTimer, Gpu, GpuTier, RenderError, Renderer, SceneBuffers, Shaders, Target,
    check_scene,
};
use luz_scene::Scene;

/// How frame times were taken.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Timing {
    /// GPU timestamps written around the render pass.
    Timestamps,
    /// Wall time from the submit to the GPU's work done (no timestamp queries on the adapter).
    SubmitToDone,
}

impl Timing {
    /// The name in `tradeoff.json`'s `timing`.
    pub fn name(self) -> &'static str {
        match self {
            Timing::Timestamps => "gpu-timestamps",
            Timing::SubmitToDone => "submit-to-done",
        }
    }
}

/// What measuring one tier at one size gave.
#[derive(Debug, Clone)]
pub struct Measured {
    /// The image, RGBA8, top row first.
    pub image: Vec<u8>,
    /// The median frame time, ms: GPU work only for the GPU tiers, the whole CPU render for
    /// the reference.
    pub frame_ms: f64,
    /// Frames timed (after the warm-up).
    pub frames: usize,
    /// Creating the shader modules and the pipeline, ms (0 for the reference).
    pub pipeline_ms: f64,
    /// The shader crate compiling the permutation, ms (0 for the reference).
    pub compile_ms: f64,
    /// Copying the image back and mapping it, beyond the frame, ms (0 for the reference).
    pub readback_ms: f64,
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

/// The median of `values` (0 for none).
pub fn median(mut values: Vec<f64>) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    values.sort_by(f64::total_cmp);
    let n = values.len();
    if n % 2 == 1 {
        values[n / 2]
    } else {
        (values[n / 2 - 1] + values[n / 2]) / 2.0
    }
}

/// Frames to draw: `warm_up` untimed, then `frames` timed.
#[derive(Debug, Clone, Copy)]
pub struct Frames {
    pub warm_up: usize,
    pub frames: usize,
}

/// Measures the GPU tier `tier` on `scene` (at its size) into an RGBA8 target.
pub fn gpu_tier(
    gpu: &Gpu,
    scene: &Scene,
    tier: GpuTier,
    frames: Frames,
    timer: Option<&FrameTimer>,
) -> Result<Measured, RenderError> {
    let checked = check_scene(gpu, scene)?;
    let format = ColorFormat::Rgba8Unorm;
    let shaders = Shaders::compile_tier(checked.config(), tier)?;
    let compile_ms = ms(shaders.compile_time);
    let renderer = Renderer::from_shaders(gpu, shaders, format)?;
    let buffers = SceneBuffers::new(gpu, &renderer, &checked)?;
    let target = Target::multisampled(gpu, scene.width, scene.height, format, tier.samples)?;
    // The first frame also compiles the driver's shaders: it is neither timed nor warm.
    let image = renderer.draw(gpu, &buffers, &target)?.image;
    for _ in 0..frames.warm_up {
        renderer.time_frame(gpu, &buffers, &target, None)?;
    }
    let mut times = Vec::with_capacity(frames.frames);
    let mut walls = Vec::with_capacity(frames.frames);
    for _ in 0..frames.frames.max(1) {
        let t = renderer.time_frame(gpu, &buffers, &target, timer)?;
        walls.push(ms(t.wall));
        times.push(ms(t.gpu.unwrap_or(t.wall)));
    }
    let wall = median(walls);
    let read = renderer.draw(gpu, &buffers, &target)?;
    Ok(Measured {
        image: image.as_rgba8().map(<[u8]>::to_vec).unwrap_or_default(),
        frame_ms: median(times),
        frames: frames.frames.max(1),
        pipeline_ms: ms(renderer.pipeline_time()),
        compile_ms,
        readback_ms: (ms(read.time) - wall).max(0.0),
    })
}

/// Renders the f64 reference of `scene` with `supersample` × `supersample` samples a pixel,
/// shaded per fragment; returns the image and the time it took.
pub fn reference(scene: &Scene, supersample: u32) -> (ReferenceImage, Duration) {
    let start = Instant::now();
    let image = render(
        scene,
        &ReferenceOptions {
            supersample,
            shading: Shading::Fragment,
        },
        &|_| {},
    );
    (image, start.elapsed())
}

/// The reference tier as a measured row: the supersampled reference and its render time.
pub fn reference_tier(image: &ReferenceImage, time: Duration) -> Measured {
    Measured {
        image: image.to_rgba8(),
        frame_ms: ms(time),
        frames: 1,
        pipeline_ms: 0.0,
        compile_ms: 0.0,
        readback_ms: 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_median_of_an_even_count_is_the_mean_of_the_middle_two() {
        assert_eq!(median(vec![]), 0.0);
        assert_eq!(median(vec![3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(vec![4.0, 1.0, 3.0, 2.0]), 2.5);
    }
}
