#include "scene/scene_origin.h"

#include <algorithm>
#include <cmath>

#include "common/format.h"

namespace pf {
namespace {

// The snap grid in typical triangle edges: a scene whose camera is within 32 edges of
// the file's origin keeps its coordinates; elsewhere the points near the camera stay
// within ~32 edges of the origin, 2^-18 of an edge in float32, far below any offset.
constexpr double kSnapEdges = 64.0;
// Float steps a typical triangle edge must hold at the scene's farthest point.
constexpr double kMinStepsPerEdge = 1024.0;

bool finite(const glm::dvec3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

std::string number(double v) { return formatNumber(v, 3); }

}  // namespace

void GeometryMeasure::addTriangle(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
    if (!finite(a) || !finite(b) || !finite(c)) return;
    m_bounds.extend(a);
    m_bounds.extend(b);
    m_bounds.extend(c);
    const double longest = std::max({glm::length(b - a), glm::length(c - b), glm::length(a - c)});
    if (!(longest > 0.0) || !std::isfinite(longest)) return;
    int exponent = 0;
    std::frexp(longest, &exponent);  // longest in [2^(exponent-1), 2^exponent)
    ++m_edgeExponents[size_t(std::clamp(exponent - kMinExponent, 0, kExponents - 1))];
    ++m_triangles;
}

double GeometryMeasure::typicalEdge() const {
    size_t seen = 0;
    for (int i = 0; i < kExponents; ++i) {
        seen += m_edgeExponents[size_t(i)];
        if (m_triangles > 0 && 2 * seen > m_triangles) return std::ldexp(1.0, i + kMinExponent - 1);
    }
    return 0.0;
}

glm::dvec3 chooseSceneOrigin(const GeometryMeasure& geometry, const std::optional<glm::dvec3>& viewpoint) {
    const FileBounds& b = geometry.bounds();
    const double edge = geometry.typicalEdge();
    if (b.empty() || !(edge > 0.0)) return glm::dvec3(0.0);
    const glm::dvec3 centre = viewpoint && finite(*viewpoint) ? glm::clamp(*viewpoint, b.min, b.max)
                                                              : 0.5 * (b.min + b.max);
    // Round half up (not away from zero): translating the scene by whole grid steps
    // moves the origin by exactly as many. A power-of-two grid keeps the division and
    // the subtraction of the origin from a vertex exact in double.
    const double grid = kSnapEdges * edge;
    const glm::dvec3 origin = glm::floor(centre / grid + 0.5) * grid;
    return finite(origin) ? origin : glm::dvec3(0.0);
}

std::string farGeometryWarning(const Bounds& worldBounds, double typicalEdge) {
    if (worldBounds.empty() || !(typicalEdge > 0.0)) return {};
    const glm::vec3 reach = glm::max(glm::abs(worldBounds.min), glm::abs(worldBounds.max));
    const float farthest = std::max({reach.x, reach.y, reach.z});
    if (!std::isfinite(farthest)) return {};
    const double step = double(std::nextafter(farthest, INFINITY)) - double(farthest);
    if (step * kMinStepsPerEdge <= typicalEdge) return {};
    return "the scene reaches " + number(double(farthest)) +
           " units from its render origin (near the camera): float32 resolves " + number(step) +
           " units there, more than 1/" + std::to_string(int(kMinStepsPerEdge)) + " of a typical triangle edge (" +
           number(typicalEdge) + "); geometry that far from the camera may crack and leak light "
           "(ray offsets there are 256 steps); the part near the camera keeps full precision";
}

}  // namespace pf
