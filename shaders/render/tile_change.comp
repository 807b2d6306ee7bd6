// How much each tile changed since it was last taken for sending: one work group per
// tile, the mean over its pixels of
//     sum_c |cur_c - ref_c| / (sum_c max(|cur_c|, |ref_c|) + 1/256)
// on the packed halfs (0 exactly when the tile's halfs are unchanged, about the
// relative change otherwise; the floor keeps near-black noise from counting as change).
//   in:  TILE_PACKED, TILE_REFERENCE (slots of half RGB)
//   out: TILE_CHANGE[tile]
#include "lib/dispatch.glsl"
#include "lib/tiles.glsl"
#include "shared/bindings.h"

layout(local_size_x = WORKGROUP_SIZE) in;
layout(std430, binding = BINDING_TILE_PACKED) readonly buffer Packed { uint current[]; };
layout(std430, binding = BINDING_TILE_REFERENCE) readonly buffer Reference { uint reference[]; };
layout(std430, binding = BINDING_TILE_CHANGE) writeonly buffer Change { float change[]; };

shared float partial[WORKGROUP_SIZE];

float currentHalf(uint base, uint j) {
    vec2 v = unpackHalf2x16(current[base + j / 2u]);
    return (j & 1u) == 0u ? v.x : v.y;
}

float referenceHalf(uint base, uint j) {
    vec2 v = unpackHalf2x16(reference[base + j / 2u]);
    return (j & 1u) == 0u ? v.x : v.y;
}

void main() {
    uint t = globalIndex() / WORKGROUP_SIZE;
    uint lane = gl_LocalInvocationIndex;
    bool live = t < u_tileCount;
    float sum = 0.0;
    uvec4 r = live ? tileRect(t) : uvec4(0u);
    uint pixels = r.z * r.w, base = t * tileSlotWords();
    for (uint p = lane; p < pixels; p += WORKGROUP_SIZE) {
        float difference = 0.0, scale = 0.0;
        for (uint c = 0u; c < 3u; ++c) {
            float a = currentHalf(base, 3u * p + c), b = referenceHalf(base, 3u * p + c);
            difference += abs(a - b);
            scale += max(abs(a), abs(b));
        }
        sum += difference / (scale + 1.0 / 256.0);
    }
    partial[lane] = sum;
    barrier();
    for (uint stride = WORKGROUP_SIZE / 2u; stride > 0u; stride /= 2u) {
        if (lane < stride) partial[lane] += partial[lane + stride];
        barrier();
    }
    if (live && lane == 0u) change[t] = partial[0] / float(max(pixels, 1u));
}
