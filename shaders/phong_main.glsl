// The per-pixel fragment shader's body, shared by its entry points: phong.frag (the model of
// docs/lighting-model.md, for NUM_PLIGHTS point lights, NUM_DLIGHTS directional lights,
// NUM_SLIGHTS spot lights and, when FOG is 1, exponential-squared fog), and the approximations
// phong_cull.frag (CULL_LIGHTS), phong_blinn.frag (SPECULAR_BLINN) and phong_half.frag
// (LIGHTING_HALF: the lighting in f16, its inputs converted as it reads them).

#include "lighting.glsl"
#include "object.glsl"
#include "lights_block.glsl"
#include "shade.glsl"

layout(location = 0) in vec3 vPosition;
layout(location = 1) in vec3 vNormal;

layout(location = 0) out vec4 fragColor;

void main() {
    fragColor = vec4(shadeFragment(object.material, REAL3(vPosition), normalize(REAL3(vNormal))), 1.0);
}
