//! Culling per object, the other half of the `cull` approximation (the shader's `culled` test
//! is the per-fragment half): a mesh whose bounding sphere lies wholly beyond a light's reach
//! ([`luz_model::Reach`], from the light's attenuation and the mesh's material) gets no code
//! for that light. Each mesh is drawn with the permutation of the lights that can reach it, and
//! its own `Lights` block holding those: "model only what a scene requires", for each object.
//!
//! The bound is the per-fragment one: a light left out of a mesh contributes less than ε at
//! every point of the sphere, so at every fragment of the mesh, where the shader's own test
//! would have skipped it too.

use glam::DVec3;
use luz_model::{LightConfig, ViewLights};
use luz_scene::Scene;

/// The lights one mesh is drawn with.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshLights {
    /// The lights that can reach the mesh, in block order.
    pub lights: ViewLights,
    /// How many of the scene's lights were left out.
    pub culled: usize,
}

impl MeshLights {
    /// The permutation the mesh needs: its lights, and the scene's fog.
    pub fn config(&self, fog: bool) -> LightConfig {
        self.lights.config(fog)
    }
}

/// The bounding sphere of mesh `i` in view space (where the lights are): the centre of its
/// vertices' bounding box, and the largest distance from it to a vertex. The mesh's triangles,
/// hence every fragment drawn of it, lie inside.
pub fn bounding_sphere(scene: &Scene, i: usize) -> (DVec3, f64) {
    let model_view = scene.model_view_matrix(i);
    let points: Vec<DVec3> = scene.meshes[i]
        .shape
        .mesh()
        .positions
        .iter()
        .map(|p| model_view.transform_point3(*p))
        .collect();
    let (lo, hi) = points.iter().fold(
        (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    );
    let centre = (lo + hi) * 0.5;
    let radius = points
        .iter()
        .map(|p| p.distance(centre))
        .fold(0.0, f64::max);
    (centre, radius)
}

/// For each mesh of `scene`, the lights whose reach its bounding sphere meets.
pub fn lights_per_mesh(scene: &Scene) -> Vec<MeshLights> {
    let all = scene.lights_in_view_space();
    (0..scene.meshes.len())
        .map(|i| {
            let (centre, radius) = bounding_sphere(scene, i);
            let m = &scene.meshes[i].material;
            let kept = ViewLights::new(all.iter().copied().filter(|light| {
                let reach = light.reach(m.kd, m.ks);
                match light.position_and_attenuation() {
                    // The nearest point of the sphere is this far from the light (or inside).
                    Some((position, _)) => {
                        !reach.culls_beyond((position.distance(centre) - radius).max(0.0))
                    }
                    None => !reach.culls_beyond(f64::INFINITY),
                }
            }));
            MeshLights {
                culled: all.len() - kept.len(),
                lights: kept,
            }
        })
        .collect()
}
