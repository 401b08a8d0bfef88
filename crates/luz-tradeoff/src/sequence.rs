//! The scene-sequence study: one scene drawn under a sequence of light configurations, one
//! after another, and what each way of modelling only what a configuration needs pays for it
//! (per-pixel tier, one sample a pixel, the scene's own size):
//! - `specialized`: a permutation per configuration, luz's compile and a pipeline each (kept
//!   in a cache, so that a configuration seen again would cost nothing more);
//! - `override`: the override-specialized shader compiled once, a pipeline per configuration;
//! - `uber`: the uber-shader compiled once, one pipeline.
//!
//! Each configuration's first frame is drawn and read back cold (after its pipeline was made),
//! then [`WARM_FRAMES`] more are timed. The total for F frames a configuration is the setup
//! (compiles and pipelines), the first frames, and F − 1 times the warm frames: linear in F, so
//! two strategies cross at most once ([`crossovers`]). Every time is wall time, submit to done,
//! as a user waits for it; the buffers' upload is the same for every strategy and left out.

use std::collections::HashMap;
use std::time::{Duration, Instant};

use luz_render::{
    ColorFormat, Gpu, Modules, RenderError, Renderer, SceneBuffers, Shaders, Target, UBER_MAX,
    check_scene,
};
use luz_scene::{LightConfig, LightKind, Scene};
use serde::Serialize;

use crate::measure::{ShaderChoice, median};

/// The largest count of each kind in the sequence: every combination of 0 to this many.
pub const SEQUENCE_MAX_COUNT: u32 = 3;

/// The frames a configuration in the totals and the chart.
pub const FRAMES_PER_CONFIGURATION: [u32; 4] = [1, 10, 100, 1000];

/// The warm frames timed after each configuration's first (their median is its frame time):
/// one, as the 64 configurations' sum is what the totals use.
pub const WARM_FRAMES: usize = 1;

/// The strategies, in the order of their setup cost on a first frame (most first).
pub const STRATEGIES: [ShaderChoice; 3] = [
    ShaderChoice::Specialized,
    ShaderChoice::Override,
    ShaderChoice::Uber,
];

/// The sequence: every combination of 0 to [`SEQUENCE_MAX_COUNT`] lights of each kind (64 for
/// three kinds), the fog on when the counts add up to an odd number (half of them).
pub fn configurations() -> Vec<LightConfig> {
    let base = SEQUENCE_MAX_COUNT + 1;
    let n = base.pow(LightKind::COUNT as u32);
    (0..n)
        .map(|i| {
            let (config, sum) = LightKind::ALL.iter().enumerate().fold(
                (LightConfig::none(), 0),
                |(c, sum), (k, &kind)| {
                    let count = (i / base.pow(k as u32)) % base;
                    (c.with(kind, count), sum + count)
                },
            );
            config.with_fog(sum % 2 == 1)
        })
        .collect()
}

/// Where lights come from when the scene has fewer of a kind than a configuration needs: three
/// of each kind above and around the origin, and a thin fog.
const POOL: &str = "\
[[point_light]]\nposition = [2, 3, 2]\nintensity = [0.4, 0.4, 0.4]\nattenuation = [1, 0.1, 0.02]\n\
[[point_light]]\nposition = [-2, 3, 1]\nintensity = [0.3, 0.3, 0.4]\nattenuation = [1, 0.1, 0.02]\n\
[[point_light]]\nposition = [0, 2, -3]\nintensity = [0.4, 0.3, 0.3]\nattenuation = [1, 0.1, 0.02]\n\
[[directional_light]]\ndirection = [-1, -1, -1]\nintensity = [0.3, 0.3, 0.3]\n\
[[directional_light]]\ndirection = [1, -1, 0]\nintensity = [0.2, 0.2, 0.25]\n\
[[directional_light]]\ndirection = [0, -1, 1]\nintensity = [0.25, 0.2, 0.2]\n\
[[spot_light]]\nposition = [0, 5, 0]\ndirection = [0, -1, 0]\nintensity = [0.5, 0.5, 0.5]\nhalf_angle = 30\n\
[[spot_light]]\nposition = [3, 4, 3]\ndirection = [-1, -1, -1]\nintensity = [0.4, 0.4, 0.4]\nhalf_angle = 25\n\
[[spot_light]]\nposition = [-3, 4, 3]\ndirection = [1, -1, -1]\nintensity = [0.4, 0.4, 0.4]\nhalf_angle = 20\n\
[fog]\ncolor = [0.5, 0.5, 0.5]\ndensity = 0.02\n\
[[mesh]]\nshape = \"cube\"\n[mesh.material]\nkd = [1, 1, 1]\n";

/// The pool of lights ([`POOL`]) as a scene.
pub fn pool() -> Scene {
    luz_scene::parse_scene(POOL, std::path::Path::new("sequence-pool.toml"))
        .expect("the sequence's pool of lights is a valid scene")
}

/// `base` lit as `config` says: of each kind, the scene's own lights first, then the pool's;
/// the scene's fog, else the pool's, when `config` has fog.
pub fn scene_with(base: &Scene, config: LightConfig, pool: &Scene) -> Scene {
    let mut scene = base.clone();
    scene.lights = LightKind::ALL
        .iter()
        .flat_map(|&kind| {
            let lights: Vec<_> = (base.lights.iter().chain(&pool.lights))
                .filter(|l| l.kind() == kind)
                .cloned()
                .collect();
            lights.into_iter().take(config.count(kind) as usize)
        })
        .collect();
    scene.fog = if config.fog {
        base.fog.or(pool.fog)
    } else {
        None
    };
    scene
}

/// One strategy's sequence on one scene.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SequenceRow {
    pub scene: String,
    /// Whether the run drew these configurations before (the first scene's sequence is drawn
    /// twice, the later scenes' once): the driver then finds its compiled shaders. `false`:
    /// the first time, when the driver compiles each shader at its first draw, unless its disk
    /// cache holds it from an earlier run (an empty `MESA_SHADER_CACHE_DIR` makes it cold).
    pub repeat: bool,
    /// `specialized`, `override` or `uber`.
    pub shader: &'static str,
    pub width: u32,
    pub height: u32,
    /// Configurations in the sequence.
    pub configurations: usize,
    /// luz's compiles, ms: one a configuration, or one in all.
    pub compile_ms: f64,
    /// Shader modules and pipelines made, ms.
    pub pipeline_ms: f64,
    /// Pipelines made (distinct configurations, or one).
    pub pipelines: usize,
    /// Each configuration's first frame, drawn and read back, ms, summed.
    pub first_frames_ms: f64,
    /// Each configuration's warm frame time (the median of [`WARM_FRAMES`]), ms, summed.
    pub warm_frames_ms: f64,
    /// The whole sequence for each count of [`FRAMES_PER_CONFIGURATION`], ms.
    pub totals: Vec<Total>,
}

/// The sequence's total time at `frames` frames a configuration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Total {
    pub frames: u32,
    pub ms: f64,
}

/// The columns of a sequence table ([`SequenceRow::cells`]).
pub fn header() -> Vec<String> {
    let mut header: Vec<String> = [
        "scene",
        "drawn",
        "shader",
        "configurations",
        "pipelines",
        "compile ms",
        "pipeline ms",
        "first frames ms",
        "warm frames ms",
    ]
    .map(String::from)
    .to_vec();
    header.extend(FRAMES_PER_CONFIGURATION.map(|f| format!("total at {f}, s")));
    header
}

impl SequenceRow {
    /// The row's cells under [`header`], as text.
    pub fn cells(&self) -> Vec<String> {
        let mut cells = vec![
            self.scene.clone(),
            if self.repeat { "again" } else { "first time" }.into(),
            self.shader.into(),
            self.configurations.to_string(),
            self.pipelines.to_string(),
            format!("{:.1}", self.compile_ms),
            format!("{:.1}", self.pipeline_ms),
            format!("{:.1}", self.first_frames_ms),
            format!("{:.1}", self.warm_frames_ms),
        ];
        cells.extend(self.totals.iter().map(|t| format!("{:.2}", t.ms / 1e3)));
        cells
    }

    /// What the sequence costs before its frames: luz's compiles and the pipelines.
    pub fn setup_ms(&self) -> f64 {
        self.compile_ms + self.pipeline_ms
    }

    /// The sequence at `frames` frames a configuration (at least 1), ms.
    pub fn total_ms(&self, frames: f64) -> f64 {
        self.setup_ms() + self.first_frames_ms + (frames - 1.0).max(0.0) * self.warm_frames_ms
    }
}

/// How two strategies compare on a scene's sequence: where one overtakes the other, or that
/// one is faster at every frame count.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Crossover {
    pub scene: String,
    /// The sequence's [`SequenceRow::repeat`].
    pub repeat: bool,
    /// The strategy that is faster from `frames` on (at every count, without `frames`).
    pub faster: &'static str,
    /// The other (faster below `frames`).
    pub slower: &'static str,
    /// Frames a configuration at which the two totals are equal, if they are at one or more.
    pub frames: Option<f64>,
}

impl Crossover {
    /// `practica2: override overtakes uber from 3 frames a configuration`.
    pub fn sentence(&self) -> String {
        let scene = if self.repeat {
            self.scene.clone()
        } else {
            format!("{} (first time)", self.scene)
        };
        match self.frames {
            Some(f) => format!(
                "{scene}: {} overtakes {} from {} frames a configuration",
                self.faster,
                self.slower,
                f.ceil()
            ),
            None => format!(
                "{scene}: {} is faster than {} at every frame count",
                self.faster, self.slower
            ),
        }
    }
}

/// Every pair of strategies on the same scene and pass: the frame count a configuration at
/// which their totals cross (one or more), or the one that is faster throughout.
pub fn crossovers(rows: &[SequenceRow]) -> Vec<Crossover> {
    let mut out = Vec::new();
    for (i, a) in rows.iter().enumerate() {
        let same = |b: &&SequenceRow| (&b.scene, b.repeat) == (&a.scene, a.repeat);
        for b in rows.iter().skip(i + 1).filter(same) {
            // total(F) = start + (F − 1) · slope; equal where F − 1 = Δstart / −Δslope.
            let start = |r: &SequenceRow| r.setup_ms() + r.first_frames_ms;
            let slope = b.warm_frames_ms - a.warm_frames_ms;
            let f = 1.0 + (start(a) - start(b)) / slope;
            let crossing = (f.is_finite() && f >= 1.0).then_some(f);
            // Past the crossing, the one with the cheaper frames; without one, the cheaper
            // at one frame (and so at every count).
            let a_faster = match crossing {
                Some(_) => slope > 0.0,
                None => a.total_ms(1.0) <= b.total_ms(1.0),
            };
            let (faster, slower) = if a_faster { (a, b) } else { (b, a) };
            out.push(Crossover {
                scene: a.scene.clone(),
                repeat: a.repeat,
                faster: faster.shader,
                slower: slower.shader,
                frames: crossing,
            });
        }
    }
    out
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

/// A strategy's pipelines, made as the sequence needs them.
struct Pipelines {
    choice: ShaderChoice,
    /// The override-specialized or uber-shader's modules, made once.
    shared: Option<Modules>,
    cache: HashMap<LightConfig, Renderer>,
    compile: Duration,
    pipeline: Duration,
}

impl Pipelines {
    fn new(gpu: &Gpu, choice: ShaderChoice) -> Result<Pipelines, RenderError> {
        let mut p = Pipelines {
            choice,
            shared: None,
            cache: HashMap::new(),
            compile: Duration::ZERO,
            pipeline: Duration::ZERO,
        };
        let shaders = match choice {
            ShaderChoice::Specialized => return Ok(p),
            ShaderChoice::Override => Shaders::compile_override(LightConfig::none(), 1)?,
            ShaderChoice::Uber => Shaders::compile_uber(1)?,
        };
        p.compile += shaders.compile_time;
        let modules = Modules::new(gpu, shaders)?;
        p.pipeline += modules.module_time();
        p.shared = Some(modules);
        Ok(p)
    }

    /// The pipeline that draws `config`: made now if the strategy needs a new one.
    fn get(&mut self, gpu: &Gpu, config: LightConfig) -> Result<&Renderer, RenderError> {
        let key = match self.choice {
            ShaderChoice::Uber => UBER_MAX,
            ShaderChoice::Specialized | ShaderChoice::Override => config,
        };
        if !self.cache.contains_key(&key) {
            let format = ColorFormat::Rgba8Unorm;
            let renderer = match &self.shared {
                Some(modules) => {
                    let start = Instant::now();
                    let r = Renderer::from_modules(gpu, modules, key, format)?;
                    self.pipeline += start.elapsed();
                    r
                }
                None => {
                    let shaders = Shaders::compile(config)?;
                    self.compile += shaders.compile_time;
                    let r = Renderer::from_shaders(gpu, shaders, format)?;
                    self.pipeline += r.pipeline_time();
                    r
                }
            };
            self.cache.insert(key, renderer);
        }
        Ok(&self.cache[&key])
    }
}

/// What one strategy's sequence measured on one scene, and the first frame of each
/// configuration (RGBA8).
pub struct Measured {
    pub row: SequenceRow,
    pub images: Vec<Vec<u8>>,
}

/// Draws `base` under every configuration of `configs` with `choice`'s pipelines.
pub fn measure(
    gpu: &Gpu,
    name: &str,
    base: &Scene,
    configs: &[LightConfig],
    (choice, repeat): (ShaderChoice, bool),
) -> Result<Measured, RenderError> {
    let pool = pool();
    let mut pipelines = Pipelines::new(gpu, choice)?;
    let target = Target::with_size(gpu, base.width, base.height, ColorFormat::Rgba8Unorm)?;
    let (mut first, mut warm) = (0.0, 0.0);
    let mut images = Vec::with_capacity(configs.len());
    for &config in configs {
        let scene = scene_with(base, config, &pool);
        let checked = check_scene(gpu, &scene)?;
        let renderer = pipelines.get(gpu, config)?;
        let buffers = SceneBuffers::new(gpu, renderer, &checked)?;
        let frame = renderer.draw(gpu, &buffers, &target)?;
        first += ms(frame.time);
        images.push(
            frame
                .image
                .as_rgba8()
                .map(<[u8]>::to_vec)
                .unwrap_or_default(),
        );
        let mut times = Vec::with_capacity(WARM_FRAMES);
        for _ in 0..WARM_FRAMES {
            times.push(ms(renderer.time_frame(gpu, &buffers, &target, None)?.wall));
        }
        warm += median(times);
    }
    let mut row = SequenceRow {
        scene: name.to_string(),
        repeat,
        shader: choice.name(),
        width: base.width,
        height: base.height,
        configurations: configs.len(),
        compile_ms: ms(pipelines.compile),
        pipeline_ms: ms(pipelines.pipeline),
        pipelines: pipelines.cache.len(),
        first_frames_ms: first,
        warm_frames_ms: warm,
        totals: Vec::new(),
    };
    row.totals = FRAMES_PER_CONFIGURATION
        .iter()
        .map(|&frames| Total {
            frames,
            ms: row.total_ms(f64::from(frames)),
        })
        .collect();
    Ok(Measured { row, images })
}

/// The study on each scene (at its own size): every strategy's sequence, and where they
/// cross; the first scene's twice, the first time and again ([`SequenceRow::repeat`]). A
/// strategy whose first frames differ from the specialized shader's by more than 1 LSB is an
/// error (they draw the same lighting).
pub fn study(
    gpu: &Gpu,
    scenes: &[(&str, &Scene)],
    configs: &[LightConfig],
    progress: &dyn Fn(&str),
) -> Result<(Vec<SequenceRow>, Vec<Crossover>), SequenceError> {
    let mut rows = Vec::new();
    let passes = scenes
        .first()
        .map(|&first| (first, false))
        .into_iter()
        .chain(scenes.iter().map(|&s| (s, true)));
    for ((name, scene), repeat) in passes {
        let mut exact: Option<Vec<Vec<u8>>> = None;
        for choice in STRATEGIES {
            progress(&format!("sequence: {name} {}", choice.name()));
            let m = measure(gpu, name, scene, configs, (choice, repeat))?;
            match &exact {
                None => exact = Some(m.images),
                Some(images) => check_images((name, scene), choice, configs, images, &m.images)?,
            }
            rows.push(m.row);
        }
    }
    let crossings = crossovers(&rows);
    Ok((rows, crossings))
}

/// Each configuration's first frame by `choice` against the specialized shader's.
fn check_images(
    (name, scene): (&str, &Scene),
    choice: ShaderChoice,
    configs: &[LightConfig],
    exact: &[Vec<u8>],
    images: &[Vec<u8>],
) -> Result<(), SequenceError> {
    for (i, (a, b)) in exact.iter().zip(images).enumerate() {
        let stats = luz_compare::compare_rgba8(b, a, None, scene.width, scene.height);
        if stats.max_difference > 1 {
            return Err(SequenceError::Differs {
                scene: name.to_string(),
                shader: choice.name(),
                config: configs[i].name(),
                lsb: stats.max_difference,
            });
        }
    }
    Ok(())
}

/// Why the study stopped.
#[derive(Debug)]
pub enum SequenceError {
    Render(RenderError),
    /// A strategy drew a configuration other than the specialized shader did.
    Differs {
        scene: String,
        shader: &'static str,
        config: String,
        lsb: u8,
    },
}

impl From<RenderError> for SequenceError {
    fn from(e: RenderError) -> SequenceError {
        SequenceError::Render(e)
    }
}

impl std::fmt::Display for SequenceError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SequenceError::Render(e) => e.fmt(f),
            SequenceError::Differs {
                scene,
                shader,
                config,
                lsb,
            } => write!(
                f,
                "the sequence on {scene}: the {shader} shader's image of {config} differs from \
                 the specialized shader's by {lsb} LSB (they light it the same way)"
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sequence_is_every_combination_of_counts_with_the_fog_in_half() {
        let configs = configurations();
        assert_eq!(configs.len(), 64);
        let distinct: std::collections::HashSet<_> = configs.iter().collect();
        assert_eq!(distinct.len(), 64);
        assert_eq!(configs.iter().filter(|c| c.fog).count(), 32);
        // The override-specialized and uber-shaders draw every one.
        assert!(configs.iter().all(|c| c.within(UBER_MAX)));
        assert!(configs.iter().all(|c| {
            c.within(
                LightConfig::none()
                    .with(LightKind::Point, 3)
                    .with(LightKind::Directional, 3)
                    .with(LightKind::Spot, 3),
            )
        }));
    }

    #[test]
    fn the_pool_lights_every_configuration() {
        let pool = pool();
        for kind in LightKind::ALL {
            let n = pool.lights.iter().filter(|l| l.kind() == kind).count();
            assert_eq!(n as u32, SEQUENCE_MAX_COUNT, "{kind:?}");
        }
        let base = crate::scaling::lights_scene(1);
        for config in configurations() {
            assert_eq!(scene_with(&base, config, &pool).light_config(), config);
        }
    }

    fn row(shader: &'static str, setup: f64, first: f64, warm: f64) -> SequenceRow {
        SequenceRow {
            scene: "s".into(),
            repeat: true,
            shader,
            width: 1,
            height: 1,
            configurations: 64,
            compile_ms: setup,
            pipeline_ms: 0.0,
            pipelines: 1,
            first_frames_ms: first,
            warm_frames_ms: warm,
            totals: Vec::new(),
        }
    }

    #[test]
    fn a_strategy_with_cheaper_frames_overtakes_one_with_a_cheaper_start() {
        // a: 1000 to start, 10 a frame; b: 100 to start, 20 a frame; equal at F − 1 = 90.
        let rows = [row("a", 990.0, 10.0, 10.0), row("b", 80.0, 20.0, 20.0)];
        let c = crossovers(&rows);
        assert_eq!(c.len(), 1);
        assert_eq!((c[0].faster, c[0].slower), ("a", "b"));
        let f = c[0].frames.unwrap();
        assert!((f - 91.0).abs() < 1e-9, "{c:?}");
        assert!((rows[0].total_ms(f) - rows[1].total_ms(f)).abs() < 1e-9);
        assert_eq!(
            c[0].sentence(),
            "s: a overtakes b from 91 frames a configuration"
        );
        // One cheaper in both ways is faster throughout, whichever comes first.
        for never in [
            [row("a", 10.0, 1.0, 1.0), row("b", 80.0, 20.0, 20.0)],
            [row("b", 80.0, 20.0, 20.0), row("a", 10.0, 1.0, 1.0)],
        ] {
            let c = crossovers(&never);
            assert_eq!((c[0].faster, c[0].slower, c[0].frames), ("a", "b", None));
            assert_eq!(
                c[0].sentence(),
                "s: a is faster than b at every frame count"
            );
        }
    }
}
