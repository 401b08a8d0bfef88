//! The rewrites of glslang's own SPIR-V before naga's SPIR-V front end reads it: the split of
//! combined image samplers (`front::combined`), for every kind of combined sampler the textured
//! fixtures use, and the lowering of what naga does not read (`front::lower`). spirv-val
//! accepts what each writes, and naga's SPIR-V front end and validator read it.

use std::process::Command;

use luz_shader::front::combined::{SplitSampler, split};
use luz_shader::front::lower::lower;
use luz_shader::front::spirv::{spirv_bytes, spirv_in_options, spirv_words};
use luz_test_support::path;
use rspirv::binary::Assemble;

/// glslangValidator -V on `file` (its includes beside it), the SPIR-V's words.
fn glslang(file: &str, env: &str) -> Vec<u32> {
    glslang_with(file, env, &[])
}

/// [`glslang`] with `extra` arguments (`-I` folders).
fn glslang_with(file: &str, env: &str, extra: &[String]) -> Vec<u32> {
    let out = tempfile::NamedTempFile::new().unwrap();
    let status = Command::new("glslangValidator")
        .args(["-V", "--target-env", env])
        .args(extra)
        .arg("-o")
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
            naga_reads(&words, &format!("{file} for {env}"));
        }
    }
}

/// The module naga's SPIR-V front end reads from `words`, which naga's validator accepts.
fn naga_reads(words: &[u32], what: &str) -> naga::Module {
    let module = naga::front::spv::parse_u8_slice(&spirv_bytes(words), &spirv_in_options())
        .unwrap_or_else(|e| panic!("{what}: {e}"));
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::all(),
    )
    .validate(&module)
    .unwrap_or_else(|e| panic!("{what}: {e:?}"));
    module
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

/// The opcodes of `words`, each as often as it occurs.
fn ops(words: &[u32]) -> Vec<rspirv::spirv::Op> {
    let module = rspirv::dr::load_words(words).unwrap();
    module.all_inst_iter().map(|i| i.class.opcode).collect()
}

#[test]
fn what_naga_does_not_read_of_glslang_s_spirv_is_lowered_to_valid_spirv_it_reads() {
    use rspirv::spirv::Op;
    // SPIR-V 1.5 (Vulkan 1.2), where glslang writes a struct copy as OpCopyLogical.
    let env = "vulkan1.2";
    let dir = "tests/fixtures/projects/deferred";
    let include = vec![format!("-I{}", path(&format!("{dir}/include")).display())];
    for (file, construct) in [
        ("composition.frag", Op::Undef),
        ("blur.frag", Op::SpecConstantOp),
        ("cull.comp", Op::CopyLogical),
    ] {
        let words = glslang_with(&format!("{dir}/shaders/{file}"), env, &include);
        assert!(ops(&words).contains(&construct), "{file}: {construct:?}");
        let mut module = rspirv::dr::load_words(&words).unwrap();
        assert!(lower(&mut module), "{file}");
        // The fragment shaders' combined samplers are split too, as on the way to naga.
        split(&mut module, &Default::default()).unwrap();
        let lowered = module.assemble();
        spirv_val(&lowered, env).unwrap_or_else(|e| panic!("{file}: {e}"));
        let module = naga_reads(&lowered, file);
        match file {
            // Only module scope's OpUndef is left, which naga reads as a zero value.
            "composition.frag" => {
                let module = rspirv::dr::load_words(&lowered).unwrap();
                let in_functions = module.functions.iter().flat_map(|f| &f.blocks);
                let undef = in_functions
                    .flat_map(|b| &b.instructions)
                    .any(|i| i.class.opcode == Op::Undef);
                assert!(!undef);
            }
            // The comparison is made in `main` (naga's function behind the entry point), on
            // the specialization constant: a pipeline that specializes it still picks the
            // direction.
            "blur.frag" => {
                assert!(!ops(&lowered).contains(&Op::SpecConstantOp));
                assert_eq!(module.overrides.len(), 1);
                let reads_override = module.functions.iter().any(|(_, f)| {
                    f.expressions
                        .iter()
                        .any(|(_, e)| matches!(e, naga::Expression::Override(_)))
                });
                assert!(reads_override, "{:?}", module.functions);
            }
            // The copies are made member by member, the write-only buffer is writable and the
            // read-only one is not.
            "cull.comp" => {
                assert!(!ops(&lowered).contains(&Op::CopyLogical));
                let access = |block: &str| {
                    let g = module
                        .global_variables
                        .iter()
                        .find(|(_, g)| module.types[g.ty].name.as_deref() == Some(block));
                    match g.map(|(_, g)| g.space) {
                        Some(naga::AddressSpace::Storage { access }) => access,
                        other => panic!("{block}: {other:?}"),
                    }
                };
                assert!(access("Draws").contains(naga::StorageAccess::STORE));
                assert!(!access("Meshes").contains(naga::StorageAccess::STORE));
            }
            _ => unreachable!(),
        }
    }
}
