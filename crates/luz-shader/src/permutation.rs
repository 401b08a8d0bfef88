//! Permutations: a shader plus the define set it is compiled with.
//!
//! The light shaders take one count define per light kind (`NUM_PLIGHTS`, `NUM_DLIGHTS`,
//! `NUM_SLIGHTS`: array lengths, 0 removes the kind's code; the list is luz-model's table of
//! kinds) and `FOG` (0 or 1). A shader is specialized over the ones it mentions
//! ([`UsedDefines`]) and no others; one that mentions none has one permutation, `default`.

use luz_model::{FOG_DEFINE, KINDS, LightConfig, LightKind};
use serde::Serialize;

/// The defines a light shader is specialized by, in the order they are written: each light
/// kind's count (in the table's order), then `FOG`.
pub fn light_defines() -> impl Iterator<Item = &'static str> {
    KINDS.iter().map(|k| k.define).chain([FOG_DEFINE])
}

/// Which light defines a shader mentions: each light kind's count define, and `FOG`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub struct UsedDefines {
    /// The count define of each kind, in [`LightKind`] order.
    pub kinds: [bool; LightKind::COUNT],
    /// `FOG`.
    pub fog: bool,
}

impl UsedDefines {
    /// Every light define.
    pub const ALL: UsedDefines = UsedDefines {
        kinds: [true; LightKind::COUNT],
        fog: true,
    };

    /// The defines for which `mentions(define)` is true.
    pub fn from_fn(mentions: impl Fn(&str) -> bool) -> UsedDefines {
        UsedDefines {
            kinds: LightKind::ALL.map(|k| mentions(k.info().define)),
            fog: mentions(FOG_DEFINE),
        }
    }

    /// Whether the shader mentions none of the light defines (it has one permutation).
    pub fn is_empty(&self) -> bool {
        !self.fog && !self.kinds.iter().any(|&u| u)
    }

    /// Whether the shader mentions `kind`'s count define.
    pub fn uses(&self, kind: LightKind) -> bool {
        self.kinds[kind.index()]
    }

    /// `lights` with the counts of unused defines set to 0 and fog off (what the shader
    /// compiles the same whatever they are).
    pub fn project(&self, lights: LightConfig) -> LightConfig {
        let mut out = LightConfig::none().with_fog(self.fog && lights.fog);
        for kind in LightKind::ALL {
            if self.uses(kind) {
                out = out.with(kind, lights.count(kind));
            }
        }
        out
    }

    /// The permutation name over the defines used: `p2-d1-s1-fog`, or `p2` for a shader that
    /// mentions only `NUM_PLIGHTS`.
    pub fn name_of(&self, lights: LightConfig) -> String {
        lights.name_over(|k| self.uses(k), self.fog)
    }

    /// The defines used, with their values.
    pub fn defines_of(&self, lights: LightConfig) -> Vec<(String, String)> {
        lights.defines_over(|k| self.uses(k), self.fog)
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
    /// The light defines the shader's own files set unconditionally (`#define NUM_PLIGHTS 2`):
    /// not written by luz, not spanned by the matrix, shown with the permutation.
    pub fixed: Vec<(String, String)>,
    #[serde(skip)]
    pub lights: Option<LightConfig>,
}

impl Permutation {
    pub fn default_for(shader: &str) -> Permutation {
        Permutation {
            shader: shader.to_string(),
            name: "default".to_string(),
            defines: Vec::new(),
            fixed: Vec::new(),
            lights: None,
        }
    }

    /// The permutation of a shader that uses `used` for `lights` (projected onto `used`).
    pub fn with_lights(shader: &str, used: UsedDefines, lights: LightConfig) -> Permutation {
        if used.is_empty() {
            return Permutation::default_for(shader);
        }
        let lights = used.project(lights);
        Permutation {
            shader: shader.to_string(),
            name: used.name_of(lights),
            defines: used.defines_of(lights),
            fixed: Vec::new(),
            lights: Some(lights),
        }
    }

    /// The same permutation of a shader whose files set `fixed` themselves: its light
    /// configuration then holds the counts the file chose (those that are plain numbers).
    pub fn fixed_by_file(mut self, fixed: Vec<(String, String)>) -> Permutation {
        if fixed.is_empty() {
            return self;
        }
        let mut lights = self.lights.unwrap_or_else(LightConfig::none);
        for (define, value) in &fixed {
            let Ok(n) = value.parse::<u32>() else {
                continue;
            };
            if define == FOG_DEFINE {
                lights = lights.with_fog(n != 0);
            } else if let Some(kind) = LightKind::ALL
                .into_iter()
                .find(|k| k.info().define == define)
            {
                lights = lights.with(kind, n);
            }
        }
        self.lights = Some(lights);
        self.fixed = fixed;
        self
    }

    /// The permutation with the user's `defines` (`-D`) added. A define luz already sets for
    /// it (a light count the matrix spans) is refused: the matrix, not the user, sets it.
    pub fn with_user_defines(self, defines: &[(String, String)]) -> Result<Permutation, String> {
        self.with_defines_from("-D", defines)
    }

    /// [`Permutation::with_user_defines`], for defines that `source` gives (`-D`, or a project
    /// file's `[shaders] defines`), named so in a refusal.
    pub fn with_defines_from(
        mut self,
        source: &str,
        defines: &[(String, String)],
    ) -> Result<Permutation, String> {
        for (name, value) in defines {
            if self.defines.iter().any(|(d, _)| d == name) {
                let how = if light_defines().any(|d| d == name) {
                    format!(
                        "choose the counts with --max-lights, or fix them in the shader with `#define {name} N`"
                    )
                } else {
                    "it is a permutation axis of luz.toml: give its values there".to_string()
                };
                return Err(format!(
                    "{source} {name}: luz sets `{name}` in each permutation of {} ({how})",
                    self.shader
                ));
            }
            self.defines.push((name.clone(), value.clone()));
        }
        Ok(self)
    }

    /// The permutation at one combination of a project's own axes (`[("USE_SHADOWS", "1")]`):
    /// their defines added, and its name theirs (`USE_SHADOWS=1`), after the light counts'
    /// (`p2-fog,USE_SHADOWS=1`). No axes leave it as it is.
    pub fn with_axes(mut self, combination: &[(String, String)]) -> Permutation {
        if combination.is_empty() {
            return self;
        }
        let own: Vec<String> = combination
            .iter()
            .map(|(k, v)| format!("{k}={v}"))
            .collect();
        self.name = if self.lights.is_none() {
            own.join(",")
        } else {
            format!("{},{}", self.name, own.join(","))
        };
        self.defines.extend(combination.iter().cloned());
        self
    }

    /// `phong.frag [p2-d1-s1-fog]`
    pub fn label(&self) -> String {
        format!("{} [{}]", self.shader, self.name)
    }
}

/// `-D NAME[=VALUE]`: NAME a GLSL identifier, VALUE one line (1 when not given).
pub fn parse_define(s: &str) -> Result<(String, String), String> {
    let (name, value) = s.split_once('=').unwrap_or((s, "1"));
    let identifier = name.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_')
        && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
    if !identifier {
        return Err(format!(
            "`{name}` is not a macro name: NAME[=VALUE] with NAME letters, digits and `_`, not starting with a digit"
        ));
    }
    if value.len() > crate::limits::MAX_DEFINE_BYTES {
        return Err(format!(
            "the value of `{name}` is {} bytes, more than a define may be ({})",
            value.len(),
            crate::limits::MAX_DEFINE_BYTES
        ));
    }
    if value.chars().any(|c| c.is_control() && c != '\t') {
        return Err(format!(
            "the value of `{name}` must be one line, without control characters"
        ));
    }
    // GLSL's character set (GLSL 4.60 §3.1): no strings, no `@`, `$`, `'`, `` ` ``, nothing
    // outside ASCII. Such a value would be refused inside the shader, at no place of its own.
    if let Some(c) = value
        .chars()
        .find(|&c| !c.is_ascii() || matches!(c, '"' | '\'' | '@' | '$' | '`'))
    {
        return Err(format!(
            "the value of `{name}` holds `{c}`, which GLSL cannot read outside a comment (it has no strings)"
        ));
    }
    // Written as `#define NAME VALUE` on a line of its own: a final `\` would join the
    // shader's next line to it, a `/*` comment the shader out.
    if value.trim_end().ends_with('\\') || value.contains("/*") {
        return Err(format!(
            "the value of `{name}` may not end with `\\` nor open a `/*` comment: it would reach into the shader's own lines"
        ));
    }
    Ok((name.to_string(), value.to_string()))
}

/// The permutations of one shader: one if it uses no light define, otherwise the matrix up to
/// `max_lights` of each kind it uses, plus every `extra` configuration (what scenes need),
/// without repeats.
pub fn permutations_of(
    shader: &str,
    used: UsedDefines,
    max_lights: u32,
    extra: &[LightConfig],
) -> Vec<Permutation> {
    if used.is_empty() {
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
    fn a_define_is_a_name_and_a_value_of_one_line() {
        assert_eq!(
            parse_define("USE_NORMAL_MAP"),
            Ok(("USE_NORMAL_MAP".into(), "1".into()))
        );
        assert_eq!(
            parse_define("MAX_BONES=64"),
            Ok(("MAX_BONES".into(), "64".into()))
        );
        assert_eq!(parse_define("EMPTY="), Ok(("EMPTY".into(), String::new())));
        assert!(parse_define("2X").unwrap_err().contains("not a macro name"));
        assert!(
            parse_define("A-B=1")
                .unwrap_err()
                .contains("not a macro name")
        );
        assert!(parse_define("").unwrap_err().contains("not a macro name"));
        for value in ["F=\"x\"", "F='x'", "F=a@b", "F=é"] {
            assert!(
                parse_define(value).unwrap_err().contains("cannot read"),
                "{value}"
            );
        }
        assert!(
            parse_define("A=1\n#define B")
                .unwrap_err()
                .contains("one line")
        );
        assert!(
            parse_define("A=1.0\u{b}")
                .unwrap_err()
                .contains("control characters")
        );
        assert!(
            parse_define("A=1.0\\")
                .unwrap_err()
                .contains("may not end with")
        );
        assert!(parse_define("A=1 /*").unwrap_err().contains("/*"));
        assert_eq!(parse_define("A=x // y").unwrap().1, "x // y");
        assert!(
            parse_define(&format!("A={}", "1".repeat(5000)))
                .unwrap_err()
                .contains("more than a define may be")
        );
    }

    use LightKind::{Directional, Point, Spot};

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
        let big = LightConfig::none().with(Point, 8).with_fog(true);
        let inside = LightConfig::none()
            .with(Point, 2)
            .with(Directional, 1)
            .with(Spot, 1)
            .with_fog(true);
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
        let point_only = UsedDefines::from_fn(|d| d == "NUM_PLIGHTS");
        let big = LightConfig::none()
            .with(Point, 8)
            .with(Directional, 2)
            .with_fog(true);
        let p = permutations_of("points.frag", point_only, 3, &[big]);
        let names: Vec<&str> = p.iter().map(|p| p.name.as_str()).collect();
        assert_eq!(names, ["p0", "p1", "p2", "p3", "p8"]);
        assert_eq!(
            p[4].defines,
            vec![("NUM_PLIGHTS".to_string(), "8".to_string())]
        );
        let fog_only = UsedDefines::from_fn(|d| d == "FOG");
        let names: Vec<String> = permutations_of("fog.frag", fog_only, 3, &[])
            .into_iter()
            .map(|p| p.name)
            .collect();
        assert_eq!(names, ["nofog", "fog"]);
    }

    #[test]
    fn the_light_defines_are_the_tables() {
        let d: Vec<&str> = light_defines().collect();
        assert_eq!(d, ["NUM_PLIGHTS", "NUM_DLIGHTS", "NUM_SLIGHTS", "FOG"]);
    }
}
