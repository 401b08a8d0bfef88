//! The stage of an entry point: by its extension (glslangValidator's names), or by a project's
//! stage globs ([`super::layout`]).

use std::fmt;

use crate::target::VulkanEnv;

/// The stage of an entry-point shader, from its extension (glslangValidator's names).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Stage {
    Vertex,
    Fragment,
    Compute,
    Geometry,
    TessControl,
    TessEvaluation,
    Task,
    Mesh,
    RayGeneration,
    Intersection,
    AnyHit,
    ClosestHit,
    Miss,
    Callable,
}

impl Stage {
    /// Every stage, in the order above.
    pub const ALL: [Stage; 14] = [
        Stage::Vertex,
        Stage::Fragment,
        Stage::Compute,
        Stage::Geometry,
        Stage::TessControl,
        Stage::TessEvaluation,
        Stage::Task,
        Stage::Mesh,
        Stage::RayGeneration,
        Stage::Intersection,
        Stage::AnyHit,
        Stage::ClosestHit,
        Stage::Miss,
        Stage::Callable,
    ];

    /// The stage of a file named `*.vert`, `*.frag`, `*.comp`, `*.geom`, … (each
    /// [`Stage::extension`]); `None` for anything else (`*.glsl` files are only included).
    pub fn from_path(path: &str) -> Option<Stage> {
        let ext = path.rsplit_once('.')?.1;
        Stage::ALL.into_iter().find(|s| s.extension() == ext)
    }

    /// naga's stage, for the stages naga's GLSL front end reads (vertex, fragment, compute);
    /// `None` for the others, which only the Khronos tools check.
    pub fn naga(self) -> Option<naga::ShaderStage> {
        match self {
            Stage::Vertex => Some(naga::ShaderStage::Vertex),
            Stage::Fragment => Some(naga::ShaderStage::Fragment),
            Stage::Compute => Some(naga::ShaderStage::Compute),
            Stage::Geometry
            | Stage::TessControl
            | Stage::TessEvaluation
            | Stage::Task
            | Stage::Mesh
            | Stage::RayGeneration
            | Stage::Intersection
            | Stage::AnyHit
            | Stage::ClosestHit
            | Stage::Miss
            | Stage::Callable => None,
        }
    }

    /// The extension glslangValidator infers the stage from (and `-S` names it by).
    pub fn extension(self) -> &'static str {
        match self {
            Stage::Vertex => "vert",
            Stage::Fragment => "frag",
            Stage::Compute => "comp",
            Stage::Geometry => "geom",
            Stage::TessControl => "tesc",
            Stage::TessEvaluation => "tese",
            Stage::Task => "task",
            Stage::Mesh => "mesh",
            Stage::RayGeneration => "rgen",
            Stage::Intersection => "rint",
            Stage::AnyHit => "rahit",
            Stage::ClosestHit => "rchit",
            Stage::Miss => "rmiss",
            Stage::Callable => "rcall",
        }
    }

    /// The oldest Vulkan environment whose SPIR-V has the stage: ray tracing and
    /// `GL_EXT_mesh_shader` need SPIR-V 1.4 (Vulkan 1.2).
    pub fn min_vulkan(self) -> VulkanEnv {
        match self {
            Stage::Task
            | Stage::Mesh
            | Stage::RayGeneration
            | Stage::Intersection
            | Stage::AnyHit
            | Stage::ClosestHit
            | Stage::Miss
            | Stage::Callable => VulkanEnv::Vulkan1_2,
            Stage::Vertex
            | Stage::Fragment
            | Stage::Compute
            | Stage::Geometry
            | Stage::TessControl
            | Stage::TessEvaluation => VulkanEnv::Vulkan1_0,
        }
    }
}

impl fmt::Display for Stage {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Stage::Vertex => "vertex",
            Stage::Fragment => "fragment",
            Stage::Compute => "compute",
            Stage::Geometry => "geometry",
            Stage::TessControl => "tessellation control",
            Stage::TessEvaluation => "tessellation evaluation",
            Stage::Task => "task",
            Stage::Mesh => "mesh",
            Stage::RayGeneration => "ray generation",
            Stage::Intersection => "intersection",
            Stage::AnyHit => "any-hit",
            Stage::ClosestHit => "closest-hit",
            Stage::Miss => "miss",
            Stage::Callable => "callable",
        })
    }
}
