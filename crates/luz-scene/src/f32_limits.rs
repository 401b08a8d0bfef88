//! What the GPU's f32 arithmetic can render: the scenes beyond these bounds are refused, with
//! the field, its line and the reason, instead of being drawn wrong. The derivations are in
//! docs/scenes.md, "f32 limits"; the extreme scenes of `crates/luz-render/tests/f32_limits.rs`
//! hold the GPU against the f64 reference at each bound.

/// The largest `far / near`: 2²². The depth buffer (f32, less-than, cleared to 1) gets
/// depth(d) = f/(f − n)·(1 − n/d), computed in f32 with an error up to about 4 roundings of
/// 2⁻²⁴, i.e. 2⁻²²; a point is drawn for sure only while 1 − depth(d) > 2⁻²². At d = far/2,
/// 1 − depth = n/(f − n), so far/near ≤ 2²² keeps every point nearer than half the far
/// distance in front of the cleared depth. Beyond it, more and more of the frustum collapses
/// onto depth 1 and is lost: at far/near = 10¹⁴ all of it.
pub const MAX_FAR_OVER_NEAR: f64 = 4_194_304.0;

/// The smallest height of a pixel on the image plane at distance 1, 2·tan(fov/2)/height: 2⁻¹⁸.
/// The GPU receives view-space positions in f32, each with an error of up to about 2⁻²²
/// (four roundings of 2⁻²⁴) relative to its distance d; its image on the screen moves by that
/// error over the pixel's size d·2·tan(fov/2)/height. Vulkan rasterizers decide coverage with
/// at least 4 bits below the pixel (`subPixelPrecisionBits` ≥ 4), so the error must stay
/// under 1/16 pixel: 2⁻²² ≤ 2⁻⁴ · 2·tan(fov/2)/height. For a 480-pixel-high image that is a
/// field of view of at least 0.105°.
pub const MIN_PIXEL_SIZE: f64 = 1.0 / 262_144.0;

/// The largest ratio of a mesh's largest scale factor to its smallest: 2⁶⁰. The normals reach
/// the fragment shader as the normal matrix (scaled so that its largest entry is 1) times the
/// object's normal: along the axis of the largest factor, a vector of length
/// s_min/s_max. `normalize` squares it: (s_min/s_max)² must stay a normal f32 (≥ 2⁻¹²⁶, or the
/// fragment stage, which flushes denormals, makes it 0 and the normal NaN), which is
/// s_max/s_min ≤ 2⁶³; 2⁶⁰ keeps a margin of 8 for interpolated normals, which are shorter.
pub const MAX_SCALE_RATIO: f64 = 1_152_921_504_606_846_976.0;

/// The smallest scale factor: f32's smallest normal number, 2⁻¹²⁶ ≈ 1.1754944e-38. A smaller
/// one is subnormal in the f32 model-view matrix, which the GPU may flush to 0.
pub const MIN_SCALE: f64 = f32::MIN_POSITIVE as f64;

/// Why `far / near` is beyond f32's depth precision, if it is.
pub fn depth_range(near: f64, far: f64) -> Option<String> {
    let ratio = far / near;
    (ratio > MAX_FAR_OVER_NEAR).then(|| {
        let kept = far / (1.0 + (far - near) / near / 4_194_304.0);
        format!(
            "the near/far ratio {:e} leaves no depth precision in f32: every point farther \
             than {} falls onto the depth of the far plane (1.0) and is not drawn; keep \
             far/near ≤ 4194304 (2^22, docs/scenes.md, \"f32 limits\")",
            near / far,
            short(kept),
        )
    })
}

/// Why a field of view of `fov` degrees on an image `height` pixels high has pixels too
/// small for f32 positions, if it has.
pub fn pixel_size(fov: f64, height: u32) -> Option<String> {
    let size = 2.0 * (fov.to_radians() / 2.0).tan() / f64::from(height.max(1));
    (size < MIN_PIXEL_SIZE).then(|| {
        let min_fov = 2.0 * (MIN_PIXEL_SIZE * f64::from(height.max(1)) / 2.0).atan();
        format!(
            "a pixel of this {height}-pixel-high image spans {} of the image plane, \
             less than f32 positions resolve (2^-18): the GPU would place the geometry \
             wrong; the field of view must be at least {}° at this height (docs/scenes.md, \
             \"f32 limits\")",
            short(size),
            short(min_fov.to_degrees()),
        )
    })
}

/// Why a mesh's scale factors are beyond f32, if they are: a factor that is subnormal in f32,
/// or factors too far apart for the normals.
pub fn scale(s: [f64; 3]) -> Option<String> {
    let (min, max) = (
        s.iter().copied().fold(f64::INFINITY, f64::min),
        s.iter().copied().fold(0.0, f64::max),
    );
    if min < MIN_SCALE {
        return Some(format!(
            "the scale factor {min:e} is below f32's smallest normal number \
             (1.1754944e-38): the GPU would flush it to 0 (docs/scenes.md, \"f32 limits\")"
        ));
    }
    (max / min > MAX_SCALE_RATIO).then(|| {
        format!(
            "the scale factors are {:e} apart: the normals along the smallest would square to \
             less than f32's smallest normal number and become NaN on the GPU; keep the \
             largest factor at most 2^60 (1.15e18) times the smallest (docs/scenes.md, \
             \"f32 limits\")",
            max / min
        )
    })
}

/// A number with 4 significant digits, for messages.
fn short(x: f64) -> String {
    let s = format!("{x:.4e}");
    match s.parse::<f64>() {
        Ok(v) if (1e-3..1e6).contains(&v.abs()) => format!("{v}"),
        _ => s,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bounds_are_the_powers_of_two_derived() {
        assert_eq!(MAX_FAR_OVER_NEAR, 2f64.powi(22));
        assert_eq!(MIN_PIXEL_SIZE, 2f64.powi(-18));
        assert_eq!(MAX_SCALE_RATIO, 2f64.powi(60));
        assert_eq!(MIN_SCALE, 2f64.powi(-126));
    }

    #[test]
    fn the_default_camera_is_well_within_them() {
        assert_eq!(depth_range(0.1, 100.0), None);
        assert_eq!(pixel_size(45.0, 480), None);
        assert_eq!(scale([1.0, 1.0, 1.0]), None);
        // At the bounds themselves: accepted.
        assert_eq!(depth_range(100.0 / MAX_FAR_OVER_NEAR, 100.0), None);
        assert_eq!(scale([1.0, MAX_SCALE_RATIO, 1.0]), None);
        assert_eq!(scale([MIN_SCALE, MIN_SCALE, MIN_SCALE]), None);
    }

    #[test]
    fn beyond_them_the_reason_is_given() {
        let why = depth_range(1e-12, 100.0).unwrap();
        assert!(
            why.starts_with("the near/far ratio 1e-14 leaves no depth precision in f32"),
            "{why}"
        );
        let why = pixel_size(1e-30, 480).unwrap();
        assert!(why.contains("at least 0.10491° at this height"), "{why}");
        assert!(why.contains("spans 3.6361e-35 of"), "{why}");
        assert!(scale([1e-45, 1.0, 1.0]).unwrap().contains("1e-45"));
        assert!(scale([1e-20, 1.0, 1.0]).unwrap().contains("1e20 apart"));
    }
}
