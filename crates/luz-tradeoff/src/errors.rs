//! The error figures of an image: the shading error against the reference at the pixel
//! centres over the interior pixels, and the image error (mean and max, PSNR, FLIP) against the
//! supersampled reference over every pixel.

use std::time::Duration;

use luz_compare::{ErrorStats, FlipStats, error_stats, flip};
use luz_reference::ReferenceImage;
use luz_scene::Scene;

use crate::measure::reference;

/// The supersampled reference of a scene: the ground truth a viewer should see.
#[derive(Debug, Clone)]
pub struct Truth {
    /// The image.
    pub image: ReferenceImage,
    /// It as RGBA8.
    pub rgba: Vec<u8>,
    /// Its samples a side.
    pub supersample: u32,
    /// The time it took (the reference tier's frame time).
    pub time: Duration,
}

/// The references of a scene at one size.
#[derive(Debug, Clone)]
pub struct References {
    /// The reference at the pixel centres (one sample, as the GPU samples), RGBA8.
    pub centres: Vec<u8>,
    /// Its interior pixels: the pixel and its 8 neighbours on one face of one mesh, or all
    /// background (away from silhouettes and edges).
    pub interior: Vec<bool>,
    /// The supersampled reference, when the image error is measured (not for the scaling
    /// studies, which time only).
    pub truth: Option<Truth>,
    /// Width and height.
    pub width: u32,
    pub height: u32,
}

impl References {
    /// Renders the references of `scene` (at its size) in f64: at the pixel centres, and with
    /// `supersample` × `supersample` samples a pixel when it is given.
    pub fn of(scene: &Scene, supersample: Option<u32>) -> References {
        let (centres, _) = reference(scene, 1);
        let truth = supersample.map(|n| {
            let (image, time) = reference(scene, n);
            Truth {
                rgba: image.to_rgba8(),
                image,
                supersample: n,
                time,
            }
        });
        References {
            interior: centres.interior_mask(),
            centres: centres.to_rgba8(),
            truth,
            width: scene.width,
            height: scene.height,
        }
    }
}

/// The image error: what a viewer sees.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImageErrors {
    /// Against the supersampled reference, every pixel.
    pub stats: ErrorStats,
    /// FLIP of the image against the supersampled reference.
    pub flip: FlipStats,
}

/// The error figures of one image.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Errors {
    /// Against the reference at the same sample positions, interior pixels only.
    pub shading: ErrorStats,
    /// Against the supersampled reference, when there is one.
    pub image: Option<ImageErrors>,
}

/// The errors of `image` (RGBA8, the references' size).
pub fn errors_of(image: &[u8], refs: &References) -> Errors {
    let (w, h) = (refs.width, refs.height);
    Errors {
        shading: error_stats(image, &refs.centres, Some(&refs.interior), w, h),
        image: refs.truth.as_ref().map(|t| ImageErrors {
            stats: error_stats(image, &t.rgba, None, w, h),
            flip: flip(&t.rgba, image, w, h).0,
        }),
    }
}
