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
    /// An approximation of the lighting on top of the tier, if any.
    pub approximation: Option<Approximation>,
}

/// An approximation a user would reach for, on top of a per-pixel tier, each with its error
/// measured by `cargo xtask tradeoff`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Approximation {
    /// Light culling with a stated bound: a point or spot light whose whole contribution
    /// Il·(kd + ks)·fatt is below ε = 0.25/255 at a fragment is skipped there.
    Cull,
    /// Blinn-Phong: N·H with the exponent times 4 in place of Phong's R·V.
    BlinnPhong,
    /// f16 arithmetic in the lighting (`phong_half.frag`), where the device has it.
    Half,
}

/// The culling bound ε of [`Approximation::Cull`]: a skipped light changes a channel by less
/// than this (`CULL_EPSILON` in lighting.glsl).
pub const CULL_EPSILON: f64 = 0.25 / 255.0;

impl Approximation {
    /// Every approximation.
    pub const ALL: [Approximation; 3] = [
        Approximation::Cull,
        Approximation::BlinnPhong,
        Approximation::Half,
    ];

    /// The name in scene files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Approximation::Cull => "cull",
            Approximation::BlinnPhong => "blinn-phong",
            Approximation::Half => "half",
        }
    }

    /// The fragment shader that implements it.
    pub fn fragment_shader(self) -> &'static str {
        match self {
            Approximation::Cull => "phong_cull.frag",
            Approximation::BlinnPhong => "phong_blinn.frag",
            Approximation::Half => "phong_half.frag",
        }
    }

    /// What the device must have to draw it, beyond what every tier needs: `Some("SHADER_F16")`
    /// for half precision (wgpu's name of the feature).
    pub fn required_feature(self) -> Option<&'static str> {
        match self {
            Approximation::Half => Some("SHADER_F16"),
            _ => None,
        }
    }

    /// The names of every approximation, for messages.
    pub fn names() -> String {
        Approximation::ALL.map(Approximation::name).join(", ")
    }
}

impl fmt::Display for Approximation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Approximation {
    type Err = String;
    fn from_str(s: &str) -> Result<Approximation, String> {
        Approximation::ALL
            .into_iter()
            .find(|a| a.name() == s)
            .ok_or_else(|| {
                format!(
                    "unknown approximation {s:?}: expected one of {}",
                    Approximation::names()
                )
            })
    }
}

impl GpuTier {
    /// The tier with `approximation` on top.
    pub fn with(self, approximation: Option<Approximation>) -> GpuTier {
        GpuTier {
            approximation,
            ..self
        }
    }

    /// The vertex and fragment entry points of the built-in shaders; `Err` says why a
    /// combination has none (an approximation on the vertex tier).
    pub fn entry_points(self) -> Result<(&'static str, &'static str), String> {
        let (vertex, fragment) = self.shading.entry_points();
        match (self.approximation, self.shading) {
            (None, _) => Ok((vertex, fragment)),
            (Some(a), Shading::Fragment) => Ok((vertex, a.fragment_shader())),
            (Some(a), Shading::Vertex) => Err(format!(
                "the {a} approximation applies to the per-pixel tiers (fragment, msaa4), not to \
                 the vertex tier"
            )),
        }
    }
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
        Some(GpuTier {
            shading,
            samples,
            approximation: None,
        })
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
    fn approximations_have_shaders_on_the_per_pixel_tiers_only() {
        let fragment = Tier::Fragment.gpu().unwrap();
        assert_eq!(
            fragment.with(Some(Approximation::Cull)).entry_points(),
            Ok(("phong.vert", "phong_cull.frag"))
        );
        assert!(
            Tier::Vertex
                .gpu()
                .unwrap()
                .with(Some(Approximation::BlinnPhong))
                .entry_points()
                .is_err()
        );
        assert_eq!(
            fragment.with(Some(Approximation::Half)).entry_points(),
            Ok(("phong.vert", "phong_half.frag"))
        );
        assert_eq!(Approximation::Half.required_feature(), Some("SHADER_F16"));
        for a in Approximation::ALL {
            assert_eq!(a.name().parse::<Approximation>(), Ok(a));
        }
        assert!(
            "fast"
                .parse::<Approximation>()
                .unwrap_err()
                .contains("cull, blinn-phong, half")
        );
    }

    #[test]
    fn only_the_reference_is_not_drawn_by_the_gpu() {
        assert_eq!(Tier::Reference.gpu(), None);
        assert_eq!(Tier::Msaa4.gpu().unwrap().samples, 4);
        assert_eq!(Tier::Vertex.gpu().unwrap().shading, Shading::Vertex);
    }
}
