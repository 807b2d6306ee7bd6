#include "stage_rates.h"

#include <string_view>

namespace pf::bench {
namespace {

bool startsWith(std::string_view s, std::string_view prefix) { return s.substr(0, prefix.size()) == prefix; }

double perSecond(double count, double ms) { return ms > 0 ? count / (ms * 1e-3) : 0.0; }

}  // namespace

StageGroups groupStages(const std::map<std::string, gl::StageTime>& stages) {
    StageGroups g;
    for (const auto& [name, t] : stages) {
        const double ms = t.gpuMs;
        if (startsWith(name, "photons: emit") || name == "photons: intersect" || name == "photons: scatter" ||
            name == "photons: queue")
            g.traceMs += ms;
        else if (startsWith(name, "photons: "))
            g.buildMs += ms;
        else if (startsWith(name, "render: estimate")) {
            g.estimateMs += ms;
            if (name == "render: estimate caustic") g.causticEstimateMs += ms;
        }
        else if (name == "render: shadow rays")
            g.shadowMs += ms;
        else if (startsWith(name, "render: ")) {
            g.eyeMs += ms;
            if (name == "render: intersect") g.eyeIntersectMs += ms;
        } else if (startsWith(name, "output: "))
            g.outputMs += ms;
        else
            g.otherMs += ms;
    }
    return g;
}

StageRates stageRates(const StageGroups& g, uint64_t photonsEmitted, uint64_t photonsStored, uint64_t eyeRays,
                      uint64_t shadowRays, int mapsEstimated) {
    StageRates r;
    r.photonsTracedPerS = perSecond(double(photonsEmitted), g.traceMs);
    r.photonsBuiltPerS = perSecond(double(photonsStored), g.buildMs);
    r.queriesMin = double(shadowRays) * mapsEstimated;
    r.queriesMax = double(eyeRays) * mapsEstimated;
    r.queriesPerSMin = perSecond(r.queriesMin, g.estimateMs);
    r.queriesPerSMax = perSecond(r.queriesMax, g.estimateMs);
    r.eyeRaysPerS = perSecond(double(eyeRays), g.eyeIntersectMs);
    r.shadowRaysPerS = perSecond(double(shadowRays), g.shadowMs);
    return r;
}

}  // namespace pf::bench
