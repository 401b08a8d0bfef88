//! The scene file as TOML gives it, every value with its byte span: `RawScene` and its
//! tables, as serde reads them (unknown fields refused). The light kinds' tables are those of
//! [`lights::light_tables`]; the rest of the conversion to a [`crate::Scene`] is `convert`'s.

use std::ops::Range;

use luz_model::LightKind;
use serde::Deserialize;
use toml::Spanned;

use crate::lights::{self, Light};
use crate::value::{Checker, RawVector, SceneResult};

/// `RawScene`, with one `[[key]]` field per light kind of [`lights::light_tables`] (the scene
/// definition of the kinds), and the conversion of all the lights.
macro_rules! raw_scene {
    ($($key:ident: $raw:ty => $kind:expr,)*) => {
        #[derive(Deserialize)]
        #[serde(deny_unknown_fields)]
        pub(crate) struct RawScene {
            pub(crate) ambient: Option<RawVector>,
            pub(crate) image: Option<Spanned<RawImage>>,
            pub(crate) camera: Option<Spanned<RawCamera>>,
            #[serde(default)]
            pub(crate) mesh: Vec<Spanned<RawMesh>>,
            $(
                #[serde(default)]
                pub(crate) $key: Vec<Spanned<$raw>>,
            )*
            pub(crate) fog: Option<Spanned<RawFog>>,
            pub(crate) render: Option<Spanned<RawRender>>,
        }

        impl RawScene {
            /// Every light, kind by kind, with the span of its table.
            pub(crate) fn lights(
                &self,
                check: &Checker<'_>,
            ) -> SceneResult<Vec<(Light, Range<usize>)>> {
                let mut out = Vec::new();
                $(lights::convert_all(check, $kind, &self.$key, &mut out)?;)*
                Ok(out)
            }
        }

        /// The TOML key of each kind, as `RawScene` spells it.
        #[cfg(test)]
        const RAW_LIGHT_KEYS: &[(&str, LightKind)] = &[$((stringify!($key), $kind)),*];
    };
}
lights::light_tables!(raw_scene);

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawImage {
    pub(crate) width: Option<Spanned<u32>>,
    pub(crate) height: Option<Spanned<u32>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawCamera {
    pub(crate) eye: Option<RawVector>,
    pub(crate) target: Option<RawVector>,
    pub(crate) up: Option<RawVector>,
    pub(crate) fov: Option<Spanned<f64>>,
    pub(crate) near: Option<Spanned<f64>>,
    pub(crate) far: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawMesh {
    pub(crate) shape: Spanned<String>,
    pub(crate) segments: Option<Spanned<u32>>,
    pub(crate) rings: Option<Spanned<u32>>,
    pub(crate) subdivisions: Option<Spanned<u32>>,
    pub(crate) translate: Option<RawVector>,
    pub(crate) rotate: Option<RawVector>,
    pub(crate) scale: Option<RawVector>,
    pub(crate) material: Spanned<RawMaterial>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawMaterial {
    pub(crate) ka: Option<RawVector>,
    pub(crate) kd: RawVector,
    pub(crate) ks: Option<RawVector>,
    pub(crate) shininess: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawFog {
    pub(crate) density: Spanned<f64>,
    pub(crate) color: Option<RawVector>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawRender {
    pub(crate) tier: Option<Spanned<String>>,
    pub(crate) approximation: Option<Spanned<String>>,
    pub(crate) supersample: Option<Spanned<u32>>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_scene_keys_are_the_tables() {
        let keys: Vec<(&str, LightKind)> = RAW_LIGHT_KEYS.to_vec();
        let table: Vec<(&str, LightKind)> = luz_model::KINDS
            .iter()
            .map(|k| (k.scene_key, k.kind))
            .collect();
        assert_eq!(
            keys, table,
            "lights::light_tables! and luz-model's KINDS disagree"
        );
    }
}
