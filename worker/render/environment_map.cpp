#include "render/environment_map.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/constants.hpp>

#include "common/check.h"

namespace pf {
namespace {

constexpr double kPi = glm::pi<double>();


// Appends the normalised inclusive cdf of `weights` (n + 1 values); uniform when they sum to 0.
void appendCdf(const std::vector<double>& weights, std::vector<float>& cdf) {
    double total = 0;
    for (double w : weights) total += w;
    const size_t n = weights.size();
    cdf.push_back(0.0f);
    double sum = 0;
    for (size_t i = 0; i < n; ++i) {
        sum += weights[i];
        cdf.push_back(i + 1 == n ? 1.0f : float(total > 0 ? sum / total : double(i + 1) / double(n)));
    }
}

// The cell of cdf[offset .. offset + n] that u falls in, and where in it.
uint32_t findCell(const std::vector<float>& cdf, size_t offset, uint32_t n, float u, float* within) {
    uint32_t lo = 0, hi = n - 1;
    while (lo < hi) {
        const uint32_t mid = (lo + hi) / 2;
        if (u < cdf[offset + mid + 1]) hi = mid;
        else lo = mid + 1;
    }
    const float a = cdf[offset + lo], b = cdf[offset + lo + 1];
    *within = std::clamp(b > a ? (u - a) / (b - a) : 0.5f, 0.0f, 0.99999994f);
    return lo;
}

glm::uvec2 texelOf(const EnvironmentMap& map, const glm::vec2& uv) {
    return {std::clamp(int(uv.x * float(map.width)), 0, int(map.width) - 1),
            std::clamp(int(uv.y * float(map.height)), 0, int(map.height) - 1)};
}

double cellPdfUv(const EnvironmentMap& map, glm::uvec2 t) {
    const size_t row = map.height + 1 + size_t(t.y) * (map.width + 1);
    return double(map.cdf[t.y + 1] - map.cdf[t.y]) * map.height * double(map.cdf[row + t.x + 1] - map.cdf[row + t.x]) *
           map.width;
}

}  // namespace

EnvironmentMap buildEnvironmentMap(const EnvironmentLight& environment) {
    EnvironmentMap map;
    map.rotation = environment.rotation;
    if (!environment.hasImage()) {
        map.luminanceIntegral = 4.0 * kPi;
        return map;
    }
    const uint32_t w = environment.width, h = environment.height;
    PF_CHECK(w > 0 && h > 0);
    PF_CHECK_EQ(environment.rgb.size(), 3 * size_t(w) * h);
    map.width = w;
    map.height = h;
    map.texels.resize(size_t(w) * h);
    std::vector<double> rows(h), row(w);
    std::vector<float> conditional;
    conditional.reserve(size_t(h) * (w + 1));
    for (uint32_t j = 0; j < h; ++j) {
        const double sinTheta = std::sin(kPi * (j + 0.5) / h);
        // The row's exact solid angle, for the integral: 2 pi (cos theta_0 - cos theta_1) / w a texel.
        const double texelSolidAngle = 2.0 * kPi * (std::cos(kPi * j / h) - std::cos(kPi * (j + 1) / h)) / w;
        double rowWeight = 0;
        for (uint32_t i = 0; i < w; ++i) {
            const float* c = &environment.rgb[3 * (size_t(j) * w + i)];
            for (int k = 0; k < 3; ++k) PF_CHECK(std::isfinite(c[k]) && c[k] >= 0.0f);
            map.texels[size_t(j) * w + i] = glm::vec4(c[0], c[1], c[2], 0.0f);
            const double lum = luminance(glm::vec3(c[0], c[1], c[2]));
            row[i] = lum * sinTheta;
            rowWeight += row[i];
            map.luminanceIntegral += lum * texelSolidAngle;
        }
        rows[j] = rowWeight;
        appendCdf(row, conditional);
    }
    map.cdf.reserve(h + 1 + conditional.size());
    appendCdf(rows, map.cdf);
    map.cdf.insert(map.cdf.end(), conditional.begin(), conditional.end());
    return map;
}

glm::vec2 environmentUv(float rotation, const glm::vec3& w) {
    // In double: near the poles acos in float loses the digits sin(theta) needs.
    const double c = std::cos(double(rotation)), s = std::sin(double(rotation));
    const glm::dvec3 d = glm::normalize(glm::dvec3(w));
    const glm::dvec3 q(c * d.x + s * d.z, d.y, -s * d.x + c * d.z);
    return {float(0.5 + std::atan2(q.z, q.x) * (0.5 / kPi)), float(std::acos(std::clamp(q.y, -1.0, 1.0)) / kPi)};
}

glm::vec3 environmentDirection(float rotation, const glm::vec2& uv) {
    const float phi = float(2.0 * kPi) * (uv.x - 0.5f), theta = float(kPi) * uv.y;
    const float st = std::sin(theta);
    const glm::vec3 q(st * std::cos(phi), std::cos(theta), st * std::sin(phi));
    const float c = std::cos(rotation), s = std::sin(rotation);
    return {c * q.x - s * q.z, q.y, s * q.x + c * q.z};
}

double environmentPdf(const EnvironmentMap& map, const glm::vec3& w) {
    if (map.width == 0) return 0.25 / kPi;
    const glm::vec2 uv = environmentUv(map.rotation, w);
    const double sinTheta = std::sin(kPi * uv.y);
    if (!(sinTheta > 0)) return 0;
    return cellPdfUv(map, texelOf(map, uv)) / (2.0 * kPi * kPi * sinTheta);
}

glm::vec3 sampleEnvironment(const EnvironmentMap& map, const glm::vec2& u, double* pdf) {
    if (map.width == 0) {
        *pdf = 0.25 / kPi;
        const float z = 1.0f - 2.0f * u.x, r = std::sqrt(std::max(0.0f, 1.0f - z * z));
        const float phi = float(2.0 * kPi) * u.y;
        return {r * std::cos(phi), r * std::sin(phi), z};
    }
    float du, dv;
    const uint32_t j = findCell(map.cdf, 0, map.height, u.y, &dv);
    const size_t row = map.height + 1 + size_t(j) * (map.width + 1);
    const uint32_t i = findCell(map.cdf, row, map.width, u.x, &du);
    const glm::vec2 uv((float(i) + du) / float(map.width), (float(j) + dv) / float(map.height));
    const double sinTheta = std::sin(kPi * uv.y);
    *pdf = sinTheta > 0 ? cellPdfUv(map, {i, j}) / (2.0 * kPi * kPi * sinTheta) : 0.0;
    return environmentDirection(map.rotation, uv);
}

double luminance(const glm::vec3& c) { return 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z; }

}  // namespace pf
