//! The validated [`Scene`] and its parts (camera, meshes, materials, fog, the `[render]`
//! table), its matrices and lights in view space, and its check against a device's limits.

use glam::{DMat3, DMat4, DVec3};
use luz_model::{Approximation, LightConfig, LightKind, Tier, ViewLights};
use std::ops::Range;
use std::path::PathBuf;

use crate::defaults;
use crate::error::{SceneError, SceneErrorKind, line_column};
use crate::f32_limits;
use crate::lights::{Light, SceneLight, ViewTransform};
use crate::mesh::Shape;

/// The camera. Angles in degrees.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Position of the eye (world space).
    pub eye: DVec3,
    /// The point looked at (world space).
    pub target: DVec3,
    /// The up vector, as written (not normalized; not parallel to `target − eye`).
    pub up: DVec3,
    /// Vertical field of view, degrees, in (0, 180).
    pub fov: f64,
    /// Distance of the near plane, > 0.
    pub near: f64,
    /// Distance of the far plane, > near.
    pub far: f64,
}

impl Default for Camera {
    fn default() -> Self {
        Camera {
            eye: defaults::EYE,
            target: defaults::TARGET,
            up: defaults::UP,
            fov: defaults::FOV,
            near: defaults::NEAR,
            far: defaults::FAR,
        }
    }
}

impl Camera {
    /// The vertical field of view in radians.
    pub fn fov_radians(&self) -> f64 {
        self.fov.to_radians()
    }
}

/// A Phong material.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    /// Ambient reflectance Ka (RGB).
    pub ka: DVec3,
    /// Diffuse reflectance Kd (RGB).
    pub kd: DVec3,
    /// Specular reflectance Ks (RGB).
    pub ks: DVec3,
    /// Shininess n ≥ 0.
    pub shininess: f64,
}

/// A mesh of the scene: a shape, its placement and its material.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mesh {
    /// The shape (object space).
    pub shape: Shape,
    /// Translation T.
    pub translate: DVec3,
    /// Rotation angles about X, Y and Z, degrees.
    pub rotate: DVec3,
    /// Scale factors S (each > 0).
    pub scale: DVec3,
    /// The material.
    pub material: Material,
}

impl Mesh {
    /// The model matrix M = T · Rz · Ry · Rx · S (column vectors).
    pub fn model_matrix(&self) -> DMat4 {
        let r = self.rotate;
        DMat4::from_translation(self.translate)
            * DMat4::from_rotation_z(r.z.to_radians())
            * DMat4::from_rotation_y(r.y.to_radians())
            * DMat4::from_rotation_x(r.x.to_radians())
            * DMat4::from_scale(self.scale)
    }
}

/// Exponential-squared fog.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fog {
    /// Density ≥ 0 (per unit of view-space depth).
    pub density: f64,
    /// Fog colour (RGB); also the background.
    pub color: DVec3,
}

/// What the device can do, for [`Scene::check_limits`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct SceneLimits {
    /// Largest width or height of the image (wgpu's `max_texture_dimension_2d`).
    pub max_dimension: u32,
    /// Most lights of each kind, in [`LightKind`] order.
    pub max_lights: [usize; LightKind::COUNT],
}

impl SceneLimits {
    /// Images up to `max_dimension` a side, and at most `max_lights` lights of every kind.
    pub fn new(max_dimension: u32, max_lights: usize) -> SceneLimits {
        SceneLimits {
            max_dimension,
            max_lights: [max_lights; LightKind::COUNT],
        }
    }

    /// These limits with at most `n` lights of `kind`.
    pub fn with_max(mut self, kind: LightKind, n: usize) -> SceneLimits {
        self.max_lights[kind.index()] = n;
        self
    }

    /// The most lights of `kind`.
    pub fn max(&self, kind: LightKind) -> usize {
        self.max_lights[kind.index()]
    }
}

/// Byte ranges in [`Scene::source`] of the values that [`Scene::check_limits`] reports.
/// Ranges of fields left at their default point at their table, or are `0..0`.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Spans {
    /// `image.width`.
    pub width: Range<usize>,
    /// `image.height`.
    pub height: Range<usize>,
    /// The table (`[[point_light]]` …) of each light, parallel to [`Scene::lights`].
    pub lights: Vec<Range<usize>>,
}

/// A validated scene. All numbers are finite (and within f32's range); angles in degrees.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// The file the scene came from (for messages).
    pub path: PathBuf,
    /// The text of the file (for messages).
    pub source: String,
    /// Image width in pixels, ≥ 1.
    pub width: u32,
    /// Image height in pixels, ≥ 1.
    pub height: u32,
    /// The camera.
    pub camera: Camera,
    /// Ambient light Ia (RGB).
    pub ambient: DVec3,
    /// The meshes, in file order.
    pub meshes: Vec<Mesh>,
    /// The lights, by kind (in [`LightKind`] order), then in file order.
    pub lights: Vec<Light>,
    /// The fog, if any.
    pub fog: Option<Fog>,
    /// The `[render]` table: the quality tier.
    pub render: RenderSettings,
    /// Where some values are in `source`.
    pub spans: Spans,
}

/// The `[render]` table: how the scene is drawn unless the command line says otherwise.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RenderSettings {
    /// `render.tier` (default `fragment`).
    pub tier: Tier,
    /// `render.approximation` (default none): culling, Blinn-Phong, ... on a per-pixel tier.
    pub approximation: Option<Approximation>,
    /// `render.supersample`: n × n samples a pixel for the `reference` tier (default
    /// [`defaults::SUPERSAMPLE`]).
    pub supersample: u32,
}

impl Default for RenderSettings {
    fn default() -> Self {
        RenderSettings {
            tier: Tier::default(),
            approximation: None,
            supersample: defaults::SUPERSAMPLE,
        }
    }
}

impl Scene {
    /// Width / height.
    pub fn aspect(&self) -> f64 {
        f64::from(self.width) / f64::from(self.height)
    }

    /// The view matrix: right-handed look-at from `eye` to `target` with `up`.
    pub fn view_matrix(&self) -> DMat4 {
        let c = &self.camera;
        glam::dcamera::rh::view::look_at_mat4(c.eye, c.target, c.up.normalize())
    }

    /// The projection: right-handed perspective, Y up, depth 0..1 (WebGPU).
    pub fn projection(&self) -> DMat4 {
        let c = &self.camera;
        glam::dcamera::rh::proj::directx::perspective(c.fov_radians(), self.aspect(), c.near, c.far)
    }

    /// The model matrix of mesh `i` (panics if there is no such mesh).
    pub fn model_matrix(&self, i: usize) -> DMat4 {
        self.meshes[i].model_matrix()
    }

    /// view · model of mesh `i`.
    pub fn model_view_matrix(&self, i: usize) -> DMat4 {
        self.view_matrix() * self.model_matrix(i)
    }

    /// The normal matrix of mesh `i`: the inverse transpose of the upper 3×3 of view · model,
    /// divided by its largest entry's magnitude. Normals are directions (the shader normalizes
    /// them), so the factor changes nothing but keeps the matrix within f32: the inverse of a
    /// scale of 1e-30 would be 1e30, whose square overflows f32 in `normalize`.
    pub fn normal_matrix(&self, i: usize) -> DMat3 {
        let m = DMat3::from_mat4(self.model_view_matrix(i))
            .inverse()
            .transpose();
        let largest = m.abs().to_cols_array().into_iter().fold(0.0, f64::max);
        if largest > 0.0 && largest.is_finite() {
            m * (1.0 / largest)
        } else {
            m
        }
    }

    /// The lights of one kind, in file order: `scene.lights_of::<SpotLight>()`.
    pub fn lights_of<'a, T: SceneLight + 'a>(&'a self) -> impl Iterator<Item = &'a T> {
        self.lights.iter().filter_map(T::from_light)
    }

    /// The spans of the tables of the lights of `kind`, in file order.
    pub fn light_spans(&self, kind: LightKind) -> Vec<Range<usize>> {
        self.lights
            .iter()
            .zip(&self.spans.lights)
            .filter(|(l, _)| l.kind() == kind)
            .map(|(_, s)| s.clone())
            .collect()
    }

    /// The lights in view space: positions transformed by the view matrix, directions
    /// transformed as directions and normalized, `cos_cutoff = cos(half_angle)`.
    pub fn lights_in_view_space(&self) -> ViewLights {
        let view = ViewTransform(self.view_matrix());
        ViewLights::new(self.lights.iter().map(|l| l.to_view(&view)))
    }

    /// The shader permutation the scene needs: how many lights of each kind, and whether
    /// there is fog.
    pub fn light_config(&self) -> LightConfig {
        LightConfig::counting(self.lights.iter().map(Light::kind), self.fog.is_some())
    }

    /// Checks the scene against what the device can do: the image size and the number of
    /// lights of each kind. The error names the field and its line.
    pub fn check_limits(&self, limits: &SceneLimits) -> Result<(), SceneError> {
        let err = |span: &Range<usize>, field: &str, value: String, message: String| {
            SceneError::at(
                SceneErrorKind::Limit,
                &self.path,
                &self.source,
                span.clone(),
                field,
                value,
                message,
            )
        };
        for (field, v, span) in [
            ("image.width", self.width, &self.spans.width),
            ("image.height", self.height, &self.spans.height),
        ] {
            if v > limits.max_dimension {
                return Err(err(
                    span,
                    field,
                    v.to_string(),
                    format!(
                        "the device's textures can be at most {} pixels wide and high",
                        limits.max_dimension
                    ),
                ));
            }
        }
        if let Some(why) = f32_limits::pixel_size(self.camera.fov, self.height) {
            return Err(err(
                &self.spans.height,
                "image.height",
                self.height.to_string(),
                why,
            ));
        }
        let config = self.light_config();
        for kind in LightKind::ALL {
            let (n, max) = (config.count(kind) as usize, limits.max(kind));
            if n > max {
                let (field, what) = (kind.info().scene_key, kind.info().plural);
                let spans = self.light_spans(kind);
                let first = spans.first().cloned().unwrap_or(0..0);
                let excess = match spans.get(max) {
                    Some(s) => format!(
                        "; {field}[{max}], the first one too many, is at line {}",
                        line_column(&self.source, s.start).0
                    ),
                    None => String::new(),
                };
                return Err(err(
                    &first,
                    field,
                    format!("{n} entries"),
                    format!("{n} {what}, but the device holds at most {max}{excess}"),
                ));
            }
        }
        Ok(())
    }
}
