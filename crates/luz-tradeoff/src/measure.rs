//! The tiers timed: a GPU tier through the normal render path (the permutation the scene
//! needs, its pipeline, its buffers, a target), drawn and read back once for its image, then
//! warmed up and timed frame by frame; the reference tier timed as one CPU render.

use std::time::{Duration, Instant};

use luz_reference::{ReferenceImage, ReferenceOptions, Shading, render};
use luz_render::{
    ColorFormat, FrameTimer, Gpu, GpuTier, RenderError, SceneDraw, Shaders, Target, check_scene,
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
    /// The first frame after the pipeline was made, drawn and read back, ms (its first use:
    /// neither warm nor timed with the others); the whole render for the reference.
    pub first_frame_ms: f64,
}

impl Measured {
    /// The time to a first frame: the shader crate's compile, the pipeline's creation and the
    /// first frame, summed, ms.
    pub fn to_first_frame_ms(&self) -> f64 {
        self.compile_ms + self.pipeline_ms + self.first_frame_ms
    }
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

/// Frames to draw: `warm_up` untimed, then up to `frames` timed, stopping early (after at
/// least [`MIN_FRAMES`]) once the timed frames took `budget`: a slow configuration (256 lights
/// on a CPU rasterizer) is timed over fewer frames rather than for minutes.
#[derive(Debug, Clone, Copy)]
pub struct Frames {
    pub warm_up: usize,
    pub frames: usize,
    pub budget: Duration,
}

/// The fewest frames timed, whatever the budget.
pub const MIN_FRAMES: usize = 3;

/// Which shaders draw a GPU tier.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShaderChoice {
    /// The scene's own permutation of the tier's entry points.
    Specialized,
    /// The uber-shader (per-pixel tiers only).
    Uber,
    /// The override-specialized shader: one module at the uber-shader's maxima, the scene's
    /// counts and fog switch fixed as pipeline constants (per-pixel tiers only).
    Override,
}

impl ShaderChoice {
    /// `specialized`, `uber` or `override`.
    pub fn name(self) -> &'static str {
        match self {
            ShaderChoice::Specialized => "specialized",
            ShaderChoice::Uber => "uber",
            ShaderChoice::Override => "override",
        }
    }
}

/// A GPU configuration ready to draw: its pipeline, buffers and target, and its first frame
/// (which also compiles the driver's shaders: it is neither timed nor warm).
pub struct Prepared {
    draw: SceneDraw,
    target: Target,
    compile_ms: f64,
    image: Vec<u8>,
    first_frame: Duration,
    warm: Duration,
}

/// Compiles, creates and uploads `choice`'s shaders for `tier` on `scene` (at its size), RGBA8,
/// and draws the first frame.
pub fn prepare(
    gpu: &Gpu,
    scene: &Scene,
    (tier, choice): (GpuTier, ShaderChoice),
) -> Result<Prepared, RenderError> {
    let checked = check_scene(gpu, scene)?;
    let format = ColorFormat::Rgba8Unorm;
    let shaders = match choice {
        ShaderChoice::Specialized => Shaders::compile_tier(checked.config(), tier)?,
        ShaderChoice::Uber => Shaders::compile_uber(tier.samples)?,
        ShaderChoice::Override => Shaders::compile_override(checked.config(), tier.samples)?,
    };
    // Under culling per object, the other permutations are compiled by SceneDraw::new.
    let draw = SceneDraw::new(gpu, &checked, shaders, format)?;
    let compile_ms = ms(draw.compile_time());
    let target = Target::multisampled(gpu, scene.width, scene.height, format, tier.samples)?;
    let first = draw.draw(gpu, &target)?;
    Ok(Prepared {
        image: first
            .image
            .as_rgba8()
            .map(<[u8]>::to_vec)
            .unwrap_or_default(),
        first_frame: first.time,
        warm: first.time,
        draw,
        target,
        compile_ms,
    })
}

impl Prepared {
    fn frame(&self, gpu: &Gpu, timer: Option<&FrameTimer>) -> Result<(f64, f64), RenderError> {
        let t = self.draw.time_frame(gpu, &self.target, timer)?;
        Ok((ms(t.gpu.unwrap_or(t.wall)), ms(t.wall)))
    }
}

/// Times `configs` frame by frame, interleaved (one frame of each in turn), so that they share
/// whatever else loads the machine: the warm-up first (the frames asked for, at most a second
/// each), then up to `frames.frames` rounds, stopping after [`MIN_FRAMES`] once the rounds
/// took `frames.budget`. Returns each configuration's measurement.
pub fn interleaved(
    gpu: &Gpu,
    configs: &mut [Prepared],
    frames: Frames,
    timer: Option<&FrameTimer>,
) -> Result<Vec<Measured>, RenderError> {
    for c in configs.iter_mut() {
        for _ in 0..frames.warm_up {
            if c.warm > Duration::from_secs(1) {
                break;
            }
            c.warm += Duration::from_secs_f64(c.frame(gpu, None)?.1 / 1e3);
        }
    }
    let mut times = vec![Vec::new(); configs.len()];
    let mut walls = vec![Vec::new(); configs.len()];
    let mut spent = 0.0;
    let mut rounds = 0;
    while rounds < frames.frames.max(1)
        && (rounds < MIN_FRAMES.min(frames.frames) || spent < frames.budget.as_secs_f64() * 1e3)
    {
        for (i, c) in configs.iter().enumerate() {
            let (t, wall) = c.frame(gpu, timer)?;
            spent += wall;
            times[i].push(t);
            walls[i].push(wall);
        }
        rounds += 1;
    }
    let mut out = Vec::with_capacity(configs.len());
    for ((c, t), w) in configs.iter().zip(times).zip(walls) {
        let wall = median(w);
        let read = c.draw.draw(gpu, &c.target)?;
        out.push(Measured {
            image: c.image.clone(),
            frame_ms: median(t),
            frames: rounds,
            pipeline_ms: ms(c.draw.pipeline_time()),
            compile_ms: c.compile_ms,
            readback_ms: (ms(read.time) - wall).max(0.0),
            first_frame_ms: ms(c.first_frame),
        });
    }
    Ok(out)
}

/// Measures the GPU tier `tier` on `scene` (at its size) into an RGBA8 target, drawn by the
/// specialized shaders or the uber-shader.
pub fn gpu_tier(
    gpu: &Gpu,
    scene: &Scene,
    config: (GpuTier, ShaderChoice),
    frames: Frames,
    timer: Option<&FrameTimer>,
) -> Result<Measured, RenderError> {
    let mut prepared = [prepare(gpu, scene, config)?];
    let mut m = interleaved(gpu, &mut prepared, frames, timer)?;
    Ok(m.remove(0))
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
        first_frame_ms: ms(time),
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
