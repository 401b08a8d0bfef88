#version 450
// Cube shadow map: one triangle into six layers.
layout(triangles) in;
layout(triangle_strip, max_vertices = 18) out;
layout(set = 0, binding = 0) uniform Faces { mat4 face[6]; } faces;
layout(location = 0) out vec4 world;
void main() {
    for (int f = 0; f < 6; ++f) {
        gl_Layer = f;
        for (int v = 0; v < 3; ++v) {
            world = gl_in[v].gl_Position;
            gl_Position = faces.face[f] * world;
            EmitVertex();
        }
        EndPrimitive();
    }
}
