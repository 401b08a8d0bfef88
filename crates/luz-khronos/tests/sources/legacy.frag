#version 330 core
uniform sampler2D tex;
uniform float gain;
in vec2 uv;
out vec4 color;
void main() { color = texture(tex, uv) * gain; }
