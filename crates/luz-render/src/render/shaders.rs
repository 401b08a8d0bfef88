//! The shaders of a scene: the vertex and fragment entry points of its tier (`phong.vert` and
//! `phong.frag` per pixel, `gouraud.vert` and `gouraud.frag` per vertex) in the permutation of
//! its light configuration, compiled by the shader crate (naga), possibly on another thread.

use std::time::{Duration, Instant};

use luz_model::{GpuTier, Shading};
use luz_shader::{Compiled, LightConfig, ShaderSet};

use crate::error::RenderError;

/// The fragment shader of the lighting model (the `fragment` and `msaa4` tiers).
pub const FRAGMENT_SHADER: &str = "phong.frag";
/// Its vertex shader.
pub const VERTEX_SHADER: &str = "phong.vert";

/// The uber-shader: every kind at a maximum count, the counts and the fog switch in its
/// uniform block.
pub const UBER_SHADER: &str = "uber.frag";

/// The override-specialized shader: every kind's array at the uber-shader's maxima, the counts
/// and the fog switch specialization constants that the pipeline fixes when it is created.
pub const OVERRIDE_SHADER: &str = "override.frag";

/// The maxima the uber-shader is compiled at: 256 point lights (the largest step of the
/// scaling study), 16 directional and 16 spot lights, fog declared.
pub const UBER_MAX: LightConfig = LightConfig::none()
    .with(luz_model::LightKind::Point, 256)
    .with(luz_model::LightKind::Directional, 16)
    .with(luz_model::LightKind::Spot, 16)
    .with_fog(true);

/// Which fragment shader lights the scene.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Specialization {
    /// The permutation of the scene's own light counts and fog: no code for what it lacks.
    Specialized,
    /// The uber-shader ([`UBER_SHADER`]) compiled at [`UBER_MAX`], for every scene within it.
    Uber,
    /// The override-specialized shader ([`OVERRIDE_SHADER`]) compiled once at [`UBER_MAX`];
    /// each pipeline fixes a configuration's counts and fog switch as constants.
    Override,
}

impl Specialization {
    /// `specialized` or `uber`.
    pub fn name(self) -> &'static str {
        match self {
            Specialization::Specialized => "specialized",
            Specialization::Uber => "uber",
            Specialization::Override => "override",
        }
    }
}

/// The tier of [`Shaders::compile`]: per-pixel Phong, one sample a pixel.
pub const FRAGMENT_TIER: GpuTier = GpuTier {
    shading: Shading::Fragment,
    samples: 1,
    approximation: None,
};

/// The vertex and fragment shaders of one light configuration and tier, compiled by the shader
/// crate.
#[derive(Debug)]
pub struct Shaders {
    /// The light configuration the shaders were compiled for; for the override-specialized
    /// shader, the one its pipeline fixes by constants.
    pub config: LightConfig,
    /// The tier: which entry points, and the samples a pixel the pipeline draws with.
    pub tier: GpuTier,
    /// The scene's own permutation, or the uber-shader.
    pub specialization: Specialization,
    /// The vertex entry point (`phong.vert`, `gouraud.vert`) with the configuration's defines.
    pub vertex: Compiled,
    /// The fragment entry point (`phong.frag`, `gouraud.frag`) with the configuration's defines.
    pub fragment: Compiled,
    /// The time compiling took.
    pub compile_time: Duration,
}

/// Shaders being compiled on another thread ([`Shaders::spawn`]).
#[derive(Debug)]
pub struct PendingShaders(std::thread::JoinHandle<Result<Shaders, RenderError>>);

impl PendingShaders {
    /// Waits for the shaders.
    pub fn wait(self) -> Result<Shaders, RenderError> {
        self.0
            .join()
            .unwrap_or(Err(RenderError::CompileThreadPanicked))
    }
}

impl Shaders {
    /// Compiles `phong.vert` and the `phong.frag` permutation of `config` from the built-in
    /// shaders: the `fragment` tier.
    pub fn compile(config: LightConfig) -> Result<Shaders, RenderError> {
        Shaders::compile_tier(config, FRAGMENT_TIER)
    }

    /// Compiles the entry points of `tier` in the permutation of `config` from the built-in
    /// shaders.
    pub fn compile_tier(config: LightConfig, tier: GpuTier) -> Result<Shaders, RenderError> {
        let start = Instant::now();
        let set = ShaderSet::builtin();
        let (vertex, fragment) = tier.entry_points().map_err(RenderError::Approximation)?;
        // The half shader reaches naga through glslangValidator (luz-shader's glslang_front):
        // without it, a missing prerequisite (exit 2), not a broken shader.
        if tier.approximation == Some(luz_model::Approximation::Half) {
            luz_shader::tool::khronos::glslang()
                .map_err(|e| RenderError::Approximation(format!("the half approximation: {e}")))?;
        }
        let vertex = compile_builtin(&set, vertex, config)?;
        let fragment = compile_builtin(&set, fragment, config)?;
        Ok(Shaders {
            config,
            tier,
            specialization: Specialization::Specialized,
            vertex,
            fragment,
            compile_time: start.elapsed(),
        })
    }

    /// Compiles `phong.vert` and the uber-shader at [`UBER_MAX`] for per-pixel shading with
    /// `samples` a pixel: one pipeline for every scene within the maxima.
    pub fn compile_uber(samples: u32) -> Result<Shaders, RenderError> {
        Shaders::compile_at_maxima(UBER_SHADER, Specialization::Uber, UBER_MAX, samples)
    }

    /// Compiles `phong.vert` and the override-specialized shader at [`UBER_MAX`] for
    /// per-pixel shading with `samples` a pixel, to be specialized to `config` (within the
    /// maxima) when its pipeline is created.
    pub fn compile_override(config: LightConfig, samples: u32) -> Result<Shaders, RenderError> {
        Shaders::compile_at_maxima(OVERRIDE_SHADER, Specialization::Override, config, samples)
    }

    fn compile_at_maxima(
        fragment: &str,
        specialization: Specialization,
        config: LightConfig,
        samples: u32,
    ) -> Result<Shaders, RenderError> {
        let start = Instant::now();
        let set = ShaderSet::builtin();
        let vertex = compile_builtin(&set, VERTEX_SHADER, UBER_MAX)?;
        let fragment = compile_builtin(&set, fragment, UBER_MAX)?;
        Ok(Shaders {
            config,
            tier: GpuTier {
                shading: Shading::Fragment,
                samples,
                approximation: None,
            },
            specialization,
            vertex,
            fragment,
            compile_time: start.elapsed(),
        })
    }

    /// Compiles on another thread, so that naga's work overlaps the device's start-up
    /// ([`crate::Gpu::new`]): the command line starts it as soon as the scene is read.
    pub fn spawn(config: LightConfig, tier: GpuTier) -> PendingShaders {
        PendingShaders(std::thread::spawn(move || {
            Shaders::compile_tier(config, tier)
        }))
    }

    /// The size of a uniform block as the reflection gives it.
    pub(crate) fn block_size(
        compiled: &Compiled,
        group: u32,
        binding: u32,
    ) -> Result<u64, RenderError> {
        Shaders::declared_size(compiled, group, binding).ok_or_else(|| RenderError::MissingBlock {
            shader: compiled.permutation.label(),
            group,
            binding,
        })
    }

    /// The size of a uniform block, if the shader declares it.
    pub(crate) fn declared_size(compiled: &Compiled, group: u32, binding: u32) -> Option<u64> {
        compiled
            .reflection
            .binding(group, binding)
            .map(|b| u64::from(b.size))
    }

    /// The stages that declare the `Lights` block: where the tier shades.
    pub(crate) fn lights_stage(&self) -> wgpu::ShaderStages {
        match self.tier.shading {
            Shading::Vertex => wgpu::ShaderStages::VERTEX,
            Shading::Fragment => wgpu::ShaderStages::FRAGMENT,
        }
    }

    /// The shader that declares the `Lights` block.
    pub(crate) fn lighting(&self) -> &Compiled {
        match self.tier.shading {
            Shading::Vertex => &self.vertex,
            Shading::Fragment => &self.fragment,
        }
    }
}

/// The permutation of `shader` (a built-in entry point) that `config` selects, or the shader
/// crate's report as a [`RenderError::Shader`].
pub(crate) fn compile_builtin(
    set: &ShaderSet,
    shader: &str,
    config: LightConfig,
) -> Result<luz_shader::Compiled, RenderError> {
    luz_shader::compile_for(set, shader, config).map_err(|report| RenderError::Shader {
        permutation: format!("{shader} [{}]", config.name()),
        report: Box::new(report),
    })
}
