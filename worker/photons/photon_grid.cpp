#include "photons/photon_grid.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "common/check.h"

namespace pf {

gpu::GpuPhotonGrid choosePhotonGrid(const Bounds& bounds, double surfaceArea, uint32_t photonCount,
                                    const PhotonGridOptions& options) {
    glm::vec3 lo = bounds.empty() ? glm::vec3(-1) : bounds.min;
    glm::vec3 hi = bounds.empty() ? glm::vec3(1) : bounds.max;
    const glm::vec3 extent = glm::max(hi - lo, glm::vec3(1e-30f));
    const float longest = std::max(extent.x, std::max(extent.y, extent.z));
    float cell = options.cellSize;
    if (!(cell > 0)) {
        // photons per unit area * cell^2 ~= photonsPerCell
        const double area = surfaceArea > 0 ? surfaceArea : double(longest) * longest;
        const double density = std::max<double>(photonCount, 1) / area;
        cell = static_cast<float>(std::sqrt(options.photonsPerCell / density));
    }
    cell = std::max(cell, longest * 1e-6f);  // keeps the dimensions finite
    auto dimsFor = [&](float c) {
        return glm::uvec3(glm::max(glm::vec3(1), glm::ceil(extent / c)));
    };
    glm::uvec3 dims = dimsFor(cell);
    while (uint64_t(dims.x) * dims.y * dims.z > options.maxCells) {
        cell *= 1.25f;
        dims = dimsFor(cell);
    }
    gpu::GpuPhotonGrid g{};
    g.origin = glm::vec4(lo, cell);
    g.dims = glm::uvec4(dims, dims.x * dims.y * dims.z);
    g.counts = glm::uvec4(photonCount, 0, 0, 0);
    return g;
}

uint32_t photonCellKey(const gpu::GpuPhotonGrid& grid, const glm::vec3& p) {
    const glm::vec3 rel = (p - glm::vec3(grid.origin)) / grid.origin.w;
    glm::ivec3 c(0);
    // NaN and infinite positions land in cell 0 rather than anywhere undefined; the
    // clamp happens in float so that the int conversion is always in range.
    for (int a = 0; a < 3; ++a) {
        const float hi = float(grid.dims[a] - 1);
        c[a] = std::isfinite(rel[a]) ? int(std::clamp(std::floor(rel[a]), 0.0f, hi)) : 0;
    }
    return uint32_t(c.x) + grid.dims.x * (uint32_t(c.y) + grid.dims.y * uint32_t(c.z));
}

PhotonGridReference buildPhotonGridReference(const std::vector<gpu::GpuPhoton>& photons,
                                             const gpu::GpuPhotonGrid& grid) {
    PhotonGridReference r;
    const uint32_t cells = grid.dims.w;
    r.cellStart.assign(cells, 0);
    r.cellCount.assign(cells, 0);
    std::vector<uint32_t> keys(photons.size());
    for (size_t i = 0; i < photons.size(); ++i) {
        keys[i] = photonCellKey(grid, glm::vec3(photons[i].position));
        PF_CHECK_LT(keys[i], cells);
        r.cellCount[keys[i]]++;
    }
    uint32_t running = 0;
    for (uint32_t c = 0; c < cells; ++c) {
        r.cellStart[c] = r.cellCount[c] ? running : 0;
        running += r.cellCount[c];
    }
    r.order.resize(photons.size());
    std::iota(r.order.begin(), r.order.end(), 0u);
    std::stable_sort(r.order.begin(), r.order.end(), [&](uint32_t a, uint32_t b) { return keys[a] < keys[b]; });
    r.photons.reserve(photons.size());
    for (uint32_t i : r.order) r.photons.push_back(photons[i]);
    return r;
}

}  // namespace pf
