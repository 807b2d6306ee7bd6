// Build rates of the builders, for the record (photons per second, wall clock of
// build + glFinish, best of a few runs after a warm-up, and the per-pass GPU times
// of the named launches). Checks only that each build stored what it should.
// PHOTONFARM_BUILD_RATE_LOG2 = 18 times 2^18 photons instead of 2^16.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "gl/buffer.h"
#include "gl/dispatch.h"
#include "gl/draw.h"
#include "gl/framebuffer.h"
#include "photon_cases.h"
#include "photons/bitonic_builder.h"
#include "photons/photon_map_builder.h"
#include "support/gpu_context.h"

namespace pf {
namespace {

double bestSeconds(PhotonMapBuilder& builder, const gl::Buffer& input, uint32_t count,
                   const gpu::GpuPhotonGrid& grid, PhotonMap& map, int runs) {
    builder.build(input, count, grid, map);  // warm-up: programs, buffers, framebuffer
    gl::finish();
    double best = 1e30;
    for (int i = 0; i < runs; ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        builder.build(input, count, grid, map);
        gl::finish();
        best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    return best;
}

TEST(PhotonMapBuildRate, ReportsPhotonsPerSecond) {
    test::gpuContext();
    const char* env = std::getenv("PHOTONFARM_BUILD_RATE_LOG2");
    const uint32_t log2 = env ? uint32_t(std::atoi(env)) : 16u;
    const uint32_t count = 1u << log2;
    // About 8 photons a cell, as choosePhotonGrid() aims for.
    const uint32_t side = std::max(1u, uint32_t(std::cbrt(double(count) / 8.0)));
    const gpu::GpuPhotonGrid grid = test::gridOf({side, side, side}, 1.0f);
    const gl::Buffer input = gl::Buffer::of(test::randomPhotons(count, grid, 42));

    struct Entry {
        std::string label;
        std::unique_ptr<PhotonMapBuilder> builder;
    };
    Entry entries[] = {{"bitonic (shared-memory stages)", makePhotonMapBuilder("bitonic")},
                       {"bitonic (one stage a dispatch)",
                        std::make_unique<BitonicBuilder>(BitonicVariant::kGlobal)},
                       {"counting", makePhotonMapBuilder("counting")},
                       {"stencil", makePhotonMapBuilder("stencil")}};
    std::printf("photon map build, %u photons, %u cells (framebuffer <= %d px, points <= %.0f px):\n",
                count, grid.dims.w, gl::Framebuffer::maxSize(), gl::maxPointSize());
    for (Entry& e : entries) {
        PhotonMap map;
        const double seconds = bestSeconds(*e.builder, input, count, grid, map, 3);
        gl::GpuProfiler profiler;
        gl::setProfiler(&profiler);
        e.builder->build(input, count, grid, map);
        gl::setProfiler(nullptr);
        profiler.collect();
        std::printf("  %-32s %8.2f ms  %12.0f photons/s  [", e.label.c_str(), seconds * 1e3, count / seconds);
        for (const auto& [stage, time] : profiler.stages())
            std::printf(" %s %.2f ms x%llu;", stage.c_str(), time.gpuMs, (unsigned long long)time.launches);
        std::printf(" ]\n");
        RecordProperty(e.label, std::to_string(count / seconds) + " photons/s");
        EXPECT_EQ(map.info.counts.x, count);
        EXPECT_EQ(map.info.counts.y + map.info.counts.z, count);
    }
}

}  // namespace
}  // namespace pf
