// The photon grid as the estimate reads it: GpuPhotonGrid, per-cell ranges and the
// photons in cell order (every builder produces this layout). The key math lives in
// lib/photon_cell.glsl. The ranges and photons are buffer textures over the builders'
// storage buffers (photons/photon_map_builder.h PhotonMap::bind): a query's reads
// differ from lane to lane, the texture path's strength (lib/scene_buffers.glsl).
#ifndef PF_LIB_PHOTON_GRID_GLSL
#define PF_LIB_PHOTON_GRID_GLSL

#include "shared/photon_types.h"
#include "shared/bindings.h"
#include "lib/photon_cell.glsl"

layout(std430, binding = BINDING_PHOTON_GRID) readonly buffer PhotonGridBlock { GpuPhotonGrid photonGrid; };
layout(binding = TEXUNIT_CELL_START) uniform usamplerBuffer cellStartTexels;
layout(binding = TEXUNIT_CELL_COUNT) uniform usamplerBuffer cellCountTexels;
layout(binding = TEXUNIT_GRID_PHOTONS) uniform usamplerBuffer gridPhotonTexels;

uint cellStartOf(uint key) { return texelFetch(cellStartTexels, int(key)).x; }
uint cellCountOf(uint key) { return texelFetch(cellCountTexels, int(key)).x; }

// GpuPhoton i's three texels: position, power, direction (w: the PHOTON_FLAG_* bits).
vec3 gridPhotonPosition(uint i) { return uintBitsToFloat(texelFetch(gridPhotonTexels, int(3u * i)).xyz); }
vec3 gridPhotonPower(uint i) { return uintBitsToFloat(texelFetch(gridPhotonTexels, int(3u * i + 1u)).xyz); }
vec4 gridPhotonDirection(uint i) { return uintBitsToFloat(texelFetch(gridPhotonTexels, int(3u * i + 2u))); }

#endif
