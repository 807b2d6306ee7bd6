// The light table for next-event estimation and (later) photon emission: every
// emissive triangle and punctual light as a GpuLight, with a selection probability
// proportional to its emitted power and the inclusive cdf the GPU searches.
#pragma once

#include <vector>

#include "gl/gpu_types.h"
#include "scene/scene.h"

namespace pf {

struct LightTable {
    std::vector<gpu::GpuLight> lights;
    double totalPower = 0;  // W (luminance-weighted), the normaliser of the cdf
    // Punctual and directional lights with an emission guide (photons/emission_guide.h):
    // the first EMISSION_GUIDE_MAX_LIGHTS of them, GpuLight.meta.w = ordinal + 1, the
    // directional ones first (the first directionalLights ordinals).
    uint32_t guidedLights = 0, directionalLights = 0;
    // Per entry of `lights`, what it came from: an emissive triangle's material (an index
    // of Scene::materials) or a punctual light's index in Scene::lights (what
    // `photonfarm info` names; lights of zero power have no entry).
    std::vector<uint32_t> source;
};

// Emitted power used for selection (luminance-weighted watts).
double emittedPower(const Material& material, float area);

// `triangleOrder` maps GPU triangle slots to scene triangles (Bvh::triangleOrder), so
// that light entries name GPU slots.
LightTable buildLightTable(const Scene& scene, const std::vector<uint32_t>& triangleOrder);

}  // namespace pf
