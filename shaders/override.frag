#version 450
// The override-specialized shader: the third way between a permutation per scene (phong.frag)
// and the uber-shader (uber.frag). One module, compiled once at the uber-shader's maxima
// (NUM_PLIGHTS, NUM_DLIGHTS, NUM_SLIGHTS, fog declared); the scene's counts and its fog switch
// are specialization constants that the pipeline fixes when it is created (WGSL `override`,
// wgpu's PipelineCompilationOptions::constants), so the driver sees constant loop bounds. The
// lighting is phong.frag's: only the loop bounds and the fog test differ. cargo xtask tradeoff
// times it against the specialized phong.frag and the uber-shader.
//
// The maxima and the constant ids are the file's own choice (luz-render's UBER_MAX and
// override_constants say the same, and tests hold them together): the fog switch at 0, each
// kind at 1 + its index in luz-model's table. Set here unconditionally, the
// maxima are not spanned by validate's matrix: the shader is one permutation.
#define NUM_PLIGHTS 256
#define NUM_DLIGHTS 16
#define NUM_SLIGHTS 16
#define FOG 1

layout(constant_id = 0) const bool FOG_ON = false;
layout(constant_id = 1) const int POINT_LIGHTS = 0;
layout(constant_id = 2) const int DIRECTIONAL_LIGHTS = 0;
layout(constant_id = 3) const int SPOT_LIGHTS = 0;

#define PLIGHTS_COUNT min(POINT_LIGHTS, NUM_PLIGHTS)
#define DLIGHTS_COUNT min(DIRECTIONAL_LIGHTS, NUM_DLIGHTS)
#define SLIGHTS_COUNT min(SPOT_LIGHTS, NUM_SLIGHTS)
#define FOG_APPLY if (FOG_ON) { c = applyFog(lights.fog, c, P); }

#include "phong_main.glsl"
