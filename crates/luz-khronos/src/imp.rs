//! The calls into `cpp/khronos.cpp`, when the libraries are linked in.

use std::ffi::{CStr, CString, c_char, c_int};

use super::{Answer, RawAnswer, Request, Rules, Unavailable, Versions};

unsafe extern "C" {
    fn luz_glslang(request: *const Request, answer: *mut RawAnswer);
    fn luz_spirv_val(env: *const c_char, words: *const u32, count: usize, answer: *mut RawAnswer);
    fn luz_answer_free(answer: *mut RawAnswer);
    fn spvSoftwareVersionDetailsString() -> *const c_char;
}

pub fn linked() -> Result<Versions, &'static str> {
    // SAFETY: SPIRV-Tools returns a static, NUL-terminated string.
    let spirv_tools = unsafe { CStr::from_ptr(spvSoftwareVersionDetailsString()) };
    Ok(Versions {
        glslang: env!("LUZ_GLSLANG_VERSION"),
        spirv_tools: spirv_tools.to_string_lossy().into_owned(),
    })
}

pub fn glslang(
    stage: c_int,
    vulkan: Option<(c_int, c_int)>,
    rules: Rules,
    source: &str,
) -> Result<Answer, Unavailable> {
    let (client_version, target_version) = vulkan.unwrap_or((0, 0));
    let request = Request {
        stage,
        spirv: c_int::from(vulkan.is_some()),
        client_version,
        target_version,
        relaxed: c_int::from(rules.relaxed),
        auto_map: c_int::from(rules.auto_map),
        source: source.as_ptr().cast(),
        source_len: source.len(),
    };
    if c_int::try_from(source.len()).is_err() {
        return Err(Unavailable(
            "the source is larger than glslang reads (2 GiB)".into(),
        ));
    }
    let mut raw = empty();
    // SAFETY: the request points at `source`, alive for the call; the C++ side fills `raw`
    // with buffers it allocated, which `take` copies and frees.
    unsafe { luz_glslang(&request, &mut raw) };
    checked(raw)
}

pub fn spirv_val(env: &str, words: &[u32]) -> Result<Answer, Unavailable> {
    let env_c = CString::new(env).map_err(|_| Unavailable(format!("bad environment {env:?}")))?;
    let mut raw = empty();
    // SAFETY: `env_c` and `words` live for the call; `raw` as in `glslang`.
    unsafe { luz_spirv_val(env_c.as_ptr(), words.as_ptr(), words.len(), &mut raw) };
    checked(raw)
}

/// The answer, or (`ok` below 0: an unknown environment, a C++ exception) why there is none.
fn checked(raw: RawAnswer) -> Result<Answer, Unavailable> {
    let failed = raw.ok < 0;
    let answer = take(raw);
    if failed {
        return Err(Unavailable(answer.log));
    }
    Ok(answer)
}

fn empty() -> RawAnswer {
    RawAnswer {
        ok: 0,
        log: std::ptr::null_mut(),
        words: std::ptr::null_mut(),
        word_count: 0,
    }
}

/// The answer's contents as Rust values; the C++ buffers freed.
fn take(mut raw: RawAnswer) -> Answer {
    let log = if raw.log.is_null() {
        String::new()
    } else {
        // SAFETY: a NUL-terminated buffer the C++ side allocated.
        unsafe { CStr::from_ptr(raw.log) }
            .to_string_lossy()
            .into_owned()
    };
    let spirv = if raw.words.is_null() {
        Vec::new()
    } else {
        // SAFETY: `word_count` words the C++ side allocated.
        unsafe { std::slice::from_raw_parts(raw.words, raw.word_count) }
            .iter()
            .flat_map(|w| w.to_le_bytes())
            .collect()
    };
    let ok = raw.ok == 1;
    // SAFETY: frees what the C++ side allocated, once.
    unsafe { luz_answer_free(&mut raw) };
    Answer { ok, log, spirv }
}
