#include "photons/knn_reference.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "shared/bindings.h"

namespace pf {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kConeKappa = 1.0;
}  // namespace

// Each operation is done in double and rounded to float: double has more than
// 2·24 + 2 bits, so that equals the float operation exactly, and the conversions keep
// the compiler from fusing a multiply and an add into an fma (as the GLSL `precise`).
float photonDistance2(const glm::vec3& p, const glm::vec3& x) {
    const glm::vec3 d = p - x;
    const float xx = float(double(d.x) * d.x);
    const float yy = float(double(d.y) * d.y);
    const float zz = float(double(d.z) * d.z);
    return float(double(float(double(xx) + yy)) + zz);
}

bool photonAccepted(const gpu::GpuPhoton& photon, const PhotonFilter& filter) {
    const uint32_t flags = gpu::floatToBits(photon.direction.w);
    if ((flags & filter.flagMask) != filter.flagValue) return false;
    if (filter.normal == glm::vec3(0.0f)) return true;
    return glm::dot(glm::vec3(photon.direction), filter.normal) < 0.0f;
}

bool photonOnQuerySurface(const gpu::GpuPhoton& photon, const glm::vec3& x, float maxRadius,
                          const PhotonFilter& filter) {
    if (filter.normal == glm::vec3(0.0f)) return true;
    // A photon exactly on the slab's face may fall either way on the GPU (its dot's
    // rounding is the driver's); random test photons never lie there.
    return glm::dot(glm::vec3(photon.position) - x, filter.normal) >= -float(KNN_SURFACE_SLAB) * maxRadius;
}

KnnResult knnBruteForce(const std::vector<gpu::GpuPhoton>& photons, const glm::vec3& x,
                        uint32_t k, float maxRadius, const PhotonFilter& filter) {
    KnnResult r;
    k = std::min<uint32_t>(k, KNN_MAX_K);
    const float maxR2 = maxRadius * maxRadius;
    r.radius2 = maxR2;
    const bool nanQuery = std::isnan(x.x) || std::isnan(x.y) || std::isnan(x.z);
    if (k == 0 || !(maxRadius > 0) || nanQuery) return r;
    std::vector<std::pair<float, uint32_t>> near;
    for (uint32_t i = 0; i < photons.size(); ++i) {
        const float d2 = photonDistance2(glm::vec3(photons[i].position), x);
        if (d2 <= maxR2 && photonAccepted(photons[i], filter) && photonOnQuerySurface(photons[i], x, maxRadius, filter))
            near.emplace_back(d2, i);
    }
    const size_t n = std::min<size_t>(k, near.size());
    std::partial_sort(near.begin(), near.begin() + n, near.end());
    for (size_t i = 0; i < n; ++i) {
        r.dist2.push_back(near[i].first);
        r.indices.push_back(near[i].second);
    }
    if (n == k) r.radius2 = r.dist2.back();
    return r;
}

std::vector<uint32_t> radiusBruteForce(const std::vector<gpu::GpuPhoton>& photons,
                                       const glm::vec3& x, float radius,
                                       const PhotonFilter& filter) {
    std::vector<uint32_t> found;
    if (!(radius > 0)) return found;
    const float r2 = radius * radius;
    for (uint32_t i = 0; i < photons.size(); ++i) {
        if (photonDistance2(glm::vec3(photons[i].position), x) <= r2 && photonAccepted(photons[i], filter) &&
            photonOnQuerySurface(photons[i], x, radius, filter)) {
            found.push_back(i);
        }
    }
    return found;
}

glm::dvec3 radianceEstimate(const std::vector<gpu::GpuPhoton>& photons,
                            const std::vector<uint32_t>& found, const glm::vec3& x,
                            const glm::dvec3& albedo, double radius2, bool coneFilter) {
    if (found.empty() || !(radius2 > 0) || !std::isfinite(radius2)) return glm::dvec3(0);
    const double r = std::sqrt(radius2);
    glm::dvec3 sum(0);
    for (uint32_t i : found) {
        const float d2 = photonDistance2(glm::vec3(photons[i].position), x);
        const double d = std::sqrt(double(d2));
        const double w = coneFilter ? std::max(1.0 - d / (kConeKappa * r), 0.0) : 1.0;
        sum += glm::dvec3(glm::vec3(photons[i].power)) * w;
    }
    const double norm = coneFilter ? 1.0 - 2.0 / (3.0 * kConeKappa) : 1.0;
    return albedo / kPi * sum / (kPi * radius2 * norm);
}

std::vector<uint32_t> knnCountedPhotons(const KnnResult& result, uint32_t k) {
    std::vector<uint32_t> counted = result.indices;
    if (counted.size() >= 2 && counted.size() == std::min<uint32_t>(k, KNN_MAX_K)) counted.pop_back();
    return counted;
}

glm::dvec3 radianceKnnReference(const std::vector<gpu::GpuPhoton>& photons,
                                const glm::vec3& x, const glm::dvec3& albedo, uint32_t k,
                                float maxRadius, bool coneFilter,
                                const PhotonFilter& filter) {
    const KnnResult r = knnBruteForce(photons, x, k, maxRadius, filter);
    return radianceEstimate(photons, knnCountedPhotons(r, k), x, albedo, r.radius2, coneFilter);
}

glm::dvec3 radianceRadiusReference(const std::vector<gpu::GpuPhoton>& photons,
                                   const glm::vec3& x, const glm::dvec3& albedo,
                                   float radius, bool coneFilter,
                                   const PhotonFilter& filter) {
    const std::vector<uint32_t> found = radiusBruteForce(photons, x, radius, filter);
    const double radius2 = double(radius) * radius;
    return radianceEstimate(photons, found, x, albedo, radius2, coneFilter);
}

}  // namespace pf
