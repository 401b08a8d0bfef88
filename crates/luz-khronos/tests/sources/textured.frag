#version 450
// A material pass as engines write them: textures, a uniform block, a push constant.
layout(set = 0, binding = 0) uniform sampler2D albedo;
layout(set = 0, binding = 1) uniform sampler2D normals;
layout(set = 1, binding = 0) uniform Frame { mat4 view; vec4 light; } frame;
layout(push_constant) uniform Push { float exposure; } push;
layout(location = 0) in vec2 uv;
layout(location = 1) in vec3 normal;
layout(location = 0) out vec4 color;
void main() {
    vec3 n = normalize(normal + texture(normals, uv).xyz * 2.0 - 1.0);
    float lit = max(dot(n, normalize(frame.light.xyz)), 0.0);
    color = vec4(texture(albedo, uv).rgb * lit * push.exposure, 1.0);
}
