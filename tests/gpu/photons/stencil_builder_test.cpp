// Stencil routing (stencil_builder.h) against buildPhotonGridReference(): every
// cell keeps exactly min(n, S) of its photons, the first ones in input order (GL
// orders per-fragment operations by primitive), with power scaled by n / m where
// photons were dropped; dropped = sum of max(0, n - S).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "common/error.h"
#include "gl/buffer.h"
#include "photon_cases.h"
#include "photons/photon_grid.h"
#include "photons/stencil_builder.h"
#include "support/gpu_context.h"

namespace pf {
namespace {

// Builds with slot side `side` and checks the map cell by cell.
void expectRoutedLikeReference(const std::vector<gpu::GpuPhoton>& photons, const gpu::GpuPhotonGrid& grid,
                               uint32_t side) {
    const uint32_t count = uint32_t(photons.size());
    const uint32_t slots = side * side;
    const PhotonGridReference ref = buildPhotonGridReference(photons, grid);
    StencilBuilder builder(side);
    gl::Buffer input = gl::Buffer::of(photons);
    PhotonMap map;
    builder.build(input, count, grid, map);
    const test::HostMap got = test::download(map, size_t(grid.dims.w) * slots);

    uint64_t stored = 0, dropped = 0;
    size_t badCells = 0, badPhotons = 0;
    for (uint32_t cell = 0; cell < grid.dims.w; ++cell) {
        const uint32_t n = ref.cellCount[cell];
        const uint32_t m = std::min(n, slots);
        stored += m;
        dropped += n - m;
        badCells += got.cellStart[cell] != cell * slots || got.cellCount[cell] != m ||
                    got.cellTotal[cell] != n;
        if (got.cellCount[cell] != m) continue;
        const float scale = n > m ? float(n) / float(m) : 1.0f;
        for (uint32_t i = 0; i < m; ++i) {
            const gpu::GpuPhoton& a = got.photons[size_t(cell) * slots + i];
            const gpu::GpuPhoton& b = ref.photons[ref.cellStart[cell] + i];
            bool ok = test::sameBits(a.position, b.position) && test::sameBits(a.direction, b.direction);
            if (n == m) {
                ok = ok && test::sameBits(a.power, b.power);
            } else {
                for (int c = 0; c < 3; ++c)
                    ok = ok && std::abs(a.power[c] - b.power[c] * scale) <= 1e-6f * b.power[c] * scale;
            }
            badPhotons += !ok;
        }
    }
    EXPECT_EQ(badCells, 0u);
    EXPECT_EQ(badPhotons, 0u);
    EXPECT_EQ(map.info.counts, glm::uvec4(count, uint32_t(stored), uint32_t(dropped), slots));
    EXPECT_EQ(got.grid.counts, map.info.counts);
}

using test::smallGrid;

TEST(StencilBuilder, RandomPhotonsOfAwkwardCounts) {
    test::gpuContext();
    for (uint32_t n : {0u, 1u, 3u, 1000u, 4097u}) {
        SCOPED_TRACE("n = " + std::to_string(n));
        expectRoutedLikeReference(test::randomPhotons(n, smallGrid(), n + 17), smallGrid(), 4);
    }
}

TEST(StencilBuilder, SmallSlotsDropAndCompensateInManyCells) {
    test::gpuContext();
    for (uint32_t side : {1u, 2u, 3u}) {
        SCOPED_TRACE("side = " + std::to_string(side));
        expectRoutedLikeReference(test::randomPhotons(2000, smallGrid(), side), smallGrid(), side);
    }
}

TEST(StencilBuilder, AllPhotonsInOneCellKeepS) {
    test::gpuContext();
    const gpu::GpuPhotonGrid grid = smallGrid();
    std::vector<gpu::GpuPhoton> photons;
    const glm::vec3 at = glm::vec3(grid.origin) + glm::vec3(7.5f, 4.5f, 2.5f) * grid.origin.w;  // last cell
    for (uint32_t i = 0; i < 3000; ++i) photons.push_back(test::photonAt(at, i));
    expectRoutedLikeReference(photons, grid, 4);
}

TEST(StencilBuilder, BoundariesAndNonFinitePositions) {
    test::gpuContext();
    const gpu::GpuPhotonGrid grid = smallGrid();
    std::vector<gpu::GpuPhoton> photons = test::boundaryPhotons(grid);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (uint32_t i = 0; i < 20; ++i) {
        gpu::GpuPhoton p = test::photonAt(glm::vec3(0), 100 + i);
        const float inf = std::numeric_limits<float>::infinity();
        p.position = glm::vec4(i % 2 ? nan : 0.0f, nan, i % 3 ? inf : nan, 0.0f);
        photons.push_back(p);
    }
    expectRoutedLikeReference(photons, grid, 4);
}

TEST(StencilBuilder, ManyCellsOverSeveralBlockRows) {
    test::gpuContext();
    const gpu::GpuPhotonGrid grid = test::gridOf({64, 48, 20}, 1.0f);
    expectRoutedLikeReference(test::randomPhotons(50000, grid, 8), grid, 4);
}

TEST(StencilBuilder, LargeCount) {
    test::gpuContext();
    const gpu::GpuPhotonGrid grid = test::gridOf({40, 32, 25}, 0.5f);
    expectRoutedLikeReference(test::randomPhotons(1u << 18, grid, 18), grid, 4);
}

TEST(StencilBuilder, ReuseAcrossGridsGrowsTheFramebuffer) {
    test::gpuContext();
    StencilBuilder builder;
    PhotonMap map;
    for (const glm::uvec3 dims : {glm::uvec3(2, 2, 1), glm::uvec3(40, 30, 10), glm::uvec3(3, 3, 3)}) {
        const gpu::GpuPhotonGrid grid = test::gridOf(dims, 1.0f);
        const std::vector<gpu::GpuPhoton> photons = test::randomPhotons(5000, grid, dims.x);
        const PhotonGridReference ref = buildPhotonGridReference(photons, grid);
        gl::Buffer input = gl::Buffer::of(photons);
        builder.build(input, uint32_t(photons.size()), grid, map);
        const test::HostMap got = test::download(map, 0);
        size_t bad = 0;
        for (uint32_t c = 0; c < grid.dims.w; ++c) bad += got.cellCount[c] != std::min(ref.cellCount[c], 16u);
        EXPECT_EQ(bad, 0u) << "dims " << dims.x << "x" << dims.y << "x" << dims.z;
    }
}

TEST(StencilBuilder, RefusesGridsBeyondItsSlots) {
    test::gpuContext();
    StencilBuilder builder;
    const gpu::GpuPhotonGrid grid = test::gridOf({256, 256, 256}, 1.0f);
    gl::Buffer input(sizeof(gpu::GpuPhoton));
    PhotonMap map;
    EXPECT_THROW(builder.build(input, 0, grid, map), SettingsError);
    EXPECT_THROW(StencilBuilder(16), SettingsError);
}

}  // namespace
}  // namespace pf
