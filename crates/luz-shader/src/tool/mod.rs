//! The Khronos tools as processes: one runner (a timeout, stack room, a crash told from a
//! verdict) and one driver per tool. What their verdicts mean for a shader is
//! [`crate::external`]'s and the glslang front ends' ([`crate::front`]).

pub mod cache;
pub mod glslang;
pub mod glslang_many;
pub mod process;
pub mod spirv_val;
