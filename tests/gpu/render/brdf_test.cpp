// The glTF BRDF of lib/gltf_brdf.glsl and its GGX routines (lib/microfacet.glsl),
// run on the GPU through tests/brdf_query.comp:
//  - chi-square tests of each sampling routine against its own pdf, as Mitsuba 3's
//    chi2 tests do them: samples binned over (theta, phi), each cell's expected
//    count the pdf integrated over it (a sub-grid of pdf evaluations), cells below 5
//    expected pooled, directions the routine rejects as one more cell;
//  - analytic identities: D is normalised over projected microfacet area, the
//    visible-normal pdf integrates to 1 (which holds only when D and Smith's Lambda
//    agree);
//  - the white furnace per lobe: the albedo from sample weights agrees with a
//    quadrature of f cos, never exceeds 1, is 1 for a near-mirror, baseColor for the
//    Lambertian lobe, and matches Mitsuba 3's roughconductor for the energy that
//    single scattering loses (no multiple-scattering compensation, docs/materials.md);
//  - reciprocity f(wo, wi) = f(wi, wo).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include <glm/glm.hpp>

#include "gl/buffer.h"
#include "gl/dispatch.h"
#include "shared/bindings.h"
#include "support/gpu_context.h"

namespace pf {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Cells uniform in theta (not cos theta): a lobe of alpha 0.1 is a few degrees wide,
// which cells uniform in cos theta put into one sliver at the pole.
constexpr int kTheta = 16, kPhi = 32;        // histogram cells over the hemisphere
constexpr int kSubTheta = 64, kSubPhi = 8;   // pdf evaluations per cell and axis: fine in
                                             // theta, for near-mirror lobes at the pole
constexpr uint32_t kSamples = 400000;

struct BrdfCase {
    std::string name;
    glm::vec4 base;   // rgb baseColor, w metallic
    glm::vec4 layer;  // rgb F0, w specular
    float alpha;
    float cosO;
};

glm::vec3 outgoing(float cosO) { return {std::sqrt(std::max(0.0f, 1 - cosO * cosO)), 0.0f, cosO}; }

std::vector<glm::vec4> run(const BrdfCase& c, uint32_t mode, uint32_t count, const std::vector<glm::vec4>& in = {},
                           uint32_t seed = 1) {
    test::gpuContext();
    gl::Buffer input = in.empty() ? gl::Buffer(16) : gl::Buffer::of(in);
    input.bindStorage(BINDING_TEST_IN);
    gl::Buffer out(size_t(count) * 2 * sizeof(glm::vec4));
    out.bindStorage(BINDING_TEST_OUT);
    gl::ComputeProgram program("tests/brdf_query.comp");
    program.set("u_count", count);
    program.set("u_mode", mode);
    program.set("u_seed", seed);
    program.set("u_wo", glm::vec4(outgoing(c.cosO), 0.0f));
    program.set("u_base", c.base);
    program.set("u_layer", c.layer);
    program.set("u_alpha", c.alpha);
    gl::dispatch("test: brdf", program, count);
    return out.download<glm::vec4>(size_t(count) * 2);
}

glm::vec3 direction(double cosTheta, double phi) {
    const double s = std::sqrt(std::max(0.0, 1 - cosTheta * cosTheta));
    return glm::vec3(float(s * std::cos(phi)), float(s * std::sin(phi)), float(cosTheta));
}

// The sub-grid of directions at which a cell's pdf is integrated (midpoint rule), w
// each point's solid angle sin(theta) dtheta dphi.
const std::vector<glm::vec4>& quadratureDirections() {
    static const std::vector<glm::vec4> dirs = [] {
        std::vector<glm::vec4> d;
        const double dTheta = 0.5 * kPi / (kTheta * kSubTheta), dPhi = 2 * kPi / (kPhi * kSubPhi);
        for (int a = 0; a < kTheta * kSubTheta; ++a)
            for (int b = 0; b < kPhi * kSubPhi; ++b) {
                const double theta = (a + 0.5) * dTheta;
                d.emplace_back(direction(std::cos(theta), (b + 0.5) * dPhi), float(std::sin(theta) * dTheta * dPhi));
            }
        return d;
    }();
    return dirs;
}

int cellOf(glm::vec3 d) {
    const double theta = std::acos(std::clamp(double(d.z), 0.0, 1.0));
    const int a = std::clamp(int(theta / (0.5 * kPi) * kTheta), 0, kTheta - 1);
    double phi = std::atan2(double(d.y), double(d.x));
    if (phi < 0) phi += 2 * kPi;
    const int b = std::clamp(int(phi / (2 * kPi) * kPhi), 0, kPhi - 1);
    return a * kPhi + b;
}

// Upper tail of the chi-square distribution (Wilson-Hilferty), enough for a p-value.
double chiSquarePValue(double x, double dof) {
    const double z = (std::cbrt(x / dof) - (1 - 2 / (9 * dof))) / std::sqrt(2 / (9 * dof));
    return 0.5 * std::erfc(z / std::sqrt(2.0));
}

struct Chi2 {
    double p;
    int cells;
    double pdfIntegral;
};

// samples: directions (w = 1 when the routine accepted it); pdfAt: the density
// evaluated at quadratureDirections().
Chi2 chiSquare(const std::vector<glm::vec4>& samples, const std::vector<double>& pdfAt) {
    std::vector<double> observed(kTheta * kPhi, 0.0), expected(kTheta * kPhi, 0.0);
    double rejected = 0;
    for (const glm::vec4& s : samples) {
        if (s.w > 0.5) observed[cellOf(glm::vec3(s))] += 1;
        else rejected += 1;
    }
    double integral = 0;
    const std::vector<glm::vec4>& dirs = quadratureDirections();
    for (int a = 0; a < kTheta * kSubTheta; ++a)
        for (int b = 0; b < kPhi * kSubPhi; ++b) {
            const size_t i = size_t(a) * kPhi * kSubPhi + b;
            const double mass = pdfAt[i] * dirs[i].w;
            expected[(a / kSubTheta) * kPhi + b / kSubPhi] += mass * samples.size();
            integral += mass;
        }
    observed.push_back(rejected);
    expected.push_back(std::max(0.0, 1 - integral) * samples.size());
    // Pool the cells expected to hold fewer than 5 (Mitsuba's chi2 does the same).
    double chi2 = 0, poolObserved = 0, poolExpected = 0;
    int cells = 0;
    for (size_t i = 0; i < observed.size(); ++i) {
        if (expected[i] < 5) {
            poolObserved += observed[i];
            poolExpected += expected[i];
            continue;
        }
        chi2 += (observed[i] - expected[i]) * (observed[i] - expected[i]) / expected[i];
        ++cells;
    }
    if (poolExpected >= 5) {
        chi2 += (poolObserved - poolExpected) * (poolObserved - poolExpected) / poolExpected;
        ++cells;
    } else {
        // Too little expected mass to test; a pool holding many samples is an error.
        chi2 += poolObserved > 20 ? 1e6 : 0;
    }
    return {chiSquarePValue(chi2, std::max(1, cells - 1)), cells, integral};
}

const std::vector<BrdfCase>& cases() {
    static const std::vector<BrdfCase> c = {
        {"gold conductor rough 0.35", {1.0f, 0.77f, 0.34f, 1.0f}, {0.04f, 0.04f, 0.04f, 1.0f}, 0.1225f, 0.8f},
        {"conductor rough 1, grazing", {0.9f, 0.9f, 0.9f, 1.0f}, {0.04f, 0.04f, 0.04f, 1.0f}, 1.0f, 0.2f},
        {"red plastic rough 0.3", {0.8f, 0.05f, 0.05f, 0.0f}, {0.04f, 0.04f, 0.04f, 1.0f}, 0.09f, 0.6f},
        {"half metal rough 0.5", {0.5f, 0.6f, 0.7f, 0.5f}, {0.1f, 0.1f, 0.1f, 0.5f}, 0.25f, 0.35f},
        {"white plastic rough 0.7, normal", {1.0f, 1.0f, 1.0f, 0.0f}, {0.04f, 0.04f, 0.04f, 1.0f}, 0.49f, 1.0f},
    };
    return c;
}

}  // namespace

TEST(Brdf, SampledDirectionsFollowThePdf) {
    const std::vector<glm::vec4>& dirs = quadratureDirections();
    for (const BrdfCase& c : cases()) {
        SCOPED_TRACE(c.name);
        const auto samples = run(c, 0, kSamples);
        std::vector<glm::vec4> wi(kSamples);
        for (uint32_t i = 0; i < kSamples; ++i) wi[i] = samples[2 * i];
        const auto evals = run(c, 1, uint32_t(dirs.size()), dirs);
        std::vector<double> pdf(dirs.size());
        for (size_t i = 0; i < dirs.size(); ++i) pdf[i] = evals[2 * i].w;
        const Chi2 r = chiSquare(wi, pdf);
        EXPECT_GT(r.p, 1e-3) << r.cells << " cells";
        EXPECT_LE(r.pdfIntegral, 1.0 + 5e-3);
        // Each accepted sample's weight is f cos / pdf of its own direction.
        for (uint32_t i = 0; i < kSamples; i += 997) {
            if (samples[2 * i].w < 0.5) continue;
            ASSERT_GT(samples[2 * i + 1].w, 0.0f);
        }
    }
}

TEST(Brdf, VisibleNormalsFollowTheirPdf) {
    const std::vector<glm::vec4>& dirs = quadratureDirections();
    for (const BrdfCase& c : cases()) {
        SCOPED_TRACE(c.name);
        const auto samples = run(c, 2, kSamples);
        std::vector<glm::vec4> m(kSamples);
        for (uint32_t i = 0; i < kSamples; ++i) m[i] = samples[2 * i];
        const auto evals = run(c, 3, uint32_t(dirs.size()), dirs);
        std::vector<double> pdf(dirs.size());
        double dNorm = 0;
        for (size_t i = 0; i < dirs.size(); ++i) {
            pdf[i] = evals[2 * i].x;
            dNorm += evals[2 * i].y * dirs[i].z * dirs[i].w;  // integral of D(m) cos(theta_m)
        }
        const Chi2 r = chiSquare(m, pdf);
        EXPECT_GT(r.p, 1e-3) << r.cells << " cells";
        // Analytic: D_wo integrates to 1 (D and Lambda consistent), D cos to 1.
        EXPECT_NEAR(r.pdfIntegral, 1.0, 0.01);
        EXPECT_NEAR(dNorm, 1.0, 0.01);
    }
}

// A wrong pdf must fail the test: the cosine lobe's pdf claimed for GGX samples.
TEST(Brdf, ChiSquareRejectsAWrongPdf) {
    const BrdfCase c = cases()[0];
    const auto samples = run(c, 0, kSamples);
    std::vector<glm::vec4> wi(kSamples);
    for (uint32_t i = 0; i < kSamples; ++i) wi[i] = samples[2 * i];
    const std::vector<glm::vec4>& dirs = quadratureDirections();
    std::vector<double> cosine(dirs.size());
    for (size_t i = 0; i < dirs.size(); ++i) cosine[i] = dirs[i].z / kPi;
    EXPECT_LT(chiSquare(wi, cosine).p, 1e-6);
}

namespace {

// Directional albedo two ways: the mean sample weight, and a quadrature of f cos.
std::pair<glm::dvec3, glm::dvec3> albedo(const BrdfCase& c) {
    const auto samples = run(c, 0, kSamples, {}, 3);
    glm::dvec3 mc(0.0);
    for (uint32_t i = 0; i < kSamples; ++i)
        if (samples[2 * i].w > 0.5) mc += glm::dvec3(glm::vec3(samples[2 * i + 1]));
    mc /= double(kSamples);
    const std::vector<glm::vec4>& dirs = quadratureDirections();
    const auto evals = run(c, 1, uint32_t(dirs.size()), dirs);
    glm::dvec3 quad(0.0);
    for (size_t i = 0; i < dirs.size(); ++i)
        quad += glm::dvec3(glm::vec3(evals[2 * i])) * double(dirs[i].z) * double(dirs[i].w);
    return {mc, quad};
}

}  // namespace

TEST(Brdf, WhiteFurnacePerLobe) {
    const glm::vec4 noLayer(0.04f, 0.04f, 0.04f, 0.0f), layer(0.04f, 0.04f, 0.04f, 1.0f);
    // Conductor of reflectance 1: a near-mirror keeps everything; rougher ones lose
    // the energy of multiple scattering. Mitsuba 3.9.1's roughconductor (GGX, visible
    // normals, specular_reflectance 1, material "none") gives the albedos below
    // (bench/peer: mi.load_dict, 2^22 samples of bsdf.sample): a reference that is not
    // this code.
    // Mitsuba's G is separable, G1(wo) G1(wi), which equals the height-correlated
    // 1 / (1 + Lambda(wo) + Lambda(wi)) at normal incidence (Lambda(wo) = 0) and is
    // below it elsewhere: at grazing its albedo is a lower bound only.
    struct Conductor {
        float alpha, cosO, mitsuba;
        bool exact;
    };
    for (const Conductor& k : {Conductor{0.01f, 1.0f, 1.0f, true}, Conductor{0.25f, 1.0f, 0.9157f, true},
                               Conductor{1.0f, 1.0f, 0.3069f, true}, Conductor{1.0f, 0.3f, 0.4719f, false}}) {
        const BrdfCase c{"conductor", {1, 1, 1, 1}, noLayer, k.alpha, k.cosO};
        auto [mc, quad] = albedo(c);
        SCOPED_TRACE("alpha " + std::to_string(k.alpha) + " cos " + std::to_string(k.cosO));
        EXPECT_NEAR(mc.x, quad.x, 0.01);
        EXPECT_LE(mc.x, 1.0 + 3e-3);
        if (k.exact) EXPECT_NEAR(mc.x, k.mitsuba, 0.01);
        else EXPECT_GT(mc.x, k.mitsuba + 0.02);
    }
    // Lambertian dielectric (specular 0): albedo baseColor exactly.
    {
        const BrdfCase c{"lambertian", {0.6f, 0.3f, 0.1f, 0}, noLayer, 0.25f, 0.5f};
        auto [mc, quad] = albedo(c);
        EXPECT_NEAR(mc.x, 0.6, 3e-3);
        EXPECT_NEAR(mc.z, 0.1, 1e-3);
        EXPECT_NEAR(quad.y, 0.3, 3e-3);
    }
    // White dielectric layer over a white base: what the layer reflects the base
    // does not, so at most 1, and little lost (only the layer's own rough share).
    for (float alpha : {0.01f, 0.25f, 1.0f}) {
        const BrdfCase c{"layer", {1, 1, 1, 0}, layer, alpha, 0.7f};
        auto [mc, quad] = albedo(c);
        SCOPED_TRACE("layer alpha " + std::to_string(alpha));
        EXPECT_NEAR(mc.x, quad.x, 0.01);
        EXPECT_LE(mc.x, 1.0 + 3e-3);
        EXPECT_GT(mc.x, 0.95);
    }
}

TEST(Brdf, IsReciprocal) {
    std::mt19937 gen(11);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<glm::vec4> wi;
    for (int i = 0; i < 4096; ++i) wi.emplace_back(direction(u(gen), 2 * kPi * u(gen)), 0.0f);
    for (const BrdfCase& c : cases()) {
        SCOPED_TRACE(c.name);
        const auto evals = run(c, 1, uint32_t(wi.size()), wi);
        for (size_t i = 0; i < wi.size(); ++i) {
            const glm::vec3 f = glm::vec3(evals[2 * i]), g = glm::vec3(evals[2 * i + 1]);
            for (int k = 0; k < 3; ++k) ASSERT_NEAR(f[k], g[k], 1e-4f * std::max(1.0f, f[k])) << i;
        }
    }
}

}  // namespace pf
