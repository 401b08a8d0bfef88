//! Quality tiers: how a scene is lit and sampled, from the cheapest to the ground truth.
//!
//! A scene picks one in its `[render]` table (`tier = "vertex"`), the command line overrides it
//! (`--tier`), and `cargo xtask tradeoff` measures all of them side by side.

use std::fmt;
use std::str::FromStr;

/// A quality tier.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, PartialOrd, Ord)]
pub enum Tier {
    /// Gouraud: the model's lighting evaluated per vertex (the same `lighting.glsl` functions)
    /// and the colour interpolated across each triangle.
    Vertex,
    /// Per-pixel Phong in f32: the practical's method, and the default.
    #[default]
    Fragment,
    /// The fragment tier with 4× multisampling.
    Msaa4,
    /// The f64 CPU reference, n × n supersampled: the ground truth.
    Reference,
}

/// How a GPU tier shades: the entry points it draws with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Shading {
    /// Lighting in the vertex stage (`gouraud.vert`, `gouraud.frag`).
    Vertex,
    /// Lighting in the fragment stage (`phong.vert`, `phong.frag`).
    Fragment,
}

/// What a GPU tier asks of the pipeline.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct GpuTier {
    /// Where the lighting is evaluated.
    pub shading: Shading,
    /// Samples per pixel of the colour and depth targets (1 or 4).
    pub samples: u32,
}

impl Tier {
    /// Every tier, cheapest first.
    pub const ALL: [Tier; 4] = [Tier::Vertex, Tier::Fragment, Tier::Msaa4, Tier::Reference];

    /// The name in scene files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Tier::Vertex => "vertex",
            Tier::Fragment => "fragment",
            Tier::Msaa4 => "msaa4",
            Tier::Reference => "reference",
        }
    }

    /// One line on what the tier does.
    pub fn description(self) -> &'static str {
        match self {
            Tier::Vertex => "Gouraud: lighting per vertex, colour interpolated",
            Tier::Fragment => "per-pixel Phong in f32 (the default)",
            Tier::Msaa4 => "per-pixel Phong with 4x multisampling",
            Tier::Reference => "the f64 CPU reference, supersampled",
        }
    }

    /// What the GPU draws for this tier; `None` for the CPU reference.
    pub fn gpu(self) -> Option<GpuTier> {
        let (shading, samples) = match self {
            Tier::Vertex => (Shading::Vertex, 1),
            Tier::Fragment => (Shading::Fragment, 1),
            Tier::Msaa4 => (Shading::Fragment, 4),
            Tier::Reference => return None,
        };
        Some(GpuTier { shading, samples })
    }

    /// The names of every tier, for messages: `vertex, fragment, msaa4, reference`.
    pub fn names() -> String {
        Tier::ALL.map(Tier::name).join(", ")
    }
}

impl fmt::Display for Tier {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A name that is not a tier's.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnknownTier(pub String);

impl fmt::Display for UnknownTier {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "unknown tier {:?}: expected one of {}",
            self.0,
            Tier::names()
        )
    }
}

impl std::error::Error for UnknownTier {}

impl FromStr for Tier {
    type Err = UnknownTier;
    fn from_str(s: &str) -> Result<Tier, UnknownTier> {
        Tier::ALL
            .into_iter()
            .find(|t| t.name() == s)
            .ok_or_else(|| UnknownTier(s.to_string()))
    }
}

impl Shading {
    /// The vertex and fragment entry points of the built-in shaders.
    pub fn entry_points(self) -> (&'static str, &'static str) {
        match self {
            Shading::Vertex => ("gouraud.vert", "gouraud.frag"),
            Shading::Fragment => ("phong.vert", "phong.frag"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_unknown_names_list_the_tiers() {
        for t in Tier::ALL {
            assert_eq!(t.name().parse::<Tier>(), Ok(t));
        }
        let e = "phong".parse::<Tier>().unwrap_err();
        assert_eq!(
            e.to_string(),
            "unknown tier \"phong\": expected one of vertex, fragment, msaa4, reference"
        );
        assert_eq!(Tier::default(), Tier::Fragment);
    }

    #[test]
    fn only_the_reference_is_not_drawn_by_the_gpu() {
        assert_eq!(Tier::Reference.gpu(), None);
        assert_eq!(Tier::Msaa4.gpu().unwrap().samples, 4);
        assert_eq!(Tier::Vertex.gpu().unwrap().shading, Shading::Vertex);
    }
}
