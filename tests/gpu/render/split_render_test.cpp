// No single storage block limits the scene or the image (render/scene_layout.h,
// render/image_bands.h): with the block limit lowered (PHOTONFARM_MAX_BLOCK_BYTES) so
// far that a small scene's triangles, BVH nodes and shading data are split into
// several blocks and a small image into many bands, the render is the same, bit for
// bit, as with the scene and image in one block each. The split only changes where
// each value is read and written, never what is computed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <memory>

#include "common/error.h"
#include "render/renderer.h"
#include "scene/gltf_loader.h"
#include "support/gpu_context.h"
#include "support/test_paths.h"

namespace pf {
namespace {

// Sets PHOTONFARM_MAX_BLOCK_BYTES for one scope.
class BlockLimit {
public:
    explicit BlockLimit(size_t bytes) { setenv("PHOTONFARM_MAX_BLOCK_BYTES", std::to_string(bytes).c_str(), 1); }
    ~BlockLimit() { unsetenv("PHOTONFARM_MAX_BLOCK_BYTES"); }
};

struct Result {
    Image image;
    Checkpoint checkpoint;
    SceneBlockLayout layout;
    uint32_t bands = 0;
    float error = 0;
};

Result render(const Scene& scene, const RenderSettings& s) {
    Renderer r(scene, s);
    for (int i = 0; i < s.passes; ++i) r.renderPass();
    Result out;
    out.image = r.image();
    out.checkpoint = r.checkpoint();
    out.layout = r.sceneLayout();
    out.bands = r.imageBands().count();
    out.error = r.errorEstimate();
    EXPECT_EQ(r.stats().nonFiniteSamples, 0u);
    return out;
}

RenderSettings settings() {
    RenderSettings s;
    s.width = 64;
    s.height = 48;
    s.passes = 2;
    s.photons = 20000;
    return s;
}

}  // namespace

// The caustic ring: 1986 triangles, glass and metal under a point light, so SPPM's
// per-pixel statistics are split with the sums. 24 KiB blocks hold 512 triangles.
TEST(SplitRender, SceneAndImageSplitIntoManyBlocksRenderTheSameBitForBit) {
    test::gpuContext();
    const Scene scene = loadScene(test::scenePath("caustic_ring.gltf"));
    const RenderSettings s = settings();
    const Result whole = render(scene, s);
    EXPECT_EQ(whole.bands, 1u);
    EXPECT_EQ(whole.layout.triangles.chunks, 1u);
    Result split;
    {
        BlockLimit limit(24 * 1024);
        split = render(scene, s);
    }
    EXPECT_EQ(split.layout.triangles.chunks, 4u);
    EXPECT_GE(split.layout.shading.chunks, 2u);
    EXPECT_GE(split.layout.nodes.chunks, 2u);
    EXPECT_GE(split.bands, 4u);
    ASSERT_EQ(split.image.rgb.size(), whole.image.rgb.size());
    size_t differing = 0;
    for (size_t i = 0; i < whole.image.rgb.size(); ++i) differing += split.image.rgb[i] != whole.image.rgb[i];
    EXPECT_EQ(differing, 0u);
    // The checkpoint's SPPM statistics are in the plain order whatever the bands.
    EXPECT_FALSE(whole.checkpoint.sppmPixels.empty());
    EXPECT_EQ(split.checkpoint.sppmPixels, whole.checkpoint.sppmPixels);
    // The error estimate sums its partials in another order: equal to rounding.
    EXPECT_NEAR(split.error, whole.error, 1e-5 * std::abs(whole.error));
}

// A checkpoint taken in bands resumes in one block and the other way round, as a
// checkpoint taken and resumed in one block does.
TEST(SplitRender, ACheckpointResumesTheSameAcrossDifferentSplits) {
    test::gpuContext();
    const Scene scene = loadScene(test::scenePath("caustic_ring.gltf"));
    RenderSettings s = settings();
    s.passes = 1;
    auto firstPass = [&](bool banded) {
        std::unique_ptr<BlockLimit> limit = banded ? std::make_unique<BlockLimit>(24 * 1024) : nullptr;
        Renderer r(scene, s);
        r.renderPass();
        return r.checkpoint();
    };
    auto resume = [&](const Checkpoint& c, bool banded) {
        std::unique_ptr<BlockLimit> limit = banded ? std::make_unique<BlockLimit>(24 * 1024) : nullptr;
        Renderer r(scene, s);
        r.restore(c);
        r.renderPass();
        return r.image().rgb;
    };
    const Checkpoint whole = firstPass(false), banded = firstPass(true);
    const std::vector<float> reference = resume(whole, false);
    EXPECT_EQ(resume(banded, false), reference);
    EXPECT_EQ(resume(whole, true), reference);
}

TEST(SplitRender, ABlockLimitBelowOneKibibyteIsRefused) {
    test::gpuContext();
    BlockLimit limit(100);
    const Scene scene = loadScene(test::scenePath("cornell_box.gltf"));
    EXPECT_THROW(Renderer(scene, settings()), SettingsError);
}

// PHOTONFARM_DEVICE_MEMORY_MB is the budget where the device reports none (llvmpipe):
// a render that needs more is refused before anything is uploaded, naming its parts.
TEST(SplitRender, ARenderBeyondTheConfiguredDeviceMemoryIsRefusedAtLoad) {
    test::gpuContext();
    const Scene scene = loadScene(test::scenePath("cornell_box.gltf"));
    RenderSettings s = settings();
    s.photons = 200000;
    setenv("PHOTONFARM_DEVICE_MEMORY_MB", "16", 1);
    try {
        Renderer r(scene, s);
        unsetenv("PHOTONFARM_DEVICE_MEMORY_MB");
        FAIL() << "no refusal";
    } catch (const SettingsError& e) {
        unsetenv("PHOTONFARM_DEVICE_MEMORY_MB");
        const std::string m = e.what();
        EXPECT_NE(m.find("the photon maps 92 MiB (fewer --photons)"), std::string::npos) << m;
        EXPECT_NE(m.find("16 MiB PHOTONFARM_DEVICE_MEMORY_MB allows"), std::string::npos) << m;
    }
    s.photons = 20000;
    setenv("PHOTONFARM_DEVICE_MEMORY_MB", "64", 1);
    EXPECT_NO_THROW(Renderer(scene, s));
    unsetenv("PHOTONFARM_DEVICE_MEMORY_MB");
}

}  // namespace pf
