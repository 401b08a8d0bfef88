//! A scene checked against the device that draws it: [`check_scene`] and the [`CheckedScene`]
//! the renderer, the buffers and the target take.

use luz_model::{KINDS, KindInfo, LightConfig};
use luz_scene::{Scene, SceneError, SceneErrorKind};

use crate::error::RenderError;
use crate::gpu::Gpu;
use crate::uniforms;

/// A scene that [`check_scene`] accepted for a device. The renderer, the buffers and the
/// target take only this, so a scene that has not been checked cannot reach the device, and a
/// render checks its scene once.
///
/// ```compile_fail
/// # fn f(gpu: &luz_render::Gpu, scene: &luz_scene::Scene) {
/// // An unchecked scene does not reach the device:
/// let target = luz_render::Target::new(gpu, scene, luz_render::ColorFormat::Rgba8Unorm);
/// # }
/// ```
///
/// ```no_run
/// # fn f(gpu: &luz_render::Gpu, scene: &luz_scene::Scene) -> Result<(), luz_render::RenderError> {
/// let checked = luz_render::check_scene(gpu, scene)?;
/// let target = luz_render::Target::new(gpu, &checked, luz_render::ColorFormat::Rgba8Unorm)?;
/// # Ok(()) }
/// ```
#[derive(Debug, Clone, Copy)]
pub struct CheckedScene<'a> {
    scene: &'a Scene,
    config: LightConfig,
}

impl<'a> CheckedScene<'a> {
    /// The scene.
    pub fn scene(&self) -> &'a Scene {
        self.scene
    }

    /// The shader permutation it needs.
    pub fn config(&self) -> LightConfig {
        self.config
    }
}

impl std::ops::Deref for CheckedScene<'_> {
    type Target = Scene;
    fn deref(&self) -> &Scene {
        self.scene
    }
}

/// Checks that the device can hold `scene`: [`Scene::check_limits`] with the device's
/// [`Gpu::scene_limits`], and then that all its lights fit in one uniform block together.
/// The error names the field and its line.
pub fn check_scene<'a>(gpu: &Gpu, scene: &'a Scene) -> Result<CheckedScene<'a>, RenderError> {
    scene.check_limits(&gpu.scene_limits())?;
    let config = scene.light_config();
    let size = uniforms::lights_size(config) as u64;
    let max = gpu.device.limits().max_uniform_buffer_binding_size;
    if size > max {
        return Err(lights_too_large(scene, config, size, max).into());
    }
    Ok(CheckedScene { scene, config })
}

/// The error for lights that do not fit in one uniform block together.
fn lights_too_large(scene: &Scene, config: LightConfig, size: u64, max: u64) -> SceneError {
    let list = |f: &dyn Fn(&KindInfo) -> String, sep: &str| {
        KINDS.iter().map(f).collect::<Vec<_>>().join(sep)
    };
    let counts = list(&|k| format!("{} {}", config.count(k.kind), k.plural), ", ");
    let sizes = list(
        &|k| format!("{} bytes per {}", k.gpu_size, k.scene_key),
        ", ",
    );
    SceneError::at(
        SceneErrorKind::Limit,
        &scene.path,
        &scene.source,
        scene.spans.lights.first().cloned().unwrap_or(0..0),
        list(&|k| k.scene_key.to_string(), ", "),
        format!(
            "{} entries",
            list(&|k| config.count(k.kind).to_string(), " + ")
        ),
        format!(
            "{counts} take {size} bytes of uniform data ({sizes}, and {} for ambient and \
             fog), but the device's uniform blocks hold at most {max} bytes",
            uniforms::LIGHTS_FIXED_BYTES,
        ),
    )
}
