// The per-pass constants block (GpuFrame) every pass reads: camera, image, pass and
// seed, scene counts and extent.
#pragma once

#include "gl/gpu_types.h"
#include "render/scene_packing.h"
#include "api/render_settings.h"
#include "scene/scene.h"

namespace pf {

gpu::GpuFrame makeFrame(const Camera& camera, const RenderSettings& settings, const PackedScene& scene,
                        uint32_t pass);

}  // namespace pf
