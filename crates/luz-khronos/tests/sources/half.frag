#version 450
#extension GL_EXT_shader_explicit_arithmetic_types_float16 : require
layout(location = 0) in vec3 normal;
layout(location = 0) out vec4 color;
void main() {
    f16vec3 n = f16vec3(normalize(normal));
    float16_t d = max(dot(n, f16vec3(0.0hf, 1.0hf, 0.0hf)), 0.0hf);
    color = vec4(float(d));
}
