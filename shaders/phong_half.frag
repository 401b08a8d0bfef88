#version 450
// Per-pixel Phong in half precision (the `half` approximation): the lighting of lighting.glsl
// and shade.glsl computed in f16 (LIGHTING_HALF); the blocks and the interpolated inputs stay
// f32 and are converted where the lighting reads them. Needs f16 arithmetic in shaders (wgpu's
// SHADER_F16). naga's GLSL front end has no f16 overloads of the built-in functions, so luz
// takes a shader that enables this extension through glslangValidator to SPIR-V and naga's
// SPIR-V front end (luz-shader's `glslang_front`). naga cannot write f16 as GLSL ES, so the
// file narrows its targets to SPIR-V and WGSL.
#extension GL_EXT_shader_explicit_arithmetic_types_float16 : require
#pragma luz targets(spirv, wgsl)

#define LIGHTING_HALF 1
#include "phong_main.glsl"
