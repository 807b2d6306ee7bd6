// Compiled with -ffp-contract=off (worker/bvh/CMakeLists.txt) to match the GLSL's
// `precise` p + k * n.
#include "bvh/ray_offset.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace pf {
namespace {

float offsetCoordinate(float p, float n, float scale) {
    const int32_t ulps = static_cast<int32_t>(kRayOffsetIntScale * n);
    int32_t bits;
    std::memcpy(&bits, &p, sizeof bits);
    // Moving the bits of a negative float up moves it away from 0, so flip the sign.
    // Unsigned arithmetic: the wrap-around GLSL's int addition has, without UB.
    bits = static_cast<int32_t>(static_cast<uint32_t>(bits) +
                                static_cast<uint32_t>(p < 0.0f ? -ulps : ulps));
    float byUlps;
    std::memcpy(&byUlps, &bits, sizeof byUlps);
    const float byDistance = p + (kRayOffsetFloatScale * scale) * n;
    return std::fabs(p) < kRayOffsetOrigin * scale ? byDistance : byUlps;
}

}  // namespace

float rayOffsetScale(glm::vec3 v0, glm::vec3 v1, glm::vec3 v2) {
    const glm::vec3 m = glm::max(glm::max(glm::abs(v0), glm::abs(v1)), glm::abs(v2));
    return std::max(m.x, std::max(m.y, m.z));
}

glm::vec3 offsetRayOrigin(glm::vec3 p, glm::vec3 n, float offsetScale) {
    const float scale = offsetScale > 0.0f ? offsetScale : 1.0f;
    return {offsetCoordinate(p.x, n.x, scale), offsetCoordinate(p.y, n.y, scale),
            offsetCoordinate(p.z, n.z, scale)};
}

}  // namespace pf
