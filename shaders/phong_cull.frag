#version 450
// Per-pixel Phong with light culling (the `cull` approximation): a point or spot light whose
// whole contribution is below CULL_EPSILON at a fragment is skipped there (lighting.glsl).

#define CULL_LIGHTS 1
#include "phong_main.glsl"
