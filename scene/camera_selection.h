// Which camera renders: the one asked for by index, else the file's first perspective
// camera, else a framing default. The default looks at the centre of the scene's
// bounds along -z from a point on +z (glTF's front view), far enough back that the
// bounding sphere fits the field of view in both directions.
#pragma once

#include <array>
#include <optional>

#include "scene/scene.h"

namespace pf {

constexpr float kDefaultYfov = 0.8f;  // radians, about 46 degrees

// index -1: the first camera, or the default when the file has none. Any other index
// must be < scene.cameras.size(), else SceneError naming the count. imageAspect is
// width / height (used to fit the default camera; non-positive means 1).
Camera selectCamera(const Scene& scene, int index, float imageAspect);

// The same camera with its pose replaced by worldFromCamera (column-major, a glTF node
// matrix in the file's coordinates, converted by Scene::origin; rigid with an optional
// uniform scale, as RenderSettings validates), keeping
// its projection: yfov and aspect ratio, the framing camera's for a scene without
// cameras. nullopt keeps the camera's own pose.
Camera selectCamera(const Scene& scene, int index, float imageAspect,
                    const std::optional<std::array<double, 16>>& worldFromCamera);

// The framing camera alone (isDefault set).
Camera defaultCamera(const Bounds& bounds, float imageAspect);

}  // namespace pf
