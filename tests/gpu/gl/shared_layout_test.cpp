// The GPU side of the shared-struct layout check (the C++ side is static_asserts in
// worker/gl/gpu_types.h): a shader writes every member of every struct with a running
// number and the C++ struct read back must see the same numbers in each member.
#include <gtest/gtest.h>

#include "gl/buffer.h"
#include "gl/dispatch.h"
#include "gl/gpu_types.h"
#include "support/gpu_context.h"

namespace pf {
namespace {

using namespace gpu;

void expectSeq(const vec4& v, float k) {
    EXPECT_EQ(v, vec4(k, k + 1, k + 2, k + 3));
}
void expectSeq(const uvec4& v, uint k) {
    EXPECT_EQ(v, uvec4(k, k + 1, k + 2, k + 3));
}

template <typename T>
T readBack(const gl::Buffer& b) {
    return b.downloadOne<T>();
}

}  // namespace

TEST(SharedLayout, GlslAndCppAgreeOnEveryMember) {
    test::gpuContext();
    std::vector<gl::Buffer> out;
    const size_t sizes[] = {sizeof(GpuTriangle), sizeof(GpuTriangleShading), sizeof(GpuBvhNode),
                            sizeof(GpuMaterial), sizeof(GpuLight), sizeof(GpuTexture),
                            sizeof(GpuFrame), sizeof(GpuRay), sizeof(GpuHit),
                            sizeof(GpuShadowRay), sizeof(GpuQueue), sizeof(GpuStats),
                            sizeof(GpuPhoton), sizeof(GpuPhotonGrid), sizeof(GpuEstimateQuery),
                            sizeof(GpuSppmPixel)};
    for (size_t i = 0; i < std::size(sizes); ++i) {
        // GpuVertex shares the block of GpuTriangleShading, GpuLightPortal that of
        // GpuTexture, GpuFirstHitPixel that of GpuSppmPixel (a shader has 16 blocks).
        out.emplace_back(sizes[i] + (i == 1    ? sizeof(GpuVertex)
                                     : i == 5  ? sizeof(GpuLightPortal)
                                     : i == 15 ? sizeof(GpuFirstHitPixel)
                                               : 0));
        out.back().bindStorage(static_cast<GLuint>(24 + i));
    }
    gl::ComputeProgram program("tests/shared_layout.comp");
    gl::dispatch("test: shared layout", program, 1);

    auto tri = readBack<GpuTriangle>(out[0]);
    expectSeq(tri.v0, 0); expectSeq(tri.v1, 4); expectSeq(tri.v2, 8);
    auto sh = readBack<GpuTriangleShading>(out[1]);
    expectSeq(sh.meta, 0u);
    auto node = readBack<GpuBvhNode>(out[2]);
    expectSeq(node.boundsMin, 0); expectSeq(node.boundsMax, 4);
    auto mat = readBack<GpuMaterial>(out[3]);
    expectSeq(mat.baseColor, 0); expectSeq(mat.emission, 4); expectSeq(mat.lobes, 8);
    expectSeq(mat.meta, 12u); expectSeq(mat.layer, 16); expectSeq(mat.volume, 20);
    expectSeq(mat.textures, 24u);
    auto light = readBack<GpuLight>(out[4]);
    expectSeq(light.position, 0); expectSeq(light.direction, 4); expectSeq(light.radiance, 8);
    expectSeq(light.params, 12); expectSeq(light.meta, 16u);
    auto tex = readBack<GpuTexture>(out[5]);
    expectSeq(tex.info, 0u); expectSeq(tex.uvRow0, 4); expectSeq(tex.uvRow1, 8);
    auto frame = readBack<GpuFrame>(out[6]);
    for (int c = 0; c < 4; ++c) expectSeq(frame.worldFromCamera[c], 4.0f * c);
    expectSeq(frame.camera, 16); expectSeq(frame.image, 20u); expectSeq(frame.counts, 24u);
    expectSeq(frame.sceneBoundsMin, 28); expectSeq(frame.sceneBoundsMax, 32);
    auto ray = readBack<GpuRay>(out[7]);
    expectSeq(ray.origin, 0); expectSeq(ray.direction, 4); expectSeq(ray.throughput, 8);
    expectSeq(ray.meta, 12u);
    auto hit = readBack<GpuHit>(out[8]);
    EXPECT_EQ(hit.t, 0.0f); EXPECT_EQ(hit.triangle, 1u); EXPECT_EQ(hit.b1, 2.0f); EXPECT_EQ(hit.b2, 3.0f);
    auto shadow = readBack<GpuShadowRay>(out[9]);
    expectSeq(shadow.origin, 0); expectSeq(shadow.direction, 4); expectSeq(shadow.contribution, 8);
    expectSeq(shadow.meta, 12u);
    auto queue = readBack<GpuQueue>(out[10]);
    EXPECT_EQ(queue.rayCount, 0u); EXPECT_EQ(queue.nextRayCount, 1u); EXPECT_EQ(queue.shadowCount, 2u);
    EXPECT_EQ(queue.estimateCount, 3u);
    expectSeq(queue.rayDispatch, 4u); expectSeq(queue.shadowDispatch, 8u);
    expectSeq(queue.estimateDispatch, 12u);
    auto stats = readBack<GpuStats>(out[11]);
    EXPECT_EQ(stats.nonFiniteSamples, 0u); EXPECT_EQ(stats.raysTraced, 1u);
    EXPECT_EQ(stats.shadowRaysTraced, 2u); EXPECT_EQ(stats.truncatedSearches, 3u);
    EXPECT_EQ(stats.causticEstimatesLit, 4u);
    auto photon = readBack<GpuPhoton>(out[12]);
    expectSeq(photon.position, 0); expectSeq(photon.power, 4); expectSeq(photon.direction, 8);
    auto grid = readBack<GpuPhotonGrid>(out[13]);
    expectSeq(grid.origin, 0); expectSeq(grid.dims, 4u); expectSeq(grid.counts, 8u);
    auto query = readBack<GpuEstimateQuery>(out[14]);
    expectSeq(query.position, 0); expectSeq(query.normal, 4); expectSeq(query.weight, 8);
    expectSeq(query.meta, 12u); expectSeq(query.outgoing, 16); expectSeq(query.brdfBase, 20);
    expectSeq(query.brdfLayer, 24); expectSeq(query.wallNormals, 28u); expectSeq(query.wallDistances, 32);
    auto sppm = readBack<GpuSppmPixel>(out[15]);
    expectSeq(sppm.tau, 0); expectSeq(sppm.count, 4);
    auto vertex = out[1].downloadOne<GpuVertex>(sizeof(GpuTriangleShading));
    EXPECT_EQ(vertex.normal, 0u); EXPECT_EQ(vertex.tangent, 1u);
    EXPECT_EQ(vertex.uv, vec2(2.0f, 3.0f));
    auto portal = out[5].downloadOne<GpuLightPortal>(sizeof(GpuTexture));
    expectSeq(portal.corner, 0); expectSeq(portal.edgeU, 4); expectSeq(portal.edgeV, 8);
    auto firstHit = out[15].downloadOne<GpuFirstHitPixel>(sizeof(GpuSppmPixel));
    expectSeq(firstHit.normalDepth, 0); expectSeq(firstHit.positionHits, 4); expectSeq(firstHit.albedo, 8);
    expectSeq(firstHit.index, 12); expectSeq(firstHit.denoisingNormal, 16);
}

}  // namespace pf
