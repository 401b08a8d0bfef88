//! The Khronos tools, linked in or as processes ([`khronos`] chooses): one process runner (a
//! timeout, stack room, a crash told from a verdict) and one driver per tool. What their verdicts mean for a shader is
//! [`crate::external`]'s and the glslang front ends' ([`crate::front`]).

pub mod cache;
pub mod glslang;
pub mod glslang_many;
pub mod khronos;
pub mod process;
pub mod spirv_val;

/// A setting of the tools from the environment (`LUZ_KHRONOS`, `LUZ_TOOL_TIMEOUT_SECS`,
/// `LUZ_CACHE_DIR`, `LUZ_CACHE_MAX_MB`): `None` when unset, empty or blank, so that they read
/// alike; a value that is not UTF-8 is kept, for its reader to refuse.
pub fn setting(name: &str) -> Option<std::ffi::OsString> {
    std::env::var_os(name).filter(|v| v.to_str().is_none_or(|s| !s.trim().is_empty()))
}
