// Stencil build, step 2 (fragment stage): writes the routed photon into its slot.
// The fixed-function stencil test (GL_EQUAL slots - 1, GL_INCR on pass and fail,
// set by stencil_route_pass.cpp) keeps exactly one fragment of the point: the free
// slot with the lowest number; a cell that is full keeps none (the photon is dropped).
// In:  the photon's bits and index + 1 (flat, from stencil_route.vert).
// Out: colour planes SLOT_POSITION, SLOT_POWER, SLOT_DIRECTION (RGBA32UI) and
//      SLOT_INDEX (R32UI) of shared/photon_build.h.
// Limits: bits pass unchanged through integer targets.
#include "shared/photon_build.h"

flat in uvec4 v_position;
flat in uvec4 v_power;
flat in uvec4 v_direction;
flat in uint v_index;

layout(location = SLOT_POSITION) out uvec4 o_position;
layout(location = SLOT_POWER) out uvec4 o_power;
layout(location = SLOT_DIRECTION) out uvec4 o_direction;
layout(location = SLOT_INDEX) out uint o_index;

void main() {
    o_position = v_position;
    o_power = v_power;
    o_direction = v_direction;
    o_index = v_index;
}
