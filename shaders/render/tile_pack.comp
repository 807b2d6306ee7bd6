// Packs the image so far into half-float RGB tiles: one invocation per word of every
// tile slot (two halfs, packHalf2x16: the first in the low bytes, so the words are the
// wire format's little-endian halfs). NaN becomes 0 and values beyond the half range
// saturate to ±65504, like floatToHalf in api/tile_set.h.
//   in:  RESOLVED[3 * pixel + c] (linear radiance)
//   out: TILE_PACKED[tile * slotWords + k]
#include "lib/dispatch.glsl"
#include "lib/tiles.glsl"
#include "shared/bindings.h"

layout(local_size_x = WORKGROUP_SIZE) in;
layout(std430, binding = BINDING_RESOLVED) readonly buffer Resolved { float resolved[]; };
layout(std430, binding = BINDING_TILE_PACKED) writeonly buffer Packed { uint current[]; };

// Half j of tile r (0 past its data: the padding).
float channel(uvec4 r, uint j) {
    if (j >= r.z * r.w * 3u) return 0.0;
    uint p = j / 3u, c = j % 3u;
    uint x = r.x * u_tileSize + p % r.z, y = r.y * u_tileSize + p / r.z;
    float v = resolved[3u * (y * u_width + x) + c];
    return isnan(v) ? 0.0 : clamp(v, -65504.0, 65504.0);
}

void main() {
    uint i = globalIndex();
    uint slot = tileSlotWords();
    if (i >= slot * u_tileCount) return;
    uint t = i / slot, k = i % slot;
    uvec4 r = tileRect(t);
    current[i] = k < tileDataWords(r) ? packHalf2x16(vec2(channel(r, 2u * k), channel(r, 2u * k + 1u))) : 0u;
}
