// Issue 20: photon grid keys and photon distances are computed in the loader's
// re-centred frame, so a scene at survey coordinates files its photons in the cells,
// and finds them at the distances, of the same scene at the origin; in the file's own
// float coordinates they would collapse onto float32's 1-unit steps at 1e7.
#include <gtest/gtest.h>

#include <algorithm>

#include "photons/photon_grid.h"
#include "scene/gltf_loader.h"
#include "support/test_paths.h"

namespace pf {
namespace {

// One photon a triangle, at the same barycentrics on every triangle.
std::vector<glm::vec3> photonsOn(const Scene& s, bool inFileFloats) {
    std::vector<glm::vec3> out;
    for (size_t t = 0; t < s.triangleCount(); ++t) {
        const glm::vec3 a = s.positions[3 * t], b = s.positions[3 * t + 1], c = s.positions[3 * t + 2];
        const glm::vec3 p = 0.2f * a + 0.3f * b + 0.5f * c;
        out.push_back(inFileFloats ? glm::vec3(s.inFile(p)) : p);
    }
    return out;
}

// Each photon's position in grid cells of 0.05 from the grid's corner (the stored
// photons' box), as photonCellKey floors it: the key is these coordinates' floor.
std::vector<glm::vec3> cellCoordinates(const std::vector<glm::vec3>& photons) {
    Bounds b;
    for (const glm::vec3& p : photons) b.extend(p);
    PhotonGridOptions o;
    o.cellSize = 0.05f;
    const gpu::GpuPhotonGrid g = choosePhotonGrid(b, 0.0, uint32_t(photons.size()), o);
    std::vector<glm::vec3> cells;
    for (const glm::vec3& p : photons) cells.push_back((p - glm::vec3(g.origin)) / g.origin.w);
    return cells;
}

// Largest difference of two photon sets' cell coordinates, in cells.
float largestCellShift(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& b) {
    const std::vector<glm::vec3> ca = cellCoordinates(a), cb = cellCoordinates(b);
    float worst = 0;
    for (size_t i = 0; i < ca.size(); ++i) worst = std::max(worst, glm::length(ca[i] - cb[i]));
    return worst;
}

TEST(PhotonGridFar, KeysAndDistancesInTheRecentredFrameMatchTheSceneAtTheOrigin) {
    const Scene base = loadScene(test::scenePath("cornell_box.gltf"));
    const std::vector<glm::vec3> p0 = photonsOn(base, false);
    for (const char* t : {"1e5", "1e7"}) {
        SCOPED_TRACE(t);
        const Scene far = loadScene(test::scenePath(std::string("cornell_box_at_") + t + ".gltf"));
        const std::vector<glm::vec3> p1 = photonsOn(far, false);
        ASSERT_EQ(p0.size(), p1.size());
        // Float noise only: a key can differ only for a photon within 1e-3 cells of a
        // cell boundary (the room's walls lie on them).
        EXPECT_LT(largestCellShift(p0, p1), 1e-3f);
        for (size_t i = 1; i < p0.size(); ++i)
            EXPECT_NEAR(glm::distance(p1[i], p1[i - 1]), glm::distance(p0[i], p0[i - 1]), 1e-5f) << i;
    }
    // The file's frame in float32: 1-unit steps at 1e7, 20 cells (the test can fail).
    const Scene far = loadScene(test::scenePath("cornell_box_at_1e7.gltf"));
    EXPECT_GT(largestCellShift(p0, photonsOn(far, true)), 1.0f);
}

}  // namespace
}  // namespace pf
