//! A frame's draws: what [`render_scene_with`](super::render_scene_with) and the measuring
//! commands draw. Usually one pipeline for the whole scene; under the `cull` approximation one
//! part per set of lights that reach a mesh ([`super::objects`]), each with the pipeline of its
//! own permutation (shared by the parts of equal counts) and its own `Lights` block, all in one
//! render pass.

use std::collections::HashMap;
use std::time::Duration;

use luz_model::{Approximation, LightConfig, ViewLights};

use super::buffers::SceneBuffers;
use super::checked::CheckedScene;
use super::format::ColorFormat;
use super::frame::{Frame, FrameTime, FrameTimer, Part, draw_parts, time_parts};
use super::objects::{MeshLights, lights_per_mesh};
use super::pipeline::Renderer;
use super::shaders::{Shaders, Specialization};
use super::target::Target;
use crate::error::RenderError;
use crate::gpu::Gpu;

/// The pipelines and buffers of one scene's frame.
#[derive(Debug)]
pub struct SceneDraw {
    renderers: Vec<Renderer>,
    /// Each part: the index of its renderer, and its buffers.
    parts: Vec<(usize, SceneBuffers)>,
    /// Under culling per object, the lights each mesh is drawn with.
    objects: Option<Vec<MeshLights>>,
}

impl SceneDraw {
    /// The draws of `scene` with `shaders`: their pipeline over every mesh; or, when they are
    /// the specialized shaders of the `cull` approximation, one part per mesh's lights (the
    /// pipelines of the other permutations compiled here; `shaders` serves the meshes that
    /// need its own).
    pub fn new(
        gpu: &Gpu,
        scene: &CheckedScene<'_>,
        shaders: Shaders,
        format: ColorFormat,
    ) -> Result<SceneDraw, RenderError> {
        if shaders.tier.approximation == Some(Approximation::Half) {
            check_half_range(scene)?;
        }
        let per_object = shaders.tier.approximation == Some(Approximation::Cull)
            && shaders.specialization == Specialization::Specialized;
        if !per_object {
            let renderer = Renderer::from_shaders(gpu, shaders, format)?;
            let buffers = SceneBuffers::new(gpu, &renderer, scene)?;
            return Ok(SceneDraw {
                renderers: vec![renderer],
                parts: vec![(0, buffers)],
                objects: None,
            });
        }
        let fog = scene.fog.is_some();
        let objects = lights_per_mesh(scene);
        // Meshes lit by the same lights share a part; parts of equal counts, a pipeline.
        let mut groups: Vec<(&ViewLights, Vec<usize>)> = Vec::new();
        for (i, m) in objects.iter().enumerate() {
            match groups.iter_mut().find(|(l, _)| **l == m.lights) {
                Some((_, meshes)) => meshes.push(i),
                None => groups.push((&m.lights, vec![i])),
            }
        }
        let tier = shaders.tier;
        let mut configs: Vec<LightConfig> = Vec::new();
        for (lights, _) in &groups {
            let c = lights.config(fog);
            if !configs.contains(&c) {
                configs.push(c);
            }
        }
        let mut given = Some(shaders);
        let mut renderers = Vec::with_capacity(configs.len());
        let mut index = HashMap::new();
        for c in configs {
            let shaders = match given.take_if(|s| s.config == c) {
                Some(s) => s,
                None => Shaders::compile_tier(c, tier)?,
            };
            index.insert(c, renderers.len());
            renderers.push(Renderer::from_shaders(gpu, shaders, format)?);
        }
        let parts = groups
            .iter()
            .map(|(lights, meshes)| {
                let r = index[&lights.config(fog)];
                SceneBuffers::for_meshes(gpu, &renderers[r], scene, lights, meshes).map(|b| (r, b))
            })
            .collect::<Result<_, _>>()?;
        Ok(SceneDraw {
            renderers,
            parts,
            objects: Some(objects),
        })
    }

    fn parts(&self) -> Vec<Part<'_>> {
        self.parts
            .iter()
            .map(|(r, b)| (&self.renderers[*r], b))
            .collect()
    }

    /// Draws one frame into `target` and reads it back.
    pub fn draw(&self, gpu: &Gpu, target: &Target) -> Result<Frame, RenderError> {
        draw_parts(gpu, &self.parts(), target)
    }

    /// As [`Renderer::time_frame`], for every part of the frame.
    pub fn time_frame(
        &self,
        gpu: &Gpu,
        target: &Target,
        timer: Option<&FrameTimer>,
    ) -> Result<FrameTime, RenderError> {
        time_parts(gpu, &self.parts(), target, timer)
    }

    /// The pipelines, one per permutation drawn.
    pub fn renderers(&self) -> &[Renderer] {
        &self.renderers
    }

    /// Under culling per object, the lights each mesh is drawn with.
    pub fn objects(&self) -> Option<&[MeshLights]> {
        self.objects.as_deref()
    }

    /// The time the shader crate took to compile every permutation.
    pub fn compile_time(&self) -> Duration {
        self.renderers.iter().map(Renderer::compile_time).sum()
    }

    /// The time wgpu took to create the pipelines.
    pub fn pipeline_time(&self) -> Duration {
        self.renderers.iter().map(Renderer::pipeline_time).sum()
    }

    /// The time the uploads took.
    pub fn upload_time(&self) -> Duration {
        self.parts.iter().map(|(_, b)| b.upload_time()).sum()
    }
}

/// The largest finite f16.
pub const F16_MAX: f64 = 65504.0;

/// Under `half`, every view-space position and every distance from a light to a surface point
/// is an f16: a scene whose lights and meshes (their bounding spheres) reach so far from the eye
/// that |light| + |surface point| passes [`F16_MAX`] would compute an infinity there. Refused
/// before anything is created, naming the farthest light or mesh.
fn check_half_range(scene: &CheckedScene<'_>) -> Result<(), RenderError> {
    let scene = scene.scene();
    let lights = scene.lights_in_view_space();
    // Each light as the scene names it: `point_light[k]`, k its place among its kind.
    let all: Vec<_> = lights.iter().collect();
    let name = |i: usize| {
        let kind = all[i].kind();
        let k = all[..i].iter().filter(|l| l.kind() == kind).count();
        format!("{}[{k}]", kind.info().scene_key)
    };
    let farthest_light = all
        .iter()
        .enumerate()
        .filter_map(|(i, l)| l.position_and_attenuation().map(|(p, _)| (i, p.length())))
        .fold(
            (None, 0.0),
            |best, (i, d)| if d > best.1 { (Some(i), d) } else { best },
        );
    let farthest_mesh = (0..scene.meshes.len())
        .map(|i| {
            let (centre, radius) = super::objects::bounding_sphere(scene, i);
            (i, centre.length() + radius)
        })
        .fold(
            (None, 0.0),
            |best, (i, d)| if d > best.1 { (Some(i), d) } else { best },
        );
    let reach = farthest_light.1 + farthest_mesh.1;
    if reach.is_finite() && reach < F16_MAX {
        return Ok(());
    }
    let what = match (farthest_light, farthest_mesh) {
        ((Some(l), dl), (_, dm)) if dl >= dm => format!("{} is {dl:.0} from the eye", name(l)),
        (_, (Some(m), dm)) => format!("mesh[{m}] reaches {dm:.0} from the eye"),
        _ => "the scene".to_string(),
    };
    Err(RenderError::Approximation(format!(
        "the half approximation computes the lighting in f16, whose largest finite value is {F16_MAX}: in this scene a light and a surface point can be up to {reach:.0} apart in view space ({what}), which f16 cannot hold; render it without `half`, or nearer the eye"
    )))
}
