#version 450
// Per-pixel Blinn-Phong (the `blinn-phong` approximation): N·H with the exponent times 4 in
// place of Phong's R·V (lighting.glsl).

#define SPECULAR_BLINN 1
#include "phong_main.glsl"
