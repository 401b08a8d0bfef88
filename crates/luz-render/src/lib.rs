//! luz-render: scenes executed headless on wgpu with the luz shaders.
//!
//! Must never depend on luz-reference outside its tests: the reference is the independent
//! ground truth the GPU path is held against.

pub mod output;

pub use output::write_atomic;

use luz_scene::Scene;
use luz_shader::LightConfig;

/// The shader permutation a scene needs: exactly its light counts and its fog.
pub fn light_config(scene: &Scene) -> LightConfig {
    let counts = scene.light_counts();
    LightConfig {
        point: counts.point as u32,
        directional: counts.directional as u32,
        spot: counts.spot as u32,
        fog: counts.fog,
    }
}
