#include "photons/sppm_reference.h"

#include <cmath>

namespace pf {
namespace {

constexpr double kPi = 3.14159265358979323846;

}  // namespace

void sppmUpdate(SppmPixelReference& p, double m, const glm::dvec3& phi, double alpha) {
    if (!(m > 0)) return;
    const double n = p.n + alpha * m;
    const double r = p.radius * std::sqrt(n / (p.n + m));
    p.tau = (p.tau + phi) * (r * r) / (p.radius * p.radius);
    p.n = n;
    p.radius = r;
    p.found += m;
    p.passes += 1;
}

glm::dvec3 sppmEstimateReference(SppmPixelReference& p, const std::vector<gpu::GpuPhoton>& photons,
                                 const glm::vec3& x, const glm::vec3& n, const glm::dvec3& weight,
                                 uint32_t k, float maxRadius, double alpha) {
    const PhotonFilter filter{n, 0u, 0u};
    if (!(p.radius > 0)) {
        const KnnResult seed = knnBruteForce(photons, x, k, maxRadius, filter);
        if (seed.indices.empty()) return glm::dvec3(0.0);
        p.radius = std::sqrt(seed.radius2);  // in float, as the GPU takes it
    }
    // The GPU gathers within the float radius; so does the reference.
    const float radius = float(p.radius);
    p.radius = radius;
    const std::vector<uint32_t> found = radiusBruteForce(photons, x, radius, filter);
    glm::dvec3 sum(0.0);
    for (uint32_t i : found) sum += glm::dvec3(glm::vec3(photons[i].power));
    const double r2 = double(radius) * radius;
    const glm::dvec3 L = found.empty() ? glm::dvec3(0.0) : weight * sum / (kPi * kPi * r2);
    sppmUpdate(p, double(found.size()), weight * sum / kPi, alpha);
    return L;
}

glm::dvec3 sppmRadiance(const SppmPixelReference& p, double passes) {
    if (!(p.radius > 0) || !(passes > 0)) return glm::dvec3(0.0);
    return p.tau / (passes * kPi * p.radius * p.radius);
}

}  // namespace pf
