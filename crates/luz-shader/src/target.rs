//! The targets luz writes a shader for (SPIR-V, WGSL, GLSL ES) and what each can express.

use naga::valid::Capabilities;

/// The Vulkan environment glslangValidator compiles for and spirv-val validates against.
pub const SPIRV_TARGET_ENV: &str = "vulkan1.1";

/// What a shader is validated for: SPIR-V (Vulkan) and WGSL, both by default
/// (`--targets spirv,wgsl`). The validator allows what the targets can express
/// ([`Targets::capabilities`]); each target's output is read back and validated with its own
/// capabilities, and a target that cannot express a shader is reported as exactly that
/// ([`Code::TargetUnsupported`]), not as an invalid shader.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Targets {
    pub spirv: bool,
    pub wgsl: bool,
    /// GLSL ES [`GLSL_VERSION`] for wgpu's GL backend.
    pub glsl: bool,
}

impl Default for Targets {
    fn default() -> Targets {
        Targets {
            spirv: true,
            wgsl: true,
            glsl: true,
        }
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

/// What SPIR-V for Vulkan can express beyond naga's defaults (each a Vulkan feature or
/// extension that spirv-val and glslangValidator accept): push constants, f64, f16, 64- and
/// 16-bit integers, clip and cull distances, multiview, primitive index, early depth test,
/// dual-source blending.
pub const SPIRV_CAPABILITIES: Capabilities = Capabilities::MULTISAMPLED_SHADING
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
/// blending, primitive index. Not f64, nor 64-bit integers.
pub const WGSL_CAPABILITIES: Capabilities = Capabilities::MULTISAMPLED_SHADING
    .union(Capabilities::CUBE_ARRAY_TEXTURES)
    .union(Capabilities::IMMEDIATES)
    .union(Capabilities::SHADER_FLOAT16)
    .union(Capabilities::CLIP_DISTANCES)
    .union(Capabilities::DUAL_SOURCE_BLENDING)
    .union(Capabilities::PRIMITIVE_INDEX);

impl Targets {
    /// `spirv`, `wgsl` or both, comma-separated.
    pub fn parse(list: &str) -> Result<Targets, String> {
        let mut t = Targets {
            spirv: false,
            wgsl: false,
            glsl: false,
        };
        for name in list.split(',').map(str::trim) {
            match name {
                "spirv" => t.spirv = true,
                "wgsl" => t.wgsl = true,
                "glsl" => t.glsl = true,
                other => {
                    return Err(format!(
                        "unknown target `{other}`: the targets are `spirv`, `wgsl` and `glsl` (comma-separated)"
                    ));
                }
            }
        }
        Ok(t)
    }

    /// The names of the targets, in `--targets` spelling.
    pub fn names(self) -> Vec<&'static str> {
        [
            (self.spirv, "spirv"),
            (self.wgsl, "wgsl"),
            (self.glsl, "glsl"),
        ]
        .into_iter()
        .filter_map(|(on, name)| on.then_some(name))
        .collect()
    }

    /// The validator's capabilities: those of any target (each output is then held to its own
    /// target's on read-back).
    pub fn capabilities(self) -> Capabilities {
        let mut c = Capabilities::default();
        if self.spirv {
            c |= SPIRV_CAPABILITIES;
        }
        if self.wgsl {
            c |= WGSL_CAPABILITIES;
        }
        if self.glsl {
            c |= GLSL_CAPABILITIES;
        }
        c
    }
}
