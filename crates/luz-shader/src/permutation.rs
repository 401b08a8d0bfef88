//! Permutations: a shader plus the define set it is compiled with.
//!
//! The light shaders take four defines: `NUM_PLIGHTS`, `NUM_DLIGHTS`, `NUM_SLIGHTS` (array
//! lengths, 0 removes the type's code) and `FOG` (0 or 1). A shader that mentions none of them
//! has one permutation, `default`.

use serde::Serialize;

/// The defines a light shader is specialized by, in the order they are written.
pub const LIGHT_DEFINES: [&str; 4] = ["NUM_PLIGHTS", "NUM_DLIGHTS", "NUM_SLIGHTS", "FOG"];

/// The light counts and fog switch of a permutation (or of a scene: what it needs compiled).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub struct LightConfig {
    pub point: u32,
    pub directional: u32,
    pub spot: u32,
    pub fog: bool,
}

impl LightConfig {
    /// The permutation name: `p2-d1-s1-fog`, `p0-d0-s0-nofog`.
    pub fn name(&self) -> String {
        format!(
            "p{}-d{}-s{}-{}",
            self.point,
            self.directional,
            self.spot,
            if self.fog { "fog" } else { "nofog" }
        )
    }

    pub fn defines(&self) -> Vec<(String, String)> {
        let values = [
            self.point.to_string(),
            self.directional.to_string(),
            self.spot.to_string(),
            u32::from(self.fog).to_string(),
        ];
        LIGHT_DEFINES
            .iter()
            .zip(values)
            .map(|(k, v)| (k.to_string(), v))
            .collect()
    }

    /// Every count 0..=max of each light type, times fog off and on.
    pub fn matrix(max_lights: u32) -> Vec<LightConfig> {
        let mut out = Vec::new();
        for point in 0..=max_lights {
            for directional in 0..=max_lights {
                for spot in 0..=max_lights {
                    for fog in [false, true] {
                        out.push(LightConfig {
                            point,
                            directional,
                            spot,
                            fog,
                        });
                    }
                }
            }
        }
        out
    }
}

/// One shader compiled one way.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Permutation {
    /// The entry point, relative to the shader root (`phong.frag`).
    pub shader: String,
    /// `default`, or the light configuration's name.
    pub name: String,
    pub defines: Vec<(String, String)>,
    #[serde(skip)]
    pub lights: Option<LightConfig>,
}

impl Permutation {
    pub fn default_for(shader: &str) -> Permutation {
        Permutation {
            shader: shader.to_string(),
            name: "default".to_string(),
            defines: Vec::new(),
            lights: None,
        }
    }

    pub fn with_lights(shader: &str, lights: LightConfig) -> Permutation {
        Permutation {
            shader: shader.to_string(),
            name: lights.name(),
            defines: lights.defines(),
            lights: Some(lights),
        }
    }

    /// `phong.frag [p2-d1-s1-fog]`
    pub fn label(&self) -> String {
        format!("{} [{}]", self.shader, self.name)
    }
}

/// The permutations of one shader: one if it uses no light define, otherwise the matrix up to
/// `max_lights` of each type plus every `extra` configuration (what scenes need), without repeats.
pub fn permutations_of(
    shader: &str,
    uses_light_defines: bool,
    max_lights: u32,
    extra: &[LightConfig],
) -> Vec<Permutation> {
    if !uses_light_defines {
        return vec![Permutation::default_for(shader)];
    }
    let mut configs = LightConfig::matrix(max_lights);
    for e in extra {
        if !configs.contains(e) {
            configs.push(*e);
        }
    }
    configs
        .into_iter()
        .map(|c| Permutation::with_lights(shader, c))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_matrix_has_128_permutations() {
        let p = permutations_of("phong.frag", true, 3, &[]);
        assert_eq!(p.len(), 128);
        let names: std::collections::BTreeSet<_> = p.iter().map(|p| p.name.clone()).collect();
        assert_eq!(names.len(), 128);
        assert!(names.contains("p0-d0-s0-nofog") && names.contains("p3-d3-s3-fog"));
    }

    #[test]
    fn scenes_widen_the_matrix_without_repeats() {
        let big = LightConfig {
            point: 8,
            directional: 0,
            spot: 0,
            fog: true,
        };
        let inside = LightConfig {
            point: 2,
            directional: 1,
            spot: 1,
            fog: true,
        };
        let p = permutations_of("phong.frag", true, 3, &[big, inside]);
        assert_eq!(p.len(), 129);
        assert_eq!(p.last().unwrap().name, "p8-d0-s0-fog");
        assert_eq!(
            p.last().unwrap().defines,
            vec![
                ("NUM_PLIGHTS".into(), "8".into()),
                ("NUM_DLIGHTS".into(), "0".into()),
                ("NUM_SLIGHTS".into(), "0".into()),
                ("FOG".into(), "1".into()),
            ]
        );
        assert_eq!(permutations_of("phong.vert", false, 3, &[big]).len(), 1);
    }
}
