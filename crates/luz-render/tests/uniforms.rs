//! The uniform data against the reflected block layouts of the compiled shaders, byte for byte:
//! for every permutation of the default matrix (0..=3 lights of each type, fog off and on) and
//! a big one, every field the reflection lists must hold, at its reflected offset, the value
//! meant for it; every byte of the block must belong to a field the test checked; and the
//! sizes must agree.

use std::collections::BTreeMap;

use glam::{DMat4, DVec3};
use luz_model::gpu::uniform_bytes;
use luz_render::probe::{PROBE_SHADER, ProbeCase, cases_bytes};
use luz_render::render::{FRAGMENT_SHADER, VERTEX_SHADER};
use luz_render::uniforms::{self, CameraUniform, ObjectUniform};
use luz_scene::{
    Fog, LightKind, Material, ViewDirectionalLight, ViewLights, ViewPointLight, ViewSpotLight,
};
use luz_shader::reflect::Binding;
use luz_shader::{Compiled, LightConfig, ShaderSet, compile_for};

fn compile(shader: &str, config: LightConfig) -> Compiled {
    compile_for(&ShaderSet::builtin(), shader, config)
        .unwrap_or_else(|r| panic!("{shader} [{}]:\n{}", config.name(), r.to_human()))
}

fn f32_bytes(values: &[f64]) -> Vec<u8> {
    values
        .iter()
        .flat_map(|&v| (v as f32).to_le_bytes())
        .collect()
}

fn vec3(v: DVec3) -> Vec<u8> {
    f32_bytes(&v.to_array())
}

fn mat4(m: DMat4) -> Vec<u8> {
    f32_bytes(&m.to_cols_array())
}

/// Distinct values: each call gives the next one (exact in f32, none repeated).
struct Distinct(u32);

impl Distinct {
    fn next(&mut self) -> f64 {
        self.0 += 1;
        f64::from(self.0) * 0.5 + 0.25
    }
    fn vec3(&mut self) -> DVec3 {
        DVec3::new(self.next(), self.next(), self.next())
    }
}

/// Lights of `config` with every value distinct, and the bytes each leaf field must hold,
/// by its path in the block.
fn lights_of(config: LightConfig) -> (DVec3, ViewLights, Option<Fog>, BTreeMap<String, Vec<u8>>) {
    let mut d = Distinct(0);
    let mut want = BTreeMap::new();
    let pad = || vec![0u8; 4];
    let ambient = d.vec3();
    want.insert("ambient".to_string(), vec3(ambient));
    want.insert("_pad0".to_string(), pad());
    let mut lights = ViewLights::default();
    for i in 0..config.count(LightKind::Point) {
        let l = ViewPointLight {
            position: d.vec3(),
            intensity: d.vec3(),
            attenuation: d.vec3(),
        };
        let p = format!("plights[{i}]");
        want.insert(format!("{p}.position"), vec3(l.position));
        want.insert(format!("{p}.intensity"), vec3(l.intensity));
        want.insert(format!("{p}.attenuation"), vec3(l.attenuation));
        for n in 0..3 {
            want.insert(format!("{p}._pad{n}"), pad());
        }
        lights.push(l);
    }
    for i in 0..config.count(LightKind::Directional) {
        let l = ViewDirectionalLight {
            direction: d.vec3(),
            intensity: d.vec3(),
        };
        let p = format!("dlights[{i}]");
        want.insert(format!("{p}.direction"), vec3(l.direction));
        want.insert(format!("{p}.intensity"), vec3(l.intensity));
        for n in 0..2 {
            want.insert(format!("{p}._pad{n}"), pad());
        }
        lights.push(l);
    }
    for i in 0..config.count(LightKind::Spot) {
        let l = ViewSpotLight {
            position: d.vec3(),
            direction: d.vec3(),
            cos_cutoff: d.next(),
            intensity: d.vec3(),
            attenuation: d.vec3(),
        };
        let p = format!("slights[{i}]");
        want.insert(format!("{p}.position"), vec3(l.position));
        want.insert(format!("{p}.cosCutoff"), f32_bytes(&[l.cos_cutoff]));
        want.insert(format!("{p}.direction"), vec3(l.direction));
        want.insert(format!("{p}.intensity"), vec3(l.intensity));
        want.insert(format!("{p}.attenuation"), vec3(l.attenuation));
        for n in 0..3 {
            want.insert(format!("{p}._pad{n}"), pad());
        }
        lights.push(l);
    }
    let fog = config.fog.then(|| Fog {
        density: d.next(),
        color: d.vec3(),
    });
    if let Some(f) = &fog {
        want.insert("fog.color".to_string(), vec3(f.color));
        want.insert("fog.density".to_string(), f32_bytes(&[f.density]));
    }
    (ambient, lights, fog, want)
}

/// Holds `bytes` against the reflected `block`: the sizes agree, every leaf field holds the
/// bytes `want` has for its path, no field is left unchecked, every byte of the block is in
/// a checked field, and every value the test meant to place was placed.
fn check_block(label: &str, block: &Binding, bytes: &[u8], want: &BTreeMap<String, Vec<u8>>) {
    assert_eq!(
        bytes.len(),
        block.size as usize,
        "{label}: {} bytes built, the reflected block {} is {} bytes",
        bytes.len(),
        block.type_name,
        block.size
    );
    let is_leaf = |path: &str| {
        !block.fields.iter().any(|f| {
            f.path.len() > path.len()
                && f.path.starts_with(path)
                && matches!(f.path.as_bytes()[path.len()], b'.' | b'[')
        })
    };
    let mut covered = vec![false; bytes.len()];
    let mut seen = 0;
    for field in &block.fields {
        let range = field.offset as usize..(field.offset + field.size) as usize;
        assert!(
            range.end <= bytes.len(),
            "{label}: {} lies beyond the block",
            field.path
        );
        if !is_leaf(&field.path) {
            continue;
        }
        let expected = want.get(&field.path).unwrap_or_else(|| {
            panic!(
                "{label}: the reflection lists {} ({}), which the test does not know",
                field.path, field.ty
            )
        });
        assert_eq!(
            &bytes[range.clone()],
            &expected[..],
            "{label}: {} ({}) at offset {}",
            field.path,
            field.ty,
            field.offset
        );
        assert_eq!(
            expected.len(),
            field.size as usize,
            "{label}: size of {}",
            field.path
        );
        for c in &mut covered[range] {
            assert!(!*c, "{label}: {} overlaps another field", field.path);
            *c = true;
        }
        seen += 1;
    }
    assert_eq!(
        seen,
        want.len(),
        "{label}: fields the test meant to place but the reflection does not list"
    );
    if let Some(gap) = covered.iter().position(|c| !c) {
        panic!("{label}: byte {gap} of the block is in no field");
    }
}

/// The values are distinct, so a swap of two fields could not go unseen.
fn assert_distinct(label: &str, want: &BTreeMap<String, Vec<u8>>) {
    let mut values: Vec<[u8; 4]> = want
        .iter()
        .filter(|(path, _)| !path.rsplit('.').next().unwrap_or("").starts_with("_pad"))
        .flat_map(|(_, b)| b.chunks_exact(4).map(|c| [c[0], c[1], c[2], c[3]]))
        .collect();
    let n = values.len();
    values.sort();
    values.dedup();
    assert_eq!(values.len(), n, "{label}: the test values are not distinct");
}

fn check_lights(config: LightConfig) {
    let compiled = compile(FRAGMENT_SHADER, config);
    let label = compiled.permutation.label();
    let block = compiled
        .reflection
        .binding(0, 1)
        .unwrap_or_else(|| panic!("{label}: no Lights block at set 0, binding 1"));
    assert_eq!(block.type_name, "Lights", "{label}");
    let (ambient, lights, fog, want) = lights_of(config);
    assert_distinct(&label, &want);
    let bytes = uniforms::lights_bytes(ambient, &lights, fog.as_ref());
    assert_eq!(
        bytes.len(),
        uniforms::lights_size(config),
        "{label}: lights_size"
    );
    check_block(&label, block, &bytes, &want);
}

#[test]
fn lights_match_the_reflection_in_every_permutation_of_the_default_matrix() {
    let matrix = LightConfig::matrix(luz_shader::DEFAULT_MAX_LIGHTS);
    assert_eq!(matrix.len(), 128);
    for config in matrix {
        check_lights(config);
    }
}

#[test]
fn lights_match_the_reflection_in_a_big_permutation() {
    for config in [
        LightConfig::none()
            .with(LightKind::Point, 24)
            .with(LightKind::Directional, 9)
            .with(LightKind::Spot, 17)
            .with_fog(true),
        LightConfig::none().with(LightKind::Directional, 40),
    ] {
        check_lights(config);
    }
}

const OBJECT_SCENE: &str = r#"
[camera]
eye = [0.5, 1.25, 3.5]
target = [0.25, -0.5, -2]
up = [0.1, 1, 0.2]
fov = 52
near = 0.25
far = 40
[[mesh]]
shape = "cube"
translate = [0.75, -1.5, -4.25]
rotate = [17, -33, 11]
scale = [1.5, 0.75, 2.25]
[mesh.material]
ka = [0.11, 0.12, 0.13]
kd = [0.21, 0.22, 0.23]
ks = [0.31, 0.32, 0.33]
shininess = 17.5
"#;

#[test]
fn camera_and_object_match_the_reflection_of_both_stages() {
    let scene = luz_scene::parse_scene(OBJECT_SCENE, "object.toml".as_ref())
        .unwrap_or_else(|e| panic!("{e}"));
    let config = scene.light_config();
    let vertex = compile(VERTEX_SHADER, config);
    let fragment = compile(FRAGMENT_SHADER, config);

    let camera = CameraUniform::of(&scene);
    let want: BTreeMap<String, Vec<u8>> =
        [("projection".to_string(), mat4(scene.projection()))].into();
    let block = vertex
        .reflection
        .binding(0, 0)
        .expect("Camera at set 0, binding 0");
    assert_eq!(block.type_name, "Camera");
    check_block("phong.vert Camera", block, &uniform_bytes(&camera), &want);

    let object = ObjectUniform::of(&scene, 0);
    let m = &scene.meshes[0].material;
    let pad = vec![0u8; 4];
    let want: BTreeMap<String, Vec<u8>> = [
        ("modelView", mat4(scene.model_view_matrix(0))),
        (
            "normalMatrix",
            mat4(DMat4::from_mat3(scene.normal_matrix(0))),
        ),
        ("material.ka", vec3(m.ka)),
        ("material.shininess", f32_bytes(&[m.shininess])),
        ("material.kd", vec3(m.kd)),
        ("material._pad0", pad.clone()),
        ("material.ks", vec3(m.ks)),
        ("material._pad1", pad),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .collect();
    for (stage, compiled) in [("phong.vert", &vertex), ("phong.frag", &fragment)] {
        let block = compiled
            .reflection
            .binding(1, 0)
            .expect("Object at set 1, binding 0");
        assert_eq!(block.type_name, "Object");
        check_block(
            &format!("{stage} Object"),
            block,
            &uniform_bytes(&object),
            &want,
        );
    }
}

/// The probe's `Cases` storage buffer: a runtime-sized array of `ProbeCase`, which the
/// reflection lists with its first two elements (so the stride is checked too).
#[test]
fn probe_cases_match_the_reflection_of_the_storage_buffer() {
    let compiled = compile(
        PROBE_SHADER,
        LightConfig::none()
            .with(LightKind::Point, 1)
            .with(LightKind::Directional, 1)
            .with(LightKind::Spot, 1)
            .with_fog(true),
    );
    let block = compiled
        .reflection
        .binding(1, 0)
        .expect("Cases at set 1, binding 0");
    assert_eq!(
        (block.space, block.type_name.as_str()),
        ("storage", "Cases")
    );
    let mut d = Distinct(0);
    let mut want = BTreeMap::new();
    let pad = || vec![0u8; 4];
    let mut cases = Vec::new();
    for i in 0..2 {
        let c = ProbeCase {
            position: d.vec3(),
            normal: d.vec3(),
            material: Material {
                ka: d.vec3(),
                kd: d.vec3(),
                ks: d.vec3(),
                shininess: d.next(),
            },
        };
        let p = format!("cases[{i}]");
        want.insert(format!("{p}.position"), vec3(c.position));
        want.insert(format!("{p}.normal"), vec3(c.normal));
        want.insert(format!("{p}.material.ka"), vec3(c.material.ka));
        want.insert(format!("{p}.material.kd"), vec3(c.material.kd));
        want.insert(format!("{p}.material.ks"), vec3(c.material.ks));
        want.insert(
            format!("{p}.material.shininess"),
            f32_bytes(&[c.material.shininess]),
        );
        for n in 0..2 {
            want.insert(format!("{p}._pad{n}"), pad());
            want.insert(format!("{p}.material._pad{n}"), pad());
        }
        cases.push(c);
    }
    assert_distinct("probe.comp Cases", &want);
    let bytes = cases_bytes(&cases);
    // The block's size is one element's; with two cases the buffer holds two strides.
    let mut two = block.clone();
    two.size = 2 * block.size;
    check_block("probe.comp Cases", &two, &bytes, &want);
}

/// The table's GLSL names are the shader's: with one light of a kind, the `Lights` block has
/// the array `block_array` of `glsl_struct`, one element `gpu_size` bytes long, a shader
/// specialized over the kind's `define` and its function `shade_function`.
#[test]
fn the_table_of_kinds_names_what_the_shader_declares() {
    for kind in LightKind::ALL {
        let info = kind.info();
        let compiled = compile(FRAGMENT_SHADER, LightConfig::none().with(kind, 1));
        assert!(
            compiled
                .permutation
                .defines
                .iter()
                .any(|(d, v)| d == info.define && v == "1"),
            "{kind:?}: {:?}",
            compiled.permutation.defines
        );
        let block = compiled.reflection.binding(0, 1).expect("Lights");
        let array = block
            .field(info.block_array)
            .unwrap_or_else(|| panic!("{kind:?}: no `{}` in Lights", info.block_array));
        assert_eq!(
            array.ty,
            format!("array<{}, 1>", info.glsl_struct),
            "{kind:?}"
        );
        assert_eq!(array.size as usize, info.gpu_size, "{kind:?}");
        assert!(
            compiled
                .module
                .functions
                .iter()
                .any(|(_, f)| f.name.as_deref() == Some(info.shade_function)),
            "{kind:?}: no function `{}` in the shader",
            info.shade_function
        );
    }
}
