//! The cost as the work grows: frame time against the number of point lights and against the
//! pixel count, for the specialized shader and the uber-shader, per-pixel tier.

use luz_scene::Scene;

use crate::plan::Size;

/// The point-light counts of the lights study.
pub const LIGHT_STEPS: [usize; 5] = [1, 4, 16, 64, 256];

/// The sizes of the pixels study, 320×240 to 1920×1080.
pub const PIXEL_STEPS: [Size; 4] = [
    Size {
        width: 320,
        height: 240,
    },
    Size {
        width: 640,
        height: 480,
    },
    Size {
        width: 1280,
        height: 720,
    },
    Size {
        width: 1920,
        height: 1080,
    },
];

/// The name of the lights study's scene in the rows.
pub const LIGHTS_SCENE: &str = "point-lights";

/// The lights study's scene: a floor and three objects under `n` point lights spread on a
/// square grid 1.5 units above the floor, 640 × 480.
pub fn lights_scene(n: usize) -> Scene {
    let mut text = String::from(
        "ambient = [0.05, 0.05, 0.05]\n\
         [camera]\neye = [0, 6, 9]\ntarget = [0, 0, 0]\nfov = 50\nfar = 60\n\
         [[mesh]]\nshape = \"plane\"\nsubdivisions = 8\nscale = [8, 1, 8]\n\
         [mesh.material]\nkd = [0.5, 0.5, 0.5]\nks = [0.3, 0.3, 0.3]\nshininess = 16\n\
         [[mesh]]\nshape = \"sphere\"\ntranslate = [-2.5, 1, 0]\n\
         [mesh.material]\nkd = [0.8, 0.3, 0.2]\nks = [0.6, 0.6, 0.6]\nshininess = 48\n\
         [[mesh]]\nshape = \"cube\"\ntranslate = [2.5, 0.8, 0]\nrotate = [0, 30, 0]\n\
         [mesh.material]\nkd = [0.2, 0.6, 0.3]\nks = [0.6, 0.6, 0.6]\nshininess = 48\n",
    );
    let side = (n as f64).sqrt().ceil().max(1.0) as usize;
    let intensity = (4.0 / n as f64).clamp(0.02, 1.0);
    for i in 0..n {
        let (gx, gz) = ((i % side) as f64, (i / side) as f64);
        let at = |g: f64| -7.0 + 14.0 * (g + 0.5) / side as f64;
        text.push_str(&format!(
            "[[point_light]]\nposition = [{:.4}, 1.5, {:.4}]\nintensity = [{intensity}, {intensity}, {intensity}]\nattenuation = [1, 0.2, 0.2]\n",
            at(gx),
            at(gz)
        ));
    }
    luz_scene::parse_scene(&text, std::path::Path::new("point-lights.toml"))
        .expect("the lights study's scene is valid")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_lights_scene_has_the_lights_asked_for() {
        for n in LIGHT_STEPS {
            assert_eq!(lights_scene(n).lights.len(), n);
        }
    }
}
