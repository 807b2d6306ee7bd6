// The photon grid as the estimate reads it: GpuPhotonGrid, per-cell ranges and the
// photons in cell order (every builder produces this layout). The key math lives in
// lib/photon_cell.glsl.
#ifndef PF_LIB_PHOTON_GRID_GLSL
#define PF_LIB_PHOTON_GRID_GLSL

#include "shared/photon_types.h"
#include "shared/bindings.h"
#include "lib/photon_cell.glsl"

layout(std430, binding = BINDING_PHOTON_GRID) readonly buffer PhotonGridBlock { GpuPhotonGrid photonGrid; };
layout(std430, binding = BINDING_CELL_START) readonly buffer CellStart { uint cellStart[]; };
layout(std430, binding = BINDING_CELL_COUNT) readonly buffer CellCount { uint cellCount[]; };
layout(std430, binding = BINDING_GRID_PHOTONS) readonly buffer GridPhotons { GpuPhoton gridPhotons[]; };

#endif
