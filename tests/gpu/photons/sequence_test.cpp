// The stratified numbers of photon paths (shaders/lib/photon_sequence.glsl) and of eye
// paths over passes (lib/pixel_sequence.glsl), both lib/sobol.glsl's, drawn on the GPU
// through tests/sequence_query.comp: a pass's points are a (t,m,2)-net
// in every aligned block of 2^m indices, t = 0 for the point on the light and 2 (at
// m = 12) for the other pairs, as Sobol's dimensions 2-3 and 4-5 are unscrambled (what
// makes a pass's photons cover a light and their bounces evenly); and one photon's
// numbers over many passes are uniform and independent of its others (what keeps
// every pass unbiased).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "gl/buffer.h"
#include "gl/compute_program.h"
#include "gl/dispatch.h"
#include "shared/bindings.h"
#include "support/gpu_context.h"

namespace pf {
namespace {

struct SetQuery {
    uint32_t seed = 1, pass = 0, kind = 0, set = 0, pair = 0;
};

// How the shader walks: one photon over passes, photons of one pass, a pixel over passes,
// pixels in one pass.
enum class Walk : uint32_t { kPhotonOverPasses = 0, kPhotonsOfAPass = 1, kPixelOverPasses = 2, kPixelsOfAPass = 3 };

// `count` points from `first` along the walk (over a pixel's passes: q.kind is the
// pixel and `first` the first pass; over pixels: `first` is the first pixel).
std::vector<glm::vec2> drawWalk(SetQuery q, uint32_t first, uint32_t count, Walk walk) {
    test::gpuContext();
    gl::Buffer out(count * sizeof(glm::vec4));
    out.bindStorage(BINDING_TEST_OUT);
    gl::ComputeProgram program("tests/sequence_query.comp");
    program.set("u_count", count);
    program.set("u_first", first);
    program.set("u_seed", q.seed);
    program.set("u_pass", q.pass);
    program.set("u_kind", q.kind);
    program.set("u_set", q.set);
    program.set("u_pair", q.pair);
    program.set("u_byIndex", uint32_t(walk));
    gl::dispatch("test: sequence", program, count);
    std::vector<glm::vec2> points;
    for (const glm::vec4& p : out.download<glm::vec4>(count)) points.emplace_back(p.x, p.y);
    return points;
}

// Points first .. first + count - 1 of one pass's set (byIndex), or point `first` of
// the sets of passes pass .. pass + count - 1.
std::vector<glm::vec2> draw(SetQuery q, uint32_t first, uint32_t count, bool byIndex) {
    return drawWalk(q, first, count, byIndex ? Walk::kPhotonsOfAPass : Walk::kPhotonOverPasses);
}

// How many of the (t,m,2)-net's elementary rectangles (2^-k by 2^-(m-t-k), every k)
// do not hold exactly 2^t of the 2^m points.
int netDefects(const std::vector<glm::vec2>& points, int m, int t) {
    int defects = 0;
    const int e = m - t;
    for (int k = 0; k <= e; ++k) {
        std::vector<int> counts(size_t(1) << e, 0);
        for (const glm::vec2& p : points) {
            const uint32_t a = std::min(uint32_t(p.x * float(1u << k)), (1u << k) - 1);
            const uint32_t b = std::min(uint32_t(p.y * float(1u << (e - k))), (1u << (e - k)) - 1);
            ++counts[a * (1u << (e - k)) + b];
        }
        for (int c : counts) defects += c != (1 << t);
    }
    return defects;
}

double chiSquare(const std::vector<glm::vec2>& points, int bins) {
    std::vector<double> counts(size_t(bins) * bins, 0.0);
    for (const glm::vec2& p : points) {
        const int a = std::clamp(int(p.x * bins), 0, bins - 1), b = std::clamp(int(p.y * bins), 0, bins - 1);
        counts[size_t(a) * bins + b] += 1;
    }
    const double expected = double(points.size()) / counts.size();
    double chi2 = 0;
    for (double c : counts) chi2 += (c - expected) * (c - expected) / expected;
    return chi2;
}

}  // namespace

TEST(PhotonSequence, EveryAlignedBlockOfAPassIsANet) {
    // 2^12 photons of a pass, from its start and from an aligned block further on (a
    // pass's later waves), for two seeds, both kinds, each pair of the emission's set
    // and the second bounce's set.
    for (SetQuery q : {SetQuery{1, 0, 0, 0, 0}, SetQuery{7, 3, 1, 0, 0}, SetQuery{1, 5, 0, 1, 0}}) {
        for (uint32_t first : {0u, 3u << 12}) {
            EXPECT_EQ(netDefects(draw(q, first, 1u << 12, true), 12, 0), 0)
                << "seed " << q.seed << " pass " << q.pass << " set " << q.set << " from " << first;
        }
    }
    for (uint32_t pair : {1u, 2u}) {
        // Sobol's dimensions 2-3 and 4-5 are (2,12,2)-nets unscrambled; the scramble keeps it.
        EXPECT_EQ(netDefects(draw(SetQuery{3, 2, 0, 0, pair}, 0, 1u << 12, true), 12, 2), 0) << "pair " << pair;
    }
}

TEST(PhotonSequence, APassThatIsNotAPowerOfTwoStillCoversTheSquareEvenly) {
    // 3000 points (a pass's photon count need not be a power of two) in 10 x 10 cells:
    // near 30 each; independent random points would have a chi-square near 99.
    const auto points = draw(SetQuery{2, 1, 0, 0, 0}, 0, 3000, true);
    EXPECT_LT(chiSquare(points, 10), 15.0);
}

TEST(PhotonSequence, OnePhotonsPointIsUniformOverPasses) {
    // Photon 12345's point in 196 000 passes, on 14 x 14 cells: uniform (the chi-square
    // below its 0.1 % critical value for 195 degrees of freedom), so each pass is unbiased.
    EXPECT_LT(chiSquare(draw(SetQuery{1, 0, 0, 0, 0}, 12345, 196000, false), 14), 262.0);
    EXPECT_LT(chiSquare(draw(SetQuery{9, 0, 1, 0, 2}, 4096, 196000, false), 14), 262.0);
}

TEST(PhotonSequence, APhotonsSetsAreUncorrelated) {
    // One photon's point on the light, its first bounce's numbers (the same set's next
    // pair), its second bounce's (another set) and an aimed photon's point, over
    // 100 000 passes: correlation coefficients near 0 (|r| < 4 / sqrt(n)).
    const uint32_t n = 100000;
    const auto position = draw(SetQuery{1, 0, 0, 0, 0}, 77, n, false);
    const auto first = draw(SetQuery{1, 0, 0, 0, 1}, 77, n, false);
    const auto second = draw(SetQuery{1, 0, 0, 1, 0}, 77, n, false);
    const auto caustic = draw(SetQuery{1, 0, 1, 0, 0}, 77, n, false);
    auto correlation = [&](const std::vector<glm::vec2>& a, const std::vector<glm::vec2>& b, int ca, int cb) {
        double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
        for (uint32_t i = 0; i < n; ++i) {
            const double x = a[i][ca], y = b[i][cb];
            sa += x, sb += y, saa += x * x, sbb += y * y, sab += x * y;
        }
        const double cov = sab / n - (sa / n) * (sb / n);
        return cov / std::sqrt((saa / n - (sa / n) * (sa / n)) * (sbb / n - (sb / n) * (sb / n)));
    };
    const double limit = 4.0 / std::sqrt(double(n));
    for (int ca = 0; ca < 2; ++ca)
        for (int cb = 0; cb < 2; ++cb) {
            EXPECT_LT(std::abs(correlation(position, first, ca, cb)), limit) << ca << " " << cb;
            EXPECT_LT(std::abs(correlation(position, second, ca, cb)), limit) << ca << " " << cb;
            EXPECT_LT(std::abs(correlation(position, caustic, ca, cb)), limit) << ca << " " << cb;
        }
    EXPECT_LT(std::abs(correlation(position, position, 0, 1)), limit);
}

TEST(PixelSequence, APixelsSamplesOverItsFirstPassesAreANet) {
    // A pixel's jitter over its first 2^10 passes, and its first vertex's light point,
    // for two pixels: one point in each elementary rectangle.
    for (uint32_t pixel : {0u, 40017u})
        for (uint32_t set : {0u, 1u}) {
            const auto points = drawWalk(SetQuery{1, 0, pixel, set, 0}, 0, 1u << 10, Walk::kPixelOverPasses);
            EXPECT_EQ(netDefects(points, 10, 0), 0) << "pixel " << pixel << " set " << set;
        }
}

TEST(PixelSequence, NeighbouringPixelsDrawIndependentPoints) {
    // Pass 5's jitter of 40 000 consecutive pixels: uniform over the square, and each
    // pixel's uncorrelated with the next one's (no pattern across the image).
    const uint32_t n = 40000;
    const auto points = drawWalk(SetQuery{1, 5, 0, 0, 0}, 0, n, Walk::kPixelsOfAPass);
    EXPECT_LT(chiSquare(points, 14), 262.0);
    for (int c = 0; c < 2; ++c) {
        double s = 0, ss = 0, sn = 0;
        for (uint32_t i = 0; i + 1 < n; ++i) {
            s += points[i][c], ss += points[i][c] * points[i][c], sn += points[i][c] * points[i + 1][c];
        }
        const double m = s / (n - 1), var = ss / (n - 1) - m * m;
        EXPECT_LT(std::abs((sn / (n - 1) - m * m) / var), 4.0 / std::sqrt(double(n))) << "coordinate " << c;
    }
}

}  // namespace pf
