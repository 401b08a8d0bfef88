// The per-fragment shading of docs/lighting-model.md: ambient, every light, the final clamp and
// the fog, at view-space position P with unit normal N, in the lighting's precision (`real3`: f32, or
// f16 under LIGHTING_HALF). Needs lighting.glsl (its SHADE_LIGHTS
// is the loop over each kind's lights) and lights_block.glsl first. The fragment shader calls
// it for each pixel; the compute probe calls it at chosen inputs to hold it against the f64
// reference.

#ifndef FOG_APPLY
#define FOG_APPLY c = applyFog(lights.fog, c, P);
#endif

real3 shadeFragment(Material m, real3 P, real3 N) {
    real3 V = NORMALIZE(-P);
    real3 c = REAL3(lights.ambient) * REAL3(m.ka);
    SHADE_LIGHTS // every light of every kind (lighting.glsl)
    c = clamp(c, REAL(0.0), REAL(1.0));
#if FOG
    FOG_APPLY // c = applyFog(lights.fog, c, P), or only when the uber-shader's switch is on
#endif
    return c;
}
