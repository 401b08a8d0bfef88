//! What the function probe's samples are: one input struct per function of `lighting.glsl`,
//! whose fields, in order, are the floats `probe.glsl` reads from its sample's `x` (a `[f32; 3]`
//! is a vec3 the shader reads as three floats). Their layout in the storage buffer is derived
//! by encase (std430: floats and float arrays pack without padding), so the struct is the one
//! statement of where each input is; each field also carries the name the probe's report
//! gives it.

use encase::ShaderType;
use encase::internal::WriteInto;
use luz_model::LightKind;
use luz_model::gpu::storage_bytes;

/// The floats of one sample (`PROBE_ARGS` of `probe.glsl`).
pub const PROBE_ARGS: usize = 32;

/// The function a sample evaluates. Its inputs are [`FunctionInput`]'s.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ProbeFunction {
    /// `distanceAttenuation`.
    Attenuation,
    /// `specularFactor`.
    Specular,
    /// `insideCone`.
    Cone,
    /// `applyFog`.
    Fog,
    /// A kind's light term: the table's `shade_function` (`shadePLight` ...).
    Light(LightKind),
    /// `shadeFragment`, over the lights of the run.
    Shade,
}

impl ProbeFunction {
    /// Every function: those the light terms call, each kind's term, `shadeFragment`.
    pub const ALL: [ProbeFunction; 5 + LightKind::COUNT] = {
        let mut all = [ProbeFunction::Shade; 5 + LightKind::COUNT];
        all[0] = ProbeFunction::Attenuation;
        all[1] = ProbeFunction::Specular;
        all[2] = ProbeFunction::Cone;
        all[3] = ProbeFunction::Fog;
        let mut i = 0;
        while i < LightKind::COUNT {
            all[4 + i] = ProbeFunction::Light(LightKind::ALL[i]);
            i += 1;
        }
        all
    };

    /// The GLSL function's name.
    pub fn glsl_name(self) -> &'static str {
        match self {
            ProbeFunction::Attenuation => "distanceAttenuation",
            ProbeFunction::Specular => "specularFactor",
            ProbeFunction::Cone => "insideCone",
            ProbeFunction::Fog => "applyFog",
            ProbeFunction::Light(kind) => kind.info().shade_function,
            ProbeFunction::Shade => "shadeFragment",
        }
    }

    /// Its number in the sample, `op` (`F_ATTENUATION` ... of `probe.glsl`).
    pub fn op(self) -> u32 {
        match self {
            ProbeFunction::Attenuation => 0,
            ProbeFunction::Specular => 1,
            ProbeFunction::Cone => 2,
            ProbeFunction::Fog => 3,
            ProbeFunction::Light(LightKind::Point) => 4,
            ProbeFunction::Light(LightKind::Directional) => 5,
            ProbeFunction::Light(LightKind::Spot) => 6,
            ProbeFunction::Shade => 7,
        }
    }
}

/// A part of a sample: a float, a vec3 (`[f32; 3]`) or a group of them.
pub trait ProbeArg {
    /// The names of its floats, in buffer order, `name` being its field's: `k.x`, `k.y`,
    /// `k.z` for a vec3 `k`; a group's own fields name theirs.
    fn names(name: &str, out: &mut Vec<String>);
}

impl ProbeArg for f32 {
    fn names(name: &str, out: &mut Vec<String>) {
        out.push(name.to_string());
    }
}

impl ProbeArg for [f32; 3] {
    fn names(name: &str, out: &mut Vec<String>) {
        out.extend(["x", "y", "z"].map(|c| format!("{name}.{c}")));
    }
}

/// The names of `T`'s floats, in buffer order.
pub fn arg_names<T: ProbeArg>() -> Vec<String> {
    let mut out = Vec::new();
    T::names("", &mut out);
    out
}

/// An input struct: its fields, each with the name the report gives it, laid out by encase.
macro_rules! probe_input {
    ($(#[$meta:meta])* pub struct $name:ident {
        $($(#[$field_meta:meta])* pub $field:ident: $ty:ty => $label:literal,)*
    }) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, Default, PartialEq, ShaderType)]
        pub struct $name {
            $($(#[$field_meta])* pub $field: $ty,)*
        }

        impl ProbeArg for $name {
            fn names(_: &str, out: &mut Vec<String>) {
                $(<$ty as ProbeArg>::names($label, out);)*
            }
        }
    };
}

probe_input! {
    /// `distanceAttenuation(k, d)`. Out: x.
    pub struct AttenuationInput {
        /// (k0, k1, k2).
        pub k: [f32; 3] => "k",
        pub d: f32 => "d",
    }
}

probe_input! {
    /// `specularFactor(N, L, V, dot(N, L), n)`. Out: x.
    pub struct SpecularInput {
        pub n: [f32; 3] => "N",
        pub l: [f32; 3] => "L",
        pub v: [f32; 3] => "V",
        pub shininess: f32 => "shininess",
    }
}

probe_input! {
    /// `insideCone(L, D, cos α)`, with L as `shadeSLight` computes it from the light's
    /// position, P and N. Out: x = 1 inside, 0 outside; y = dot(−L, D).
    pub struct ConeInput {
        pub light_position: [f32; 3] => "Pl",
        pub p: [f32; 3] => "P",
        pub direction: [f32; 3] => "D",
        pub cos_cutoff: f32 => "cos",
        pub n: [f32; 3] => "N",
    }
}

probe_input! {
    /// `applyFog(fog, c, P)`. Out: xyz.
    pub struct FogInput {
        pub colour: [f32; 3] => "colour",
        pub density: f32 => "density",
        pub c: [f32; 3] => "c",
        pub p: [f32; 3] => "P",
    }
}

probe_input! {
    /// A material (`Material`'s order: ka, shininess, kd, ks), a view-space point P and its
    /// normal N: `shadeFragment(m, P, N)`'s inputs (with the run's lights), and the first
    /// part of every light term's. Out: xyz.
    pub struct SurfaceInput {
        pub ka: [f32; 3] => "ka",
        pub shininess: f32 => "shininess",
        pub kd: [f32; 3] => "kd",
        pub ks: [f32; 3] => "ks",
        pub p: [f32; 3] => "P",
        pub n: [f32; 3] => "N",
    }
}

probe_input! {
    /// `shadePLight(l, m, P, N, V)`, V = normalize(−P). Out: xyz.
    pub struct PointInput {
        pub surface: SurfaceInput => "",
        pub position: [f32; 3] => "Pl",
        pub intensity: [f32; 3] => "Il",
        /// (k0, k1, k2).
        pub attenuation: [f32; 3] => "k",
    }
}

probe_input! {
    /// `shadeDLight(l, m, P, N, V)`, V = normalize(−P). Out: xyz.
    pub struct DirectionalInput {
        pub surface: SurfaceInput => "",
        /// The way the light travels.
        pub direction: [f32; 3] => "D",
        pub intensity: [f32; 3] => "Il",
    }
}

probe_input! {
    /// `shadeSLight(l, m, P, N, V)`, V = normalize(−P). Out: xyz.
    pub struct SpotInput {
        pub surface: SurfaceInput => "",
        pub position: [f32; 3] => "Pl",
        pub intensity: [f32; 3] => "Il",
        /// (k0, k1, k2).
        pub attenuation: [f32; 3] => "k",
        pub direction: [f32; 3] => "D",
        pub cos_cutoff: f32 => "cos",
    }
}

/// The inputs of one light's term, by kind.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LightInput {
    Point(PointInput),
    Directional(DirectionalInput),
    Spot(SpotInput),
}

impl LightInput {
    /// The kind of light.
    pub fn kind(&self) -> LightKind {
        match self {
            LightInput::Point(_) => LightKind::Point,
            LightInput::Directional(_) => LightKind::Directional,
            LightInput::Spot(_) => LightKind::Spot,
        }
    }

    /// The material, P and N.
    pub fn surface(&self) -> &SurfaceInput {
        match self {
            LightInput::Point(l) => &l.surface,
            LightInput::Directional(l) => &l.surface,
            LightInput::Spot(l) => &l.surface,
        }
    }
}

/// One sample: a function and its inputs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FunctionInput {
    Attenuation(AttenuationInput),
    Specular(SpecularInput),
    Cone(ConeInput),
    Fog(FogInput),
    Light(LightInput),
    /// `shadeFragment`: the lights are the run's.
    Shade(SurfaceInput),
}

/// An input struct, whichever function's.
trait Input {
    /// Its floats as encase lays them out in a storage buffer.
    fn floats(&self) -> Vec<f32>;
    /// Their names.
    fn names(&self) -> Vec<String>;
}

impl<T: ShaderType + WriteInto + ProbeArg> Input for T {
    fn floats(&self) -> Vec<f32> {
        storage_bytes(self)
            .chunks_exact(4)
            .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
            .collect()
    }

    fn names(&self) -> Vec<String> {
        arg_names::<T>()
    }
}

impl FunctionInput {
    /// The function it is the input of.
    pub fn function(&self) -> ProbeFunction {
        match self {
            FunctionInput::Attenuation(_) => ProbeFunction::Attenuation,
            FunctionInput::Specular(_) => ProbeFunction::Specular,
            FunctionInput::Cone(_) => ProbeFunction::Cone,
            FunctionInput::Fog(_) => ProbeFunction::Fog,
            FunctionInput::Light(l) => ProbeFunction::Light(l.kind()),
            FunctionInput::Shade(_) => ProbeFunction::Shade,
        }
    }

    fn input(&self) -> &dyn Input {
        match self {
            FunctionInput::Attenuation(x) => x,
            FunctionInput::Specular(x) => x,
            FunctionInput::Cone(x) => x,
            FunctionInput::Fog(x) => x,
            FunctionInput::Light(LightInput::Point(x)) => x,
            FunctionInput::Light(LightInput::Directional(x)) => x,
            FunctionInput::Light(LightInput::Spot(x)) => x,
            FunctionInput::Shade(x) => x,
        }
    }

    /// Its floats in buffer order, each with its name (`k.x`, `d`, ...).
    pub fn named_args(&self) -> Vec<(String, f32)> {
        let input = self.input();
        input.names().into_iter().zip(input.floats()).collect()
    }

    /// The sample's `x` as `probe.glsl` reads it: the input's floats, then zeros.
    pub fn args(&self) -> [f32; PROBE_ARGS] {
        let floats = self.input().floats();
        assert!(
            floats.len() <= PROBE_ARGS,
            "{self:?} is longer than a sample"
        );
        let mut x = [0.0; PROBE_ARGS];
        x[..floats.len()].copy_from_slice(&floats);
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn every_function() -> Vec<FunctionInput> {
        vec![
            FunctionInput::Attenuation(AttenuationInput::default()),
            FunctionInput::Specular(SpecularInput::default()),
            FunctionInput::Cone(ConeInput::default()),
            FunctionInput::Fog(FogInput::default()),
            FunctionInput::Light(LightInput::Point(PointInput::default())),
            FunctionInput::Light(LightInput::Directional(DirectionalInput::default())),
            FunctionInput::Light(LightInput::Spot(SpotInput::default())),
            FunctionInput::Shade(SurfaceInput::default()),
        ]
    }

    #[test]
    fn every_input_packs_without_padding_and_fits_a_sample() {
        for x in every_function() {
            let n = x.input().names().len();
            assert_eq!(x.input().floats().len(), n, "{x:?}");
            assert!(n <= PROBE_ARGS, "{x:?}");
        }
    }

    /// Where `probe.glsl` reads the inputs (`arg3(i, 16u)` ...): a field's value lands at the
    /// index its name has, and that index is the shader's.
    #[test]
    fn the_inputs_are_where_probe_glsl_reads_them() {
        let at = |x: FunctionInput, name: &str| {
            let names: Vec<String> = x.named_args().into_iter().map(|(n, _)| n).collect();
            let i = names.iter().position(|n| n == name).unwrap();
            assert_eq!(x.args()[i], 7.0, "{name} of {x:?}");
            i
        };
        let mut s = SpotInput::default();
        s.surface.p[0] = 7.0;
        assert_eq!(at(FunctionInput::Light(LightInput::Spot(s)), "P.x"), 10);
        let s = SpotInput {
            cos_cutoff: 7.0,
            ..Default::default()
        };
        assert_eq!(at(FunctionInput::Light(LightInput::Spot(s)), "cos"), 28);
        let mut s = SpotInput::default();
        s.direction[0] = 7.0;
        assert_eq!(at(FunctionInput::Light(LightInput::Spot(s)), "D.x"), 25);
        let mut d = DirectionalInput::default();
        d.intensity[0] = 7.0;
        assert_eq!(
            at(FunctionInput::Light(LightInput::Directional(d)), "Il.x"),
            19
        );
        let mut p = PointInput::default();
        p.attenuation[0] = 7.0;
        assert_eq!(at(FunctionInput::Light(LightInput::Point(p)), "k.x"), 22);
        let mut c = ConeInput::default();
        c.n[0] = 7.0;
        assert_eq!(at(FunctionInput::Cone(c), "N.x"), 10);
        let mut f = FogInput::default();
        f.p[0] = 7.0;
        assert_eq!(at(FunctionInput::Fog(f), "P.x"), 7);
        let sp = SpecularInput {
            shininess: 7.0,
            ..Default::default()
        };
        assert_eq!(at(FunctionInput::Specular(sp), "shininess"), 9);
        let a = AttenuationInput {
            d: 7.0,
            ..Default::default()
        };
        assert_eq!(at(FunctionInput::Attenuation(a), "d"), 3);
        let mut m = SurfaceInput::default();
        m.ks[0] = 7.0;
        assert_eq!(at(FunctionInput::Shade(m), "ks.x"), 7);
    }
}
