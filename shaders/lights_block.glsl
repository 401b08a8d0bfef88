// The scene's lights (set 0, binding 1), shared by every shader that shades: the fragment
// shader and the compute probe declare the block identically by including this file.
// Needs lighting.glsl first (the light structs).

layout(set = 0, binding = 1) uniform Lights {
    vec3 ambient;
    float _pad0;
#if NUM_PLIGHTS > 0
    PointLight plights[NUM_PLIGHTS];
#endif
#if NUM_DLIGHTS > 0
    DirLight dlights[NUM_DLIGHTS];
#endif
#if NUM_SLIGHTS > 0
    SpotLight slights[NUM_SLIGHTS];
#endif
#if FOG
    Fog fog;
#endif
} lights;
