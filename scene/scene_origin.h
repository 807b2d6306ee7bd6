// Where the loader re-centres a scene before its coordinates become float32 (issue 20).
// CAD, BIM and GIS exports place buildings at survey coordinates, 1e5..1e7 units from
// the origin, where a float step is 0.008..1 unit; the renderer would lose light and
// colour there (its ray offsets are 256 float steps). So the loader flattens the node
// hierarchy in double, picks an origin near the camera, and converts to float only
// relative to it; Scene::origin keeps the offset for what users read back.
//
// The origin: the viewpoint (the camera that renders, or a camera transform), clamped
// into the scene's bounds, snapped to a grid of about twice the typical triangle edge.
//  - Near the camera, because the error a pixel shows is the float step of what it
//    sees relative to its distance: centred at the viewer, every surface keeps ~2^-24
//    of its distance, which is as fine as its projection needs. The bounds' centre
//    would leave a room at one end of a large site as imprecise as the site is large.
//  - Clamped into the bounds: a camera far outside the scene (a long lens) gains
//    nothing by moving the origin past the nearest geometry, and loses the scene's own
//    precision; the eye position only needs precision relative to its distance.
//  - Snapped: a scene near the file's origin keeps its own coordinates exactly, and a
//    scene translated by a multiple of the grid gives exactly the same floats.
// Without a camera the origin is the bounds' centre, where the framing camera looks.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>

#include <glm/glm.hpp>

#include "scene/scene.h"

namespace pf {

// Which camera will render: its index (-1 the first) or a camera-to-world transform in
// the file's coordinates (column-major, RenderSettings::cameraTransform) that replaces it.
struct Viewpoint {
    int camera = -1;
    std::optional<std::array<double, 16>> worldFromCamera;
};

// The file-space geometry the origin is chosen from: bounds, and a histogram of the
// triangles' longest edges by binary exponent (the typical edge, without storing one
// length per triangle).
class GeometryMeasure {
public:
    void addTriangle(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c);
    const FileBounds& bounds() const { return m_bounds; }
    // The median triangle's longest edge, rounded down to a power of two; 0 without
    // triangles.
    double typicalEdge() const;

private:
    static constexpr int kMinExponent = -160, kExponents = 320;
    FileBounds m_bounds;
    std::array<size_t, kExponents> m_edgeExponents{};
    size_t m_triangles = 0;
};

// The origin for a scene measured as `geometry`, seen from `viewpoint` (file
// coordinates; nullopt: no camera). Finite; 0 for a scene without triangles.
glm::dvec3 chooseSceneOrigin(const GeometryMeasure& geometry, const std::optional<glm::dvec3>& viewpoint);

// The warning for a scene whose extent float32 cannot resolve even re-centred: when
// the float step at its farthest point from the origin is over 1/1024 of the typical
// triangle edge (ray offsets there, 256 steps, are then a quarter of a triangle). Empty
// when the scene is fine.
std::string farGeometryWarning(const Bounds& worldBounds, double typicalEdge);

}  // namespace pf
