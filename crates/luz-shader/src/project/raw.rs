//! `luz.toml` as TOML gives it: every table with its known keys only (an unknown key is
//! refused by name), and the values whose checks need a place kept with their span.

use std::fmt;
use std::marker::PhantomData;

use serde::Deserialize;
use serde::de::{Deserializer, MapAccess, Visitor};
use toml::Spanned;

/// The whole file.
#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
pub struct RawProject {
    /// What the shaders are validated for: `spirv`, `wgsl`, `glsl`.
    pub targets: Option<Spanned<Vec<Spanned<String>>>>,
    /// The Vulkan environment: `vulkan1.0` … `vulkan1.3`.
    pub target_env: Option<Spanned<String>>,
    /// The GLSL of the `glsl` target: `es300` … `es320`, `gl330` … `gl460`.
    pub glsl: Option<Spanned<String>>,
    /// Scene files (globs) whose light configurations are checked too.
    #[serde(default)]
    pub scenes: Vec<Spanned<String>>,
    #[serde(default)]
    pub shaders: RawShaders,
    #[serde(default)]
    pub permutations: Vec<Spanned<RawRule>>,
    pub snapshots: Option<Spanned<RawSnapshots>>,
}

/// `[shaders]`.
#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
pub struct RawShaders {
    pub root: Option<Spanned<String>>,
    pub roots: Option<Spanned<Vec<Spanned<String>>>>,
    #[serde(default)]
    pub exclude: Vec<Spanned<String>>,
    #[serde(default)]
    pub include: Vec<Spanned<String>>,
    #[serde(default)]
    pub defines: Ordered<Spanned<toml::Value>>,
    #[serde(default)]
    pub stages: Ordered<Spanned<String>>,
}

/// One `[[permutations]]`.
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct RawRule {
    pub shaders: Spanned<OneOrMany>,
    pub lights: Option<Spanned<i64>>,
    #[serde(default)]
    pub axes: Ordered<Spanned<toml::Value>>,
    #[serde(default)]
    pub skip: Vec<Spanned<Ordered<Spanned<toml::Value>>>>,
}

/// `[snapshots]`.
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct RawSnapshots {
    pub dir: Spanned<String>,
    #[serde(default)]
    pub select: Vec<Spanned<RawSelect>>,
}

/// One `[[snapshots.select]]`: the permutations of the shaders a glob matches, all of them or
/// the one named.
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct RawSelect {
    pub shader: Spanned<String>,
    pub permutation: Option<Spanned<String>>,
}

/// A glob, or a list of them.
#[derive(Deserialize, Debug)]
#[serde(untagged)]
pub enum OneOrMany {
    One(String),
    Many(Vec<String>),
}

impl OneOrMany {
    pub fn items(&self) -> Vec<&str> {
        match self {
            OneOrMany::One(s) => vec![s.as_str()],
            OneOrMany::Many(v) => v.iter().map(String::as_str).collect(),
        }
    }
}

/// A TOML table read as its entries in the order written, each key with its span.
#[derive(Debug)]
pub struct Ordered<V>(pub Vec<(Spanned<String>, V)>);

impl<V> Default for Ordered<V> {
    fn default() -> Self {
        Ordered(Vec::new())
    }
}

impl<'de, V: Deserialize<'de>> Deserialize<'de> for Ordered<V> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Entries<V>(PhantomData<V>);
        impl<'de, V: Deserialize<'de>> Visitor<'de> for Entries<V> {
            type Value = Ordered<V>;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a table")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
                let mut out = Vec::new();
                while let Some(key) = map.next_key::<Spanned<String>>()? {
                    out.push((key, map.next_value()?));
                }
                Ok(Ordered(out))
            }
        }
        d.deserialize_map(Entries(PhantomData))
    }
}
