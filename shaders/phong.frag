#version 450
// Per-pixel Phong shading of docs/lighting-model.md, for NUM_PLIGHTS point lights, NUM_DLIGHTS
// directional lights, NUM_SLIGHTS spot lights and, when FOG is 1, exponential-squared fog.

#include "lighting.glsl"
#include "object.glsl"

layout(set = 0, binding = 1) uniform Lights {
    vec3 ambient;
    float _pad0;
#if NUM_PLIGHTS > 0
    PointLight plights[NUM_PLIGHTS];
#endif
#if NUM_DLIGHTS > 0
    DirLight dlights[NUM_DLIGHTS];
#endif
#if NUM_SLIGHTS > 0
    SpotLight slights[NUM_SLIGHTS];
#endif
#if FOG
    Fog fog;
#endif
} lights;

layout(location = 0) in vec3 vPosition;
layout(location = 1) in vec3 vNormal;

layout(location = 0) out vec4 fragColor;

void main() {
    vec3 P = vPosition;
    vec3 N = normalize(vNormal);
    vec3 V = normalize(-P);
    Material m = object.material;

    vec3 c = lights.ambient * m.ka;
#if NUM_PLIGHTS > 0
    for (int i = 0; i < NUM_PLIGHTS; i++) {
        c += shadePLight(lights.plights[i], m, P, N, V);
    }
#endif
#if NUM_DLIGHTS > 0
    for (int i = 0; i < NUM_DLIGHTS; i++) {
        c += shadeDLight(lights.dlights[i], m, P, N, V);
    }
#endif
#if NUM_SLIGHTS > 0
    for (int i = 0; i < NUM_SLIGHTS; i++) {
        c += shadeSLight(lights.slights[i], m, P, N, V);
    }
#endif
    c = clamp(c, 0.0, 1.0);
#if FOG
    c = applyFog(lights.fog, c, P);
#endif
    fragColor = vec4(c, 1.0);
}
