//! The uniform blocks of the shaders as `#[repr(C)]` structs, and their bytes for a scene.
//!
//! Every struct of the shaders is made of `vec3 + float` pairs (or `mat4`s), so that its std140
//! layout, its WGSL layout and the `#[repr(C)]` layout of the structs here are one and the
//! same: 16-byte rows, no implicit padding. The `Lights` block has arrays whose lengths are
//! the scene's light counts, so its bytes are built by concatenating the fixed-layout structs
//! in block order: [`LightsHeader`], the point lights, the directional lights, the spot
//! lights, then [`FogUniform`] when the scene has fog. The tests hold every field against the
//! reflected layout of the compiled shaders, byte for byte.
//!
//! The scene's values are f64; they are rounded to the nearest f32 here, once.

use bytemuck::{Pod, Zeroable};
use glam::{DMat3, DMat4, DVec3};
use luz_scene::{
    Fog, Material, Scene, ViewDirectionalLight, ViewLights, ViewPointLight, ViewSpotLight,
};
use luz_shader::LightConfig;

/// A column-major `mat4`.
pub type Mat4 = [[f32; 4]; 4];

/// `uniform Camera` (set 0, binding 0; vertex stage).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct CameraUniform {
    /// View space to clip space.
    pub projection: Mat4,
}

/// `struct Material` inside `uniform Object`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct MaterialUniform {
    /// Ka.
    pub ka: [f32; 3],
    /// n.
    pub shininess: f32,
    /// Kd.
    pub kd: [f32; 3],
    /// Padding (0).
    pub _pad0: f32,
    /// Ks.
    pub ks: [f32; 3],
    /// Padding (0).
    pub _pad1: f32,
}

/// `uniform Object` (set 1, binding 0; vertex and fragment stages).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct ObjectUniform {
    /// Object space to view space.
    pub model_view: Mat4,
    /// The inverse transpose of `model_view`'s upper 3×3, in the upper 3×3 of a mat4 (the rest
    /// is the identity's).
    pub normal_matrix: Mat4,
    /// The mesh's material.
    pub material: MaterialUniform,
}

/// The fixed start of `uniform Lights`: `vec3 ambient; float _pad0;`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct LightsHeader {
    /// Ia.
    pub ambient: [f32; 3],
    /// Padding (0).
    pub _pad0: f32,
}

/// `struct PointLight`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct PointLightUniform {
    /// View-space position.
    pub position: [f32; 3],
    /// Padding (0).
    pub _pad0: f32,
    /// Il.
    pub intensity: [f32; 3],
    /// Padding (0).
    pub _pad1: f32,
    /// (k0, k1, k2).
    pub attenuation: [f32; 3],
    /// Padding (0).
    pub _pad2: f32,
}

/// `struct DirLight`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct DirLightUniform {
    /// View-space direction the light travels, unit length.
    pub direction: [f32; 3],
    /// Padding (0).
    pub _pad0: f32,
    /// Il.
    pub intensity: [f32; 3],
    /// Padding (0).
    pub _pad1: f32,
}

/// `struct SpotLight`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct SpotLightUniform {
    /// View-space position.
    pub position: [f32; 3],
    /// cos α.
    pub cos_cutoff: f32,
    /// View-space direction it points to, unit length.
    pub direction: [f32; 3],
    /// Padding (0).
    pub _pad0: f32,
    /// Il.
    pub intensity: [f32; 3],
    /// Padding (0).
    pub _pad1: f32,
    /// (k0, k1, k2).
    pub attenuation: [f32; 3],
    /// Padding (0).
    pub _pad2: f32,
}

/// `struct Fog`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct FogUniform {
    /// Fog colour.
    pub color: [f32; 3],
    /// Density.
    pub density: f32,
}

/// Bytes of one point light in the `Lights` block.
pub const POINT_LIGHT_BYTES: usize = size_of::<PointLightUniform>();
/// Bytes of one directional light.
pub const DIR_LIGHT_BYTES: usize = size_of::<DirLightUniform>();
/// Bytes of one spot light.
pub const SPOT_LIGHT_BYTES: usize = size_of::<SpotLightUniform>();
/// Bytes of the `Lights` block that do not depend on the light counts, fog included (the worst
/// case).
pub const LIGHTS_FIXED_BYTES: usize = size_of::<LightsHeader>() + size_of::<FogUniform>();

/// The size of the `Lights` block of a permutation.
pub fn lights_size(config: LightConfig) -> usize {
    size_of::<LightsHeader>()
        + config.point as usize * POINT_LIGHT_BYTES
        + config.directional as usize * DIR_LIGHT_BYTES
        + config.spot as usize * SPOT_LIGHT_BYTES
        + if config.fog {
            size_of::<FogUniform>()
        } else {
            0
        }
}

pub(crate) fn v3(v: DVec3) -> [f32; 3] {
    v.as_vec3().to_array()
}

/// A `DMat4` as a column-major f32 mat4.
pub fn mat4(m: DMat4) -> Mat4 {
    m.as_mat4().to_cols_array_2d()
}

/// A `DMat3` in the upper 3×3 of a mat4 whose last row and column are the identity's.
pub fn mat3_in_mat4(m: DMat3) -> Mat4 {
    mat4(DMat4::from_mat3(m))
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
            _pad0: 0.0,
            ks: v3(m.ks),
            _pad1: 0.0,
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

impl PointLightUniform {
    /// A view-space point light.
    pub fn of(l: &ViewPointLight) -> PointLightUniform {
        PointLightUniform {
            position: v3(l.position),
            _pad0: 0.0,
            intensity: v3(l.intensity),
            _pad1: 0.0,
            attenuation: v3(l.attenuation),
            _pad2: 0.0,
        }
    }
}

impl DirLightUniform {
    /// A view-space directional light.
    pub fn of(l: &ViewDirectionalLight) -> DirLightUniform {
        DirLightUniform {
            direction: v3(l.direction),
            _pad0: 0.0,
            intensity: v3(l.intensity),
            _pad1: 0.0,
        }
    }
}

impl SpotLightUniform {
    /// A view-space spot light.
    pub fn of(l: &ViewSpotLight) -> SpotLightUniform {
        SpotLightUniform {
            position: v3(l.position),
            cos_cutoff: l.cos_cutoff as f32,
            direction: v3(l.direction),
            _pad0: 0.0,
            intensity: v3(l.intensity),
            _pad1: 0.0,
            attenuation: v3(l.attenuation),
            _pad2: 0.0,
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

/// The bytes of the `Lights` block for these lights: its arrays are as long as `lights`' lists,
/// and the fog is there when `fog` is.
pub fn lights_bytes(ambient: DVec3, lights: &ViewLights, fog: Option<&Fog>) -> Vec<u8> {
    let config = LightConfig {
        point: lights.point.len() as u32,
        directional: lights.directional.len() as u32,
        spot: lights.spot.len() as u32,
        fog: fog.is_some(),
    };
    let mut out = Vec::with_capacity(lights_size(config));
    out.extend_from_slice(bytemuck::bytes_of(&LightsHeader {
        ambient: v3(ambient),
        _pad0: 0.0,
    }));
    for l in &lights.point {
        out.extend_from_slice(bytemuck::bytes_of(&PointLightUniform::of(l)));
    }
    for l in &lights.directional {
        out.extend_from_slice(bytemuck::bytes_of(&DirLightUniform::of(l)));
    }
    for l in &lights.spot {
        out.extend_from_slice(bytemuck::bytes_of(&SpotLightUniform::of(l)));
    }
    if let Some(f) = fog {
        out.extend_from_slice(bytemuck::bytes_of(&FogUniform::of(f)));
    }
    out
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

    #[test]
    fn structs_are_rows_of_16_bytes() {
        assert_eq!(size_of::<CameraUniform>(), 64);
        assert_eq!(size_of::<MaterialUniform>(), 48);
        assert_eq!(size_of::<ObjectUniform>(), 176);
        assert_eq!(size_of::<LightsHeader>(), 16);
        assert_eq!(POINT_LIGHT_BYTES, 48);
        assert_eq!(DIR_LIGHT_BYTES, 32);
        assert_eq!(SPOT_LIGHT_BYTES, 64);
        assert_eq!(size_of::<FogUniform>(), 16);
    }

    #[test]
    fn lights_size_counts_every_part() {
        let c = LightConfig {
            point: 2,
            directional: 1,
            spot: 1,
            fog: true,
        };
        assert_eq!(lights_size(c), 16 + 96 + 32 + 64 + 16);
    }
}
