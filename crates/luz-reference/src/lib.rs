//! The f64 CPU reference of luz: the spec's per-fragment lighting ([`shade`]) and a ray-cast
//! renderer of whole scenes ([`render`]) that reproduces what a GPU rasterizer computes
//! (pixel centres, back-face culling, depth range, perspective-correct interpolation), in f64.
//!
//! It shares no code with the shaders: it is the ground truth they are checked against.

mod fragment;
pub mod lights;
pub mod precision;
mod raycast;

pub use fragment::{apply_fog, shade};
pub use luz_model::Shading;
pub use luz_scene::{Fog, Material, ViewLights};
pub use raycast::{Hit, Tracer};

use glam::DVec3;
use luz_scene::Scene;
use rayon::prelude::*;
use std::sync::atomic::{AtomicU32, Ordering};

/// What a pixel shows: (mesh index, face id), or `None` for the background.
pub type Surface = Option<(u32, u32)>;

/// Options of [`render`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ReferenceOptions {
    /// n × n samples per pixel at the centres of an n × n grid inside the pixel, averaged
    /// (after the clamp and the fog, before quantization). 1 = the pixel centre only, as the
    /// GPU samples. 0 is taken as 1.
    pub supersample: u32,
    /// Where the lighting is evaluated: per fragment (the spec's method), or per vertex and
    /// interpolated (what the `vertex` tier draws, to test that tier apart from its error).
    pub shading: Shading,
}

impl Default for ReferenceOptions {
    fn default() -> Self {
        ReferenceOptions {
            supersample: 1,
            shading: Shading::Fragment,
        }
    }
}

/// A reference image.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceImage {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// The final colour of each pixel (clamped, fogged, averaged over the samples; not
    /// quantized), row-major, top row first.
    pub color: Vec<DVec3>,
    /// What the ray through each pixel's centre hit: (mesh index, face id), or `None` for
    /// the background.
    pub surface: Vec<Surface>,
}

impl ReferenceImage {
    /// Index of pixel (x, y) in `color` and `surface`.
    pub fn index(&self, x: u32, y: u32) -> usize {
        y as usize * self.width as usize + x as usize
    }

    /// The colour of pixel (x, y), y = 0 at the top.
    pub fn pixel(&self, x: u32, y: u32) -> DVec3 {
        self.color[self.index(x, y)]
    }

    /// RGBA8 as an `Rgba8Unorm` target stores it: round(clamp(c, 0, 1)·255), alpha 255.
    pub fn to_rgba8(&self) -> Vec<u8> {
        let q = |x: f64| (x.clamp(0.0, 1.0) * 255.0).round() as u8;
        let mut out = Vec::with_capacity(self.color.len() * 4);
        for c in &self.color {
            out.extend_from_slice(&[q(c.x), q(c.y), q(c.z), 255]);
        }
        out
    }

    /// True where the pixel and its 8 neighbours all have the same `surface` (the same mesh
    /// and face, or all background): away from silhouettes and face edges, where a
    /// rasterizer and the reference must agree closely. Pixels on the image border are not
    /// interior.
    pub fn interior_mask(&self) -> Vec<bool> {
        let (w, h) = (self.width as usize, self.height as usize);
        let mut mask = vec![false; w * h];
        for y in 1..h.saturating_sub(1) {
            for x in 1..w.saturating_sub(1) {
                let s = self.surface[y * w + x];
                mask[y * w + x] = (y - 1..=y + 1)
                    .all(|yy| (x - 1..=x + 1).all(|xx| self.surface[yy * w + xx] == s));
            }
        }
        mask
    }
}

/// Renders `scene` in f64 by casting a ray through each sample (see [`ReferenceOptions`]),
/// in parallel over rows. `progress` is called after each row with the number of rows done
/// so far (the total is `scene.height`); it may be called from several threads.
pub fn render(
    scene: &Scene,
    options: &ReferenceOptions,
    progress: &(dyn Fn(u32) + Sync),
) -> ReferenceImage {
    let tracer = Tracer::with_shading(scene, options.shading);
    let (w, h) = (scene.width, scene.height);
    let n = options.supersample.max(1);
    let done = AtomicU32::new(0);
    let rows: Vec<(Vec<DVec3>, Vec<Surface>)> = (0..h)
        .into_par_iter()
        .map(|y| {
            let mut color = Vec::with_capacity(w as usize);
            let mut surface = Vec::with_capacity(w as usize);
            for x in 0..w {
                let centre = tracer.trace_pixel(f64::from(x) + 0.5, f64::from(y) + 0.5);
                surface.push(centre.map(|h| (h.mesh, h.face)));
                if n == 1 {
                    color.push(tracer.color_of(centre.as_ref()));
                } else {
                    let mut sum = DVec3::ZERO;
                    for j in 0..n {
                        for i in 0..n {
                            let sx = f64::from(x) + (f64::from(i) + 0.5) / f64::from(n);
                            let sy = f64::from(y) + (f64::from(j) + 0.5) / f64::from(n);
                            sum += tracer.color_of(tracer.trace_pixel(sx, sy).as_ref());
                        }
                    }
                    color.push(sum / f64::from(n * n));
                }
            }
            progress(done.fetch_add(1, Ordering::Relaxed) + 1);
            (color, surface)
        })
        .collect();
    let mut color = Vec::with_capacity(w as usize * h as usize);
    let mut surface = Vec::with_capacity(w as usize * h as usize);
    for (c, s) in rows {
        color.extend(c);
        surface.extend(s);
    }
    ReferenceImage {
        width: w,
        height: h,
        color,
        surface,
    }
}
