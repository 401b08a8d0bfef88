// Per-object data, shared by the vertex stage (the matrices) and the fragment stage (the
// material): both stages must declare the block identically, so it lives in one file.

#include "material.glsl"

layout(set = 1, binding = 0) uniform Object {
    mat4 modelView;     // object space to view space
    mat4 normalMatrix;  // inverse transpose of modelView's upper 3x3 (in a mat4 for layout)
    Material material;
} object;
