//! The error figures of an image: the shading error against the reference at the pixel
//! centres over the interior pixels, and the image error (mean and max, PSNR, FLIP) against the
//! supersampled reference over every pixel.

use std::time::Duration;

use luz_compare::{ErrorStats, FlipStats, error_stats, flip};
use luz_reference::ReferenceImage;
use luz_scene::Scene;

use crate::measure::reference;

/// The two references of a scene at one size.
#[derive(Debug, Clone)]
pub struct References {
    /// The reference at the pixel centres (one sample, as the GPU samples), RGBA8.
    pub centres: Vec<u8>,
    /// Its interior pixels: the pixel and its 8 neighbours on one face of one mesh, or all
    /// background (away from silhouettes and edges).
    pub interior: Vec<bool>,
    /// The supersampled reference (the ground truth a viewer should see).
    pub truth: ReferenceImage,
    /// It as RGBA8.
    pub truth_rgba: Vec<u8>,
    /// Its samples a side.
    pub supersample: u32,
    /// The time the supersampled reference took (the reference tier's frame time).
    pub truth_time: Duration,
    /// Width and height.
    pub width: u32,
    pub height: u32,
}

impl References {
    /// Renders both references of `scene` (at its size) in f64.
    pub fn of(scene: &Scene, supersample: u32) -> References {
        let (centres, _) = reference(scene, 1);
        let (truth, truth_time) = reference(scene, supersample);
        References {
            interior: centres.interior_mask(),
            centres: centres.to_rgba8(),
            truth_rgba: truth.to_rgba8(),
            truth,
            supersample,
            truth_time,
            width: scene.width,
            height: scene.height,
        }
    }
}

/// The error figures of one image.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Errors {
    /// Against the reference at the same sample positions, interior pixels only.
    pub shading: ErrorStats,
    /// Against the supersampled reference, every pixel.
    pub image: ErrorStats,
    /// FLIP of the image against the supersampled reference.
    pub flip: FlipStats,
}

/// The errors of `image` (RGBA8, the references' size).
pub fn errors_of(image: &[u8], refs: &References) -> Errors {
    let (w, h) = (refs.width, refs.height);
    Errors {
        shading: error_stats(image, &refs.centres, Some(&refs.interior), w, h),
        image: error_stats(image, &refs.truth_rgba, None, w, h),
        flip: flip(&refs.truth_rgba, image, w, h).0,
    }
}
