#version 450
// Gouraud shading (the `vertex` tier): the lighting model of docs/lighting-model.md evaluated
// per vertex, with the same shadeFragment as phong.frag (ambient, every light, the clamp and
// the fog), and the colour interpolated across each triangle by the rasterizer.

#include "lighting.glsl"
#include "object.glsl"
#include "lights_block.glsl"
#include "shade.glsl"

layout(set = 0, binding = 0) uniform Camera {
    mat4 projection;
} camera;

layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;

layout(location = 0) out vec3 vColor;

void main() {
    vec4 p = object.modelView * vec4(aPosition, 1.0);
    vec3 n = mat3(object.normalMatrix) * aNormal;
    vColor = shadeFragment(object.material, p.xyz, normalize(n));
    gl_Position = camera.projection * p;
}
