// The light table for next-event estimation and photon emission: every emissive
// triangle and punctual light as a GpuLight, with a selection probability proportional
// to its emitted power and the inclusive cdf the GPU searches.
// A directional light emits its photons over a disc of the scene's bounding radius,
// upstream of the scene, and its power is its irradiance times the disc's area. Where
// the scene marks light portals (Scene::portals, PHOTONFARM_light_portals) that it
// passes, it emits only along the lines that cross them: a point uniform by projected
// area on one of its portals (picked by projected area), moved back along the light's
// direction onto the plane of that disc, so the photon is traced from outside like any
// other and what stands outside the window still casts its shadow. Its power is then
// its irradiance times the portals' projected area (the power that crosses them), which
// is also what the light is selected by, for photons and shadow rays alike.
// The environment (Scene::environment) is one more entry, the last: it emits its photons
// over a disc of the scene's bounding radius perpendicular to a direction its
// distribution draws (render/environment_map.h), so its power is pi R^2 times its
// radiance's integral over the sphere (luminance-weighted).
#pragma once

#include <vector>

#include "gl/gpu_types.h"
#include "render/environment_map.h"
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
    // GpuLightPortal records, each directional light's portals together (GpuLight.meta.y
    // the first, meta.z the count), as that light sees them.
    std::vector<gpu::GpuLightPortal> portals;
    // The environment's entry in `lights` (-1: none, or it emits no power) and its
    // image's tables (empty for a constant environment or none).
    int environment = -1;
    EnvironmentMap environmentMap;
};

// Emitted power used for selection (luminance-weighted watts).
double emittedPower(const Material& material, float area);

// `triangleOrder` maps GPU triangle slots to scene triangles (Bvh::triangleOrder), so
// that light entries name GPU slots.
LightTable buildLightTable(const Scene& scene, const std::vector<uint32_t>& triangleOrder);

}  // namespace pf
