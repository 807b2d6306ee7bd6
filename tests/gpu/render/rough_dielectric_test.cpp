// The rough dielectric of lib/rough_dielectric.glsl (Walter et al. 2007), run on the
// GPU through tests/rough_dielectric_query.comp:
//  - a chi-square test of its sampling against its pdf over the whole sphere
//    (reflection above, refraction below), as Mitsuba 3's chi2 tests do it: cells over
//    (theta, phi), each cell's expected count the pdf integrated over it, cells below 5
//    expected pooled; the accepted samples against the normalised pdf, and the pdf's
//    mass against the share accepted;
//  - energy: the mean sample weight (the directional albedo) equals a quadrature of
//    f |cos| over the sphere, never exceeds 1 (no multiple-scattering compensation:
//    rough glass loses what bounces between microfacets, as the rough metal does), is
//    1 for a nearly smooth surface, and splits between reflection and refraction by
//    the Fresnel reflectance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "gl/buffer.h"
#include "gl/dispatch.h"
#include "shared/bindings.h"
#include "support/gpu_context.h"

namespace pf {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Cells uniform in theta (not cos theta), so that a lobe near a pole spans several:
// a refracted lobe is narrower than the microfacet normals' spread by 1 - n1/n2.
constexpr int kTheta = 32, kPhi = 32;  // histogram cells over the sphere
constexpr int kSubTheta = 32, kSubPhi = 8;  // pdf evaluations per cell and axis: fine in theta,
                                            // where the refraction's support ends sharply
constexpr uint32_t kSamples = 400000;

struct GlassCase {
    std::string name;
    float eta;  // n on wo's side / n on the other
    float alpha;
    float cosO;
    bool thin = false;  // the thin wall (roughThinWallSample) instead of the solid's interface
};

glm::vec3 outgoing(float cosO) { return {std::sqrt(std::max(0.0f, 1 - cosO * cosO)), 0.0f, cosO}; }

std::vector<glm::vec4> run(const GlassCase& c, uint32_t mode, uint32_t count, const std::vector<glm::vec4>& in = {}) {
    test::gpuContext();
    gl::Buffer input = in.empty() ? gl::Buffer(16) : gl::Buffer::of(in);
    input.bindStorage(BINDING_TEST_IN);
    gl::Buffer out(size_t(count) * 2 * sizeof(glm::vec4));
    out.bindStorage(BINDING_TEST_OUT);
    gl::ComputeProgram program("tests/rough_dielectric_query.comp");
    program.set("u_count", count);
    program.set("u_mode", mode + (c.thin ? 2u : 0u));
    program.set("u_seed", 3u);
    program.set("u_wo", glm::vec4(outgoing(c.cosO), 0.0f));
    program.set("u_eta", c.eta);
    program.set("u_alpha", c.alpha);
    gl::dispatch("test: rough dielectric", program, count);
    return out.download<glm::vec4>(size_t(count) * 2);
}

glm::vec3 direction(double cosTheta, double phi) {
    const double s = std::sqrt(std::max(0.0, 1 - cosTheta * cosTheta));
    return glm::vec3(float(s * std::cos(phi)), float(s * std::sin(phi)), float(cosTheta));
}

// The midpoint sub-grid over the sphere at which the pdf and f are integrated, and
// each point's solid angle sin(theta) dtheta dphi.
std::vector<glm::vec4> quadratureDirections() {
    std::vector<glm::vec4> dirs;
    for (int a = 0; a < kTheta * kSubTheta; ++a)
        for (int b = 0; b < kPhi * kSubPhi; ++b) {
            const double theta = kPi * (a + 0.5) / (kTheta * kSubTheta);
            dirs.emplace_back(direction(std::cos(theta), 2 * kPi * (b + 0.5) / (kPhi * kSubPhi)),
                              float(std::sin(theta) * (kPi / (kTheta * kSubTheta)) * (2 * kPi / (kPhi * kSubPhi))));
        }
    return dirs;
}

int cellOf(glm::vec3 d) {
    const double theta = std::acos(std::clamp(double(d.z), -1.0, 1.0));
    const int a = std::clamp(int(theta / kPi * kTheta), 0, kTheta - 1);
    double phi = std::atan2(double(d.y), double(d.x));
    if (phi < 0) phi += 2 * kPi;
    return a * kPhi + std::clamp(int(phi / (2 * kPi) * kPhi), 0, kPhi - 1);
}

// Upper tail of the chi-square distribution (Wilson-Hilferty).
double chiSquarePValue(double x, double dof) {
    const double z = (std::cbrt(x / dof) - (1 - 2 / (9 * dof))) / std::sqrt(2 / (9 * dof));
    return 0.5 * std::erfc(z / std::sqrt(2.0));
}

struct Evaluated {
    std::vector<double> pdf;  // the pdf times each quadrature point's solid angle
    double albedo = 0;  // quadrature of f |cos|
};

Evaluated evaluate(const GlassCase& c) {
    const std::vector<glm::vec4> dirs = quadratureDirections();
    const std::vector<glm::vec4> out = run(c, 1, uint32_t(dirs.size()), dirs);
    Evaluated e;
    for (size_t i = 0; i < dirs.size(); ++i) {
        e.pdf.push_back(out[2 * i].y * dirs[i].w);  // probability mass of the point
        e.albedo += out[2 * i].x * std::abs(dirs[i].z) * dirs[i].w;
    }
    return e;
}

const GlassCase kCases[] = {
    {"entering_rough0.5", 1 / 1.5f, 0.25f, 0.6f},
    {"entering_rough0.6_grazing", 1 / 1.5f, 0.36f, 0.3f},
    {"leaving_rough0.4", 1.5f, 0.16f, 0.9f},
    {"leaving_rough0.6_beyond_critical", 1.5f, 0.36f, 0.5f},
    {"entering_rough0.8", 1 / 1.5f, 0.64f, 0.7f},
};

// Roughness 1 (alpha 1) puts a finite density right at the edge of the refraction's
// support (microfacets seen edge-on), narrower than the quadrature resolves: its
// chi-square is not meaningful, its albedo is.
const GlassCase kRoughest{"entering_rough1", 1 / 1.5f, 1.0f, 0.7f};
// Thin walls: the reflection lobe and its mirror image below.
const GlassCase kThinCases[] = {
    {"thin_rough0.5", 1 / 1.5f, 0.25f, 0.6f, true},
    {"thin_rough0.3_steep", 1 / 1.5f, 0.09f, 0.9f, true},
    {"thin_rough0.7_grazing", 1 / 1.5f, 0.49f, 0.3f, true},
};

}  // namespace

TEST(RoughDielectric, SamplesMatchThePdfOverTheSphere) {
    std::vector<GlassCase> cases(std::begin(kCases), std::end(kCases));
    cases.insert(cases.end(), std::begin(kThinCases), std::end(kThinCases));
    for (const GlassCase& c : cases) {
        const std::vector<glm::vec4> out = run(c, 0, kSamples);
        const Evaluated e = evaluate(c);
        std::vector<double> observed(kTheta * kPhi, 0.0), expected(kTheta * kPhi, 0.0);
        double rejected = 0, integral = 0;
        for (uint32_t i = 0; i < kSamples; ++i) {
            if (out[2 * i].w > 0.5) observed[cellOf(glm::vec3(out[2 * i]))] += 1;
            else rejected += 1;
        }
        for (int a = 0; a < kTheta * kSubTheta; ++a)
            for (int b = 0; b < kPhi * kSubPhi; ++b) {
                const double mass = e.pdf[size_t(a) * kPhi * kSubPhi + b];
                expected[(a / kSubTheta) * kPhi + b / kSubPhi] += mass * kSamples;
                integral += mass;
            }
        // The accepted samples' distribution against the pdf normalised over the sphere:
        // the pdf's mass (the share accepted) is checked on its own below, as the midpoint
        // quadrature misses a few tenths of a per cent at the refraction's support edge.
        for (double& e : expected) e *= (kSamples - rejected) / (integral * kSamples);
        double chi2 = 0, poolO = 0, poolE = 0;
        int cells = 0;
        for (size_t i = 0; i < observed.size(); ++i) {
            if (expected[i] < 5) {
                poolO += observed[i];
                poolE += expected[i];
                continue;
            }
            chi2 += (observed[i] - expected[i]) * (observed[i] - expected[i]) / expected[i];
            ++cells;
        }
        if (poolE >= 5) {
            chi2 += (poolO - poolE) * (poolO - poolE) / poolE;
            ++cells;
        } else {
            chi2 += poolO > 20 ? 1e6 : 0;
        }
        const double p = chiSquarePValue(chi2, std::max(1, cells - 1));
        EXPECT_GT(p, 0.01 / cases.size()) << c.name << ": chi2 " << chi2 << " over " << cells << " cells";
        // The pdf's mass is the share of samples accepted (the rest left on the wrong side).
        EXPECT_NEAR(integral, 1 - rejected / kSamples, 0.01) << c.name << ": the pdf integrates to " << integral
                                                            << ", " << rejected << " samples rejected";
        EXPECT_GT(cells, 50) << c.name;
    }
}

// Reflection or refraction by the Fresnel reflectance at the sampled normal: nearly
// smooth (roughness 0.1) at 53 degrees, the share of reflections is the smooth
// Fresnel reflectance there, about 0.065 entering glass and 1 beyond the critical
// angle leaving it.
double smoothFresnel(double cosI, double eta) {
    const double sin2T = eta * eta * (1 - cosI * cosI);
    if (sin2T >= 1) return 1;
    const double cosT = std::sqrt(1 - sin2T);
    const double rs = (eta * cosI - cosT) / (eta * cosI + cosT), rp = (cosI - eta * cosT) / (cosI + eta * cosT);
    return 0.5 * (rs * rs + rp * rp);
}

TEST(RoughDielectric, ReflectsByTheFresnelReflectance) {
    for (const GlassCase& c : {GlassCase{"entering", 1 / 1.5f, 0.01f, 0.6f}, GlassCase{"leaving", 1.5f, 0.01f, 0.6f}}) {
        const std::vector<glm::vec4> out = run(c, 0, kSamples);
        size_t reflected = 0, valid = 0;
        for (uint32_t i = 0; i < kSamples; ++i) {
            if (out[2 * i].w < 0.5) continue;
            ++valid;
            reflected += out[2 * i + 1].z > 0.5 ? 1 : 0;
        }
        const double expected = smoothFresnel(c.cosO, c.eta);
        EXPECT_NEAR(double(reflected) / valid, expected, 0.003 + 0.01 * expected) << c.name;
    }
}

TEST(RoughDielectric, AlbedoFromWeightsMatchesTheQuadratureAndStaysBelowOne) {
    std::vector<GlassCase> cases(std::begin(kCases), std::end(kCases));
    cases.insert(cases.end(), std::begin(kThinCases), std::end(kThinCases));
    cases.push_back(kRoughest);
    for (const GlassCase& c : cases) {
        const std::vector<glm::vec4> out = run(c, 0, kSamples);
        double mean = 0;
        for (uint32_t i = 0; i < kSamples; ++i) {
            if (out[2 * i].w < 0.5) continue;
            mean += out[2 * i + 1].x;
            EXPECT_LE(out[2 * i + 1].x, 1.0f + 1e-5f) << c.name;  // G2 / G1 <= 1
        }
        mean /= kSamples;
        const double quadrature = evaluate(c).albedo;
        EXPECT_NEAR(mean, quadrature, 0.01 + 0.01 * quadrature) << c.name;
        EXPECT_LE(mean, 1.0) << c.name;
        if (c.alpha < 0.2f) {
            EXPECT_GT(mean, 0.9) << c.name << ": at roughness 0.4 single scattering loses little";
        }
    }
    // Nearly smooth (roughness 0.1): nothing is lost, and the reflected share is the
    // smooth Fresnel reflectance at normal incidence ((1.5 - 1) / (1.5 + 1))^2 = 0.04.
    const GlassCase smooth{"entering_rough0.1", 1 / 1.5f, 0.01f, 1.0f};
    const std::vector<glm::vec4> out = run(smooth, 0, kSamples);
    double mean = 0, reflected = 0;
    for (uint32_t i = 0; i < kSamples; ++i) {
        if (out[2 * i].w < 0.5) continue;
        mean += out[2 * i + 1].x;
        if (out[2 * i + 1].z > 0.5) reflected += out[2 * i + 1].x;
    }
    EXPECT_GT(mean / kSamples, 0.995);
    EXPECT_NEAR(reflected / kSamples, 0.04, 0.003);
}

// Against an independent implementation: Mitsuba 3's roughdielectric (GGX, visible
// normals), sampled 2^22 times a case by bench/peer/rough_dielectric_moments.py
// (Mitsuba 3.9.1, llvm_ad_rgb; its refraction weight's radiance 1/eta^2 taken out).
// Each case's share of the weight refracted (T) and reflected (R), and the weighted
// mean x and z of each way's directions, agree: a lobe of the right energy but the
// wrong shape or centre (a wrong refraction Jacobian, a half-vector on the wrong side)
// moves them by far more. Mitsuba's Smith G is separable where ours is height-
// correlated; at these roughnesses that moves no figure by 1e-3.
struct MitsubaMoments {
    float eta, cosO, alpha, t, r, tx, tz, rx, rz;
};
const MitsubaMoments kMitsubaMoments[] = {
    {0.66667f, 1.00000f, 0.04000f, 0.95987f, 0.03996f, 0.00003f, -0.99941f, -0.00056f, 0.98442f},
    {0.66667f, 1.00000f, 0.16000f, 0.95797f, 0.03893f, 0.00010f, -0.99448f, -0.00124f, 0.88850f},
    {0.66667f, 0.70000f, 0.04000f, 0.94827f, 0.05125f, -0.47754f, -0.87755f, -0.70847f, 0.68848f},
    {0.66667f, 0.70000f, 0.16000f, 0.94099f, 0.05028f, -0.49130f, -0.86175f, -0.65138f, 0.63938f},
    {0.66667f, 0.50000f, 0.04000f, 0.90981f, 0.08903f, -0.58065f, -0.81250f, -0.86145f, 0.48994f},
    {0.66667f, 0.50000f, 0.16000f, 0.90228f, 0.07866f, -0.60734f, -0.78064f, -0.80271f, 0.48063f},
    {1.50000f, 1.00000f, 0.04000f, 0.95778f, 0.04053f, -0.00004f, -0.99885f, -0.00055f, 0.97298f},
    {1.50000f, 1.00000f, 0.16000f, 0.92603f, 0.04503f, -0.00009f, -0.99020f, -0.00177f, 0.79510f},
    {1.50000f, 0.70000f, 0.04000f, 0.05302f, 0.94211f, -0.94816f, -0.25361f, -0.71653f, 0.68722f},
    {1.50000f, 0.70000f, 0.16000f, 0.25686f, 0.67499f, -0.89788f, -0.37060f, -0.73359f, 0.60925f},
    {1.50000f, 0.50000f, 0.04000f, 0.00407f, 0.99056f, -0.91559f, -0.29159f, -0.85501f, 0.50333f},
    {1.50000f, 0.50000f, 0.16000f, 0.05162f, 0.85930f, -0.90432f, -0.32380f, -0.79057f, 0.52974f},
};

TEST(RoughDielectric, LobesMatchMitsubasRoughDielectric) {
    for (const MitsubaMoments& m : kMitsubaMoments) {
        const GlassCase c{"mitsuba", m.eta, m.alpha, m.cosO};
        const std::vector<glm::vec4> out = run(c, 0, kSamples);
        double sum[2] = {}, x[2] = {}, z[2] = {};
        for (uint32_t i = 0; i < kSamples; ++i) {
            if (out[2 * i].w < 0.5) continue;
            const int way = out[2 * i + 1].z > 0.5 ? 1 : 0;  // 0 refracted, 1 reflected
            const double w = out[2 * i + 1].x;
            sum[way] += w;
            x[way] += w * out[2 * i].x;
            z[way] += w * out[2 * i].z;
        }
        const std::string name = "eta " + std::to_string(m.eta) + " cos " + std::to_string(m.cosO) + " alpha " +
                                 std::to_string(m.alpha);
        EXPECT_NEAR(sum[0] / kSamples, m.t, 2.5e-3) << name << ": refracted share";
        EXPECT_NEAR(sum[1] / kSamples, m.r, 2.5e-3) << name << ": reflected share";
        // The mean direction of a way that carries a few per cent is noise at 400 000.
        if (m.t > 0.2f) {
            EXPECT_NEAR(x[0] / sum[0], m.tx, 2e-3) << name << ": refracted mean x";
            EXPECT_NEAR(z[0] / sum[0], m.tz, 2e-3) << name << ": refracted mean z";
        }
        if (m.r > 0.2f) {
            EXPECT_NEAR(x[1] / sum[1], m.rx, 2e-3) << name << ": reflected mean x";
            EXPECT_NEAR(z[1] / sum[1], m.rz, 2e-3) << name << ": reflected mean z";
        }
    }
}

// A rough thin wall lets light on in its direction, spread as the reflection spreads:
// the transmitted share is 1 - F, nearly the smooth wall's at roughness 0.15, and the
// mean transmitted direction is the incoming ray's own, d = -wo (a smooth wall does not
// bend it); rougher, the lobe around d widens.
TEST(RoughDielectric, ThinWallPassesLightOnUnbentAndSpreadsItByItsRoughness) {
    const float cosO = 0.8f;
    const glm::vec3 d = -outgoing(cosO);
    double spread[2];
    for (int k = 0; k < 2; ++k) {
        const GlassCase c{k == 0 ? "thin_rough0.15" : "thin_rough0.5", 1 / 1.5f, k == 0 ? 0.0225f : 0.25f, cosO, true};
        const std::vector<glm::vec4> out = run(c, 0, kSamples);
        glm::dvec3 mean(0);
        double transmitted = 0, cosSum = 0;
        for (uint32_t i = 0; i < kSamples; ++i) {
            if (out[2 * i].w < 0.5 || out[2 * i + 1].z > 0.5) continue;
            const glm::vec3 wi(out[2 * i]);
            EXPECT_LT(wi.z, 0.0f);
            const double w = out[2 * i + 1].x;
            mean += w * glm::dvec3(wi);
            transmitted += w;
            cosSum += w * glm::dot(wi, d);
        }
        const glm::dvec3 axis = glm::normalize(mean);
        // Centred on d; the rougher lobe's mean leans a little, as GGX reflection's
        // off-specular peak does.
        EXPECT_GT(glm::dot(axis, glm::dvec3(d)), k == 0 ? 0.9995 : 0.99) << c.name;
        spread[k] = cosSum / transmitted;
        if (k == 0) {
            EXPECT_NEAR(transmitted / kSamples, 1 - smoothFresnel(cosO, 1 / 1.5), 0.01) << c.name;
        }
    }
    EXPECT_GT(spread[0], 0.98) << "roughness 0.15: nearly unbent";
    EXPECT_LT(spread[1], spread[0] - 0.05) << "roughness 0.5 spreads it";
}

}  // namespace pf
