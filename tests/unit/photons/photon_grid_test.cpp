// choosePhotonGrid() and photonCellKey() (worker/photons/photon_grid.cpp): the
// cell cap, the cell size override, degenerate bounds, and keys on boundaries.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "photons/photon_grid.h"

namespace pf {
namespace {

Bounds box(glm::vec3 lo, glm::vec3 hi) {
    Bounds b;
    b.extend(lo);
    b.extend(hi);
    return b;
}

void expectCovers(const gpu::GpuPhotonGrid& g, const Bounds& b) {
    EXPECT_EQ(g.dims.w, g.dims.x * g.dims.y * g.dims.z);
    EXPECT_GT(g.origin.w, 0.0f);
    EXPECT_TRUE(std::isfinite(g.origin.w));
    const glm::vec3 hi = glm::vec3(g.origin) + glm::vec3(g.dims) * g.origin.w;
    EXPECT_LE(g.origin.x, b.min.x);
    EXPECT_GE(hi.x, b.max.x);
    EXPECT_GE(hi.y, b.max.y);
    EXPECT_GE(hi.z, b.max.z);
}

TEST(PhotonGrid, CellCountCapIsRespected) {
    const Bounds b = box(glm::vec3(0), glm::vec3(100, 50, 20));
    for (uint32_t cap : {1u, 7u, 1000u, 1u << 16}) {
        PhotonGridOptions o;
        o.maxCells = cap;
        const gpu::GpuPhotonGrid g = choosePhotonGrid(b, 1e4, 100'000'000, o);
        EXPECT_LE(g.dims.w, cap);
        expectCovers(g, b);
    }
}

TEST(PhotonGrid, DefaultAimsAtPhotonsPerCellOverTheSurface) {
    const Bounds b = box(glm::vec3(0), glm::vec3(10));
    const gpu::GpuPhotonGrid g = choosePhotonGrid(b, 600.0, 600 * 8);
    // 8 photons per unit area -> cells of 1 x 1 x 1.
    EXPECT_NEAR(g.origin.w, 1.0f, 1e-5f);
    EXPECT_EQ(g.dims, glm::uvec4(10, 10, 10, 1000));
    EXPECT_EQ(g.counts, glm::uvec4(600 * 8, 0, 0, 0));
}

TEST(PhotonGrid, CellSizeOverrideIsHonoured) {
    const Bounds b = box(glm::vec3(-2, 0, 1), glm::vec3(8, 5, 2));
    PhotonGridOptions o;
    o.cellSize = 0.5f;
    const gpu::GpuPhotonGrid g = choosePhotonGrid(b, 1.0, 10, o);
    EXPECT_EQ(g.origin, glm::vec4(-2, 0, 1, 0.5f));
    EXPECT_EQ(g.dims, glm::uvec4(20, 10, 2, 400));
}

TEST(PhotonGrid, OverrideStillObeysTheCap) {
    const Bounds b = box(glm::vec3(0), glm::vec3(1));
    PhotonGridOptions o;
    o.cellSize = 1e-4f;
    o.maxCells = 4096;
    const gpu::GpuPhotonGrid g = choosePhotonGrid(b, 6.0, 10, o);
    EXPECT_LE(g.dims.w, 4096u);
    expectCovers(g, b);
}

TEST(PhotonGrid, DegenerateBoundsGiveAFiniteGrid) {
    // Empty bounds: the unit cube around the origin, [-1, 1]^3.
    const gpu::GpuPhotonGrid empty = choosePhotonGrid(Bounds{}, 0.0, 0);
    EXPECT_EQ(glm::vec3(empty.origin), glm::vec3(-1));
    expectCovers(empty, box(glm::vec3(-1), glm::vec3(1)));
    // A flat box: one cell through its thickness.
    const Bounds flat = box(glm::vec3(0, 0, 3), glm::vec3(4, 4, 3));
    const gpu::GpuPhotonGrid f = choosePhotonGrid(flat, 16.0, 1000);
    EXPECT_EQ(f.dims.z, 1u);
    expectCovers(f, flat);
    // A single point: finite and capped (the cells are tiny, since the extent is
    // clamped to 1e-30 and the cell size follows it).
    const Bounds point = box(glm::vec3(5), glm::vec3(5));
    const gpu::GpuPhotonGrid p = choosePhotonGrid(point, 0.0, 1'000'000);
    EXPECT_LE(p.dims.w, PhotonGridOptions{}.maxCells);
    expectCovers(p, point);
}

gpu::GpuPhotonGrid grid432() {
    gpu::GpuPhotonGrid g{};
    g.origin = glm::vec4(1.0f, -2.0f, 0.5f, 0.25f);
    g.dims = glm::uvec4(4, 3, 2, 24);
    return g;
}

TEST(PhotonGrid, KeyFormulaIsXFastest) {
    const gpu::GpuPhotonGrid g = grid432();
    auto centre = [&](int x, int y, int z) {
        return glm::vec3(g.origin) + (glm::vec3(x, y, z) + 0.5f) * g.origin.w;
    };
    EXPECT_EQ(photonCellKey(g, centre(0, 0, 0)), 0u);
    EXPECT_EQ(photonCellKey(g, centre(1, 0, 0)), 1u);
    EXPECT_EQ(photonCellKey(g, centre(0, 1, 0)), 4u);
    EXPECT_EQ(photonCellKey(g, centre(0, 0, 1)), 12u);
    EXPECT_EQ(photonCellKey(g, centre(3, 2, 1)), 23u);
}

TEST(PhotonGrid, BoundaryGoesToTheUpperCellAndFacesClampInside) {
    const gpu::GpuPhotonGrid g = grid432();
    const glm::vec3 lo(g.origin);
    const float cell = g.origin.w;
    const glm::vec3 mid = lo + glm::vec3(0.5f) * cell;
    // Exactly on the plane between cells 0 and 1 of x: cell 1.
    EXPECT_EQ(photonCellKey(g, glm::vec3(lo.x + cell, mid.y, mid.z)), 1u);
    EXPECT_EQ(photonCellKey(g, glm::vec3(std::nextafter(lo.x + cell, 0.0f), mid.y, mid.z)), 0u);
    // The min corner is cell 0, the max corner (an outer face) the last cell.
    EXPECT_EQ(photonCellKey(g, lo), 0u);
    const glm::vec3 hi = lo + glm::vec3(g.dims) * cell;
    EXPECT_EQ(photonCellKey(g, hi), 23u);
    EXPECT_EQ(photonCellKey(g, glm::vec3(hi.x, lo.y, lo.z)), 3u);
    // Outside the box: clamped.
    EXPECT_EQ(photonCellKey(g, lo - 10.0f), 0u);
    EXPECT_EQ(photonCellKey(g, hi + 1e6f), 23u);
}

TEST(PhotonGrid, NonFiniteCoordinatesGoToCellZeroOnTheirAxis) {
    const gpu::GpuPhotonGrid g = grid432();
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    const glm::vec3 hi = glm::vec3(g.origin) + glm::vec3(g.dims) * g.origin.w - 1e-3f;
    EXPECT_EQ(photonCellKey(g, glm::vec3(nan)), 0u);
    EXPECT_EQ(photonCellKey(g, glm::vec3(nan, hi.y, hi.z)), 0u + 4u * (2u + 3u * 1u));
    EXPECT_EQ(photonCellKey(g, glm::vec3(hi.x, inf, hi.z)), 3u + 4u * (0u + 3u * 1u));
    EXPECT_EQ(photonCellKey(g, glm::vec3(hi.x, hi.y, -inf)), 3u + 4u * 2u);
}

}  // namespace
}  // namespace pf
