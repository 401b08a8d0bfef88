#version 450
// Gouraud shading (the `vertex` tier): the colour lit per vertex by gouraud.vert, interpolated.

layout(location = 0) in vec3 vColor;

layout(location = 0) out vec4 fragColor;

void main() {
    fragColor = vec4(vColor, 1.0);
}
