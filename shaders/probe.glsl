// The function probe: each function of lighting.glsl (and shadeFragment) evaluated on one
// sample of its inputs, in a compute shader or in a fragment shader (one pixel per sample),
// so that `cargo xtask probe` can hold the adapter's f32 results against f64 in both stages.
//
// Included by three small entry points that luz-render writes (`#define PROBE_VERTEX`,
// `PROBE_COMPUTE` or `PROBE_FRAGMENT`, then this file); they are not part of the shader matrix.
// A sample is 32 floats and the function's number (`op`, `ProbeFunction::op`). Where each input
// is among the floats is said once, by the function's input struct in
// `luz_render::probe::functions::inputs` (its fields in order, laid out by encase); the reads
// below follow it, and its test holds a field of each struct at the offset read here.

#ifdef PROBE_VERTEX
// A triangle that covers the viewport.
void main() {
    vec2 p = vec2(float((gl_VertexIndex << 1) & 2), float(gl_VertexIndex & 2));
    gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
#else

#include "lighting.glsl"
#include "lights_block.glsl"
#include "shade.glsl"

#define PROBE_ARGS 32
// The width of the fragment probe's target: sample i is pixel (i % width, i / width).
#define PROBE_WIDTH 256

#define F_ATTENUATION 0u
#define F_SPECULAR 1u
#define F_CONE 2u
#define F_FOG 3u
#define F_POINT 4u
#define F_DIRECTIONAL 5u
#define F_SPOT 6u
#define F_SHADE 7u

struct Sample {
    float x[PROBE_ARGS];
    uint op;
};

layout(set = 1, binding = 0) readonly buffer Samples {
    Sample samples[];
};

vec3 arg3(uint i, uint at) {
    return vec3(samples[i].x[at], samples[i].x[at + 1u], samples[i].x[at + 2u]);
}

float arg(uint i, uint at) {
    return samples[i].x[at];
}

// The material: SurfaceInput's first fields (ka, shininess, kd, ks: Material's order).
Material materialArg(uint i) {
    return Material(arg3(i, 0u), arg(i, 3u), arg3(i, 4u), 0.0, arg3(i, 7u), 0.0);
}

// The light terms (PointInput, DirectionalInput, SpotInput): a SurfaceInput, then the light;
// V = normalize(-P) as shadeFragment computes it.
vec3 lightTerm(uint i, uint op) {
    Material m = materialArg(i);
    vec3 P = arg3(i, 10u);
    vec3 N = arg3(i, 13u);
    vec3 V = normalize(-P);
#if NUM_PLIGHTS > 0
    if (op == F_POINT) {
        // PointInput
        PointLight l = PointLight(arg3(i, 16u), 0.0, arg3(i, 19u), 0.0, arg3(i, 22u), 0.0);
        return shadePLight(l, m, P, N, V);
    }
#endif
#if NUM_DLIGHTS > 0
    if (op == F_DIRECTIONAL) {
        // DirectionalInput
        DirLight l = DirLight(arg3(i, 16u), 0.0, arg3(i, 19u), 0.0);
        return shadeDLight(l, m, P, N, V);
    }
#endif
#if NUM_SLIGHTS > 0
    if (op == F_SPOT) {
        // SpotInput
        SpotLight l = SpotLight(arg3(i, 16u), arg(i, 28u), arg3(i, 25u), 0.0, arg3(i, 19u),
                                0.0, arg3(i, 22u), 0.0);
        return shadeSLight(l, m, P, N, V);
    }
#endif
    return vec3(0.0);
}

// The function of sample i on its inputs.
vec4 evaluate(uint i) {
    uint op = samples[i].op;
#if NUM_PLIGHTS > 0 || NUM_SLIGHTS > 0
    if (op == F_ATTENUATION) {
        // AttenuationInput
        return vec4(distanceAttenuation(arg3(i, 0u), arg(i, 3u)), 0.0, 0.0, 0.0);
    }
#endif
    if (op == F_SPECULAR) {
        // SpecularInput; NdotL = dot(N, L) as phongTerm has it
        vec3 N = arg3(i, 0u);
        vec3 L = arg3(i, 3u);
        return vec4(specularFactor(N, L, arg3(i, 6u), dot(N, L), arg(i, 9u)), 0.0, 0.0, 0.0);
    }
#if NUM_SLIGHTS > 0
    if (op == F_CONE) {
        // ConeInput; L as shadeSLight computes it. Out: the test, and dot(-L, D).
        vec3 toLight = arg3(i, 0u) - arg3(i, 3u);
        vec3 L = directionToLight(toLight, length(toLight), arg3(i, 10u));
        vec3 D = arg3(i, 6u);
        return vec4(insideCone(L, D, arg(i, 9u)) ? 1.0 : 0.0, dot(-L, D), 0.0, 0.0);
    }
#endif
#if FOG
    if (op == F_FOG) {
        // FogInput
        Fog fog = Fog(arg3(i, 0u), arg(i, 3u));
        return vec4(applyFog(fog, arg3(i, 4u), arg3(i, 7u)), 0.0);
    }
#endif
    if (op == F_SHADE) {
        // SurfaceInput; the lights are the block's
        return vec4(shadeFragment(materialArg(i), arg3(i, 10u), arg3(i, 13u)), 0.0);
    }
    return vec4(lightTerm(i, op), 0.0);
}

#ifdef PROBE_COMPUTE
layout(local_size_x = 64) in;

layout(set = 1, binding = 1) buffer Results {
    vec4 results[];
};

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i < uint(samples.length())) {
        results[i] = evaluate(i);
    }
}
#endif

#ifdef PROBE_FRAGMENT
layout(location = 0) out vec4 result;

void main() {
    uint i = uint(gl_FragCoord.y) * uint(PROBE_WIDTH) + uint(gl_FragCoord.x);
    result = i < uint(samples.length()) ? evaluate(i) : vec4(0.0);
}
#endif

#endif
