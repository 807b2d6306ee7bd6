#include "photon_cases.h"

#include <cstring>
#include <random>

namespace pf::test {

gpu::GpuPhotonGrid gridOf(glm::uvec3 dims, float cell, glm::vec3 origin) {
    gpu::GpuPhotonGrid g{};
    g.origin = glm::vec4(origin, cell);
    g.dims = glm::uvec4(dims, dims.x * dims.y * dims.z);
    return g;
}

gpu::GpuPhoton photonAt(glm::vec3 p, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    gpu::GpuPhoton photon{};
    photon.position = glm::vec4(p, u(rng));
    photon.power = glm::vec4(u(rng), u(rng), u(rng), 0.0f);
    const glm::vec3 d = glm::normalize(glm::vec3(u(rng) - 0.5f, u(rng) - 0.5f, u(rng) - 0.5f) + 1e-3f);
    const uint32_t flags = rng() & PHOTON_FLAG_CAUSTIC;
    float w;
    std::memcpy(&w, &flags, sizeof w);
    photon.direction = glm::vec4(d, w);
    return photon;
}

std::vector<gpu::GpuPhoton> randomPhotons(uint32_t count, const gpu::GpuPhotonGrid& grid, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    const glm::vec3 lo(grid.origin);
    const glm::vec3 size = glm::vec3(grid.dims) * grid.origin.w;
    std::vector<gpu::GpuPhoton> photons;
    photons.reserve(count);
    for (uint32_t i = 0; i < count; ++i) {
        const glm::vec3 p = lo + glm::vec3(u(rng), u(rng), u(rng)) * size;
        photons.push_back(photonAt(p, seed * 7919u + i));
    }
    return photons;
}

std::vector<gpu::GpuPhoton> boundaryPhotons(const gpu::GpuPhotonGrid& grid) {
    const glm::vec3 lo(grid.origin);
    const float cell = grid.origin.w;
    const glm::vec3 mid = lo + glm::vec3(grid.dims) * cell * 0.5f;
    std::vector<gpu::GpuPhoton> photons;
    uint32_t seed = 1;
    for (int axis = 0; axis < 3; ++axis) {
        for (uint32_t k = 0; k <= grid.dims[axis]; ++k) {
            glm::vec3 p = mid;
            p[axis] = lo[axis] + float(k) * cell;
            photons.push_back(photonAt(p, seed++));
        }
    }
    const glm::vec3 hi = lo + glm::vec3(grid.dims) * cell;
    for (const glm::vec3& p : {lo, hi, lo - cell, hi + cell, glm::vec3(hi.x, lo.y, hi.z)})
        photons.push_back(photonAt(p, seed++));
    return photons;
}

bool sameBits(const glm::vec4& a, const glm::vec4& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool sameBits(const gpu::GpuPhoton& a, const gpu::GpuPhoton& b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

bool bitsLess(const gpu::GpuPhoton& a, const gpu::GpuPhoton& b) {
    return std::memcmp(&a, &b, sizeof a) < 0;
}

HostMap download(const PhotonMap& map, size_t photonSlots) {
    HostMap h;
    h.grid = map.grid.downloadOne<gpu::GpuPhotonGrid>();
    const size_t cells = h.grid.dims.w;
    h.cellStart = map.cellStart.download<uint32_t>(cells);
    h.cellCount = map.cellCount.download<uint32_t>(cells);
    if (map.cellTotal) h.cellTotal = map.cellTotal.download<uint32_t>(cells);
    h.photons = map.photons.download<gpu::GpuPhoton>(photonSlots);
    return h;
}

}  // namespace pf::test
