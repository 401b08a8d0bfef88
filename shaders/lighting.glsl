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

// The largest finite f32, used to keep a huge attenuation finite (a tiny k0 is allowed).
const float MAX_FINITE = 3.4028234e38;

#include "material.glsl"

// Specular factor max(dot(R, V), 0)^n, zero where the light is behind the surface.
// x^0 is 1 (also for x = 0), reached without calling pow(0, 0), which GLSL leaves undefined.
// R·V ≤ 1 for unit vectors; it is clamped to 1 as well, so that a normal that is not quite unit
// length (or R·V rounded above 1) cannot raise the factor above 1 or, with a large n, to +inf.
float specularFactor(vec3 N, vec3 L, vec3 V, float NdotL, float shininess) {
    if (NdotL <= 0.0) {
        return 0.0;
    }
    if (shininess == 0.0) {
        return 1.0;
    }
#ifdef SPECULAR_BLINN
    // Blinn-Phong (the `blinn-phong` approximation): N·H with H the half vector, and the
    // exponent times 4, which keeps a highlight about the size of Phong's R·V one.
    vec3 H = L + V;
    float h = length(H);
    if (h == 0.0) {
        return 0.0;
    }
    return pow(clamp(dot(N, H / h), 0.0, 1.0), 4.0 * shininess);
#else
    vec3 R = reflect(-L, N);
    return pow(clamp(dot(R, V), 0.0, 1.0), shininess);
#endif
}

// One light's diffuse and specular contribution, with the practical's per-term clamps.
vec3 phongTerm(Material m, vec3 N, vec3 L, vec3 V, vec3 Il, float fatt) {
    float NdotL = dot(N, L);
    float diff = max(NdotL, 0.0);
    float spec = specularFactor(N, L, V, NdotL, m.shininess);
    return clamp(Il * m.kd * diff * fatt, 0.0, 1.0) + clamp(Il * m.ks * spec * fatt, 0.0, 1.0);
}

#if NUM_PLIGHTS > 0 || NUM_SLIGHTS > 0
// fatt = 1 / (k0 + k1 d + k2 d^2), kept finite when the denominator is tiny.
float distanceAttenuation(vec3 k, float d) {
    return min(1.0 / (k.x + k.y * d + k.z * d * d), MAX_FINITE);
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
bool culled(vec3 intensity, Material m, float fatt) {
    vec3 whole = intensity * (m.kd + m.ks) * fatt;
    return max(whole.x, max(whole.y, whole.z)) < CULL_EPSILON;
}
#endif

// The direction to a light at distance d along toLight; a light exactly on the surface shines
// along the normal (normalize(vec3(0)) would be NaN).
vec3 directionToLight(vec3 toLight, float d, vec3 N) {
    return d > 0.0 ? toLight / d : N;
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

vec3 shadePLight(PointLight light, Material m, vec3 P, vec3 N, vec3 V) {
    vec3 toLight = light.position - P;
    float d = length(toLight);
#ifdef CULL_LIGHTS
    if (culled(light.intensity, m, distanceAttenuation(light.attenuation, d))) {
        return vec3(0.0);
    }
#endif
    vec3 L = directionToLight(toLight, d, N);
    return phongTerm(m, N, L, V, light.intensity, distanceAttenuation(light.attenuation, d));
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

vec3 shadeDLight(DirLight light, Material m, vec3 P, vec3 N, vec3 V) {
    return phongTerm(m, N, -light.direction, V, light.intensity, 1.0);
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
bool insideCone(vec3 L, vec3 D, float cosCutoff) {
    return dot(-L, D) > cosCutoff;
}

vec3 shadeSLight(SpotLight light, Material m, vec3 P, vec3 N, vec3 V) {
    vec3 toLight = light.position - P;
    float d = length(toLight);
#ifdef CULL_LIGHTS
    if (culled(light.intensity, m, distanceAttenuation(light.attenuation, d))) {
        return vec3(0.0);
    }
#endif
    vec3 L = directionToLight(toLight, d, N);
    if (insideCone(L, light.direction, light.cosCutoff)) {
        return phongTerm(m, N, L, V, light.intensity, distanceAttenuation(light.attenuation, d));
    }
    return vec3(0.0);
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
vec3 applyFog(Fog fog, vec3 c, vec3 P) {
    float dz = fog.density * -P.z;
    float f = clamp(exp(-(dz * dz)), 0.0, 1.0);
    return f * c + (1.0 - f) * fog.color;
}
#endif
