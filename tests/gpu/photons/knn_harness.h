// Test support for the GPU kNN-grid and fixed-radius gather (shaders/lib/knn.glsl,
// shaders/lib/radiance_estimate.glsl): photon sets, a CPU-built photon map uploaded in
// the layout every builder produces, the two test shaders run over query lists, and
// comparisons with the brute force of worker/photons/knn_reference.h.
//
// Tie rule: photons at equal distance may swap which of them is k-th. A GPU result
// matches when its count and k-th distance (radius²) equal the brute force exactly,
// it lists no photon twice, every photon strictly nearer than the k-th is in it, and
// every photon in it is accepted and no farther than the k-th.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "gl/buffer.h"
#include "gl/buffer_texture.h"
#include "gl/shader_library.h"
#include "photons/knn_reference.h"
#include "photons/photon_grid.h"

namespace pf::test {

// A photon map on the GPU, built on the CPU (buildPhotonGridReference). Indices the
// shaders return refer to `photons()`, the photons in cell order.
class KnnPhotonMap {
public:
    KnnPhotonMap(const std::vector<gpu::GpuPhoton>& photons,
                 const gpu::GpuPhotonGrid& grid);
    const std::vector<gpu::GpuPhoton>& photons() const { return m_reference.photons; }
    const gpu::GpuPhotonGrid& grid() const { return m_grid; }
    void bind() const;

private:
    gpu::GpuPhotonGrid m_grid;
    PhotonGridReference m_reference;
    gl::Buffer m_gridBuffer, m_cellStart, m_cellCount, m_photons;
    // Read as the renderer's maps are (PhotonMap::bind).
    gl::BufferTexture m_cellStartTexels, m_cellCountTexels, m_photonTexels;
};

// A grid of cubic cells of `cellSize` over the photons' bounds.
gpu::GpuPhotonGrid gridOver(const std::vector<gpu::GpuPhoton>& photons, float cellSize);

// Photon sets. Powers are random and distinct, flags are PHOTON_FLAG_CAUSTIC with
// probability 0.3, directions point down (−z) unless said otherwise.
gpu::GpuPhoton makePhoton(glm::vec3 position, glm::vec3 power, glm::vec3 direction,
                          uint32_t flags);
std::vector<gpu::GpuPhoton> uniformPhotons(size_t n, glm::vec3 lo, glm::vec3 hi,
                                           uint32_t seed);
// `blobs` Gaussian clusters of `perBlob` photons (sigma) plus `background` uniform ones.
std::vector<gpu::GpuPhoton> clusteredPhotons(size_t blobs, size_t perBlob, float sigma,
                                             size_t background, uint32_t seed);
// Photons on the plane z = 0.5 over [0,1]²; a fraction `fromBelow` travels up (+z).
std::vector<gpu::GpuPhoton> planePhotons(size_t n, float fromBelow, uint32_t seed);

struct KnnQuery {
    glm::vec4 position;  // w = maxRadius (kNN) or radius (gather)
    glm::vec4 normal;    // xyz surface filter, 0 = none
};
std::vector<KnnQuery> uniformQueries(size_t n, glm::vec3 lo, glm::vec3 hi, float radius,
                                     uint32_t seed, glm::vec3 normal = glm::vec3(0));

struct KnnOptions {
    uint32_t k = 16;
    uint32_t flagMask = 0;
    uint32_t flagValue = 0;
    bool coneFilter = false;
    float albedo = 0.75f;
    gl::Defines defines;  // e.g. KNN_MAX_EXAMINED
};

struct KnnGpuResult {
    uint32_t count = 0;
    bool truncated = false;
    float radius2 = 0;
    glm::vec3 radiance{0};
    std::vector<uint32_t> indices;  // nearest first
};
std::vector<KnnGpuResult> runKnnQueries(const KnnPhotonMap& map,
                                        const std::vector<KnnQuery>& queries,
                                        const KnnOptions& options);
// estimateRadianceKnn() alone, per query.
std::vector<glm::vec3> runKnnEstimates(const KnnPhotonMap& map,
                                       const std::vector<KnnQuery>& queries,
                                       const KnnOptions& options);

struct RadiusGpuResult {
    uint32_t count = 0;
    bool truncated = false;
    glm::vec3 flux{0};
    glm::vec3 coneFlux{0};
    glm::vec3 radiance{0};
};
std::vector<RadiusGpuResult> runRadiusQueries(const KnnPhotonMap& map,
                                              const std::vector<KnnQuery>& queries,
                                              const KnnOptions& options);

PhotonFilter filterOf(const KnnQuery& query, const KnnOptions& options);

// The comparisons (tie rule above; radiance within 1e-4 relative).
::testing::AssertionResult knnMatchesBruteForce(const KnnPhotonMap& map,
                                                const KnnQuery& query,
                                                const KnnOptions& options,
                                                const KnnGpuResult& gpu);
::testing::AssertionResult radiusMatchesBruteForce(const KnnPhotonMap& map,
                                                   const KnnQuery& query,
                                                   const KnnOptions& options,
                                                   const RadiusGpuResult& gpu);
::testing::AssertionResult radianceNear(glm::dvec3 expected, glm::vec3 actual,
                                        double relative);

// Runs `queries` and expects every result to match; returns the results.
std::vector<KnnGpuResult> expectKnnMatches(const KnnPhotonMap& map,
                                           const std::vector<KnnQuery>& queries,
                                           const KnnOptions& options);
std::vector<RadiusGpuResult> expectRadiusMatches(const KnnPhotonMap& map,
                                                 const std::vector<KnnQuery>& queries,
                                                 const KnnOptions& options);

}  // namespace pf::test
