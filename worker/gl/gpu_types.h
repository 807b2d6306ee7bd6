// The C++ view of shaders/shared/types.h with layout checks: each struct must have the
// size and member offsets std430 gives it in GLSL. tests/gpu/gl/shared_layout_test.cpp
// checks the same from the GPU side.
#pragma once

#include <cstddef>

#include "shared/bindings.h"
#include "shared/types.h"
#include "shared/photon_types.h"

namespace pf::gpu {

static_assert(sizeof(GpuTriangle) == 48);
static_assert(sizeof(GpuTriangleShading) == 16);
static_assert(sizeof(GpuVertex) == 16);
static_assert(offsetof(GpuVertex, uv) == 8);
static_assert(sizeof(GpuBvhNode) == 32);
static_assert(sizeof(GpuWideBvhNode) == 64);
static_assert(offsetof(GpuWideBvhNode, child) == 48);
static_assert(sizeof(GpuMaterial) == 112);
static_assert(offsetof(GpuMaterial, layer) == 64);
static_assert(offsetof(GpuMaterial, meta) == 48);
static_assert(sizeof(GpuLight) == 80);
static_assert(offsetof(GpuLight, meta) == 64);
static_assert(sizeof(GpuLightPortal) == 48);
static_assert(offsetof(GpuLightPortal, edgeV) == 32);
static_assert(sizeof(GpuTexture) == 48);
static_assert(sizeof(GpuFrame) == 160);
static_assert(sizeof(GpuFirstHitPixel) == 80);
static_assert(offsetof(GpuFirstHitPixel, denoisingNormal) == 64);
static_assert(offsetof(GpuFirstHitPixel, index) == 48);
static_assert(offsetof(GpuFrame, camera) == 64);
static_assert(offsetof(GpuFrame, sceneBoundsMax) == 128);
static_assert(offsetof(GpuFrame, sequence) == 144);
static_assert(sizeof(GpuRay) == 64);
static_assert(sizeof(GpuHit) == 16);
static_assert(offsetof(GpuHit, b2) == 12);
static_assert(sizeof(GpuShadowRay) == 64);
static_assert(sizeof(GpuQueue) == 64);
static_assert(offsetof(GpuQueue, estimateDispatch) == 48);
static_assert(offsetof(GpuQueue, rayDispatch) == 16);
static_assert(sizeof(GpuStats) == 32);
static_assert(sizeof(GpuPhoton) == 48);
static_assert(sizeof(GpuPhotonGrid) == 48);
static_assert(sizeof(GpuEstimateQuery) == 144);
static_assert(offsetof(GpuEstimateQuery, wallDistances) == 128);
static_assert(offsetof(GpuEstimateQuery, brdfLayer) == 96);
static_assert(sizeof(GpuPhotonCounters) == 80);
static_assert(offsetof(GpuPhotonCounters, globalMax) == 64);
static_assert(sizeof(GpuSppmPixel) == 32);
static_assert(offsetof(GpuSppmPixel, count) == 16);

inline float bitsToFloat(uint u) {
    float f;
    static_assert(sizeof f == sizeof u);
    __builtin_memcpy(&f, &u, sizeof f);
    return f;
}
inline uint floatToBits(float f) {
    uint u;
    __builtin_memcpy(&u, &f, sizeof u);
    return u;
}

}  // namespace pf::gpu
