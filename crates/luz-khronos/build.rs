//! Links glslang and SPIRV-Tools from the system's static libraries (Debian: `glslang-dev` and
//! `spirv-tools`) when they are there, with `cpp/khronos.cpp` over them; else luz runs the
//! tools' binaries. `LUZ_KHRONOS_LIBRARIES`: `auto` (the default), `require` (a build without
//! them fails, saying what to install) or `off`. `LUZ_KHRONOS_LIB_DIR`: where to look first.

use std::path::{Path, PathBuf};

/// The static libraries, in link order.
const LIBRARIES: &[&str] = &[
    "glslang-default-resource-limits",
    "SPIRV",
    "glslang",
    "MachineIndependent",
    "OSDependent",
    "GenericCodeGen",
    "OGLCompiler",
    "SPIRV-Tools-opt",
    "SPIRV-Tools",
];

/// The headers the C++ file includes, under an include folder.
const HEADERS: &[&str] = &[
    "glslang/Public/ShaderLang.h",
    "glslang/Public/ResourceLimits.h",
    "glslang/SPIRV/GlslangToSpv.h",
    "glslang/build_info.h",
    "spirv-tools/libspirv.hpp",
];

fn main() {
    println!("cargo:rerun-if-changed=cpp/khronos.cpp");
    println!("cargo:rerun-if-env-changed=LUZ_KHRONOS_LIBRARIES");
    println!("cargo:rerun-if-env-changed=LUZ_KHRONOS_LIB_DIR");
    println!("cargo:rustc-check-cfg=cfg(luz_khronos_linked)");
    let mode = std::env::var("LUZ_KHRONOS_LIBRARIES").unwrap_or_else(|_| "auto".into());
    if mode == "off" {
        return;
    }
    match find().and_then(|(lib_dir, include_dir)| link(&lib_dir, &include_dir)) {
        Ok(()) => {}
        Err(missing) if mode == "require" => {
            panic!(
                "LUZ_KHRONOS_LIBRARIES=require, but {missing} was not found: install glslang and SPIRV-Tools' libraries (Debian: `apt-get install -y glslang-dev spirv-tools`) or set LUZ_KHRONOS_LIB_DIR"
            )
        }
        Err(missing) => println!(
            "cargo:warning=luz-khronos: {missing} not found: luz will run glslangValidator and spirv-val as processes (slower); `apt-get install -y glslang-dev spirv-tools` and rebuild to link them in"
        ),
    }
}

/// The library and include folders holding everything, or the first thing missing.
fn find() -> Result<(PathBuf, PathBuf), String> {
    let mut lib_dirs: Vec<PathBuf> = Vec::new();
    if let Some(dir) = std::env::var_os("LUZ_KHRONOS_LIB_DIR") {
        lib_dirs.push(dir.into());
    }
    let arch = std::env::var("CARGO_CFG_TARGET_ARCH").unwrap_or_default();
    let os = std::env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    if os != "linux" {
        return Err(format!(
            "a build for {os} (only Linux's system libraries are looked for)"
        ));
    }
    lib_dirs.extend(
        [
            format!("/usr/lib/{arch}-linux-gnu"),
            "/usr/lib64".to_string(),
            "/usr/lib".to_string(),
            "/usr/local/lib".to_string(),
        ]
        .map(PathBuf::from),
    );
    let lib_dir = lib_dirs
        .iter()
        .find(|dir| {
            LIBRARIES
                .iter()
                .all(|l| dir.join(format!("lib{l}.a")).is_file())
        })
        .ok_or_else(|| {
            let first_missing = LIBRARIES
                .iter()
                .find(|l| {
                    !lib_dirs
                        .iter()
                        .any(|d| d.join(format!("lib{l}.a")).is_file())
                })
                .unwrap_or(&LIBRARIES[0]);
            format!("lib{first_missing}.a")
        })?
        .clone();
    let include_dir = [lib_dir.join("../../include"), lib_dir.join("../include")]
        .into_iter()
        .chain([
            PathBuf::from("/usr/include"),
            PathBuf::from("/usr/local/include"),
        ])
        .find(|dir| HEADERS.iter().all(|h| dir.join(h).is_file()))
        .ok_or_else(|| format!("the headers {}", HEADERS.join(", ")))?;
    Ok((lib_dir, include_dir))
}

/// Compiles `cpp/khronos.cpp` and links it with the libraries; `Err` when no C++ compiler
/// compiles it.
fn link(lib_dir: &Path, include_dir: &Path) -> Result<(), String> {
    cc::Build::new()
        .cpp(true)
        .std("c++17")
        .include(include_dir)
        .file("cpp/khronos.cpp")
        .warnings(false)
        .cargo_warnings(false)
        .try_compile("luz_khronos")
        .map_err(|e| format!("a C++ compiler that builds cpp/khronos.cpp ({e})"))?;
    println!("cargo:rustc-link-search=native={}", lib_dir.display());
    for library in LIBRARIES {
        println!("cargo:rustc-link-lib=static={library}");
    }
    println!("cargo:rustc-link-lib=dylib=stdc++");
    println!("cargo:rustc-link-lib=dylib=pthread");
    println!("cargo:rustc-cfg=luz_khronos_linked");
    let info =
        std::fs::read_to_string(include_dir.join("glslang/build_info.h")).unwrap_or_default();
    let part = |name: &str| {
        info.lines()
            .find_map(|l| l.strip_prefix(&format!("#define GLSLANG_VERSION_{name} ")))
            .map(|v| v.trim().trim_matches('"').to_string())
            .unwrap_or_default()
    };
    println!(
        "cargo:rustc-env=LUZ_GLSLANG_VERSION={}.{}.{}{}",
        part("MAJOR"),
        part("MINOR"),
        part("PATCH"),
        part("FLAVOR")
    );
    Ok(())
}
