//! The uniform blocks of the shaders as Rust structs whose std140 (= WGSL) layout is derived by
//! encase, and their bytes for a scene.
//!
//! Nothing is padded by hand: each struct lists the GLSL block's fields without its `_pad`
//! members, and encase places them (a `vec3` and a following `float` share a 16-byte row,
//! structs round up to 16 bytes). The `Lights` block has arrays whose lengths are the scene's
//! light counts, so its bytes are built by concatenating, in block order, [`LightsHeader`],
//! each light's bytes from luz-model's table of kinds, then [`FogUniform`] when the scene has
//! fog. The tests hold every field against the reflected layout of the compiled shaders, byte
//! for byte.
//!
//! The scene's values are f64; they are rounded to the nearest f32 here (and in the table),
//! once.

use encase::ShaderType;
use glam::DVec3;
use luz_model::gpu::{Mat4f, Vec3f, mat3_in_mat4, mat4, uniform_bytes, uniform_size, v3};
use luz_model::{KINDS, LightConfig, ViewLights};
use luz_scene::{Fog, Material, Scene};

/// `uniform Camera` (set 0, binding 0; vertex stage).
#[derive(Clone, Copy, Debug, PartialEq, ShaderType)]
pub struct CameraUniform {
    /// View space to clip space.
    pub projection: Mat4f,
}

/// `struct Material` inside `uniform Object`.
#[derive(Clone, Copy, Debug, PartialEq, ShaderType)]
pub struct MaterialUniform {
    /// Ka.
    pub ka: Vec3f,
    /// n.
    pub shininess: f32,
    /// Kd.
    pub kd: Vec3f,
    /// Ks.
    pub ks: Vec3f,
}

/// `uniform Object` (set 1, binding 0; vertex and fragment stages).
#[derive(Clone, Copy, Debug, PartialEq, ShaderType)]
pub struct ObjectUniform {
    /// Object space to view space.
    pub model_view: Mat4f,
    /// The inverse transpose of `model_view`'s upper 3×3, in the upper 3×3 of a mat4 (the rest
    /// is the identity's).
    pub normal_matrix: Mat4f,
    /// The mesh's material.
    pub material: MaterialUniform,
}

/// The fixed start of `uniform Lights`: `vec3 ambient`.
#[derive(Clone, Copy, Debug, PartialEq, ShaderType)]
pub struct LightsHeader {
    /// Ia.
    pub ambient: Vec3f,
}

/// `struct Fog`.
#[derive(Clone, Copy, Debug, PartialEq, ShaderType)]
pub struct FogUniform {
    /// Fog colour.
    pub color: Vec3f,
    /// Density.
    pub density: f32,
}

/// Bytes of the `Lights` block that do not depend on the light counts, fog included (the worst
/// case).
pub const LIGHTS_FIXED_BYTES: usize = uniform_size::<LightsHeader>() + uniform_size::<FogUniform>();

/// The size of the `Lights` block of a permutation.
pub fn lights_size(config: LightConfig) -> usize {
    let lights: usize = KINDS
        .iter()
        .map(|k| config.count(k.kind) as usize * k.gpu_size)
        .sum();
    let fog = if config.fog {
        uniform_size::<FogUniform>()
    } else {
        0
    };
    uniform_size::<LightsHeader>() + lights + fog
}

impl CameraUniform {
    /// The scene's projection.
    pub fn of(scene: &Scene) -> CameraUniform {
        CameraUniform {
            projection: mat4(scene.projection()),
        }
    }
}

impl MaterialUniform {
    /// A material, rounded to f32.
    pub fn of(m: &Material) -> MaterialUniform {
        MaterialUniform {
            ka: v3(m.ka),
            shininess: m.shininess as f32,
            kd: v3(m.kd),
            ks: v3(m.ks),
        }
    }
}

impl ObjectUniform {
    /// Mesh `i` of the scene: its model-view and normal matrices (computed in f64, then rounded)
    /// and its material.
    pub fn of(scene: &Scene, i: usize) -> ObjectUniform {
        ObjectUniform {
            model_view: mat4(scene.model_view_matrix(i)),
            normal_matrix: mat3_in_mat4(scene.normal_matrix(i)),
            material: MaterialUniform::of(&scene.meshes[i].material),
        }
    }
}

impl FogUniform {
    /// The fog.
    pub fn of(f: &Fog) -> FogUniform {
        FogUniform {
            color: v3(f.color),
            density: f.density as f32,
        }
    }
}

/// The bytes of the `Lights` block for these lights: its arrays are as long as each kind's
/// lights, and the fog is there when `fog` is.
pub fn lights_bytes(ambient: DVec3, lights: &ViewLights, fog: Option<&Fog>) -> Vec<u8> {
    let mut out = Vec::with_capacity(lights_size(lights.config(fog.is_some())));
    out.extend(uniform_bytes(&LightsHeader {
        ambient: v3(ambient),
    }));
    for light in lights {
        out.extend(light.gpu_bytes());
    }
    if let Some(f) = fog {
        out.extend(uniform_bytes(&FogUniform::of(f)));
    }
    out
}

/// How many i32 the uber-shader's `counts` carries after its lights and fog: each kind's count
/// in the table's order, then the fog switch.
pub const UBER_COUNTS: usize = luz_model::LightKind::COUNT + 1;

/// Bytes of the uber-shader's `ivec4 counts[N]`: [`UBER_COUNTS`] i32 in vectors of four.
pub const UBER_COUNTS_BYTES: usize = UBER_COUNTS.div_ceil(4) * 16;

/// The size of the uber-shader's `Lights` block compiled at `max` (fog always declared).
pub fn uber_lights_size(max: LightConfig) -> usize {
    lights_size(max.with_fog(true)) + UBER_COUNTS_BYTES
}

/// The bytes of the uber-shader's `Lights` block compiled at `max`: the
/// [`maxima_lights_bytes`], then the counts (each kind's in the table's order, then fog on) as
/// i32, the last vector padded. `None` when the lights exceed `max`.
pub fn uber_lights_bytes(
    ambient: DVec3,
    lights: &ViewLights,
    fog: Option<&Fog>,
    max: LightConfig,
) -> Option<Vec<u8>> {
    let mut out = maxima_lights_bytes(ambient, lights, fog, max)?;
    let mut counts = [0i32; UBER_COUNTS_BYTES / 4];
    for (i, k) in KINDS.iter().enumerate() {
        counts[i] = lights.count(k.kind) as i32;
    }
    counts[KINDS.len()] = i32::from(fog.is_some());
    out.extend(counts.iter().flat_map(|c| c.to_le_bytes()));
    Some(out)
}

/// The bytes of a `Lights` block compiled at `max` with fog declared (the override-specialized
/// shader's; the uber-shader's before its counts): each kind's array at its maximum (the
/// scene's lights first, zeros after), then the fog (zeros without). `None` when the lights
/// exceed `max`.
pub fn maxima_lights_bytes(
    ambient: DVec3,
    lights: &ViewLights,
    fog: Option<&Fog>,
    max: LightConfig,
) -> Option<Vec<u8>> {
    if !lights.config(fog.is_some()).within(max) {
        return None;
    }
    let mut out = Vec::with_capacity(uber_lights_size(max));
    out.extend(uniform_bytes(&LightsHeader {
        ambient: v3(ambient),
    }));
    for k in KINDS.iter() {
        let n = lights.count(k.kind);
        let room = max.count(k.kind) as usize;
        for light in lights.of_kind(k.kind) {
            out.extend(light.gpu_bytes());
        }
        out.resize(out.len() + (room - n) * k.gpu_size, 0);
    }
    match fog {
        Some(f) => out.extend(uniform_bytes(&FogUniform::of(f))),
        None => out.resize(out.len() + uniform_size::<FogUniform>(), 0),
    }
    Some(out)
}

/// The bytes of the scene's `Lights` block (lights in view space).
pub fn scene_lights_bytes(scene: &Scene) -> Vec<u8> {
    lights_bytes(
        scene.ambient,
        &scene.lights_in_view_space(),
        scene.fog.as_ref(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use luz_model::LightKind;

    #[test]
    fn structs_are_rows_of_16_bytes() {
        assert_eq!(uniform_size::<CameraUniform>(), 64);
        assert_eq!(uniform_size::<MaterialUniform>(), 48);
        assert_eq!(uniform_size::<ObjectUniform>(), 176);
        assert_eq!(uniform_size::<LightsHeader>(), 16);
        assert_eq!(uniform_size::<FogUniform>(), 16);
    }

    #[test]
    fn lights_size_counts_every_part() {
        let c = LightConfig::none()
            .with(LightKind::Point, 2)
            .with(LightKind::Directional, 1)
            .with(LightKind::Spot, 1)
            .with_fog(true);
        assert_eq!(lights_size(c), 16 + 96 + 32 + 64 + 16);
    }
}
