//! The Khronos tools, linked in or as processes ([`khronos`] chooses): one process runner (a
//! timeout, stack room, a crash told from a verdict) and one driver per tool. What their verdicts mean for a shader is
//! [`crate::external`]'s and the glslang front ends' ([`crate::front`]).

pub mod cache;
pub mod glslang;
pub mod glslang_many;
pub mod khronos;
pub mod process;
pub mod spirv_val;
