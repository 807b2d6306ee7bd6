// Named dispatches grouped into the stages a GPU engineer quotes, and the rates
// derived from them. Stage times are RenderStats::stages (GL_TIME_ELAPSED per named
// dispatch on a GPU; on llvmpipe the wall clock between glFinish calls, see
// gl/dispatch.h), grouped by name:
//   trace     photons: emit (and emit caustic ...) | intersect | scatter | queue
//   build     every other "photons: " dispatch or draw (bitonic keys/local/step/gather,
//             cell search, grid count/tally/scan/scatter, stencil init/route/collect)
//   estimate  render: estimate caustic | estimate global (kNN or fixed radius); the
//             caustic one is also causticEstimateMs
//   shadow    render: shadow rays
//   eye       every other "render: " dispatch (camera rays, intersect, shade, queue,
//             accumulate)
//   output    "output: " (resolve, tonemap, error estimate): read-back, not a pass
#pragma once

#include <cstdint>
#include <map>
#include <string>

#include "gl/dispatch.h"

namespace pf::bench {

struct StageGroups {
    double traceMs = 0, buildMs = 0, estimateMs = 0, shadowMs = 0, eyeMs = 0, outputMs = 0, otherMs = 0;
    double eyeIntersectMs = 0;  // "render: intersect" alone: the eye rays' traversal
    double causticEstimateMs = 0;  // "render: estimate caustic" alone (part of estimateMs)
    double passMs() const { return traceMs + buildMs + estimateMs + shadowMs + eyeMs + otherMs; }
};

StageGroups groupStages(const std::map<std::string, gl::StageTime>& stages);

// Per-stage rates of one run (a configuration's final checkpoint).
struct StageRates {
    double photonsTracedPerS = 0;  // photons emitted / trace time
    double photonsBuiltPerS = 0;   // photons stored (both maps) / build time
    // Estimate queries are not counted on the GPU: each diffuse eye hit queues one
    // query per non-empty map; it also queues the shadow ray, unless the sampled light
    // is below it. So shadow rays <= queries / maps <= eye rays, and the rate is a range.
    double queriesMin = 0, queriesMax = 0;
    double queriesPerSMin = 0, queriesPerSMax = 0;
    double eyeRaysPerS = 0;     // eye rays (camera + specular bounces) / "render: intersect"
    double shadowRaysPerS = 0;  // shadow rays / "render: shadow rays"
};

StageRates stageRates(const StageGroups& g, uint64_t photonsEmitted, uint64_t photonsStored, uint64_t eyeRays,
                      uint64_t shadowRays, int mapsEstimated);

}  // namespace pf::bench
