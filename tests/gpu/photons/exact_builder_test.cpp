// The exact builders (bitonic in both variants, counting) against
// buildPhotonGridReference(): identical cellStart and cellCount, and per cell the
// same photons bit for bit (bitonic also in the same order), over the hard cases.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <string>

#include "common/error.h"
#include "gl/buffer.h"
#include "gl/gl.h"
#include "photon_cases.h"
#include "photons/bitonic_builder.h"
#include "photons/counting_builder.h"
#include "photons/photon_grid.h"
#include "shared/bindings.h"
#include "support/gpu_context.h"

namespace pf {
namespace {

struct Case {
    std::string name;
    std::function<gpu::GpuPhotonGrid()> grid;
    std::function<std::vector<gpu::GpuPhoton>(const gpu::GpuPhotonGrid&)> photons;
};

using test::smallGrid;

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

std::vector<Case> cases() {
    auto randomOf = [](uint32_t n) {
        return [n](const gpu::GpuPhotonGrid& g) { return test::randomPhotons(n, g, n + 17); };
    };
    std::vector<Case> c;
    for (uint32_t n : {0u, 1u, 3u, 1000u, 4097u})
        c.push_back({"random" + std::to_string(n), smallGrid, randomOf(n)});
    c.push_back({"oneCell", smallGrid, [](const gpu::GpuPhotonGrid& g) {
                     std::vector<gpu::GpuPhoton> p;
                     const glm::vec3 at = glm::vec3(g.origin) + glm::vec3(3.5f, 2.5f, 1.5f) * g.origin.w;
                     for (uint32_t i = 0; i < 3000; ++i) p.push_back(test::photonAt(at, i));
                     return p;
                 }});
    c.push_back({"boundaries", smallGrid,
                 [](const gpu::GpuPhotonGrid& g) { return test::boundaryPhotons(g); }});
    c.push_back({"nonFinite", smallGrid, [](const gpu::GpuPhotonGrid& g) {
                     std::vector<gpu::GpuPhoton> p = test::randomPhotons(200, g, 5);
                     const float nan = std::numeric_limits<float>::quiet_NaN();
                     const float inf = std::numeric_limits<float>::infinity();
                     for (size_t i = 0; i < p.size(); i += 7) p[i].position.x = nan;
                     for (size_t i = 3; i < p.size(); i += 11) p[i].position.y = inf;
                     for (size_t i = 5; i < p.size(); i += 13)
                         p[i].position = glm::vec4(nan, nan, -inf, 0.0f);
                     return p;
                 }});
    // More cells than one scan block, so the scan's levels run inside the build.
    c.push_back({"manyCells", [] { return test::gridOf({64, 48, 20}, 1.0f); }, randomOf(50000)});
    c.push_back({"large", [] { return test::gridOf({40, 32, 25}, 0.5f); }, randomOf(1u << 18)});
    return c;
}

std::unique_ptr<PhotonMapBuilder> makeBuilder(const std::string& name) {
    if (name == "bitonicGlobal") return std::make_unique<BitonicBuilder>(BitonicVariant::kGlobal);
    return makePhotonMapBuilder(name);
}

using Param = std::tuple<std::string, Case>;

class ExactPhotonMap : public testing::TestWithParam<Param> {};

TEST_P(ExactPhotonMap, MatchesReference) {
    test::gpuContext();
    const auto& [builderName, c] = GetParam();
    const gpu::GpuPhotonGrid grid = c.grid();
    const std::vector<gpu::GpuPhoton> photons = c.photons(grid);
    const uint32_t count = uint32_t(photons.size());
    const PhotonGridReference ref = buildPhotonGridReference(photons, grid);

    auto builder = makeBuilder(builderName);
    gl::Buffer input = gl::Buffer::of(photons);
    PhotonMap map;
    builder->build(input, count, grid, map);
    const test::HostMap got = test::download(map, count);

    EXPECT_EQ(map.info.counts, glm::uvec4(count, count, 0, 0));
    EXPECT_EQ(got.grid.counts, map.info.counts);
    EXPECT_EQ(got.grid.dims, grid.dims);
    ASSERT_EQ(got.cellCount, ref.cellCount);
    ASSERT_EQ(got.cellStart, ref.cellStart);
    const bool stable = builderName != "counting";
    size_t wrongCells = 0;
    for (uint32_t cell = 0; cell < grid.dims.w; ++cell) {
        auto begin = [&](const std::vector<gpu::GpuPhoton>& v) { return v.begin() + ref.cellStart[cell]; };
        std::vector<gpu::GpuPhoton> a(begin(got.photons), begin(got.photons) + ref.cellCount[cell]);
        std::vector<gpu::GpuPhoton> b(begin(ref.photons), begin(ref.photons) + ref.cellCount[cell]);
        if (!stable) {
            std::sort(a.begin(), a.end(), test::bitsLess);
            std::sort(b.begin(), b.end(), test::bitsLess);
        }
        bool same = true;
        for (size_t i = 0; i < a.size(); ++i) same = same && test::sameBits(a[i], b[i]);
        wrongCells += !same;
    }
    EXPECT_EQ(wrongCells, 0u);
}

INSTANTIATE_TEST_SUITE_P(Builders, ExactPhotonMap,
                         testing::Combine(testing::Values("bitonic", "bitonicGlobal", "counting"),
                                          testing::ValuesIn(cases())),
                         [](const testing::TestParamInfo<Param>& info) {
                             return std::get<0>(info.param) + "_" + std::get<1>(info.param).name;
                         });

TEST(PhotonMapBuilders, ReuseAcrossSizesKeepsResultsExact) {
    test::gpuContext();
    for (const std::string name : {"bitonic", "counting"}) {
        auto builder = makePhotonMapBuilder(name);
        PhotonMap map;
        const std::vector<std::pair<glm::uvec3, uint32_t>> runs = {
            {{8, 5, 3}, 4097}, {{30, 30, 30}, 20000}, {{2, 1, 1}, 3}, {{8, 5, 3}, 0}};
        for (const auto& [dims, n] : runs) {
            const gpu::GpuPhotonGrid grid = test::gridOf(dims, 0.5f);
            const std::vector<gpu::GpuPhoton> photons = test::randomPhotons(n, grid, n + 3);
            const PhotonGridReference ref = buildPhotonGridReference(photons, grid);
            gl::Buffer input = gl::Buffer::of(photons);
            builder->build(input, n, grid, map);
            const test::HostMap got = test::download(map, n);
            EXPECT_EQ(got.cellCount, ref.cellCount) << name << " n = " << n;
            EXPECT_EQ(got.cellStart, ref.cellStart) << name << " n = " << n;
        }
    }
}

TEST(PhotonMapBuilders, FactoryKnowsThreeNamesAndRejectsOthers) {
    test::gpuContext();
    for (const std::string& name : photonMapBuilderNames())
        EXPECT_EQ(makePhotonMapBuilder(name)->name(), name);
    try {
        makePhotonMapBuilder("kdtree");
        FAIL() << "no error";
    } catch (const SettingsError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("'kdtree'"), std::string::npos) << what;
        for (const char* valid : {"'bitonic'", "'stencil'", "'counting'"})
            EXPECT_NE(what.find(valid), std::string::npos) << what;
    }
}

TEST(PhotonMapBuilders, BindUsesTheMapBindings) {
    test::gpuContext();
    auto builder = makePhotonMapBuilder("counting");
    const gpu::GpuPhotonGrid grid = smallGrid();
    const std::vector<gpu::GpuPhoton> photons = test::randomPhotons(10, grid, 1);
    gl::Buffer input = gl::Buffer::of(photons);
    PhotonMap map;
    builder->build(input, 10, grid, map);
    // The buffer a texture unit's buffer texture reads.
    auto bufferAtUnit = [](GLuint unit) {
        glActiveTexture(GL_TEXTURE0 + unit);
        GLint texture = 0, buffer = 0;
        glGetIntegerv(GL_TEXTURE_BINDING_BUFFER, &texture);
        if (texture) glGetTextureLevelParameteriv(GLuint(texture), 0, GL_TEXTURE_BUFFER_DATA_STORE_BINDING, &buffer);
        glActiveTexture(GL_TEXTURE0);
        return GLuint(buffer);
    };
    map.bind();
    GLint bound = 0;
    glGetIntegeri_v(GL_SHADER_STORAGE_BUFFER_BINDING, BINDING_PHOTON_GRID, &bound);
    EXPECT_EQ(GLuint(bound), map.grid.id());
    EXPECT_EQ(bufferAtUnit(TEXUNIT_GRID_PHOTONS), map.photons.id());
    EXPECT_EQ(bufferAtUnit(TEXUNIT_CELL_START), map.cellStart.id());
    EXPECT_EQ(bufferAtUnit(TEXUNIT_CELL_COUNT), map.cellCount.id());
    // A build that regrows the photons' buffer is read through a texture over the new one.
    const std::vector<gpu::GpuPhoton> more = test::randomPhotons(5000, grid, 2);
    gl::Buffer moreInput = gl::Buffer::of(more);
    builder->build(moreInput, 5000, grid, map);
    map.bind();
    EXPECT_EQ(bufferAtUnit(TEXUNIT_GRID_PHOTONS), map.photons.id());
}

}  // namespace
}  // namespace pf
