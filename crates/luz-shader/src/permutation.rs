//! Permutations: a shader plus the define set it is compiled with.
//!
//! The light shaders take four defines: `NUM_PLIGHTS`, `NUM_DLIGHTS`, `NUM_SLIGHTS` (array
//! lengths, 0 removes the type's code) and `FOG` (0 or 1). A shader is specialized over the ones
//! it mentions ([`UsedDefines`]) and no others; one that mentions none has one permutation,
//! `default`.

use serde::Serialize;

/// The defines a light shader is specialized by, in the order they are written.
pub const LIGHT_DEFINES: [&str; 4] = ["NUM_PLIGHTS", "NUM_DLIGHTS", "NUM_SLIGHTS", "FOG"];

/// Which of [`LIGHT_DEFINES`] a shader mentions, in that order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub struct UsedDefines(pub [bool; 4]);

impl UsedDefines {
    pub const ALL: UsedDefines = UsedDefines([true; 4]);

    pub fn none(&self) -> bool {
        !self.0.iter().any(|&u| u)
    }

    /// `lights` with the counts of unused defines set to 0 and fog off (what the shader
    /// compiles the same whatever they are).
    pub fn project(&self, lights: LightConfig) -> LightConfig {
        let [p, d, s, f] = self.0;
        LightConfig {
            point: if p { lights.point } else { 0 },
            directional: if d { lights.directional } else { 0 },
            spot: if s { lights.spot } else { 0 },
            fog: f && lights.fog,
        }
    }
}

/// The light counts and fog switch of a permutation (or of a scene: what it needs compiled).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub struct LightConfig {
    pub point: u32,
    pub directional: u32,
    pub spot: u32,
    pub fog: bool,
}

impl LightConfig {
    /// The permutation name over all four defines: `p2-d1-s1-fog`, `p0-d0-s0-nofog`.
    pub fn name(&self) -> String {
        self.name_over(UsedDefines::ALL)
    }

    /// The name over the defines a shader uses: `p2-d1-s1-fog`, or `p2` for a shader that
    /// mentions only `NUM_PLIGHTS`.
    pub fn name_over(&self, used: UsedDefines) -> String {
        let parts = [
            format!("p{}", self.point),
            format!("d{}", self.directional),
            format!("s{}", self.spot),
            (if self.fog { "fog" } else { "nofog" }).to_string(),
        ];
        parts
            .into_iter()
            .zip(used.0)
            .filter_map(|(part, u)| u.then_some(part))
            .collect::<Vec<_>>()
            .join("-")
    }

    /// All four defines with their values.
    pub fn defines(&self) -> Vec<(String, String)> {
        self.defines_over(UsedDefines::ALL)
    }

    /// The defines a shader uses, with their values.
    pub fn defines_over(&self, used: UsedDefines) -> Vec<(String, String)> {
        let values = [
            self.point.to_string(),
            self.directional.to_string(),
            self.spot.to_string(),
            u32::from(self.fog).to_string(),
        ];
        LIGHT_DEFINES
            .iter()
            .zip(values)
            .zip(used.0)
            .filter(|(_, u)| *u)
            .map(|((k, v), _)| (k.to_string(), v))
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

    /// The permutation of a shader that uses `used` for `lights` (projected onto `used`).
    pub fn with_lights(shader: &str, used: UsedDefines, lights: LightConfig) -> Permutation {
        if used.none() {
            return Permutation::default_for(shader);
        }
        let lights = used.project(lights);
        Permutation {
            shader: shader.to_string(),
            name: lights.name_over(used),
            defines: lights.defines_over(used),
            lights: Some(lights),
        }
    }

    /// `phong.frag [p2-d1-s1-fog]`
    pub fn label(&self) -> String {
        format!("{} [{}]", self.shader, self.name)
    }
}

/// The permutations of one shader: one if it uses no light define, otherwise the matrix up to
/// `max_lights` of each type it uses, plus every `extra` configuration (what scenes need),
/// without repeats.
pub fn permutations_of(
    shader: &str,
    used: UsedDefines,
    max_lights: u32,
    extra: &[LightConfig],
) -> Vec<Permutation> {
    if used.none() {
        return vec![Permutation::default_for(shader)];
    }
    let mut configs: Vec<LightConfig> = Vec::new();
    for c in LightConfig::matrix(max_lights).iter().chain(extra) {
        let c = used.project(*c);
        if !configs.contains(&c) {
            configs.push(c);
        }
    }
    configs
        .into_iter()
        .map(|c| Permutation::with_lights(shader, used, c))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_matrix_has_128_permutations() {
        let p = permutations_of("phong.frag", UsedDefines::ALL, 3, &[]);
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
        let p = permutations_of("phong.frag", UsedDefines::ALL, 3, &[big, inside]);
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
        assert_eq!(
            permutations_of("phong.vert", UsedDefines::default(), 3, &[big]).len(),
            1
        );
    }

    #[test]
    fn a_shader_is_specialized_over_the_defines_it_uses_only() {
        let point_only = UsedDefines([true, false, false, false]);
        let big = LightConfig {
            point: 8,
            directional: 2,
            spot: 0,
            fog: true,
        };
        let p = permutations_of("points.frag", point_only, 3, &[big]);
        let names: Vec<&str> = p.iter().map(|p| p.name.as_str()).collect();
        assert_eq!(names, ["p0", "p1", "p2", "p3", "p8"]);
        assert_eq!(
            p[4].defines,
            vec![("NUM_PLIGHTS".to_string(), "8".to_string())]
        );
        let fog_only = UsedDefines([false, false, false, true]);
        let names: Vec<String> = permutations_of("fog.frag", fog_only, 3, &[])
            .into_iter()
            .map(|p| p.name)
            .collect();
        assert_eq!(names, ["nofog", "fog"]);
    }
}
