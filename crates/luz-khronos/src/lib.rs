//! Khronos' glslang and SPIRV-Tools in process: one compile or one validation is a function
//! call of a millisecond or two, where glslangValidator and spirv-val cost a process each.
//!
//! The libraries are linked from the system's (Debian's `glslang-dev` and `spirv-tools`) when
//! the build finds them (`build.rs`); [`linked`] says whether it did. They are called as the
//! command-line tools call them (`cpp/khronos.cpp`): the same rules, the same SPIR-V, and the
//! log the tools print, so that what luz reads of it is the same either way.

use std::ffi::{c_char, c_int};

mod helper;
mod worker;

use helper::on_own_stack;

pub use worker::{RETIRE_BYTES, Workers, serve_if_asked};

/// The versions linked in.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Versions {
    /// glslang's, as its `build_info.h` gives it (`12.0.0`).
    pub glslang: &'static str,
    /// SPIRV-Tools', as it reports itself (`SPIRV-Tools v2023.1 …`).
    pub spirv_tools: String,
}

/// The versions linked in, or why there are none (the build did not find the libraries).
pub fn linked() -> Result<Versions, &'static str> {
    imp::linked()
}

/// How glslang is to read a source: the options of glslangValidator that luz uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rules {
    /// `-V --target-env ENV`: Vulkan's rules, SPIR-V out; `None`: the rules of the source's
    /// `#version` (OpenGL, OpenGL ES), no SPIR-V.
    pub vulkan: Option<&'static str>,
    /// `-R`: Vulkan's relaxed rules (loose uniforms and the like).
    pub relaxed: bool,
    /// `--auto-map-locations --auto-map-bindings`.
    pub auto_map: bool,
}

impl Rules {
    /// glslangValidator's strict Vulkan rules for the environment `vulkan` (`vulkan1.1`).
    pub fn vulkan(vulkan: &'static str) -> Rules {
        Rules {
            vulkan: Some(vulkan),
            relaxed: false,
            auto_map: false,
        }
    }

    /// The rules of the source's own `#version`: glslangValidator without `-V`.
    pub fn own_version() -> Rules {
        Rules {
            vulkan: None,
            relaxed: false,
            auto_map: false,
        }
    }

    /// These rules as glslangValidator's arguments (before `--stdin -S STAGE`).
    pub fn args(&self) -> Vec<&'static str> {
        let mut out = Vec::new();
        if let Some(env) = self.vulkan {
            out.extend(["-V", "--target-env", env]);
        }
        if self.relaxed {
            out.push("-R");
        }
        if self.auto_map {
            out.extend(["--auto-map-locations", "--auto-map-bindings"]);
        }
        out
    }
}

/// What glslang or spirv-val said: success, the log as the tool prints it, and (from glslang
/// with Vulkan rules) the SPIR-V's bytes.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Answer {
    pub ok: bool,
    pub log: String,
    pub spirv: Vec<u8>,
}

/// Why a call could not be made: the libraries are not linked in, or an argument is not one
/// the tool knows (a stage's extension, a target environment).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Unavailable(pub String);

impl std::error::Error for Unavailable {}

impl std::fmt::Display for Unavailable {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

/// The room a call is given: the stack of the thread it runs on (glslang recurses over the
/// source's nesting), and, in a [worker](serve_if_asked), the time after which it is stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Room {
    pub stack_bytes: usize,
    pub timeout: std::time::Duration,
}

/// glslang on one source of the stage glslangValidator names `stage` (`frag`, `vert`, `rgen`,
/// …) under `rules`: `glslangValidator ARGS --stdin -S STAGE`, with `-o` when the rules are
/// Vulkan's. In a worker process when the program called [`serve_if_asked`], else here.
pub fn glslang(stage: &str, rules: Rules, source: &str, room: Room) -> Result<Answer, Unavailable> {
    let call = worker::Call::Glslang {
        stage,
        rules,
        source,
    };
    if worker::isolating() {
        return worker::call(&call, room);
    }
    glslang_here(stage, rules, source, room.stack_bytes)
}

/// [`glslang`] in this process, on a thread with `stack_bytes` of stack ([`helper`]).
fn glslang_here(
    stage: &str,
    rules: Rules,
    source: &str,
    stack_bytes: usize,
) -> Result<Answer, Unavailable> {
    let stage = stage_number(stage)?;
    let vulkan = rules.vulkan.map(versions_of).transpose()?;
    let source = source.to_owned();
    on_own_stack(stack_bytes, move || {
        imp::glslang(stage, vulkan, rules, &source)
    })?
}

/// spirv-val on one module's bytes for the environment `env` (`vulkan1.1`):
/// `spirv-val --target-env ENV -`. In a worker process as [`glslang`] is.
pub fn spirv_val(env: &str, bytes: &[u8], room: Room) -> Result<Answer, Unavailable> {
    if worker::isolating() {
        return worker::call(&worker::Call::SpirvVal { env, bytes }, room);
    }
    spirv_val_here(env, bytes, room.stack_bytes)
}

/// [`spirv_val`] in this process.
fn spirv_val_here(env: &str, bytes: &[u8], stack_bytes: usize) -> Result<Answer, Unavailable> {
    if !bytes.len().is_multiple_of(4) {
        return Ok(Answer {
            ok: false,
            log: format!(
                "error: the module's size, {} bytes, is not a multiple of 4\n",
                bytes.len()
            ),
            spirv: Vec::new(),
        });
    }
    let words: Vec<u32> = bytes
        .chunks_exact(4)
        .map(|w| u32::from_le_bytes([w[0], w[1], w[2], w[3]]))
        .collect();
    let env = env.to_owned();
    on_own_stack(stack_bytes, move || imp::spirv_val(&env, &words))?
}

/// glslang's `EShLanguage` of glslangValidator's name of a stage.
fn stage_number(stage: &str) -> Result<c_int, Unavailable> {
    const STAGES: &[&str] = &[
        "vert", "tesc", "tese", "geom", "frag", "comp", "rgen", "rint", "rahit", "rchit", "rmiss",
        "rcall", "task", "mesh",
    ];
    STAGES
        .iter()
        .position(|s| *s == stage)
        .map(|i| i as c_int)
        .ok_or_else(|| Unavailable(format!("glslang has no stage `{stage}`")))
}

/// The Vulkan environments glslang knows, by minor version, with the SPIR-V minor version
/// glslangValidator's `--target-env` gives each.
const ENVS: [(&str, c_int); 4] = [
    ("vulkan1.0", 0),
    ("vulkan1.1", 3),
    ("vulkan1.2", 5),
    ("vulkan1.3", 6),
];

/// `env`'s index in [`ENVS`] and its name there.
fn env_of(env: &str) -> Result<(usize, &'static str), Unavailable> {
    ENVS.iter()
        .position(|(name, _)| *name == env)
        .map(|i| (i, ENVS[i].0))
        .ok_or_else(|| Unavailable(format!("glslang has no target environment `{env}`")))
}

/// A target environment by name, `""` being none (the source's own rules).
fn known_env(env: &str) -> Result<Option<&'static str>, Unavailable> {
    if env.is_empty() {
        return Ok(None);
    }
    env_of(env).map(|(_, name)| Some(name))
}

/// glslang's client version and SPIR-V version for a Vulkan environment, as glslangValidator's
/// `--target-env` sets them.
fn versions_of(env: &'static str) -> Result<(c_int, c_int), Unavailable> {
    let (minor, _) = env_of(env)?;
    let spirv_minor = ENVS[minor].1;
    let minor = minor as c_int;
    Ok(((1 << 22) | (minor << 12), (1 << 16) | (spirv_minor << 8)))
}

#[repr(C)]
#[allow(dead_code)]
struct Request {
    stage: c_int,
    spirv: c_int,
    client_version: c_int,
    target_version: c_int,
    relaxed: c_int,
    auto_map: c_int,
    source: *const c_char,
    source_len: usize,
}

#[repr(C)]
#[allow(dead_code)]
struct RawAnswer {
    ok: c_int,
    log: *mut c_char,
    words: *mut u32,
    word_count: usize,
}

#[cfg(luz_khronos_linked)]
mod imp;

#[cfg(not(luz_khronos_linked))]
mod imp {
    use super::{Answer, Rules, Unavailable, Versions};
    use std::ffi::c_int;

    const NOT_LINKED: &str = "luz was built without glslang's and SPIRV-Tools' libraries (Debian: `apt-get install -y glslang-dev spirv-tools`, then rebuild)";

    pub fn linked() -> Result<Versions, &'static str> {
        Err(NOT_LINKED)
    }

    pub fn glslang(
        _: c_int,
        _: Option<(c_int, c_int)>,
        _: Rules,
        _: &str,
    ) -> Result<Answer, Unavailable> {
        Err(Unavailable(NOT_LINKED.into()))
    }

    pub fn spirv_val(_: &str, _: &[u32]) -> Result<Answer, Unavailable> {
        Err(Unavailable(NOT_LINKED.into()))
    }
}
