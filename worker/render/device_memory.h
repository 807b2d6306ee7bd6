// The device side of the memory plan (api/device_memory.h): how much memory this
// device has for a render, and the check that the plan's byte counts are the GPU
// structs' sizes.
#pragma once

#include <cstddef>
#include <string>

#include "api/device_memory.h"
#include "gl/gpu_types.h"
#include "render/render_plan.h"
#include "render/scene_packing.h"

namespace pf {

static_assert(device_bytes::kTriangle == sizeof(gpu::GpuTriangle));
static_assert(device_bytes::kTriangleShading == sizeof(gpu::GpuTriangleShading));
static_assert(device_bytes::kVertex == sizeof(gpu::GpuVertex));
static_assert(device_bytes::kBvhNode == sizeof(gpu::GpuWideBvhNode));
static_assert(device_bytes::kSppmPixel == sizeof(gpu::GpuSppmPixel));
static_assert(device_bytes::kPhoton == sizeof(gpu::GpuPhoton));
static_assert(device_bytes::kLightVertex == sizeof(gpu::GpuLightVertex));
static_assert(device_bytes::kCameraSplat == CAMERA_SPLAT_WORDS * sizeof(uint32_t));
static_assert(device_bytes::kFirstHitPixel == sizeof(gpu::GpuFirstHitPixel));
static_assert(device_bytes::kEyePath == 2 * sizeof(gpu::GpuRay) + sizeof(gpu::GpuHit) + sizeof(gpu::GpuShadowRay) +
                                            sizeof(gpu::GpuEstimateQuery) + 4 * sizeof(float));

// The exact counts of a packed scene under a plan (SPPM where either map uses it).
SceneCounts sceneCountsOf(const PackedScene& packed, const RenderPlan& plan);

// PHOTONFARM_DEVICE_MEMORY_MB when set, else the free memory the device reports
// (GL_NVX_gpu_memory_info, GL_ATI_meminfo), else for a software renderer (llvmpipe,
// softpipe: buffers in host memory) the host's MemAvailable, else 0 (unknown, no
// check). Needs a GL context; `source` says which, for messages.
size_t deviceMemoryBudget(std::string* source);

}  // namespace pf
