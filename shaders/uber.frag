#version 450
// The uber-shader: the alternative to specialization that a user would otherwise write. One
// shader for every scene, compiled once at the maximum count of each light kind (NUM_PLIGHTS,
// NUM_DLIGHTS, NUM_SLIGHTS) with fog (FOG 1); the scene's own counts and its fog switch are
// read from the uniform block at run time (`counts`: each kind's count, kind k at
// counts[k / 4][k % 4] in luz-model's table order, then the fog switch). The
// lighting is the same lighting.glsl and shade.glsl as phong.frag's: only the loop bounds and
// the fog test differ. cargo xtask tradeoff times it against the specialized phong.frag.
//
// The maxima are the file's own choice (luz-render's UBER_MAX says the same, and a test holds
// the two together): set here unconditionally, they are not spanned by validate's matrix, so
// the uber-shader is one permutation, as it is one shader for every scene.
#define NUM_PLIGHTS 256
#define NUM_DLIGHTS 16
#define NUM_SLIGHTS 16
#define FOG 1

#define PLIGHTS_COUNT min(lights.counts[0].x, NUM_PLIGHTS)
#define DLIGHTS_COUNT min(lights.counts[0].y, NUM_DLIGHTS)
#define SLIGHTS_COUNT min(lights.counts[0].z, NUM_SLIGHTS)
#define FOG_APPLY if (lights.counts[0].w != 0) { c = applyFog(lights.fog, c, P); }
// The kinds and the fog switch in vectors of four (luz-render's UBER_COUNTS_BYTES / 16).
#define COUNT_VECTORS 1

#include "lighting.glsl"
#include "object.glsl"

// The Lights block of lights_block.glsl with the run-time counts after it: every array at its
// maximum, the lights past a kind's count ignored.
layout(set = 0, binding = 1) uniform Lights {
    vec3 ambient;
    float _pad0;
    LIGHTS_MEMBERS
#if FOG
    Fog fog;
#endif
    ivec4 counts[COUNT_VECTORS];
} lights;

#include "shade.glsl"

layout(location = 0) in vec3 vPosition;
layout(location = 1) in vec3 vNormal;

layout(location = 0) out vec4 fragColor;

void main() {
    fragColor = vec4(shadeFragment(object.material, vPosition, normalize(vNormal)), 1.0);
}
