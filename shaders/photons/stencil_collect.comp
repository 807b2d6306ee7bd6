// Stencil build, step 3: the routed slots in the common map layout. Per slot
// (cell c, slot s; one thread each): the photon from the colour planes into
// gridPhotons[c * slots + s], cellStart[c] = c * slots, cellCount[c] = the number of
// filled slots, and the totals grid.counts.y (stored) and .z (dropped).
// Compensation (Purcell et al. 2003, §2.2.2 drops photons of full cells): in a cell
// whose true count n (cellTotal, from the grid tally) exceeds its m stored photons,
// each stored photon's power is scaled by n / m, so the cell keeps the flux of all
// n and the estimate needs no builder-specific code. Cells that kept every photon
// keep their bits exactly.
// In:  colour planes at texture units SLOT_* (shared/photon_build.h; usampler2D),
//      BINDING_BUILD_SCRATCH0 (uint cellTotal per cell),
//      BINDING_PHOTON_GRID (counts.y, .z zero on entry).
// Out: BINDING_GRID_PHOTONS (slots), BINDING_CELL_START, BINDING_CELL_COUNT,
//      BINDING_PHOTON_GRID (counts.y, counts.z, by atomics).
// Limits: slots fill in order (stencil_init), so the filled ones are 0 .. m-1;
// empty slots are not written.
#include "lib/dispatch.glsl"
#include "shared/photon_build.h"
#include "shared/photon_types.h"

layout(local_size_x = WORKGROUP_SIZE) in;

layout(binding = SLOT_POSITION) uniform usampler2D u_positions;
layout(binding = SLOT_POWER) uniform usampler2D u_powers;
layout(binding = SLOT_DIRECTION) uniform usampler2D u_directions;
layout(binding = SLOT_INDEX) uniform usampler2D u_indices;

layout(std430, binding = BINDING_BUILD_SCRATCH0) readonly buffer CellTotal { uint cellTotal[]; };
layout(std430, binding = BINDING_PHOTON_GRID) buffer Grid { GpuPhotonGrid grid; };
layout(std430, binding = BINDING_CELL_START) writeonly buffer CellStart { uint cellStart[]; };
layout(std430, binding = BINDING_CELL_COUNT) writeonly buffer CellCount { uint cellCount[]; };
layout(std430, binding = BINDING_GRID_PHOTONS) writeonly buffer GridPhotons { GpuPhoton gridPhotons[]; };

uniform uint u_cells;
uniform uint u_side;
uniform uint u_blocksPerRow;

shared uint s_stored;
shared uint s_dropped;

ivec2 slotPixel(uint cell, uint slot) {
    uvec2 block = uvec2(cell % u_blocksPerRow, cell / u_blocksPerRow);
    return ivec2(block * u_side + uvec2(slot % u_side, slot / u_side));
}

void main() {
    if (gl_LocalInvocationIndex == 0u) {
        s_stored = 0u;
        s_dropped = 0u;
    }
    barrier();

    uint slots = u_side * u_side;
    uint t = globalIndex();
    if (t < u_cells * slots) {
        uint cell = t / slots;
        uint slot = t % slots;
        ivec2 pixel = slotPixel(cell, slot);
        bool filled = texelFetch(u_indices, pixel, 0).r != 0u;
        uint total = cellTotal[cell];
        if (filled) {
            GpuPhoton photon;
            photon.position = uintBitsToFloat(texelFetch(u_positions, pixel, 0));
            photon.power = uintBitsToFloat(texelFetch(u_powers, pixel, 0));
            photon.direction = uintBitsToFloat(texelFetch(u_directions, pixel, 0));
            uint stored = min(total, slots);
            if (total > stored) photon.power.xyz *= float(total) / float(stored);
            gridPhotons[t] = photon;
        }
        // The last filled slot of a cell (or slot 0 of an empty one) speaks for it.
        bool last = filled && (slot + 1u == slots ||
                               texelFetch(u_indices, slotPixel(cell, slot + 1u), 0).r == 0u);
        if (slot == 0u) cellStart[cell] = cell * slots;
        if (slot == 0u && !filled) {
            cellCount[cell] = 0u;
            atomicAdd(s_dropped, total);
        }
        if (last) {
            cellCount[cell] = slot + 1u;
            atomicAdd(s_stored, slot + 1u);
            atomicAdd(s_dropped, total - min(total, slot + 1u));
        }
    }

    barrier();
    if (gl_LocalInvocationIndex == 0u) {
        if (s_stored != 0u) atomicAdd(grid.counts.y, s_stored);
        if (s_dropped != 0u) atomicAdd(grid.counts.z, s_dropped);
    }
}
