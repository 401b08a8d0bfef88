#version 450
#extension GL_EXT_not_an_extension : enable
layout(location = 0) out vec4 color;
void main() { color = vec4(1.0); }
