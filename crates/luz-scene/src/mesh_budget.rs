//! How much geometry a scene may hold: every mesh is built in memory by both renderers (in
//! f64, then as f32 GPU buffers, or as the reference's view-space triangles), so a scene's
//! triangles and meshes are bounded, and a scene beyond either bound is refused when it is
//! read, at the field that sizes the mesh that crosses it (docs/scenes.md, "Mesh budget").

use crate::mesh::Shape;

/// The most triangles of all meshes of a scene together: 2²² = 4,194,304 (a 2048-segment,
/// 1025-ring sphere alone, or a plane of 1448 subdivisions).
///
/// The GPU path uploads each mesh as one vertex buffer (24 bytes a vertex: position and
/// normal in f32) and one index buffer (12 bytes a triangle); WebGPU's default
/// `max_buffer_size`, 256 MiB, which every device wgpu opens meets, holds 22,369,621
/// triangles' indices: a 4096 × 4096 sphere (33,546,240 triangles), which the ranges of
/// `segments` and `rings` allow, does not fit. The budget is 5 times below that, because the
/// reference holds every front-facing triangle in view space in f64 with its normals: at the
/// budget, measured (docs/performance.md, "At the mesh budget"), the reference's peak memory is 1.4 GB
/// (a plane seen from above, every triangle in view) and the GPU path's 0.4 GB, which a CI
/// runner with 7 GB holds.
pub const MAX_SCENE_TRIANGLES: u64 = 1 << 22;

/// The most meshes of a scene: 2¹⁴ = 16,384. Each mesh costs the GPU path its own three
/// buffers (vertices, indices, object uniforms), a bind group and a draw call, and the
/// triangle budget alone would let 2,097,152 two-triangle planes through. At this bound the
/// GPU path's memory is that of the triangle budget (docs/performance.md, "At the mesh
/// budget").
pub const MAX_MESHES: usize = 1 << 14;

impl Shape {
    /// The number of triangles of [`Shape::mesh`], without building it.
    pub fn triangle_count(&self) -> u64 {
        match *self {
            Shape::Cube => 12,
            Shape::Sphere { segments, rings } => {
                2 * u64::from(segments.max(3)) * (u64::from(rings.max(2)) - 1)
            }
            Shape::Plane { subdivisions } => 2 * u64::from(subdivisions.max(1)).pow(2),
        }
    }

    /// The number of vertices of [`Shape::mesh`], without building it.
    pub fn vertex_count(&self) -> u64 {
        match *self {
            Shape::Cube => 24,
            Shape::Sphere { segments, rings } => {
                u64::from(segments.max(3)) * (u64::from(rings.max(2)) - 1) + 2
            }
            Shape::Plane { subdivisions } => (u64::from(subdivisions.max(1)) + 1).pow(2),
        }
    }
}

/// Why a mesh of `shape` (mesh `index` of the scene) is over the budget, with `before`
/// triangles in the meshes before it, if it is.
pub fn over_budget(index: usize, shape: Shape, before: u64) -> Option<String> {
    let own = shape.triangle_count();
    let total = before + own;
    (total > MAX_SCENE_TRIANGLES).then(|| {
        let what = match shape {
            Shape::Cube => "a cube".to_string(),
            Shape::Sphere { segments, rings } => {
                format!("a sphere of {segments} segments × {rings} rings")
            }
            Shape::Plane { subdivisions } => format!("a plane of {subdivisions} × {subdivisions}"),
        };
        let after = if before == 0 {
            String::new()
        } else {
            format!(
                ", after {} in the meshes before it: {} in all",
                group(before),
                group(total)
            )
        };
        format!(
            "mesh[{index}] is {what}: {} triangles{after}, over the scene's budget of {} \
             triangles for all meshes together (docs/scenes.md, \"Mesh budget\")",
            group(own),
            group(MAX_SCENE_TRIANGLES),
        )
    })
}

/// Why the mesh `index` is one too many, if it is.
pub fn too_many(index: usize) -> Option<String> {
    (index >= MAX_MESHES).then(|| {
        format!(
            "a scene holds at most {} meshes; this is mesh number {} (docs/scenes.md, \"Mesh \
             budget\")",
            group(MAX_MESHES as u64),
            group(index as u64 + 1),
        )
    })
}

/// `4194304` as `4,194,304`.
fn group(n: u64) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_counts_are_those_of_the_meshes_built() {
        for shape in [
            Shape::Cube,
            Shape::Sphere {
                segments: 3,
                rings: 2,
            },
            Shape::Sphere {
                segments: 64,
                rings: 32,
            },
            Shape::Plane { subdivisions: 1 },
            Shape::Plane { subdivisions: 16 },
        ] {
            let mesh = shape.mesh();
            assert_eq!(
                shape.triangle_count(),
                mesh.triangle_count() as u64,
                "{shape:?}"
            );
            assert_eq!(
                shape.vertex_count(),
                mesh.positions.len() as u64,
                "{shape:?}"
            );
        }
    }

    #[test]
    fn every_mesh_within_the_budget_fits_webgpu_s_default_buffers() {
        // WebGPU's default max_buffer_size (wgpu::Limits::default(), the spec's default).
        const MAX_BUFFER_SIZE: u64 = 256 << 20;
        // The largest sphere and plane within the budget, alone in a scene.
        let sphere = Shape::Sphere {
            segments: 2048,
            rings: 1025,
        };
        assert_eq!(sphere.triangle_count(), MAX_SCENE_TRIANGLES);
        let plane = Shape::Plane { subdivisions: 1448 };
        assert!(plane.triangle_count() <= MAX_SCENE_TRIANGLES);
        for shape in [sphere, plane] {
            assert!(
                12 * shape.triangle_count() <= MAX_BUFFER_SIZE / 5,
                "{shape:?}"
            );
            assert!(
                24 * shape.vertex_count() <= MAX_BUFFER_SIZE / 5,
                "{shape:?}"
            );
        }
        // And the largest the format allows does not.
        let largest = Shape::Sphere {
            segments: 4096,
            rings: 4096,
        };
        assert!(12 * largest.triangle_count() > MAX_BUFFER_SIZE);
    }

    #[test]
    fn the_mesh_that_crosses_the_budget_is_named_with_the_count() {
        let sphere = Shape::Sphere {
            segments: 2048,
            rings: 1025,
        };
        assert_eq!(over_budget(0, sphere, 0), None);
        let why = over_budget(1, Shape::Plane { subdivisions: 1 }, MAX_SCENE_TRIANGLES).unwrap();
        assert_eq!(
            why,
            "mesh[1] is a plane of 1 × 1: 2 triangles, after 4,194,304 in the meshes before it: \
             4,194,306 in all, over the scene's budget of 4,194,304 triangles for all meshes \
             together (docs/scenes.md, \"Mesh budget\")"
        );
        assert_eq!(too_many(MAX_MESHES - 1), None);
        assert!(too_many(MAX_MESHES).unwrap().contains("mesh number 16,385"));
    }
}
