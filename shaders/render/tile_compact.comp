// Writes the chosen tiles as consecutive wire records (u32 tx, ty, w, h, then the
// data words), so the host reads them back in one range, and makes what it wrote the
// tiles' reference for the next change measure. One invocation per word of a record
// slot (4 + slotWords); list[2r] is the tile of record r, list[2r + 1] its first word.
//   in:  TILE_PACKED, TILE_LIST
//   out: TILE_OUT, TILE_REFERENCE
#include "lib/dispatch.glsl"
#include "lib/tiles.glsl"
#include "shared/bindings.h"

layout(local_size_x = WORKGROUP_SIZE) in;
layout(std430, binding = BINDING_TILE_PACKED) readonly buffer Packed { uint current[]; };
layout(std430, binding = BINDING_TILE_REFERENCE) writeonly buffer Reference { uint reference[]; };
layout(std430, binding = BINDING_TILE_LIST) readonly buffer List { uint list[]; };
layout(std430, binding = BINDING_TILE_OUT) writeonly buffer Out { uint words[]; };

uniform uint u_listCount;

void main() {
    uint i = globalIndex();
    uint slot = tileSlotWords(), recordWords = 4u + slot;
    if (i >= u_listCount * recordWords) return;
    uint record = i / recordWords, k = i % recordWords;
    uint t = list[2u * record], first = list[2u * record + 1u];
    uvec4 r = tileRect(t);
    if (k >= 4u + tileDataWords(r)) return;
    uint v;
    if (k < 4u) {
        v = r[k];
    } else {
        uint source = t * slot + (k - 4u);
        v = current[source];
        reference[source] = v;
    }
    words[first + k] = v;
}
