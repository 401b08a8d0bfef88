// The per-fragment shading of docs/lighting-model.md: ambient, every light, the final clamp and
// the fog, at view-space position P with unit normal N. Needs lighting.glsl and
// lights_block.glsl first. The fragment shader calls it for each pixel; the compute probe
// calls it at chosen inputs to hold it against the f64 reference.

vec3 shadeFragment(Material m, vec3 P, vec3 N) {
    vec3 V = normalize(-P);
    vec3 c = lights.ambient * m.ka;
#if NUM_PLIGHTS > 0
    for (int i = 0; i < NUM_PLIGHTS; i++) {
        c += shadePLight(lights.plights[i], m, P, N, V);
    }
#endif
#if NUM_DLIGHTS > 0
    for (int i = 0; i < NUM_DLIGHTS; i++) {
        c += shadeDLight(lights.dlights[i], m, P, N, V);
    }
#endif
#if NUM_SLIGHTS > 0
    for (int i = 0; i < NUM_SLIGHTS; i++) {
        c += shadeSLight(lights.slights[i], m, P, N, V);
    }
#endif
    c = clamp(c, 0.0, 1.0);
#if FOG
    c = applyFog(lights.fog, c, P);
#endif
    return c;
}
