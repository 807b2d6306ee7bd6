// The SPPM estimate pass (shaders/render/estimate.comp, estimator 2) run alone over a
// photon map built on the CPU: per-pixel statistics against the CPU reference
// (worker/photons/sppm_reference.h) pass by pass, and a point light over a plane
// against its analytic radiance rho I d / (pi r^3), with the error falling as the
// passes add up (consistency), budget hits counted.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numeric>
#include <random>

#include "gl/compute_program.h"
#include "gl/dispatch.h"
#include "gl/gpu_types.h"
#include "knn_harness.h"
#include "photons/sppm_reference.h"
#include "shared/bindings.h"
#include "support/gpu_context.h"

namespace pf {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A point light of intensity I (W/sr) at height d above the plane z = 0, centred on
// (0.5, 0.5): n photons leave it uniformly over the sphere, each 4 pi I / n; those
// heading down are stored where they meet the plane.
struct PointOverPlane {
    double intensity = 0.5, height = 0.5;
    std::vector<gpu::GpuPhoton> photons(size_t n, uint32_t seed) const {
        std::mt19937 rng(seed);
        std::uniform_real_distribution<double> u(0.0, 1.0);
        std::vector<gpu::GpuPhoton> out;
        const float power = float(4 * kPi * intensity / double(n));
        for (size_t i = 0; i < n; ++i) {
            const double z = 1 - 2 * u(rng), phi = 2 * kPi * u(rng), s = std::sqrt(std::max(0.0, 1 - z * z));
            if (z >= -1e-6) continue;
            const double t = height / -z;
            if (t * s > 1.5) continue;  // far out: no query reaches it
            gpu::GpuPhoton p{};
            p.position = glm::vec4(float(0.5 + t * s * std::cos(phi)), float(0.5 + t * s * std::sin(phi)), 0.0f, 0.0f);
            p.power = glm::vec4(power, power, power, 0.0f);
            p.direction = glm::vec4(glm::normalize(glm::vec3(s * std::cos(phi), s * std::sin(phi), z)), 0.0f);
            out.push_back(p);
        }
        return out;
    }
    // rho E / pi with E = I d / r^3.
    double radiance(glm::vec2 x, double albedo) const {
        const double dx = x.x - 0.5, dy = x.y - 0.5, r2 = dx * dx + dy * dy + height * height;
        return albedo * intensity * height / (kPi * r2 * std::sqrt(r2));
    }
};

gl::Defines withSppm(gl::Defines defines) {
    defines.emplace_back("ESTIMATOR", "2u");  // ESTIMATOR_SPPM
    return defines;
}

// Runs estimate.comp in SPPM mode over `queries` (one per pixel) against `map`,
// updating `state` (GpuSppmPixel per pixel); returns this pass's radiance per pixel
// and adds the budget hits to *truncated.
class SppmPass {
public:
    explicit SppmPass(uint32_t pixels, const gl::Defines& defines = {})
        : m_pixels(pixels),
          m_program("render/estimate.comp", withSppm(defines)),
          m_state(pixels * sizeof(gpu::GpuSppmPixel)),
          m_queue(sizeof(gpu::GpuQueue)),
          m_radiance(pixels * sizeof(glm::vec4)),
          m_stats(sizeof(gpu::GpuStats)),
          m_radii(SPPM_RADIUS_BINS * sizeof(uint32_t)),
          m_frame(sizeof(gpu::GpuFrame)) {
        m_state.clear();
        m_stats.clear();
        m_radii.clear();
    }

    // `radiusCap`: MapEstimate::radiusCap (0: none). Each run is the next pass (the
    // frame's pass index, which seeds the seeding back-off's random numbers).
    std::vector<glm::vec3> run(const test::KnnPhotonMap& map, const std::vector<glm::vec3>& positions,
                               float albedo, uint32_t k, float maxRadius, float alpha, float radiusCap = 0.0f) {
        gpu::GpuFrame frame{};
        frame.image = glm::uvec4(m_pixels, 1u, m_pass++, 1u);
        m_frame.uploadValue(frame);
        m_frame.bindUniform(BINDING_FRAME);
        std::vector<gpu::GpuEstimateQuery> queries(m_pixels);
        for (uint32_t i = 0; i < m_pixels; ++i) {
            queries[i].position = glm::vec4(positions[i], 0.0f);
            queries[i].normal = glm::vec4(0.0f, 0.0f, 1.0f, 0.0f);
            queries[i].weight = glm::vec4(glm::vec3(albedo), 0.0f);
            queries[i].meta = glm::uvec4(i, ESTIMATE_GLOBAL, i, 0u);
        }
        gl::Buffer queryBuffer = gl::Buffer::of(queries);
        gpu::GpuQueue queue{};
        queue.estimateCount = m_pixels;
        m_queue.uploadValue(queue);
        m_radiance.clear();
        map.bind();
        queryBuffer.bindStorage(BINDING_ESTIMATE_QUERIES);
        m_queue.bindStorage(BINDING_QUEUE);
        m_radiance.bindStorage(BINDING_PASS_RADIANCE);
        m_stats.bindStorage(BINDING_STATS);
        m_state.bindStorage(BINDING_SPPM_PIXELS);
        m_radii.bindStorage(BINDING_SPPM_RADII);
        m_program.set("u_radiusBase", 0u);
        m_program.set("u_mapBit", ESTIMATE_GLOBAL);
        m_program.set("u_k", k);
        m_program.set("u_radius", maxRadius);
        m_program.set("u_coneFilter", 0u);
        m_program.set("u_sppmBase", 0u);
        m_program.set("u_pixelCount", m_pixels);
        m_program.set("u_alpha", alpha);
        m_program.set("u_radiusCap", radiusCap);
        gl::dispatch("test: sppm estimate", m_program, m_pixels);
        std::vector<glm::vec3> out;
        for (const glm::vec4& v : m_radiance.download<glm::vec4>(m_pixels)) out.emplace_back(v);
        return out;
    }
    std::vector<gpu::GpuSppmPixel> state() const { return m_state.download<gpu::GpuSppmPixel>(m_pixels); }
    uint32_t truncated() const { return m_stats.downloadOne<gpu::GpuStats>().truncatedSearches; }
    std::vector<uint32_t> radii() const { return m_radii.download<uint32_t>(SPPM_RADIUS_BINS); }

private:
    uint32_t m_pixels;
    uint32_t m_pass = 0;
    gl::ComputeProgram m_program;
    gl::Buffer m_state, m_queue, m_radiance, m_stats, m_radii, m_frame;
};

std::vector<glm::vec3> jitteredPixels(int side, float lo, float hi, std::mt19937& rng) {
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<glm::vec3> out;
    const float step = (hi - lo) / side;
    for (int y = 0; y < side; ++y)
        for (int x = 0; x < side; ++x)
            out.emplace_back(lo + (x + u(rng)) * step, lo + (y + u(rng)) * step, 0.0f);
    return out;
}

}  // namespace

// Pass by pass, every pixel's radius, count, tau and radiance are the CPU
// reference's, from the first (kNN-seeded) pass on.
TEST(SppmGpu, StatisticsMatchTheCpuReference) {
    test::gpuContext();
    const PointOverPlane scene;
    const int side = 6;
    SppmPass pass(side * side);
    std::vector<SppmPixelReference> reference(side * side);
    std::mt19937 rng(5);
    for (int i = 0; i < 6; ++i) {
        SCOPED_TRACE("pass " + std::to_string(i));
        const auto photons = scene.photons(6000, 40 + i);
        const test::KnnPhotonMap map(photons, test::gridOver(photons, 0.03f));
        const auto pixels = jitteredPixels(side, 0.3f, 0.7f, rng);
        const auto L = pass.run(map, pixels, 0.6f, 16, 0.3f, 0.7f);
        const auto state = pass.state();
        for (size_t p = 0; p < pixels.size(); ++p) {
            const glm::dvec3 expected = sppmEstimateReference(reference[p], photons, pixels[p], glm::vec3(0, 0, 1),
                                                              glm::dvec3(0.6), 16, 0.3f, 0.7);
            ASSERT_NEAR(state[p].tau.w, reference[p].radius, 2e-5 * reference[p].radius) << "pixel " << p;
            ASSERT_NEAR(state[p].count.x, reference[p].n, 1e-4 * reference[p].n) << "pixel " << p;
            ASSERT_NEAR(state[p].count.y, reference[p].found, 0.0) << "pixel " << p;
            ASSERT_NEAR(state[p].tau.x, reference[p].tau.x, 1e-4 * reference[p].tau.x) << "pixel " << p;
            ASSERT_NEAR(L[p].x, expected.x, 1e-4 * expected.x + 1e-9) << "pixel " << p;
        }
    }
    EXPECT_EQ(pass.truncated(), 0u);
    // The radius histogram counted every query of every pass, in the right bins.
    const auto radii = pass.radii();
    EXPECT_EQ(std::accumulate(radii.begin(), radii.end(), 0u), 6u * side * side);
    const auto state = pass.state();
    std::vector<uint32_t> lastPass(SPPM_RADIUS_BINS, 0);
    for (const auto& p : state)
        lastPass[std::min<int>(int(std::floor(-4 * std::log2(p.tau.w / 0.3f))), SPPM_RADIUS_BINS - 1)]++;
    for (int b = 0; b < SPPM_RADIUS_BINS; ++b) EXPECT_GE(radii[b], lastPass[b]) << "bin " << b;
}

// Point light over a plane: the mean of the passes (= tau / (n pi R^2)) converges to
// rho I d / (pi r^3); its error falls with the passes instead of settling at a bias.
TEST(SppmGpu, PointLightOverPlaneConverges) {
    test::gpuContext();
    const PointOverPlane scene;
    const int side = 8;
    const float albedo = 0.7f;
    SppmPass pass(side * side);
    std::vector<glm::dvec3> sum(side * side, glm::dvec3(0.0));
    std::vector<glm::vec3> centres = [&] {
        std::mt19937 none(1);
        std::vector<glm::vec3> c;
        const float step = 0.4f / side;
        for (int y = 0; y < side; ++y)
            for (int x = 0; x < side; ++x) c.emplace_back(0.3f + (x + 0.5f) * step, 0.3f + (y + 0.5f) * step, 0.0f);
        return c;
    }();
    auto rmsError = [&](int passes) {
        double e = 0;
        for (size_t p = 0; p < centres.size(); ++p) {
            const double ref = scene.radiance(glm::vec2(centres[p]), albedo);
            const double d = sum[p].x / passes / ref - 1;
            e += d * d;
        }
        return std::sqrt(e / centres.size());
    };
    std::vector<double> errors;
    for (int i = 1; i <= 64; ++i) {
        const auto photons = scene.photons(4000, 1000 + i);
        const test::KnnPhotonMap map(photons, test::gridOver(photons, 0.05f));
        const auto L = pass.run(map, centres, albedo, 32, 0.4f, 0.7f);
        for (size_t p = 0; p < centres.size(); ++p) sum[p] += glm::dvec3(L[p]);
        if (i == 4 || i == 16 || i == 64) errors.push_back(rmsError(i));
    }
    std::printf("relative RMS error after 4, 16, 64 passes: %.4f %.4f %.4f\n", errors[0], errors[1], errors[2]);
    EXPECT_LT(errors[1], errors[0]);
    EXPECT_LT(errors[2], errors[1]);
    EXPECT_LT(errors[2], 0.05);  // 64 passes x about 2000 photons: a few percent
    // The mean of the passes is the paper's tau / (n pi R^2).
    const auto state = pass.state();
    for (size_t p = 0; p < centres.size(); ++p) {
        const double paper = state[p].tau.x / (64 * kPi * double(state[p].tau.w) * state[p].tau.w);
        EXPECT_NEAR(paper, sum[p].x / 64, 1e-3 * paper);
    }
    // Directly below the light: rho I / (pi d^2).
    const double below = albedo * scene.intensity / (kPi * scene.height * scene.height);
    EXPECT_NEAR(scene.radiance(glm::vec2(0.5f), albedo), below, 1e-12);
    EXPECT_EQ(pass.truncated(), 0u);
}

// Sparse photons: a pixel's k-th nearest lies far, and without a cap it would gather
// over that distance every pass. With the cap (the map's PPPM radius, photon_maps.h)
// no pixel's radius exceeds it.
TEST(SppmGpu, TheRadiusCapBoundsSparsePixels) {
    test::gpuContext();
    const PointOverPlane scene;
    const auto photons = scene.photons(300, 11);
    const test::KnnPhotonMap map(photons, test::gridOver(photons, 0.05f));
    std::mt19937 rng(3);
    const auto pixels = jitteredPixels(6, 0.3f, 0.7f, rng);
    const float cap = 0.05f;
    SppmPass capped(36), free(36);
    capped.run(map, pixels, 0.6f, 32, 0.4f, 0.7f, cap);
    free.run(map, pixels, 0.6f, 32, 0.4f, 0.7f);
    float largestFree = 0;
    for (const auto& p : free.state()) largestFree = std::max(largestFree, p.tau.w);
    EXPECT_GT(largestFree, 2 * cap) << "the test needs pixels whose k-th photon lies beyond the cap";
    for (const auto& p : capped.state()) EXPECT_LE(p.tau.w, cap * (1 + 1e-6f));
}

// Pixels with no photon within reach: two seeding searches, then fewer and fewer
// (probability 1/2, 1/4, ... 1/16 a pass), each counted in count.w; none finds light.
TEST(SppmGpu, SeedingBacksOffWhereNoPhotonIsNear) {
    test::gpuContext();
    const PointOverPlane scene;
    const int pixels = 64, passes = 8;
    SppmPass pass(pixels);
    const std::vector<glm::vec3> far(pixels, glm::vec3(4.0f, 4.0f, 0.0f));
    for (int i = 0; i < passes; ++i) {
        const auto photons = scene.photons(2000, 200 + i);
        const test::KnnPhotonMap map(photons, test::gridOver(photons, 0.05f));
        for (const glm::vec3& L : pass.run(map, far, 0.6f, 16, 0.4f, 0.7f)) EXPECT_EQ(L, glm::vec3(0.0f));
    }
    double searches = 0;
    for (const auto& p : pass.state()) {
        EXPECT_EQ(p.tau.w, 0.0f) << "never seeded";
        EXPECT_GE(p.count.w, 2.0f) << "the first two passes always search";
        EXPECT_LT(p.count.w, float(passes));
        searches += p.count.w;
    }
    EXPECT_LT(searches / pixels, 5.0) << "without the back-off every pass searches (" << passes << ")";
}

// A search that spends its budget is counted, never silently biased.
TEST(SppmGpu, BudgetHitsAreCounted) {
    test::gpuContext();
    const PointOverPlane scene;
    const auto photons = scene.photons(4000, 7);
    const test::KnnPhotonMap map(photons, test::gridOver(photons, 0.5f));  // a few huge cells
    SppmPass pass(4, {{"KNN_MAX_EXAMINED", "64"}});
    std::vector<glm::vec3> pixels(4, glm::vec3(0.5f, 0.5f, 0.0f));
    pass.run(map, pixels, 0.5f, 16, 0.4f, 0.7f);
    EXPECT_EQ(pass.truncated(), 4u);
}

}  // namespace pf
