//! **The table of light kinds.** Everything luz knows about a kind of light that is not its
//! shading formula: the shaders' count define, the scene file's key, the permutation prefix,
//! the GLSL names, the view-space parameters and their GPU layout.
//!
//! Adding a kind of light starts here (a [`LightKind`] variant, a row of [`KINDS`], its
//! view-space struct, its GPU struct and its arm in [`ViewLight`]); ARCHITECTURE.md ("Adding a
//! kind of light") lists the other files and what points at each. Everything else
//! (permutation names and defines, the matrix, the device limits, the uniform upload, the
//! messages) reads the table.

use encase::ShaderType;
use glam::DVec3;

use crate::gpu::{Vec3f, uniform_bytes, uniform_size, v3};

/// The define that switches exponential-squared fog on (1) or off (0).
pub const FOG_DEFINE: &str = "FOG";

/// A kind of light. The order is the order of the `Lights` block, of permutation names and of
/// the shading loop.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum LightKind {
    Point,
    Directional,
    Spot,
}

/// One row of the table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct KindInfo {
    /// The kind.
    pub kind: LightKind,
    /// The shaders' compile-time array length: 0 removes the kind's code.
    pub define: &'static str,
    /// The scene file's array of tables, `[[point_light]]`.
    pub scene_key: &'static str,
    /// The part of a permutation name before the count: `p` in `p2-d1-s1-fog`.
    pub prefix: &'static str,
    /// Whether a permutation's name shows this kind even with no light of it (`p0`): true for
    /// the practical's three kinds; a kind added later says false, so that no existing
    /// permutation, snapshot or message is renamed by it.
    pub always_named: bool,
    /// In messages: `point lights`.
    pub plural: &'static str,
    /// The GLSL struct of one light.
    pub glsl_struct: &'static str,
    /// The array of the `Lights` uniform block.
    pub block_array: &'static str,
    /// The GLSL function that shades one light of the kind (`lighting.glsl`).
    pub shade_function: &'static str,
    /// Bytes of one light in the `Lights` block (its array stride), from the GPU struct.
    pub gpu_size: usize,
}

/// The table, in [`LightKind`] order.
pub const KINDS: [KindInfo; LightKind::COUNT] = [
    KindInfo {
        kind: LightKind::Point,
        define: "NUM_PLIGHTS",
        scene_key: "point_light",
        prefix: "p",
        always_named: true,
        plural: "point lights",
        glsl_struct: "PointLight",
        block_array: "plights",
        shade_function: "shadePLight",
        gpu_size: uniform_size::<PointLightGpu>(),
    },
    KindInfo {
        kind: LightKind::Directional,
        define: "NUM_DLIGHTS",
        scene_key: "directional_light",
        prefix: "d",
        always_named: true,
        plural: "directional lights",
        glsl_struct: "DirLight",
        block_array: "dlights",
        shade_function: "shadeDLight",
        gpu_size: uniform_size::<DirLightGpu>(),
    },
    KindInfo {
        kind: LightKind::Spot,
        define: "NUM_SLIGHTS",
        scene_key: "spot_light",
        prefix: "s",
        always_named: true,
        plural: "spot lights",
        glsl_struct: "SpotLight",
        block_array: "slights",
        shade_function: "shadeSLight",
        gpu_size: uniform_size::<SpotLightGpu>(),
    },
];

impl LightKind {
    /// How many kinds there are.
    pub const COUNT: usize = 3;
    /// Every kind, in block order.
    pub const ALL: [LightKind; LightKind::COUNT] =
        [LightKind::Point, LightKind::Directional, LightKind::Spot];

    /// The kind's row of [`KINDS`].
    pub const fn info(self) -> &'static KindInfo {
        &KINDS[self as usize]
    }

    /// Its position in [`LightKind::ALL`].
    pub const fn index(self) -> usize {
        self as usize
    }

    /// The kind whose scene key is `key`.
    pub fn from_scene_key(key: &str) -> Option<LightKind> {
        KINDS.iter().find(|k| k.scene_key == key).map(|k| k.kind)
    }
}

/// A point light in view space.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViewPointLight {
    /// View-space position.
    pub position: DVec3,
    /// Intensity Il (RGB).
    pub intensity: DVec3,
    /// (k0, k1, k2).
    pub attenuation: DVec3,
}

/// A directional light in view space.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViewDirectionalLight {
    /// View-space direction the light travels, unit length.
    pub direction: DVec3,
    /// Intensity Il (RGB).
    pub intensity: DVec3,
}

/// A spot light in view space.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViewSpotLight {
    /// View-space position.
    pub position: DVec3,
    /// View-space direction it points to, unit length.
    pub direction: DVec3,
    /// cos α.
    pub cos_cutoff: f64,
    /// Intensity Il (RGB).
    pub intensity: DVec3,
    /// (k0, k1, k2).
    pub attenuation: DVec3,
}

/// `struct PointLight` of `lighting.glsl`.
#[derive(Debug, Clone, Copy, PartialEq, ShaderType)]
pub struct PointLightGpu {
    pub position: Vec3f,
    pub intensity: Vec3f,
    pub attenuation: Vec3f,
}

/// `struct DirLight` of `lighting.glsl`.
#[derive(Debug, Clone, Copy, PartialEq, ShaderType)]
pub struct DirLightGpu {
    pub direction: Vec3f,
    pub intensity: Vec3f,
}

/// `struct SpotLight` of `lighting.glsl`.
#[derive(Debug, Clone, Copy, PartialEq, ShaderType)]
pub struct SpotLightGpu {
    pub position: Vec3f,
    pub cos_cutoff: f32,
    pub direction: Vec3f,
    pub intensity: Vec3f,
    pub attenuation: Vec3f,
}

/// A light of any kind, in view space.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ViewLight {
    Point(ViewPointLight),
    Directional(ViewDirectionalLight),
    Spot(ViewSpotLight),
}

impl ViewLight {
    /// Its kind.
    pub fn kind(&self) -> LightKind {
        match self {
            ViewLight::Point(_) => LightKind::Point,
            ViewLight::Directional(_) => LightKind::Directional,
            ViewLight::Spot(_) => LightKind::Spot,
        }
    }

    /// Its bytes in the `Lights` block (f64 rounded to f32 once, here), `kind().info().gpu_size`
    /// long.
    pub fn gpu_bytes(&self) -> Vec<u8> {
        match self {
            ViewLight::Point(l) => uniform_bytes(&PointLightGpu {
                position: v3(l.position),
                intensity: v3(l.intensity),
                attenuation: v3(l.attenuation),
            }),
            ViewLight::Directional(l) => uniform_bytes(&DirLightGpu {
                direction: v3(l.direction),
                intensity: v3(l.intensity),
            }),
            ViewLight::Spot(l) => uniform_bytes(&SpotLightGpu {
                position: v3(l.position),
                cos_cutoff: l.cos_cutoff as f32,
                direction: v3(l.direction),
                intensity: v3(l.intensity),
                attenuation: v3(l.attenuation),
            }),
        }
    }
}

impl From<ViewPointLight> for ViewLight {
    fn from(l: ViewPointLight) -> Self {
        ViewLight::Point(l)
    }
}
impl From<ViewDirectionalLight> for ViewLight {
    fn from(l: ViewDirectionalLight) -> Self {
        ViewLight::Directional(l)
    }
}
impl From<ViewSpotLight> for ViewLight {
    fn from(l: ViewSpotLight) -> Self {
        ViewLight::Spot(l)
    }
}

/// All lights of a scene in view space, in block order: by kind (in [`LightKind`] order), then
/// in the order they were given.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ViewLights {
    lights: Vec<ViewLight>,
}

impl ViewLights {
    /// The lights, put in block order (a stable sort by kind).
    pub fn new(lights: impl IntoIterator<Item = ViewLight>) -> ViewLights {
        let mut lights: Vec<ViewLight> = lights.into_iter().collect();
        lights.sort_by_key(ViewLight::kind);
        ViewLights { lights }
    }

    /// Adds a light at the end of its kind's lights.
    pub fn push(&mut self, light: impl Into<ViewLight>) {
        let light = light.into();
        let at = self.lights.partition_point(|l| l.kind() <= light.kind());
        self.lights.insert(at, light);
    }

    /// Every light, in block order.
    pub fn iter(&self) -> std::slice::Iter<'_, ViewLight> {
        self.lights.iter()
    }

    /// The lights of one kind, in order.
    pub fn of_kind(&self, kind: LightKind) -> impl Iterator<Item = &ViewLight> {
        self.lights.iter().filter(move |l| l.kind() == kind)
    }

    /// How many lights of `kind`.
    pub fn count(&self, kind: LightKind) -> usize {
        self.of_kind(kind).count()
    }

    /// How many lights in all.
    pub fn len(&self) -> usize {
        self.lights.len()
    }

    /// Whether there is no light.
    pub fn is_empty(&self) -> bool {
        self.lights.is_empty()
    }
}

impl<'a> IntoIterator for &'a ViewLights {
    type Item = &'a ViewLight;
    type IntoIter = std::slice::Iter<'a, ViewLight>;
    fn into_iter(self) -> Self::IntoIter {
        self.lights.iter()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_is_in_kind_order_and_its_names_are_unique() {
        for (i, k) in KINDS.iter().enumerate() {
            assert_eq!(k.kind.index(), i);
            assert_eq!(LightKind::ALL[i], k.kind);
            assert_eq!(LightKind::from_scene_key(k.scene_key), Some(k.kind));
        }
        for field in [
            |k: &KindInfo| k.define,
            |k: &KindInfo| k.scene_key,
            |k: &KindInfo| k.prefix,
            |k: &KindInfo| k.block_array,
            |k: &KindInfo| k.shade_function,
        ] {
            let mut names: Vec<&str> = KINDS.iter().map(field).collect();
            names.sort();
            names.dedup();
            assert_eq!(names.len(), LightKind::COUNT);
        }
    }

    #[test]
    fn gpu_layouts_are_rows_of_16_bytes() {
        assert_eq!(LightKind::Point.info().gpu_size, 48);
        assert_eq!(LightKind::Directional.info().gpu_size, 32);
        assert_eq!(LightKind::Spot.info().gpu_size, 64);
        let spot = ViewLight::Spot(ViewSpotLight {
            position: DVec3::new(1.0, 2.0, 3.0),
            direction: DVec3::new(5.0, 6.0, 7.0),
            cos_cutoff: 4.0,
            intensity: DVec3::new(9.0, 10.0, 11.0),
            attenuation: DVec3::new(13.0, 14.0, 15.0),
        });
        let f: Vec<f32> = spot
            .gpu_bytes()
            .chunks_exact(4)
            .map(|b| f32::from_le_bytes(b.try_into().unwrap()))
            .collect();
        let want: Vec<f32> = (1..=16)
            .map(|i| if i % 4 == 0 && i > 4 { 0.0 } else { i as f32 })
            .collect();
        assert_eq!(f, want);
    }

    #[test]
    fn lights_are_kept_in_block_order() {
        let d = ViewLight::Directional(ViewDirectionalLight {
            direction: DVec3::X,
            intensity: DVec3::ONE,
        });
        let p = |x: f64| {
            ViewLight::Point(ViewPointLight {
                position: DVec3::splat(x),
                intensity: DVec3::ONE,
                attenuation: DVec3::X,
            })
        };
        let mut lights = ViewLights::new([d, p(1.0)]);
        lights.push(p(2.0));
        let order: Vec<ViewLight> = lights.iter().copied().collect();
        assert_eq!(order, [p(1.0), p(2.0), d]);
        let c = lights.config(true);
        assert_eq!(
            (c.count(LightKind::Point), c.count(LightKind::Spot), c.fog),
            (2, 0, true)
        );
    }
}
