// The Phong material, as uploaded per object (vec3 + float pairs: one layout in std140 and WGSL).
#ifndef LUZ_MATERIAL_GLSL
#define LUZ_MATERIAL_GLSL

struct Material {
    vec3 ka;
    float shininess;
    vec3 kd;
    float _pad0;
    vec3 ks;
    float _pad1;
};

#endif
