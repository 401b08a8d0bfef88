#version 450
// Per-pixel Phong: the vertex stage transforms to view space and passes position and normal on.

#include "object.glsl"

layout(set = 0, binding = 0) uniform Camera {
    mat4 projection;
} camera;

layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;

layout(location = 0) out vec3 vPosition; // view space
layout(location = 1) out vec3 vNormal;   // view space, not normalized

void main() {
    vec4 p = object.modelView * vec4(aPosition, 1.0);
    vPosition = p.xyz;
    vNormal = mat3(object.normalMatrix) * aNormal;
    gl_Position = camera.projection * p;
}
