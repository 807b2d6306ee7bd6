#include "render/octahedral.h"

#include <cmath>

#include <glm/gtc/packing.hpp>

namespace pf {

glm::vec3 octahedralDecode(uint32_t packed) {
    const glm::vec2 e = glm::unpackSnorm2x16(packed);
    glm::vec3 n(e, 1.0f - std::abs(e.x) - std::abs(e.y));
    const float t = std::max(-n.z, 0.0f);
    n.x += n.x >= 0 ? -t : t;
    n.y += n.y >= 0 ? -t : t;
    return glm::normalize(n);
}

uint32_t octahedralEncode(glm::vec3 n) {
    const float l1 = std::abs(n.x) + std::abs(n.y) + std::abs(n.z);
    if (!(l1 > 0) || !std::isfinite(l1)) return glm::packSnorm2x16(glm::vec2(0.0f));
    n /= l1;
    glm::vec2 p(n.x, n.y);
    if (n.z < 0) {
        p = glm::vec2((1.0f - std::abs(n.y)) * (n.x >= 0 ? 1.0f : -1.0f),
                      (1.0f - std::abs(n.x)) * (n.y >= 0 ? 1.0f : -1.0f));
    }
    const glm::vec3 unit = glm::normalize(n);
    // The four snorm16 lattice points around p; keep the nearest in angle.
    const glm::vec2 base = glm::floor(glm::clamp(p, -1.0f, 1.0f) * 32767.0f);
    uint32_t best = 0;
    float bestDot = -2.0f;
    for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) {
            const glm::vec2 q = glm::clamp((base + glm::vec2(dx, dy)) / 32767.0f, -1.0f, 1.0f);
            const uint32_t packed = glm::packSnorm2x16(q);
            const float d = glm::dot(octahedralDecode(packed), unit);
            if (d > bestDot) {
                bestDot = d;
                best = packed;
            }
        }
    return best;
}

}  // namespace pf
