#version 450
// The lighting probe: shadeFragment (the very function the fragment shader calls) at chosen
// view-space positions and normals, so that the adapter's f32 lighting can be held against the
// f64 reference at inputs a rendered image rarely hits (a light on the surface, R·V = 0 with
// shininess 0, the exact edge of a cone).

#include "lighting.glsl"
#include "lights_block.glsl"
#include "shade.glsl"

layout(local_size_x = 64) in;

struct ProbeCase {
    vec3 position;   // view space
    float _pad0;
    vec3 normal;     // view space, unit length
    float _pad1;
    Material material;
};

layout(set = 1, binding = 0) readonly buffer Cases {
    ProbeCase cases[];
};

layout(set = 1, binding = 1) buffer Results {
    vec4 results[];
};

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= uint(cases.length())) {
        return;
    }
    ProbeCase k = cases[i];
    results[i] = vec4(shadeFragment(k.material, k.position, k.normal), 1.0);
}
