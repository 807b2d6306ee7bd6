#include "render/eye_sample_schedule.h"

#include <algorithm>
#include <cmath>

namespace pf {

double photonWorkPerPhoton(const PassWork& first) {
    const double photonWork = kPhotonRayWork * double(first.photonRays) +
                              kEmittedPhotonWork * double(first.photonsEmitted) +
                              kStoredPhotonWork * double(first.photonsStored);
    const double eyeWork = double(first.eyeRays) + kShadowRayWork * double(first.shadowRays) +
                           kEstimatePerK * double(first.k) * double(first.estimateQueries);
    if (first.photonsEmitted == 0 || !(eyeWork > 0)) return 0;
    return photonWork / double(first.photonsEmitted) / eyeWork;
}

uint32_t eyeSamplesPerMap(double workPerPhoton, uint64_t photons) {
    const double ratio = workPerPhoton * double(photons);
    if (!(ratio > 1)) return 1;  // also NaN and the unknown 0
    return uint32_t(std::clamp(std::lround(std::sqrt(ratio)), 1l, long(kMaxEyeSamplesPerMap)));
}

void EyeSampleSchedule::addPhotonPass(uint64_t photons) {
    // The first pass measures the work; it serves one sample.
    const bool measuring = m_samples.empty();
    m_samples.push_back(m_fixed > 0 ? m_fixed : measuring ? 1u : eyeSamplesPerMap(m_workPerPhoton, photons));
}

uint64_t EyeSampleSchedule::firstEyePass(uint32_t photonPass) const {
    uint64_t first = 0;
    for (uint32_t p = 0; p < photonPass && p < m_samples.size(); ++p) first += m_samples[p];
    return first;
}

uint64_t EyeSampleSchedule::samplesInHalf(uint64_t eyePasses, bool odd) const {
    uint64_t seen = 0, half = 0;
    for (uint32_t p = 0; p < m_samples.size() && seen < eyePasses; ++p) {
        const uint64_t n = std::min<uint64_t>(m_samples[p], eyePasses - seen);
        if ((p % 2 == 1) == odd) half += n;
        seen += n;
    }
    return half;
}

}  // namespace pf
