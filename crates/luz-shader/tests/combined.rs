//! The split of combined image samplers (`front::combined`) on glslang's own SPIR-V: spirv-val
//! accepts what it writes, for every kind of combined sampler the textured fixtures use, and
//! naga's SPIR-V front end and validator read it.

use std::process::Command;

use luz_shader::front::combined::{SplitSampler, split};
use luz_shader::front::spirv::{spirv_bytes, spirv_in_options, spirv_words};
use luz_test_support::path;
use rspirv::binary::Assemble;

/// glslangValidator -V on `file` (its includes beside it), the SPIR-V's words.
fn glslang(file: &str, env: &str) -> Vec<u32> {
    let out = tempfile::NamedTempFile::new().unwrap();
    let status = Command::new("glslangValidator")
        .args(["-V", "--target-env", env, "-o"])
        .arg(out.path())
        .arg(path(file))
        .status()
        .expect("glslangValidator on PATH (`.ci/run` installs glslang-tools)");
    assert!(status.success(), "glslangValidator rejects {file}");
    spirv_words(&std::fs::read(out.path()).unwrap())
}

/// spirv-val's verdict on `words`, for `env`.
fn spirv_val(words: &[u32], env: &str) -> Result<(), String> {
    let file = tempfile::NamedTempFile::new().unwrap();
    std::fs::write(file.path(), spirv_bytes(words)).unwrap();
    let out = Command::new("spirv-val")
        .args(["--target-env", env])
        .arg(file.path())
        .output()
        .expect("spirv-val on PATH (`.ci/run` installs spirv-tools)");
    if out.status.success() {
        Ok(())
    } else {
        Err(String::from_utf8_lossy(&out.stderr).into_owned())
    }
}

/// [`split`] on `words`: the module's words after it, and what was split.
fn split_words(words: &[u32]) -> (Vec<u32>, Vec<SplitSampler>) {
    let mut module = rspirv::dr::load_words(words).unwrap();
    let splits = split(&mut module, &Default::default())
        .unwrap()
        .expect("combined samplers to split");
    (module.assemble(), splits)
}

#[test]
fn the_split_is_valid_spirv_that_naga_reads_for_every_environment() {
    let fixtures = [
        "tests/fixtures/projects/textured/shaders/textured.frag",
        "tests/fixtures/shaders/sampler2d-maps/lit.frag",
    ];
    for file in fixtures {
        for env in ["vulkan1.0", "vulkan1.2", "vulkan1.3"] {
            let (words, splits) = split_words(&glslang(file, env));
            assert!(!splits.is_empty(), "{file}");
            spirv_val(&words, env).unwrap_or_else(|e| panic!("{file} for {env}: {e}"));
            let module =
                naga::front::spv::parse_u8_slice(&spirv_bytes(&words), &spirv_in_options())
                    .unwrap_or_else(|e| panic!("{file} for {env}: {e}"));
            naga::valid::Validator::new(
                naga::valid::ValidationFlags::all(),
                naga::valid::Capabilities::all(),
            )
            .validate(&module)
            .unwrap_or_else(|e| panic!("{file} for {env}: {e:?}"));
        }
    }
}

#[test]
fn each_sampler_takes_a_binding_past_its_set_s_highest_in_the_textures_order() {
    let words = glslang(
        "tests/fixtures/shaders/sampler2d-maps/lit.frag",
        "vulkan1.1",
    );
    let (_, splits) = split_words(&words);
    let s = |name: &str, texture_binding, sampler_binding| SplitSampler {
        name: name.to_string(),
        group: 1,
        texture_binding,
        sampler_binding,
    };
    assert_eq!(splits, [s("diffuseMap", 0, 2), s("specularMap", 1, 3)]);
    // A module with no combined sampler is left as it is.
    let plain = glslang(
        "tests/fixtures/projects/textured/shaders/mesh.vert",
        "vulkan1.1",
    );
    let mut module = rspirv::dr::load_words(&plain).unwrap();
    let before = module.assemble();
    assert_eq!(split(&mut module, &Default::default()), Ok(None));
    assert_eq!(module.assemble(), before);
}
