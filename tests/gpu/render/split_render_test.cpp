// No single storage block limits the image (render/image_bands.h): with the block
// limit lowered (PHOTONFARM_MAX_BLOCK_BYTES) so far that a small image is processed in
// many bands, the render is the same as in one band: the split changes only where each
// value is read and written, never what is computed. (The scene's per-triangle arrays
// are buffer textures whatever their size, render/scene_layout.h; the refusal of an
// array too big for one is tested here.) The same to rounding, not bit for bit: photons are stored in the order
// threads reach an atomic counter, so two renders of one scene may already sum a
// pixel's photons in another order (an unsplit render differs from itself as much).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>

#include "common/error.h"
#include "render/renderer.h"
#include "scene/gltf_loader.h"
#include "support/gpu_context.h"
#include "support/test_paths.h"

namespace pf {
namespace {

// Sets PHOTONFARM_MAX_BLOCK_BYTES for one scope.
// An environment variable set for a scope (unset at its end, also when a test throws).
class ScopedEnv {
public:
    ScopedEnv(const char* name, const std::string& value) : m_name(name) { setenv(name, value.c_str(), 1); }
    ~ScopedEnv() { unsetenv(m_name); }
    ScopedEnv(const ScopedEnv&) = delete;
    ScopedEnv& operator=(const ScopedEnv&) = delete;

private:
    const char* m_name;
};

// The storage-block limit the renderer plans with (PHOTONFARM_MAX_BLOCK_BYTES).
class BlockLimit : public ScopedEnv {
public:
    explicit BlockLimit(size_t bytes) : ScopedEnv("PHOTONFARM_MAX_BLOCK_BYTES", std::to_string(bytes)) {}
};

struct Result {
    Image image;
    Checkpoint checkpoint;
    uint32_t bands = 0;
    float error = 0;
};

Result render(const Scene& scene, const RenderSettings& s) {
    Renderer r(scene, s);
    for (int i = 0; i < s.passes; ++i) r.renderPass();
    Result out;
    out.image = r.image();
    out.checkpoint = r.checkpoint();
    out.bands = r.imageBands().count();
    out.error = r.errorEstimate();
    EXPECT_EQ(r.stats().nonFiniteSamples, 0u);
    return out;
}

// Values that differ by more than rounding (1e-4 relative; photon sums in another
// order), or in size.
size_t differingValues(const std::vector<float>& a, const std::vector<float>& b) {
    if (a.size() != b.size()) return std::max(a.size(), b.size());
    size_t n = 0;
    for (size_t i = 0; i < a.size(); ++i) n += !(std::abs(a[i] - b[i]) <= 1e-4f * std::max(std::abs(b[i]), 1e-3f));
    return n;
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

// The caustic ring: glass and metal under a point light, so SPPM's per-pixel
// statistics are banded with the sums.
TEST(SplitRender, AnImageSplitIntoManyBandsRendersTheSame) {
    test::gpuContext();
    const Scene scene = loadScene(test::scenePath("caustic_ring.gltf"));
    const RenderSettings s = settings();
    const Result whole = render(scene, s);
    EXPECT_EQ(whole.bands, 1u);
    Result split;
    {
        BlockLimit limit(4096);
        split = render(scene, s);
    }
    EXPECT_GE(split.bands, 8u);
    ASSERT_EQ(split.image.rgb.size(), whole.image.rgb.size());
    EXPECT_EQ(differingValues(split.image.rgb, whole.image.rgb), 0u);
    // The checkpoint's SPPM statistics are in the plain order whatever the bands.
    EXPECT_FALSE(whole.checkpoint.sppmPixels.empty());
    EXPECT_EQ(differingValues(split.checkpoint.sppmPixels, whole.checkpoint.sppmPixels), 0u);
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
        std::unique_ptr<BlockLimit> limit = banded ? std::make_unique<BlockLimit>(4096) : nullptr;
        Renderer r(scene, s);
        r.renderPass();
        return r.checkpoint();
    };
    auto resume = [&](const Checkpoint& c, bool banded) {
        std::unique_ptr<BlockLimit> limit = banded ? std::make_unique<BlockLimit>(4096) : nullptr;
        Renderer r(scene, s);
        r.restore(c);
        r.renderPass();
        return r.image().rgb;
    };
    const Checkpoint whole = firstPass(false), banded = firstPass(true);
    const std::vector<float> reference = resume(whole, false);
    EXPECT_EQ(differingValues(resume(banded, false), reference), 0u);
    EXPECT_EQ(differingValues(resume(whole, true), reference), 0u);
}

// A scene too big for a buffer texture is refused at load, naming the array and the
// numbers (PHOTONFARM_MAX_TEXEL_BUFFER lowers the texture limit).
TEST(SplitRender, ASceneTooBigForTheDeviceIsRefusedNamingTheArray) {
    test::gpuContext();
    const Scene scene = loadScene(test::scenePath("caustic_ring.gltf"));
    ScopedEnv texels("PHOTONFARM_MAX_TEXEL_BUFFER", "1024");
    try {
        Renderer r(scene, settings());
        FAIL() << "no refusal";
    } catch (const SettingsError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("the triangle positions need 0.09 MiB (1986 elements)"), std::string::npos) << m;
        EXPECT_NE(m.find("simplify or decimate"), std::string::npos) << m;
        EXPECT_EQ(m.find("resolution"), std::string::npos) << m;
    }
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
    {
        ScopedEnv budget("PHOTONFARM_DEVICE_MEMORY_MB", "16");
        try {
            Renderer r(scene, s);
            FAIL() << "no refusal";
        } catch (const SettingsError& e) {
            const std::string m = e.what();
            EXPECT_NE(m.find("the photon maps 92 MiB (fewer --photons)"), std::string::npos) << m;
            EXPECT_NE(m.find("16 MiB PHOTONFARM_DEVICE_MEMORY_MB allows"), std::string::npos) << m;
        }
    }
    s.photons = 20000;
    ScopedEnv budget("PHOTONFARM_DEVICE_MEMORY_MB", "64");
    EXPECT_NO_THROW(Renderer(scene, s));
}

// The checks of issue 17 at full size, too slow for every CI run on llvmpipe (minutes):
// run with PHOTONFARM_SCALE_CHECKS=1, and PHOTONFARM_SCALE_SCENE=FILE.glb for a heavy
// scene (scenes/heavy_spheres.py writes one), e.g.
//   PHOTONFARM_SCALE_CHECKS=1 build/tests/gpu/render/render_gpu_tests --gtest_filter='SplitRender.Full*'
TEST(SplitRender, FullSizeCornellBoxAt4096x4096RendersFinite) {
    if (!std::getenv("PHOTONFARM_SCALE_CHECKS")) GTEST_SKIP() << "set PHOTONFARM_SCALE_CHECKS=1";
    test::gpuContext();
    const Scene scene = loadScene(test::scenePath("cornell_box.gltf"));
    RenderSettings s;
    s.width = 4096;
    s.height = 4096;
    s.passes = 1;
    Renderer r(scene, s);
    r.renderPass();
    const Image img = r.image();
    ASSERT_EQ(img.rgb.size(), size_t(4096) * 4096 * 3);
    size_t bad = 0;
    double sum = 0;
    for (float v : img.rgb) {
        bad += !std::isfinite(v);
        sum += v;
    }
    EXPECT_EQ(bad, 0u);
    EXPECT_GT(sum, 0.0);
    std::cout << "bands " << r.imageBands().count() << ", gpuBytes " << r.stats().gpuBytes << "\n";
}

TEST(SplitRender, FullSizeHeavySceneRendersFinite) {
    const char* path = std::getenv("PHOTONFARM_SCALE_SCENE");
    if (!std::getenv("PHOTONFARM_SCALE_CHECKS") || !path)
        GTEST_SKIP() << "set PHOTONFARM_SCALE_CHECKS=1 and PHOTONFARM_SCALE_SCENE";
    test::gpuContext();
    const Scene scene = loadScene(path);
    RenderSettings s;
    s.width = 1920;
    s.height = 1080;
    s.passes = 1;
    Renderer r(scene, s);
    r.renderPass();
    const Image img = r.image();
    size_t bad = 0;
    for (float v : img.rgb) bad += !std::isfinite(v);
    EXPECT_EQ(bad, 0u);
    const RenderStats st = r.stats();
    std::cout << scene.triangleCount() << " triangles, " << st.deviceBytesPerTriangle
              << " device bytes a triangle, BVH " << st.bvhBuildSeconds << " s\n";
}

}  // namespace pf
