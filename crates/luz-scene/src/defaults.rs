//! Default values of optional fields (also listed in `docs/scenes.md`).

use glam::DVec3;

/// `image.width`.
pub const WIDTH: u32 = 640;
/// `image.height`.
pub const HEIGHT: u32 = 480;
/// `camera.eye`.
pub const EYE: DVec3 = DVec3::ZERO;
/// `camera.target`.
pub const TARGET: DVec3 = DVec3::new(0.0, 0.0, -1.0);
/// `camera.up`.
pub const UP: DVec3 = DVec3::Y;
/// `camera.fov`, degrees.
pub const FOV: f64 = 45.0;
/// `camera.near`.
pub const NEAR: f64 = 0.1;
/// `camera.far`.
pub const FAR: f64 = 100.0;
/// `render.supersample`: samples a side of a pixel of the reference tier.
pub const SUPERSAMPLE: u32 = 4;
/// The values `render.supersample` may take.
pub const SUPERSAMPLE_RANGE: std::ops::RangeInclusive<u32> = 1..=16;
/// `intensity` of every light.
pub const INTENSITY: DVec3 = DVec3::ONE;
/// `attenuation` of point and spot lights: no attenuation.
pub const ATTENUATION: DVec3 = DVec3::new(1.0, 0.0, 0.0);
/// `material.shininess`.
pub const SHININESS: f64 = 32.0;
