//! Where the time of one permutation goes: each stage of the pipeline timed on its own over the
//! default matrix, single-threaded (figures in docs/performance.md).
//!
//!     cargo run --release -p luz-shader --example stages

use std::time::Instant;

use luz_shader::back::spirv::spirv_options;
use luz_shader::front::spirv::spirv_in_options;
use luz_shader::{DEFAULT_MAX_LIGHTS, Reflection, ShaderSet, plan, source};
use naga::valid::{Capabilities, ValidationFlags, Validator};

const PASSES: usize = 3;
const STAGES: [&str; 8] = [
    "expand (includes, defines)",
    "naga GLSL front end",
    "naga validator",
    "WGSL out",
    "WGSL read back + validate",
    "SPIR-V out",
    "SPIR-V read back + validate",
    "reflection",
];

fn main() {
    let set = ShaderSet::builtin();
    let planned: Vec<_> = plan(&set, DEFAULT_MAX_LIGHTS, &[])
        .into_iter()
        .filter(|p| p.permutation.shader.starts_with("phong."))
        .collect();
    let validator = || Validator::new(ValidationFlags::all(), Capabilities::default());
    let mut seconds = [0f64; STAGES.len()];
    for _ in 0..PASSES {
        for p in &planned {
            let mut clock = Instant::now();
            let mut lap = |stage: usize| {
                seconds[stage] += clock.elapsed().as_secs_f64();
                clock = Instant::now();
            };
            let e = source::expand(&set, &p.permutation.shader, &p.permutation.defines).unwrap();
            lap(0);
            let stage = p
                .stage
                .naga()
                .expect("the repository's shaders are naga's stages");
            let options = naga::front::glsl::Options::from(stage);
            let module = naga::front::glsl::Frontend::default()
                .parse(&options, &e.text)
                .unwrap();
            lap(1);
            let info = validator().validate(&module).unwrap();
            lap(2);
            let flags = naga::back::wgsl::WriterFlags::empty();
            let wgsl = naga::back::wgsl::write_string(&module, &info, flags).unwrap();
            lap(3);
            validator()
                .validate(&naga::front::wgsl::parse_str(&wgsl).unwrap())
                .unwrap();
            lap(4);
            let pipeline = naga::back::spv::PipelineOptions {
                shader_stage: stage,
                entry_point: "main".into(),
            };
            let words =
                naga::back::spv::write_vec(&module, &info, &spirv_options(), Some(&pipeline))
                    .unwrap();
            lap(5);
            let bytes: Vec<u8> = words.iter().flat_map(|w| w.to_le_bytes()).collect();
            let back = naga::front::spv::parse_u8_slice(&bytes, &spirv_in_options()).unwrap();
            validator().validate(&back).unwrap();
            lap(6);
            Reflection::of(&module).unwrap();
            lap(7);
        }
    }
    let per = (PASSES * planned.len()) as f64;
    for (stage, s) in STAGES.iter().zip(seconds) {
        println!("{stage:30} {:.2} ms/permutation", s * 1e3 / per);
    }
}
