//! The targets luz writes a shader for (SPIR-V, WGSL, GLSL ES) and what each can express.

use naga::valid::Capabilities;

/// The Vulkan environment glslangValidator compiles for and spirv-val validates against
/// (`--target-env`; Vulkan 1.1 unless the user chose).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Default, Hash)]
pub enum VulkanEnv {
    Vulkan1_0,
    #[default]
    Vulkan1_1,
    Vulkan1_2,
    Vulkan1_3,
}

impl VulkanEnv {
    pub const ALL: [VulkanEnv; 4] = [
        VulkanEnv::Vulkan1_0,
        VulkanEnv::Vulkan1_1,
        VulkanEnv::Vulkan1_2,
        VulkanEnv::Vulkan1_3,
    ];

    /// Its name for glslangValidator's and spirv-val's `--target-env` (`vulkan1.1`).
    pub fn name(self) -> &'static str {
        match self {
            VulkanEnv::Vulkan1_0 => "vulkan1.0",
            VulkanEnv::Vulkan1_1 => "vulkan1.1",
            VulkanEnv::Vulkan1_2 => "vulkan1.2",
            VulkanEnv::Vulkan1_3 => "vulkan1.3",
        }
    }

    /// `vulkan1.0` … `vulkan1.3`.
    pub fn parse(name: &str) -> Result<VulkanEnv, String> {
        VulkanEnv::ALL
            .into_iter()
            .find(|e| e.name() == name.trim())
            .ok_or_else(|| {
                let names: Vec<&str> = VulkanEnv::ALL.iter().map(|e| e.name()).collect();
                format!(
                    "unknown target environment `{name}`: one of {}",
                    names.join(", ")
                )
            })
    }
}

impl std::fmt::Display for VulkanEnv {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The GLSL the `glsl` target is written in (`--glsl`, luz.toml's `glsl`): GLSL ES 3.00, 3.10
/// or 3.20 (what wgpu's GL backend writes on this machine's llvmpipe, the default), or desktop
/// GLSL 3.30 to 4.60.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Default, Hash)]
pub enum GlslVersion {
    Es300,
    Es310,
    #[default]
    Es320,
    Gl330,
    Gl400,
    Gl410,
    Gl420,
    Gl430,
    Gl440,
    Gl450,
    Gl460,
}

impl GlslVersion {
    pub const ALL: [GlslVersion; 11] = [
        GlslVersion::Es300,
        GlslVersion::Es310,
        GlslVersion::Es320,
        GlslVersion::Gl330,
        GlslVersion::Gl400,
        GlslVersion::Gl410,
        GlslVersion::Gl420,
        GlslVersion::Gl430,
        GlslVersion::Gl440,
        GlslVersion::Gl450,
        GlslVersion::Gl460,
    ];

    /// Its spelling: `es300` … `es320`, `gl330` … `gl460`.
    pub fn name(self) -> &'static str {
        match self {
            GlslVersion::Es300 => "es300",
            GlslVersion::Es310 => "es310",
            GlslVersion::Es320 => "es320",
            GlslVersion::Gl330 => "gl330",
            GlslVersion::Gl400 => "gl400",
            GlslVersion::Gl410 => "gl410",
            GlslVersion::Gl420 => "gl420",
            GlslVersion::Gl430 => "gl430",
            GlslVersion::Gl440 => "gl440",
            GlslVersion::Gl450 => "gl450",
            GlslVersion::Gl460 => "gl460",
        }
    }

    /// `es300` … `es320`, `gl330` … `gl460`.
    pub fn parse(name: &str) -> Result<GlslVersion, String> {
        GlslVersion::ALL
            .into_iter()
            .find(|v| v.name() == name.trim())
            .ok_or_else(|| {
                let names: Vec<&str> = GlslVersion::ALL.iter().map(|v| v.name()).collect();
                format!("unknown GLSL version `{name}`: one of {}", names.join(", "))
            })
    }

    /// naga's GLSL writer's version.
    pub fn naga(self) -> naga::back::glsl::Version {
        use naga::back::glsl::Version;
        let number = self.name()[2..].parse().expect("three digits");
        match self {
            GlslVersion::Es300 | GlslVersion::Es310 | GlslVersion::Es320 => Version::Embedded {
                version: number,
                is_webgl: false,
            },
            _ => Version::Desktop(number),
        }
    }

    /// The language, as messages give it: `GLSL ES 3.20`, `GLSL 4.50`.
    pub fn language(self) -> String {
        let n = &self.name()[2..];
        let es = if self.is_es() { " ES" } else { "" };
        format!("GLSL{es} {}.{}", &n[..1], &n[1..])
    }

    pub fn is_es(self) -> bool {
        matches!(
            self,
            GlslVersion::Es300 | GlslVersion::Es310 | GlslVersion::Es320
        )
    }

    /// The extension of its snapshots and `--emit` files: `es.glsl` for GLSL ES 3.20 (wgpu's),
    /// `es300.glsl`, `gl450.glsl` for the others.
    pub fn extension(self) -> &'static str {
        match self {
            GlslVersion::Es300 => "es300.glsl",
            GlslVersion::Es310 => "es310.glsl",
            GlslVersion::Es320 => "es.glsl",
            GlslVersion::Gl330 => "gl330.glsl",
            GlslVersion::Gl400 => "gl400.glsl",
            GlslVersion::Gl410 => "gl410.glsl",
            GlslVersion::Gl420 => "gl420.glsl",
            GlslVersion::Gl430 => "gl430.glsl",
            GlslVersion::Gl440 => "gl440.glsl",
            GlslVersion::Gl450 => "gl450.glsl",
            GlslVersion::Gl460 => "gl460.glsl",
        }
    }

    /// What the version can express beyond naga's defaults: sample shading and cube-map
    /// arrays from GLSL ES 3.20 and GLSL 4.00; f64 from GLSL 4.00; clip distances and
    /// dual-source blending in desktop GLSL. Never f16, 16- or 64-bit integers or push
    /// constants (naga writes them as a uniform).
    pub fn capabilities(self) -> Capabilities {
        let modern = !matches!(
            self,
            GlslVersion::Es300 | GlslVersion::Es310 | GlslVersion::Gl330
        );
        let mut c = Capabilities::empty();
        if modern {
            c |= GLSL_CAPABILITIES;
        }
        if !self.is_es() {
            c |= Capabilities::CLIP_DISTANCES | Capabilities::DUAL_SOURCE_BLENDING;
            if modern {
                c |= Capabilities::FLOAT64;
            }
        }
        c
    }
}

impl std::fmt::Display for GlslVersion {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// One target luz writes a shader for. Everything a target is (its `--targets` name, its
/// language's name, what it can express, the files it is written to) is a method here, matched
/// exhaustively: a new target is a variant, the arms the compiler then asks for here, and its
/// [`crate::back::writer::Writer`] in `back/`, registered in [`crate::back::WRITERS`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Target {
    /// SPIR-V for Vulkan (the run's [`VulkanEnv`]).
    Spirv,
    /// WGSL, for wgpu.
    Wgsl,
    /// GLSL ES [`GLSL_VERSION`] for wgpu's GL backend.
    Glsl,
}

impl Target {
    /// Every target, in `--targets` order.
    pub const ALL: [Target; 3] = [Target::Spirv, Target::Wgsl, Target::Glsl];

    /// Its `--targets` (and `#pragma luz targets`) spelling.
    pub fn name(self) -> &'static str {
        match self {
            Target::Spirv => "spirv",
            Target::Wgsl => "wgsl",
            Target::Glsl => "glsl",
        }
    }

    /// The language's name, as messages give it.
    pub fn language(self) -> &'static str {
        match self {
            Target::Spirv => "SPIR-V",
            Target::Wgsl => "WGSL",
            Target::Glsl => "GLSL",
        }
    }

    /// What the target can express beyond naga's defaults.
    pub fn capabilities(self) -> Capabilities {
        match self {
            Target::Spirv => SPIRV_CAPABILITIES,
            Target::Wgsl => WGSL_CAPABILITIES,
            Target::Glsl => GLSL_CAPABILITIES,
        }
    }

    /// The extension of its reviewed snapshot (`.spvasm` is the SPIR-V's disassembly).
    pub fn snapshot_extension(self) -> &'static str {
        match self {
            Target::Spirv => "spvasm",
            Target::Wgsl => "wgsl",
            Target::Glsl => "es.glsl",
        }
    }

    /// The extension of the file `--emit` writes.
    pub fn emit_extension(self) -> &'static str {
        match self {
            Target::Spirv => "spv",
            Target::Wgsl => "wgsl",
            Target::Glsl => "es.glsl",
        }
    }

    /// The target of a `--targets` name.
    pub fn from_name(name: &str) -> Option<Target> {
        Target::ALL.into_iter().find(|t| t.name() == name)
    }
}

/// What a shader is validated for: a set of [`Target`]s, all by default
/// (`--targets spirv,wgsl,glsl`). The validator allows what the targets can express
/// ([`Targets::capabilities`]); each target's output is read back and validated with its own
/// capabilities, and a target that cannot express a shader is reported as exactly that
/// ([`Code::TargetUnsupported`]), not as an invalid shader.
///
/// [`Code::TargetUnsupported`]: crate::code::Code::TargetUnsupported
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Targets {
    /// One bit per target, by its place in [`Target::ALL`].
    bits: u8,
    /// The Vulkan environment the SPIR-V is for.
    vulkan: VulkanEnv,
    /// The GLSL the `glsl` target is written in.
    glsl: GlslVersion,
}

impl Default for Targets {
    fn default() -> Targets {
        Target::ALL.into_iter().collect()
    }
}

impl FromIterator<Target> for Targets {
    fn from_iter<I: IntoIterator<Item = Target>>(targets: I) -> Targets {
        targets
            .into_iter()
            .fold(Targets::NONE, |set, t| set.with(t))
    }
}

/// The GLSL naga writes for the `glsl` target: GLSL ES 3.20, what wgpu's GL backend writes on
/// this machine's llvmpipe (it takes the version the driver's `GL_SHADING_LANGUAGE_VERSION`
/// reports; through EGL wgpu opens an OpenGL ES context).
pub const GLSL_VERSION: naga::back::glsl::Version = naga::back::glsl::Version::Embedded {
    version: 320,
    is_webgl: false,
};

/// What GLSL ES 3.20 can express beyond naga's defaults: sample shading and cube-map arrays
/// (core in ES 3.20). Not f64, f16, 64- or 16-bit integers, push constants (naga writes them as
/// a uniform), clip distances or dual-source blending.
pub const GLSL_CAPABILITIES: Capabilities =
    Capabilities::MULTISAMPLED_SHADING.union(Capabilities::CUBE_ARRAY_TEXTURES);

/// Arrays of textures, samplers, storage textures and buffers (`uniform sampler2D maps[4]`),
/// indexed uniformly or not (`nonuniformEXT`): Vulkan's descriptor arrays and descriptor
/// indexing, wgpu's `TEXTURE_BINDING_ARRAY`, `BUFFER_BINDING_ARRAY`,
/// `STORAGE_RESOURCE_BINDING_ARRAY` and their non-uniform indexing features. Not GLSL ES.
pub const BINDING_ARRAYS: Capabilities = Capabilities::TEXTURE_AND_SAMPLER_BINDING_ARRAY
    .union(Capabilities::BUFFER_BINDING_ARRAY)
    .union(Capabilities::STORAGE_TEXTURE_BINDING_ARRAY)
    .union(Capabilities::STORAGE_BUFFER_BINDING_ARRAY)
    .union(Capabilities::TEXTURE_AND_SAMPLER_BINDING_ARRAY_NON_UNIFORM_INDEXING)
    .union(Capabilities::BUFFER_BINDING_ARRAY_NON_UNIFORM_INDEXING)
    .union(Capabilities::STORAGE_TEXTURE_BINDING_ARRAY_NON_UNIFORM_INDEXING)
    .union(Capabilities::STORAGE_BUFFER_BINDING_ARRAY_NON_UNIFORM_INDEXING);

/// Subgroup operations and barriers (`GL_KHR_shader_subgroup_*`): Vulkan 1.1's subgroups,
/// wgpu's `SUBGROUP` and `SUBGROUP_BARRIER` features. Not GLSL ES.
pub const SUBGROUPS: Capabilities = Capabilities::SUBGROUP.union(Capabilities::SUBGROUP_BARRIER);

/// What SPIR-V for Vulkan can express beyond naga's defaults (each a Vulkan feature or
/// extension that spirv-val and glslangValidator accept): push constants, f64, f16, 64- and
/// 16-bit integers, clip and cull distances, multiview, primitive index, early depth test,
/// dual-source blending, arrays of bindings ([`BINDING_ARRAYS`]) and subgroups ([`SUBGROUPS`]).
pub const SPIRV_CAPABILITIES: Capabilities = BINDING_ARRAYS
    .union(SUBGROUPS)
    .union(Capabilities::MULTISAMPLED_SHADING)
    .union(Capabilities::CUBE_ARRAY_TEXTURES)
    .union(Capabilities::IMMEDIATES)
    .union(Capabilities::FLOAT64)
    .union(Capabilities::SHADER_FLOAT16)
    .union(Capabilities::SHADER_INT64)
    .union(Capabilities::SHADER_INT16)
    .union(Capabilities::CLIP_DISTANCES)
    .union(Capabilities::CULL_DISTANCE)
    .union(Capabilities::MULTIVIEW)
    .union(Capabilities::PRIMITIVE_INDEX)
    .union(Capabilities::EARLY_DEPTH_TEST)
    .union(Capabilities::DUAL_SOURCE_BLENDING);

/// What WGSL (with the extensions wgpu implements) can express beyond naga's defaults:
/// push constants (`var<immediate>`), f16 (`enable f16`), clip distances, dual-source
/// blending, primitive index, arrays of bindings (`binding_array`, [`BINDING_ARRAYS`]),
/// subgroups ([`SUBGROUPS`]). Not f64, nor 64-bit integers.
pub const WGSL_CAPABILITIES: Capabilities = BINDING_ARRAYS
    .union(SUBGROUPS)
    .union(Capabilities::MULTISAMPLED_SHADING)
    .union(Capabilities::CUBE_ARRAY_TEXTURES)
    .union(Capabilities::IMMEDIATES)
    .union(Capabilities::SHADER_FLOAT16)
    .union(Capabilities::CLIP_DISTANCES)
    .union(Capabilities::DUAL_SOURCE_BLENDING)
    .union(Capabilities::PRIMITIVE_INDEX);

impl Targets {
    /// No target.
    pub const NONE: Targets = Targets {
        bits: 0,
        vulkan: VulkanEnv::Vulkan1_1,
        glsl: GlslVersion::Es320,
    };

    /// The same targets, their GLSL in `glsl`.
    pub fn with_glsl(self, glsl: GlslVersion) -> Targets {
        Targets { glsl, ..self }
    }

    /// The GLSL the `glsl` target is written in.
    pub fn glsl(self) -> GlslVersion {
        self.glsl
    }

    /// The extension of `target`'s snapshots in this set (the GLSL's by its version).
    pub fn snapshot_extension(self, target: Target) -> &'static str {
        match target {
            Target::Glsl => self.glsl.extension(),
            t => t.snapshot_extension(),
        }
    }

    /// The extension of `target`'s `--emit` files in this set.
    pub fn emit_extension(self, target: Target) -> &'static str {
        match target {
            Target::Glsl => self.glsl.extension(),
            t => t.emit_extension(),
        }
    }

    /// What `target` can express in this set (the GLSL's by its version).
    pub fn capabilities_of(self, target: Target) -> Capabilities {
        match target {
            Target::Glsl => self.glsl.capabilities(),
            t => t.capabilities(),
        }
    }

    /// The same targets, their SPIR-V for `vulkan`.
    pub fn with_vulkan(self, vulkan: VulkanEnv) -> Targets {
        Targets { vulkan, ..self }
    }

    /// The Vulkan environment glslangValidator and spirv-val check the SPIR-V against.
    pub fn vulkan(self) -> VulkanEnv {
        self.vulkan
    }

    fn bit(target: Target) -> u8 {
        1 << (target as u8)
    }

    /// This set and `target`.
    pub fn with(self, target: Target) -> Targets {
        Targets {
            bits: self.bits | Targets::bit(target),
            ..self
        }
    }

    pub fn contains(self, target: Target) -> bool {
        self.bits & Targets::bit(target) != 0
    }

    pub fn is_empty(self) -> bool {
        self.bits == 0
    }

    /// The targets in both sets.
    pub fn intersection(self, other: Targets) -> Targets {
        Targets {
            bits: self.bits & other.bits,
            ..self
        }
    }

    /// The targets of the set, in [`Target::ALL`] order.
    pub fn iter(self) -> impl Iterator<Item = Target> {
        Target::ALL.into_iter().filter(move |&t| self.contains(t))
    }

    /// Target names, comma-separated (`spirv,wgsl`).
    pub fn parse(list: &str) -> Result<Targets, String> {
        list.split(',')
            .map(str::trim)
            .map(|name| {
                Target::from_name(name).ok_or_else(|| {
                    let names: Vec<String> = Target::ALL
                        .iter()
                        .map(|t| format!("`{}`", t.name()))
                        .collect();
                    format!(
                        "unknown target `{name}`: the targets are {} and {} (comma-separated)",
                        names[..names.len() - 1].join(", "),
                        names[names.len() - 1]
                    )
                })
            })
            .collect()
    }

    /// The names of the targets, in `--targets` spelling.
    pub fn names(self) -> Vec<&'static str> {
        self.iter().map(Target::name).collect()
    }

    /// The validator's capabilities: those of any target (each output is then held to its own
    /// target's on read-back).
    pub fn capabilities(self) -> Capabilities {
        self.iter()
            .fold(Capabilities::default(), |c, t| c | self.capabilities_of(t))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_list_of_names_is_the_set_of_their_targets() {
        let t = Targets::parse("wgsl, spirv").unwrap();
        assert!(t.contains(Target::Spirv) && t.contains(Target::Wgsl));
        assert!(!t.contains(Target::Glsl));
        assert_eq!(t.names(), ["spirv", "wgsl"]);
        assert_eq!(Targets::default().names(), ["spirv", "wgsl", "glsl"]);
        let e = Targets::parse("spirv,hlsl").unwrap_err();
        assert_eq!(
            e,
            "unknown target `hlsl`: the targets are `spirv`, `wgsl` and `glsl` (comma-separated)"
        );
    }

    #[test]
    fn each_glsl_version_is_its_name_and_naga_s_version() {
        for v in GlslVersion::ALL {
            assert_eq!(GlslVersion::parse(v.name()), Ok(v));
            let naga = v.naga().to_string();
            assert!(naga.starts_with(&v.name()[2..]), "{v}: {naga}");
            assert_eq!(naga.ends_with(" es"), v.is_es(), "{v}: {naga}");
        }
        assert_eq!(GlslVersion::Es320.language(), "GLSL ES 3.20");
        assert_eq!(GlslVersion::Gl450.language(), "GLSL 4.50");
        assert_eq!(GlslVersion::Es320.capabilities(), GLSL_CAPABILITIES);
        assert!(
            GlslVersion::Gl450
                .capabilities()
                .contains(Capabilities::FLOAT64)
        );
        assert!(
            !GlslVersion::Gl330
                .capabilities()
                .contains(Capabilities::FLOAT64)
        );
        assert!(GlslVersion::parse("es100").unwrap_err().contains("es300"));
    }

    #[test]
    fn each_target_is_its_name_and_the_set_is_each_bit() {
        for t in Target::ALL {
            assert_eq!(Target::from_name(t.name()), Some(t));
            let only = Targets::NONE.with(t);
            assert_eq!(only.iter().collect::<Vec<_>>(), [t]);
            assert_eq!(only.capabilities(), t.capabilities());
        }
        assert!(Targets::NONE.is_empty());
        let both = Targets::parse("spirv,glsl").unwrap();
        assert_eq!(
            both.intersection(Targets::parse("glsl").unwrap()).names(),
            ["glsl"]
        );
    }
}
