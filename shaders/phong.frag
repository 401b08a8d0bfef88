#version 450
// Per-pixel Phong shading of docs/lighting-model.md (the `fragment` and `msaa4` tiers).

#include "phong_main.glsl"
