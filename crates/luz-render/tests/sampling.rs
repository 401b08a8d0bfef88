//! Shaders whose textures and samplers are separate bindings (as WebGPU has them, and as a
//! combined image sampler is split into), drawn on every backend: each pixel must hold the
//! texels its own texture and sampler give. Valid WGSL that samples the wrong binding passes
//! naga's validation; only the values show it. Each case first checks, on the CPU, that a swap
//! of its textures or of its samplers would change the image beyond the tolerance, so that a
//! pass means the bindings were right.
//!
//! The binding lists come from luz-shader's reflection of each module
//! ([`sampling::resources`]); the texels of each binding are the test's, by variable name.

use crate::common::{self, sampling};

use luz_render::Backend;
use luz_shader::Reflection;
use sampling::{Declared, Depths, Kind, Pixels, SIZE, TEXELS, Texels, View};
use wgpu::{AddressMode, CompareFunction};

/// The largest difference of a channel from the expected value, in units of 1/255.
const TOLERANCE: f64 = 1.0;

/// The texel index along one axis of a [`TEXELS`]-texel layer that a nearest-filter sampler
/// with `address` reads at normalized `coord`.
fn nearest(coord: f64, address: AddressMode) -> usize {
    let n = i64::from(TEXELS);
    let i = (coord * n as f64).floor() as i64;
    let i = match address {
        AddressMode::ClampToEdge => i.clamp(0, n - 1),
        AddressMode::Repeat => i.rem_euclid(n),
        other => panic!("no model of {other:?}"),
    };
    i as usize
}

/// A texel of `layer` at normalized `(u, v)`, in [0, 1].
fn sample(layer: &Texels, (u, v): (f64, f64), address: AddressMode) -> [f64; 4] {
    let (x, y) = (nearest(u, address), nearest(v, address));
    layer[y * TEXELS as usize + x].map(|c| f64::from(c) / 255.0)
}

/// The value of a comparison sampler with `compare` at normalized `(u, v)` (clamped to the
/// edge) of `depths`, against the reference `reference`: 1 where `reference compare depth`.
fn compare(depths: &Depths, (u, v): (f64, f64), compare: CompareFunction, reference: f64) -> f64 {
    let at = |c| nearest(c, AddressMode::ClampToEdge);
    let depth = f64::from(depths[at(v) * TEXELS as usize + at(u)]);
    let passes = match compare {
        CompareFunction::Less => reference < depth,
        CompareFunction::Greater => reference > depth,
        other => panic!("no model of {other:?}"),
    };
    if passes { 1.0 } else { 0.0 }
}

/// The pixels of a [`SIZE`]×[`SIZE`] target, each `shade` of its uv (as
/// [`sampling::fullscreen_vertex`] passes it).
fn image(shade: impl Fn((f64, f64)) -> [f64; 4]) -> Vec<[f64; 4]> {
    let centre = |i: u32| (f64::from(i) + 0.5) / f64::from(SIZE);
    (0..SIZE)
        .flat_map(|y| (0..SIZE).map(move |x| (centre(x), centre(y))))
        .map(shade)
        .collect()
}

/// The largest difference of a channel between two images, in units of 1/255.
fn difference(a: &[[f64; 4]], b: &[[f64; 4]]) -> f64 {
    a.iter()
        .zip(b)
        .flat_map(|(p, q)| p.iter().zip(q).map(|(x, y)| (x - y).abs() * 255.0))
        .fold(0.0, f64::max)
}

/// Checks that each of the `swaps` (a name, and the image the swap would draw) is told apart
/// from `expected`.
fn swaps_show(expected: &[[f64; 4]], swaps: &[(&str, Vec<[f64; 4]>)]) {
    for (swap, image) in swaps {
        let d = difference(expected, image);
        assert!(
            d > 2.0 * TOLERANCE,
            "with {swap}, the image differs by only {d:.2}/255: the test could not tell"
        );
    }
}

/// Draws WGSL `fragment` on every backend ([`module_holds_on_every_backend`]).
fn holds_on_every_backend(
    fragment: &str,
    supply: impl Fn(&str, Declared) -> Kind,
    expected: &[[f64; 4]],
) {
    let module = sampling::wgsl(fragment);
    let reflection = Reflection::of(&module).unwrap_or_else(|e| panic!("{e}"));
    module_holds_on_every_backend(module, &reflection, supply, expected);
}

/// Vulkan GLSL fragment shader `glsl` as `validate` carries it (its combined image samplers
/// split by luz-shader, through glslang's SPIR-V): the module and its reflection. Valid for
/// every target, with no diagnostic.
fn transpiled(glsl: &str) -> (naga::Module, Reflection) {
    use luz_shader::{ExternalMode, ExternalTools, ShaderSet, check_one, plan};
    let set = ShaderSet::from_files("sampling", [("textured.frag", glsl)]);
    let tools = ExternalTools::find(ExternalMode::Require).unwrap_or_else(|e| panic!("{e}"));
    let planned = plan(&set, 0, &[]);
    let outcome = check_one(&set, &planned[0], &tools);
    assert!(
        outcome.diagnostics.is_empty() && outcome.through_fallback,
        "{:?}",
        outcome.diagnostics
    );
    let compiled = outcome.compiled.expect("compiled");
    (compiled.module, compiled.reflection)
}

/// Draws `module` on every backend with the resources `reflection` lists, each one's contents
/// from `supply` by variable name, and holds the pixels to `expected`.
fn module_holds_on_every_backend(
    module: naga::Module,
    reflection: &Reflection,
    supply: impl Fn(&str, Declared) -> Kind,
    expected: &[[f64; 4]],
) {
    let resources = sampling::resources(reflection, |b, d| supply(&b.variable, d))
        .unwrap_or_else(|e| panic!("{e}"));
    let mut failures = Vec::new();
    for (backend, gpu) in common::every_backend() {
        let vertex = sampling::fullscreen_vertex();
        let pixels = sampling::draw(gpu, vertex, module.clone(), &resources)
            .unwrap_or_else(|e| panic!("on {backend}: {e}"));
        let d = difference(&unorm(&pixels), expected);
        eprintln!("{backend}: largest difference {d:.2}/255");
        if d > TOLERANCE {
            failures.push(format!(
                "{backend}: differs by {d:.2}/255:\n  drawn    {pixels:?}\n  expected {:?}",
                expected.iter().map(|p| p.map(quantize)).collect::<Vec<_>>()
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

fn unorm(pixels: &Pixels) -> Vec<[f64; 4]> {
    pixels
        .iter()
        .map(|p| p.map(|c| f64::from(c) / 255.0))
        .collect()
}

fn quantize(c: f64) -> u8 {
    (c.clamp(0.0, 1.0) * 255.0).round() as u8
}

fn texture(layer: Texels) -> Kind {
    Kind::Texture {
        view: View::D2,
        layers: vec![layer],
    }
}

fn weighted(a: [f64; 4], wa: f64, b: [f64; 4], wb: f64) -> [f64; 4] {
    std::array::from_fn(|c| a[c] * wa + b[c] * wb)
}

const DIFFUSE: Texels = [
    [200, 40, 40, 255],
    [40, 200, 40, 255],
    [40, 40, 200, 255],
    [200, 200, 40, 255],
];
const SPECULAR: Texels = [
    [20, 20, 20, 255],
    [120, 120, 120, 255],
    [250, 250, 250, 255],
    [60, 160, 220, 255],
];

/// Two textures, each with its own sampler, at bindings apart from theirs (the diffuse map's
/// sampler clamps to the edge, the specular map's repeats: the coordinates run past the edges,
/// so a swap of the samplers shows at the border), mixed by weights from a uniform block in
/// another group.
#[test]
fn two_textures_sample_through_their_own_samplers_at_split_bindings() {
    const FRAGMENT: &str = "
@group(0) @binding(1) var diffuse_map: texture_2d<f32>;
@group(0) @binding(2) var specular_map: texture_2d<f32>;
@group(0) @binding(3) var diffuse_sampler: sampler;
@group(0) @binding(4) var specular_sampler: sampler;
@group(1) @binding(0) var<uniform> weights: vec4<f32>;

@fragment
fn main(@location(0) uv: vec2<f32>) -> @location(0) vec4<f32> {
    let at = uv * 2.0 - 0.5;
    return textureSample(diffuse_map, diffuse_sampler, at) * weights.x
        + textureSample(specular_map, specular_sampler, at) * weights.y;
}
";
    let weights: [f32; 4] = [0.75, 0.25, 0.0, 0.0];
    let (wd, ws) = (f64::from(weights[0]), f64::from(weights[1]));
    let draw = |diffuse: &Texels, specular: &Texels, (ad, as_): (AddressMode, AddressMode)| {
        image(|(u, v)| {
            let at = (u * 2.0 - 0.5, v * 2.0 - 0.5);
            weighted(sample(diffuse, at, ad), wd, sample(specular, at, as_), ws)
        })
    };
    let addresses = (AddressMode::ClampToEdge, AddressMode::Repeat);
    let expected = draw(&DIFFUSE, &SPECULAR, addresses);
    swaps_show(
        &expected,
        &[
            ("the textures swapped", draw(&SPECULAR, &DIFFUSE, addresses)),
            (
                "the samplers swapped",
                draw(&DIFFUSE, &SPECULAR, (addresses.1, addresses.0)),
            ),
        ],
    );
    let supply = |variable: &str, _: Declared| match variable {
        "diffuse_map" => texture(DIFFUSE),
        "specular_map" => texture(SPECULAR),
        "diffuse_sampler" | "diffuse_map_sampler" => Kind::Sampler(addresses.0),
        "specular_sampler" | "specular_map_sampler" => Kind::Sampler(addresses.1),
        "weights" | "w" => Kind::Uniform(bytemuck::cast_slice(&weights).to_vec()),
        other => panic!("no resource for {other}"),
    };
    holds_on_every_backend(FRAGMENT, supply, &expected);
    // The same shader in Vulkan GLSL with combined image samplers, as luz-shader splits them:
    // the textures keep bindings 1 and 2, their samplers 1 + 3 and 2 + 3 (one past the set's
    // highest binding).
    const GLSL: &str = "#version 450
layout(location = 0) in vec2 uv;
layout(location = 0) out vec4 color;
layout(set = 0, binding = 1) uniform sampler2D diffuse_map;
layout(set = 0, binding = 2) uniform sampler2D specular_map;
layout(set = 1, binding = 0) uniform Weights { vec4 weights; } w;
vec4 fetch(sampler2D map, vec2 at) { return texture(map, at); }
void main() {
    vec2 at = uv * 2.0 - 0.5;
    color = fetch(diffuse_map, at) * w.weights.x + texture(specular_map, at) * w.weights.y;
}
";
    let (module, reflection) = transpiled(GLSL);
    let placed: Vec<(u32, &str, Option<&str>)> = reflection
        .bindings
        .iter()
        .filter(|b| b.group == 0)
        .map(|b| (b.binding, &*b.variable, b.combined.as_deref()))
        .collect();
    assert_eq!(
        placed,
        [
            (1, "diffuse_map", Some("diffuse_map")),
            (2, "specular_map", Some("specular_map")),
            (4, "diffuse_map_sampler", Some("diffuse_map")),
            (5, "specular_map_sampler", Some("specular_map")),
        ]
    );
    module_holds_on_every_backend(module, &reflection, supply, &expected);
}

/// Two depth textures, each with its own comparison sampler (less and greater), at split
/// bindings: `sampler2DShadow` split into `texture_depth_2d` and `sampler_comparison`.
#[test]
fn two_depth_textures_compare_through_their_own_comparison_samplers() {
    const FRAGMENT: &str = "
@group(0) @binding(1) var near_map: texture_depth_2d;
@group(0) @binding(2) var far_map: texture_depth_2d;
@group(0) @binding(3) var near_sampler: sampler_comparison;
@group(0) @binding(4) var far_sampler: sampler_comparison;

const REFERENCE: f32 = 0.5;

@fragment
fn main(@location(0) uv: vec2<f32>) -> @location(0) vec4<f32> {
    let near = textureSampleCompare(near_map, near_sampler, uv, REFERENCE);
    let far = textureSampleCompare(far_map, far_sampler, uv, REFERENCE);
    return vec4<f32>(near, far, 0.0, 1.0);
}
";
    const REFERENCE: f64 = 0.5;
    const NEAR: Depths = [0.25, 0.75, 0.75, 0.25];
    const FAR: Depths = [0.75, 0.75, 0.25, 0.25];
    let draw = |near: &Depths, far: &Depths, (cn, cf): (CompareFunction, CompareFunction)| {
        image(|at| {
            let n = compare(near, at, cn, REFERENCE);
            [n, compare(far, at, cf, REFERENCE), 0.0, 1.0]
        })
    };
    let compares = (CompareFunction::Less, CompareFunction::Greater);
    let expected = draw(&NEAR, &FAR, compares);
    swaps_show(
        &expected,
        &[
            ("the textures swapped", draw(&FAR, &NEAR, compares)),
            (
                "the samplers swapped",
                draw(&NEAR, &FAR, (compares.1, compares.0)),
            ),
        ],
    );
    let supply = |variable: &str, _: Declared| match variable {
        "near_map" => Kind::Depth(NEAR),
        "far_map" => Kind::Depth(FAR),
        "near_sampler" | "near_map_sampler" => Kind::ComparisonSampler(compares.0),
        "far_sampler" | "far_map_sampler" => Kind::ComparisonSampler(compares.1),
        other => panic!("no resource for {other}"),
    };
    holds_on_every_backend(FRAGMENT, supply, &expected);
    // `sampler2DShadow` in Vulkan GLSL, as luz-shader splits it.
    const GLSL: &str = "#version 450
layout(location = 0) in vec2 uv;
layout(location = 0) out vec4 color;
layout(set = 0, binding = 1) uniform sampler2DShadow near_map;
layout(set = 0, binding = 2) uniform sampler2DShadow far_map;
void main() {
    color = vec4(texture(near_map, vec3(uv, 0.5)), texture(far_map, vec3(uv, 0.5)), 0.0, 1.0);
}
";
    let (module, reflection) = transpiled(GLSL);
    module_holds_on_every_backend(module, &reflection, supply, &expected);
}

/// A texture array of four layers, one a quadrant of the target, each quadrant all four texels
/// of its layer: `sampler2DArray` split.
#[test]
fn each_layer_of_a_texture_array_samples_its_own_texels() {
    const FRAGMENT: &str = "
@group(0) @binding(0) var layers: texture_2d_array<f32>;
@group(0) @binding(2) var layer_sampler: sampler;

@fragment
fn main(@location(0) uv: vec2<f32>) -> @location(0) vec4<f32> {
    let quadrant = vec2<u32>(uv * 2.0);
    return textureSample(layers, layer_sampler, fract(uv * 2.0), quadrant.y * 2u + quadrant.x);
}
";
    // Every texel of every layer its own colour.
    let layers: Vec<Texels> = (0u8..4)
        .map(|l| std::array::from_fn(|i| [40 + 60 * l, 40 + 60 * i as u8, 230 - 50 * l, 255]))
        .collect();
    let expected = image(|(u, v)| {
        let quadrant = ((u * 2.0).floor(), (v * 2.0).floor());
        let layer = (quadrant.1 * 2.0 + quadrant.0) as usize;
        let at = ((u * 2.0).fract(), (v * 2.0).fract());
        sample(&layers[layer], at, AddressMode::ClampToEdge)
    });
    // Any other texel or layer at a pixel would show: the pixels are apart from each other.
    for (i, p) in expected.iter().enumerate() {
        for q in &expected[..i] {
            let d = difference(&[*p], &[*q]);
            assert!(d > 2.0 * TOLERANCE, "{p:?} and {q:?} are {d:.2}/255 apart");
        }
    }
    let supply = |variable: &str, _: Declared| match variable {
        "layers" => Kind::Texture {
            view: View::D2Array,
            layers: layers.clone(),
        },
        "layer_sampler" => Kind::Sampler(AddressMode::ClampToEdge),
        other => panic!("no resource for {other}"),
    };
    holds_on_every_backend(FRAGMENT, supply, &expected);
}

/// One texture read through two samplers (legal in WGSL and in Vulkan GLSL's separate
/// `texture2D` and `sampler`, never the result of splitting a combined image sampler) draws on
/// Vulkan; wgpu's GL backend, which binds each texture with one sampler, refuses the pipeline.
#[test]
fn one_texture_through_two_samplers_draws_on_vulkan_and_is_refused_on_gl() {
    const FRAGMENT: &str = "
@group(0) @binding(0) var map: texture_2d<f32>;
@group(0) @binding(1) var clamp_sampler: sampler;
@group(0) @binding(2) var repeat_sampler: sampler;

@fragment
fn main(@location(0) uv: vec2<f32>) -> @location(0) vec4<f32> {
    let at = uv * 2.0 - 0.5;
    return textureSample(map, clamp_sampler, at) * 0.75
        + textureSample(map, repeat_sampler, at) * 0.25;
}
";
    let module = sampling::wgsl(FRAGMENT);
    let reflection = Reflection::of(&module).unwrap_or_else(|e| panic!("{e}"));
    let resources = sampling::resources(&reflection, |b, _| match b.variable.as_str() {
        "map" => texture(DIFFUSE),
        "clamp_sampler" => Kind::Sampler(AddressMode::ClampToEdge),
        _ => Kind::Sampler(AddressMode::Repeat),
    })
    .unwrap_or_else(|e| panic!("{e}"));
    let expected = image(|(u, v)| {
        let at = (u * 2.0 - 0.5, v * 2.0 - 0.5);
        let clamped = sample(&DIFFUSE, at, AddressMode::ClampToEdge);
        weighted(
            clamped,
            0.75,
            sample(&DIFFUSE, at, AddressMode::Repeat),
            0.25,
        )
    });
    for (backend, gpu) in common::every_backend() {
        let drawn = sampling::draw(
            gpu,
            sampling::fullscreen_vertex(),
            module.clone(),
            &resources,
        );
        match (backend, drawn) {
            (Backend::Vulkan, Ok(pixels)) => {
                let d = difference(&unorm(&pixels), &expected);
                assert!(d <= TOLERANCE, "{backend}: differs by {d:.2}/255");
            }
            (Backend::Gl, Err(e)) => assert!(e.contains("multiple samplers"), "{backend}: {e}"),
            (backend, drawn) => panic!("{backend}: {drawn:?}"),
        }
    }
}

/// The reflection's bindings become the resources to draw with; one that does not fit its
/// declaration, or that the helper cannot draw, is refused with its binding.
#[test]
fn the_resources_come_from_the_reflection_and_must_fit_it() {
    let module = sampling::wgsl(
        "
@group(0) @binding(1) var map: texture_2d<f32>;
@group(0) @binding(3) var map_sampler: sampler;
@group(2) @binding(0) var<uniform> tint: vec4<f32>;

@fragment
fn main(@location(0) uv: vec2<f32>) -> @location(0) vec4<f32> {
    return textureSample(map, map_sampler, uv) * tint;
}
",
    );
    let reflection = Reflection::of(&module).unwrap_or_else(|e| panic!("{e}"));
    let mut seen = Vec::new();
    let resources = sampling::resources(&reflection, |b, declared| {
        seen.push((b.group, b.binding, declared));
        match declared {
            Declared::Texture(_) => texture(DIFFUSE),
            Declared::Sampler => Kind::Sampler(AddressMode::ClampToEdge),
            Declared::Uniform { size } => Kind::Uniform(vec![0; size as usize]),
            other => panic!("{other:?} is not in the shader"),
        }
    })
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        seen,
        [
            (0, 1, Declared::Texture(View::D2)),
            (0, 3, Declared::Sampler),
            (2, 0, Declared::Uniform { size: 16 }),
        ]
    );
    let at: Vec<_> = resources.iter().map(|r| (r.group, r.binding)).collect();
    assert_eq!(at, [(0, 1), (0, 3), (2, 0)]);
    let wrong = sampling::resources(&reflection, |_, _| Kind::Depth([0.0; 4]));
    let message = wrong.expect_err("a depth texture where a texture_2d<f32> is declared");
    assert!(message.contains("group 0 binding 1 (map)"), "{message}");
    let short = sampling::resources(&reflection, |_, declared| match declared {
        Declared::Uniform { .. } => Kind::Uniform(vec![0; 8]),
        Declared::Texture(_) => texture(DIFFUSE),
        _ => Kind::Sampler(AddressMode::ClampToEdge),
    });
    let message = short.expect_err("a uniform block given fewer bytes than it has");
    assert!(message.contains("group 2 binding 0 (tint)"), "{message}");
}
