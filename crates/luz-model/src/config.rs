//! [`LightConfig`]: the light counts and fog switch of a shader permutation, or of a scene
//! (what it needs compiled).

use crate::kinds::{FOG_DEFINE, KINDS, LightKind, ViewLight, ViewLights};

/// How many lights of each kind, and whether there is fog.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub struct LightConfig {
    counts: [u32; LightKind::COUNT],
    /// Exponential-squared fog.
    pub fog: bool,
}

impl LightConfig {
    /// No light, no fog.
    pub const fn none() -> LightConfig {
        LightConfig {
            counts: [0; LightKind::COUNT],
            fog: false,
        }
    }

    /// The number of lights of `kind`.
    pub const fn count(&self, kind: LightKind) -> u32 {
        self.counts[kind.index()]
    }

    /// The counts in [`LightKind`] order.
    pub const fn counts(&self) -> [u32; LightKind::COUNT] {
        self.counts
    }

    /// Whether every kind's count is at most `max`'s (the fog is not compared): a shader
    /// compiled at `max` with run-time counts (the uber-shader) can draw these lights.
    pub fn within(&self, max: LightConfig) -> bool {
        LightKind::ALL
            .iter()
            .all(|&k| self.count(k) <= max.count(k))
    }

    /// This configuration with `n` lights of `kind`.
    pub const fn with(mut self, kind: LightKind, n: u32) -> LightConfig {
        self.counts[kind.index()] = n;
        self
    }

    /// This configuration with fog on or off.
    pub const fn with_fog(mut self, fog: bool) -> LightConfig {
        self.fog = fog;
        self
    }

    /// The permutation name over every define: `p2-d1-s1-fog`, `p0-d0-s0-nofog`.
    pub fn name(&self) -> String {
        self.name_over(|_| true, true)
    }

    /// The permutation name over the defines a shader uses: the kinds `used` selects (see
    /// [`name_parts`]), and the fog part when `fog` is used: `p2-d1-s1-fog`, or `p2`.
    pub fn name_over(&self, used: impl Fn(LightKind) -> bool, fog: bool) -> String {
        let mut parts = name_parts(self, used);
        if fog {
            parts.push(fog_name(self.fog).to_string());
        }
        parts.join("-")
    }

    /// Every define with its value: the kinds' counts, then `FOG`.
    pub fn defines(&self) -> Vec<(String, String)> {
        self.defines_over(|_| true, true)
    }

    /// The defines a shader uses, with their values: the count of each kind `used` selects,
    /// then `FOG` when `fog` is used.
    pub fn defines_over(
        &self,
        used: impl Fn(LightKind) -> bool,
        fog: bool,
    ) -> Vec<(String, String)> {
        let mut out: Vec<(String, String)> = KINDS
            .iter()
            .filter(|k| used(k.kind))
            .map(|k| (k.define.to_string(), self.count(k.kind).to_string()))
            .collect();
        if fog {
            out.push((FOG_DEFINE.to_string(), u32::from(self.fog).to_string()));
        }
        out
    }

    /// The configuration of these lights (one kind each), with fog or not.
    pub fn counting(kinds: impl IntoIterator<Item = LightKind>, fog: bool) -> LightConfig {
        let mut config = LightConfig::none().with_fog(fog);
        for k in kinds {
            config = config.with(k, config.count(k) + 1);
        }
        config
    }

    /// Every configuration with 0..=max lights of each kind, times fog off and on, in order
    /// (the first kind varies slowest, fog fastest).
    pub fn matrix(max_lights: u32) -> Vec<LightConfig> {
        let mut out = vec![LightConfig::none()];
        for kind in LightKind::ALL {
            out = out
                .into_iter()
                .flat_map(|c| (0..=max_lights).map(move |n| c.with(kind, n)))
                .collect();
        }
        out.into_iter()
            .flat_map(|c| [c.with_fog(false), c.with_fog(true)])
            .collect()
    }
}

/// The light parts of a permutation name, over the kinds `used` selects: `p2`, `d1` … A kind
/// whose row says `always_named` (the practical's three) is named with any count, `p0`; a kind
/// added later only when there are lights of it, so that adding a kind renames no existing
/// permutation (unless it would leave no part at all).
pub fn name_parts(config: &LightConfig, used: impl Fn(LightKind) -> bool) -> Vec<String> {
    parts_over(&KINDS, config, used)
}

/// [`name_parts`] over a given table.
fn parts_over(
    kinds: &[crate::kinds::KindInfo],
    config: &LightConfig,
    used: impl Fn(LightKind) -> bool,
) -> Vec<String> {
    let part = |k: &crate::kinds::KindInfo| format!("{}{}", k.prefix, config.count(k.kind));
    let used: Vec<&crate::kinds::KindInfo> = kinds.iter().filter(|k| used(k.kind)).collect();
    let named: Vec<String> = used
        .iter()
        .filter(|k| k.always_named || config.count(k.kind) > 0)
        .map(|k| part(k))
        .collect();
    if named.is_empty() {
        used.iter().map(|k| part(k)).collect()
    } else {
        named
    }
}

/// The fog part of a permutation name.
pub fn fog_name(fog: bool) -> &'static str {
    if fog { "fog" } else { "nofog" }
}

impl ViewLights {
    /// The configuration these lights need, with fog or not.
    pub fn config(&self, fog: bool) -> LightConfig {
        LightConfig::counting(self.iter().map(ViewLight::kind), fog)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_defines_follow_the_table() {
        let c = LightConfig::none()
            .with(LightKind::Point, 2)
            .with(LightKind::Directional, 1)
            .with(LightKind::Spot, 1)
            .with_fog(true);
        assert_eq!(c.name(), "p2-d1-s1-fog");
        assert_eq!(LightConfig::none().name(), "p0-d0-s0-nofog");
        assert_eq!(
            c.defines(),
            [
                ("NUM_PLIGHTS", "2"),
                ("NUM_DLIGHTS", "1"),
                ("NUM_SLIGHTS", "1"),
                ("FOG", "1")
            ]
            .map(|(a, b)| (a.to_string(), b.to_string()))
        );
    }

    #[test]
    fn a_kind_added_later_is_named_only_when_it_has_lights() {
        // The table as if spot lights had been added after the practical.
        let later = |k: &crate::kinds::KindInfo| crate::kinds::KindInfo {
            always_named: k.always_named && k.kind != LightKind::Spot,
            ..*k
        };
        let table = KINDS.each_ref().map(later);
        let c = LightConfig::none().with(LightKind::Point, 2);
        assert_eq!(parts_over(&table, &c, |_| true), ["p2", "d0"]);
        let c = c.with(LightKind::Spot, 1);
        assert_eq!(parts_over(&table, &c, |_| true), ["p2", "d0", "s1"]);
        // A shader that uses only the later kind, with none of it, still has a name.
        let spot_only = |k| k == LightKind::Spot;
        assert_eq!(parts_over(&table, &LightConfig::none(), spot_only), ["s0"]);
    }

    #[test]
    fn the_matrix_is_every_combination_in_order() {
        let m = LightConfig::matrix(3);
        assert_eq!(m.len(), 128);
        let mut sorted = m.clone();
        sorted.sort();
        assert_eq!(
            m, sorted,
            "the matrix is in the order of the old nested loops"
        );
        sorted.dedup();
        assert_eq!(sorted.len(), 128);
    }
}
