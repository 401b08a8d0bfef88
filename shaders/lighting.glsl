// The lighting model of docs/lighting-model.md: Phong shading with point, directional and spot
// lights and exponential-squared fog, computed in view space.
//
// Shared by every shader that lights something (the fragment shader, and probes and tests that
// run the same functions). The light counts NUM_PLIGHTS, NUM_DLIGHTS, NUM_SLIGHTS and the switch
// FOG are compile-time defines; a count of 0 (or FOG 0) removes that type's declarations and code.
//
// Every struct here is laid out as vec3 + float pairs, so that its std140 (GLSL) and WGSL uniform
// layouts are the same and the Rust side can upload it byte for byte.

#ifndef NUM_PLIGHTS
#define NUM_PLIGHTS 0
#endif
#ifndef NUM_DLIGHTS
#define NUM_DLIGHTS 0
#endif
#ifndef NUM_SLIGHTS
#define NUM_SLIGHTS 0
#endif
#ifndef FOG
#define FOG 0
#endif

// How many lights of each kind the loops run over: the compile-time counts here. The
// uber-shader (uber.frag) defines these first, as the counts of its uniform block bounded by
// the compile-time maxima.
#ifndef PLIGHTS_COUNT
#define PLIGHTS_COUNT NUM_PLIGHTS
#endif
#ifndef DLIGHTS_COUNT
#define DLIGHTS_COUNT NUM_DLIGHTS
#endif
#ifndef SLIGHTS_COUNT
#define SLIGHTS_COUNT NUM_SLIGHTS
#endif

// The precision of the lighting arithmetic: f32, or f16 when LIGHTING_HALF is defined (the
// `half` approximation, phong_half.frag, which enables GL_EXT_shader_explicit_arithmetic_types_float16).
// `real` and `real3` are the lighting's types; REAL(x) and REAL3(x) convert a literal or an f32
// value (the blocks and the stage inputs stay f32) into them. In f32 they are no-ops, so the
// other shaders' output is unchanged by them. Every literal in arithmetic goes through REAL: a
// bare 1.0 next to an f16 value would turn the operation into f32.
#ifdef LIGHTING_HALF
#define real float16_t
#define real3 f16vec3
#define REAL(x) float16_t(x)
#define REAL3(x) f16vec3(x)
// The largest finite f16, which keeps a huge attenuation finite (a tiny k0 is allowed).
const real MAX_FINITE = REAL(65504.0);
// length() and normalize() square their argument: in f16, dot(v, v) overflows to infinity once
// |v| passes sqrt(65504) ≈ 256, and a light 300 units away would vanish. Scaled by the largest
// component first, the length is finite over f16's whole range (luz-render refuses a scene
// whose view space reaches beyond it under `half`).
real scaledLength(real3 v) {
    real m = max(abs(v.x), max(abs(v.y), abs(v.z)));
    return m > REAL(0.0) ? m * length(v / m) : REAL(0.0);
}
real3 scaledNormalize(real3 v) {
    real m = max(abs(v.x), max(abs(v.y), abs(v.z)));
    return m > REAL(0.0) ? normalize(v / m) : v;
}
#define LENGTH(v) scaledLength(v)
#define NORMALIZE(v) scaledNormalize(v)
#else
#define real float
#define real3 vec3
#define REAL(x) (x)
#define REAL3(x) (x)
#define LENGTH(v) length(v)
#define NORMALIZE(v) normalize(v)
// The largest finite f32, used to keep a huge attenuation finite (a tiny k0 is allowed).
const real MAX_FINITE = 3.4028234e38;
#endif

#include "material.glsl"

// Specular factor max(dot(R, V), 0)^n, zero where the light is behind the surface.
// x^0 is 1 (also for x = 0), reached without calling pow(0, 0), which GLSL leaves undefined.
// R·V ≤ 1 for unit vectors; it is clamped to 1 as well, so that a normal that is not quite unit
// length (or R·V rounded above 1) cannot raise the factor above 1 or, with a large n, to +inf.
real specularFactor(real3 N, real3 L, real3 V, real NdotL, real shininess) {
    if (NdotL <= REAL(0.0)) {
        return REAL(0.0);
    }
    if (shininess == REAL(0.0)) {
        return REAL(1.0);
    }
#ifdef SPECULAR_BLINN
    // Blinn-Phong (the `blinn-phong` approximation): N·H with H the half vector, and the
    // exponent times 4, which keeps a highlight about the size of Phong's R·V one.
    real3 H = L + V;
    real h = length(H);
    if (h == REAL(0.0)) {
        return REAL(0.0);
    }
    return pow(clamp(dot(N, H / h), REAL(0.0), REAL(1.0)), REAL(4.0) * shininess);
#else
    real3 R = reflect(-L, N);
    return pow(clamp(dot(R, V), REAL(0.0), REAL(1.0)), shininess);
#endif
}

// One light's diffuse and specular contribution, with the practical's per-term clamps.
real3 phongTerm(Material m, real3 N, real3 L, real3 V, real3 Il, real fatt) {
    real NdotL = dot(N, L);
    real diff = max(NdotL, REAL(0.0));
    real spec = specularFactor(N, L, V, NdotL, REAL(m.shininess));
    return clamp(Il * REAL3(m.kd) * diff * fatt, REAL(0.0), REAL(1.0))
        + clamp(Il * REAL3(m.ks) * spec * fatt, REAL(0.0), REAL(1.0));
}

#if NUM_PLIGHTS > 0 || NUM_SLIGHTS > 0
// fatt = 1 / (k0 + k1 d + k2 d^2), kept finite when the denominator is tiny.
real distanceAttenuation(real3 k, real d) {
    return min(REAL(1.0) / (k.x + k.y * d + k.z * d * d), MAX_FINITE);
}

#ifdef CULL_LIGHTS
// Light culling with a stated bound (the `cull` approximation): a light whose whole
// contribution Il·(kd + ks)·fatt is below CULL_EPSILON in every channel is skipped. Its
// diffuse and specular terms are at most Il·kd·fatt and Il·ks·fatt, so skipping it changes
// each channel by less than CULL_EPSILON; this is the test d > reach, reach the distance at
// which fatt falls to CULL_EPSILON / max(Il·(kd + ks)).
#ifndef CULL_EPSILON
#define CULL_EPSILON (0.25 / 255.0)
#endif
bool culled(real3 intensity, Material m, real fatt) {
    real3 whole = intensity * REAL3(m.kd + m.ks) * fatt;
    return max(whole.x, max(whole.y, whole.z)) < REAL(CULL_EPSILON);
}
#endif

// The direction to a light at distance d along toLight; a light exactly on the surface shines
// along the normal (normalize(vec3(0)) would be NaN).
real3 directionToLight(real3 toLight, real d, real3 N) {
    return d > REAL(0.0) ? toLight / d : N;
}
#endif

#if NUM_PLIGHTS > 0
struct PointLight {
    vec3 position;    // view space
    float _pad0;
    vec3 intensity;
    float _pad1;
    vec3 attenuation; // k0, k1, k2
    float _pad2;
};

real3 shadePLight(PointLight light, Material m, real3 P, real3 N, real3 V) {
    real3 toLight = REAL3(light.position) - P;
    real d = LENGTH(toLight);
#ifdef CULL_LIGHTS
    if (culled(REAL3(light.intensity), m, distanceAttenuation(REAL3(light.attenuation), d))) {
        return real3(0.0);
    }
#endif
    real3 L = directionToLight(toLight, d, N);
    return phongTerm(m, N, L, V, REAL3(light.intensity), distanceAttenuation(REAL3(light.attenuation), d));
}

#define PLIGHTS_MEMBER PointLight plights[NUM_PLIGHTS];
#define PLIGHTS_SHADE for (int i = 0; i < PLIGHTS_COUNT; i++) { c += shadePLight(lights.plights[i], m, P, N, V); }
#else
#define PLIGHTS_MEMBER
#define PLIGHTS_SHADE
#endif

#if NUM_DLIGHTS > 0
struct DirLight {
    vec3 direction;   // view space, normalized: the way the light travels
    float _pad0;
    vec3 intensity;
    float _pad1;
};

real3 shadeDLight(DirLight light, Material m, real3 P, real3 N, real3 V) {
    return phongTerm(m, N, -REAL3(light.direction), V, REAL3(light.intensity), REAL(1.0));
}

#define DLIGHTS_MEMBER DirLight dlights[NUM_DLIGHTS];
#define DLIGHTS_SHADE for (int i = 0; i < DLIGHTS_COUNT; i++) { c += shadeDLight(lights.dlights[i], m, P, N, V); }
#else
#define DLIGHTS_MEMBER
#define DLIGHTS_SHADE
#endif

#if NUM_SLIGHTS > 0
struct SpotLight {
    vec3 position;    // view space
    float cosCutoff;  // cos of the half-angle
    vec3 direction;   // view space, normalized: where the light points
    float _pad0;
    vec3 intensity;
    float _pad1;
    vec3 attenuation; // k0, k1, k2
    float _pad2;
};

// The cone test: the way from the light to the fragment, -L, lies inside the cone of
// half-angle α around the spot's direction D (cosCutoff = cos α). The edge itself is outside.
bool insideCone(real3 L, real3 D, real cosCutoff) {
    return dot(-L, D) > cosCutoff;
}

real3 shadeSLight(SpotLight light, Material m, real3 P, real3 N, real3 V) {
    real3 toLight = REAL3(light.position) - P;
    real d = LENGTH(toLight);
#ifdef CULL_LIGHTS
    if (culled(REAL3(light.intensity), m, distanceAttenuation(REAL3(light.attenuation), d))) {
        return real3(0.0);
    }
#endif
    real3 L = directionToLight(toLight, d, N);
    if (insideCone(L, REAL3(light.direction), REAL(light.cosCutoff))) {
        return phongTerm(m, N, L, V, REAL3(light.intensity), distanceAttenuation(REAL3(light.attenuation), d));
    }
    return real3(0.0);
}

#define SLIGHTS_MEMBER SpotLight slights[NUM_SLIGHTS];
#define SLIGHTS_SHADE for (int i = 0; i < SLIGHTS_COUNT; i++) { c += shadeSLight(lights.slights[i], m, P, N, V); }
#else
#define SLIGHTS_MEMBER
#define SLIGHTS_SHADE
#endif

// Every light kind, in the order of luz-model's table: its array in the Lights block
// (lights_block.glsl) and its loop in shadeFragment (shade.glsl). A kind with a count of 0
// contributes nothing to either. A new kind of light is one more section above and one more
// name in each list.
#define LIGHTS_MEMBERS PLIGHTS_MEMBER DLIGHTS_MEMBER SLIGHTS_MEMBER
#define SHADE_LIGHTS PLIGHTS_SHADE DLIGHTS_SHADE SLIGHTS_SHADE

#if FOG
struct Fog {
    vec3 color;
    float density;
};

// Exponential-squared fog over the depth along the camera axis, z = -P.z.
real3 applyFog(Fog fog, real3 c, real3 P) {
    real dz = REAL(fog.density) * -P.z;
    real f = clamp(exp(-(dz * dz)), REAL(0.0), REAL(1.0));
    return f * c + (REAL(1.0) - f) * REAL3(fog.color);
}
#endif
