// CPU brute force for the photon-map queries of shaders/lib/knn.glsl and
// shaders/lib/radiance_estimate.glsl (Purcell et al. 2003, §2.3): every photon is
// examined, so these are the ground truth the GPU kNN-grid is tested against.
// Selection uses the GPU's float distance (photonDistance2: (dx·dx + dy·dy) + dz·dz
// rounded after every operation, no fma) so that the sets agree exactly; the
// radiance sums are in double.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

#include "gl/gpu_types.h"
#include "shared/photon_types.h"

namespace pf {

// Which photons a query accepts: (flags & flagMask) == flagValue and, for a non-zero
// normal, dot(direction, normal) < 0 (the photon arrived from the normal's side).
struct PhotonFilter {
    glm::vec3 normal{0.0f};
    uint32_t flagMask = 0;
    uint32_t flagValue = 0;
};

// Squared distance exactly as lib/knn.glsl computes it.
float photonDistance2(const glm::vec3& p, const glm::vec3& x);
bool photonAccepted(const gpu::GpuPhoton& photon, const PhotonFilter& filter);
// Whether a query at x with filter.normal searching within maxRadius takes the photon:
// not more than KNN_SURFACE_SLAB x maxRadius behind its tangent plane (lib/knn.glsl's
// photonOnQuerySurface).
bool photonOnQuerySurface(const gpu::GpuPhoton& photon, const glm::vec3& x, float maxRadius,
                          const PhotonFilter& filter);

struct KnnResult {
    std::vector<uint32_t> indices;  // nearest first; ties by index
    std::vector<float> dist2;       // matching squared distances
    // Squared radius of the ball the result describes: the k-th distance when k were
    // found, else maxRadius² (the GLSL knnSearch() returns the same).
    float radius2 = 0;
};

// The min(k, KNN_MAX_K) nearest accepted photons within maxRadius (d² <= maxRadius²)
// of x, by sorting all distances. k == 0, maxRadius <= 0 or a NaN x find nothing.
KnnResult knnBruteForce(const std::vector<gpu::GpuPhoton>& photons, const glm::vec3& x,
                        uint32_t k, float maxRadius, const PhotonFilter& filter = {});

// Every accepted photon within radius (d² <= radius²), in index order.
std::vector<uint32_t> radiusBruteForce(const std::vector<gpu::GpuPhoton>& photons,
                                       const glm::vec3& x, float radius,
                                       const PhotonFilter& filter = {});

// Jensen's estimate L = (albedo/π) Σ Φ_p w_p / (π r² norm) over the given photons;
// with the cone filter w_p = 1 − d_p/(κ r), norm = 1 − 2/(3κ), κ = 1, else w_p = 1,
// norm = 1. Zero when nothing was found or r² is 0 or not finite.
glm::dvec3 radianceEstimate(const std::vector<gpu::GpuPhoton>& photons,
                            const std::vector<uint32_t>& found, const glm::vec3& x,
                            const glm::dvec3& albedo, double radius2, bool coneFilter);

// The photons a kNN estimate for k counts: all found, but the k-th when k were found —
// it only sets r (shaders/lib/radiance_estimate.glsl says why).
std::vector<uint32_t> knnCountedPhotons(const KnnResult& result, uint32_t k);

// The same over the kNN result (r = KnnResult::radius2; when k were found the k-th
// only sets r and is not counted) and over a fixed radius.
glm::dvec3 radianceKnnReference(const std::vector<gpu::GpuPhoton>& photons,
                                const glm::vec3& x, const glm::dvec3& albedo, uint32_t k,
                                float maxRadius, bool coneFilter,
                                const PhotonFilter& filter = {});
glm::dvec3 radianceRadiusReference(const std::vector<gpu::GpuPhoton>& photons,
                                   const glm::vec3& x, const glm::dvec3& albedo,
                                   float radius, bool coneFilter,
                                   const PhotonFilter& filter = {});

}  // namespace pf
