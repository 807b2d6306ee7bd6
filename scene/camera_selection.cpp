#include "scene/camera_selection.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"

namespace pf {

Camera defaultCamera(const Bounds& bounds, float imageAspect) {
    const bool usable = !bounds.empty() && std::isfinite(glm::length(bounds.extent()));
    const glm::vec3 center = usable ? bounds.center() : glm::vec3(0.0f);
    float radius = usable ? 0.5f * glm::length(bounds.extent()) : 1.0f;
    if (!(radius > 0.0f)) radius = 1.0f;
    const float aspect =
        std::isfinite(imageAspect) && imageAspect > 0.0f ? imageAspect : 1.0f;

    // The sphere fits when the distance makes its angular radius the smaller half-fov.
    const float halfY = 0.5f * kDefaultYfov;
    const float halfX = std::atan(std::tan(halfY) * aspect);
    const float distance = radius / std::sin(std::min(halfX, halfY));

    Camera camera;
    camera.name = "default (framing the scene from +z)";
    camera.yfov = kDefaultYfov;
    camera.aspectRatio = 0.0f;
    camera.isDefault = true;
    camera.worldFromCamera = glm::mat4(1.0f);  // looks down -z, +y up
    camera.worldFromCamera[3] = glm::vec4(center + glm::vec3(0.0f, 0.0f, distance), 1.0f);
    return camera;
}

Camera selectCamera(const Scene& scene, int index, float imageAspect) {
    if (index == -1) {
        return scene.cameras.empty() ? defaultCamera(scene.bounds, imageAspect)
                                     : scene.cameras[0];
    }
    if (index < 0 || size_t(index) >= scene.cameras.size()) {
        throw SceneError("selectCamera(): camera index " + std::to_string(index) +
                         " is out of range: the scene has " +
                         std::to_string(scene.cameras.size()) + " camera" +
                         (scene.cameras.size() == 1 ? "" : "s") +
                         " (-1 picks the first, or a default)");
    }
    return scene.cameras[size_t(index)];
}

Camera selectCamera(const Scene& scene, int index, float imageAspect,
                    const std::optional<std::array<double, 16>>& worldFromCamera) {
    Camera camera = selectCamera(scene, index, imageAspect);
    if (!worldFromCamera) return camera;
    // The transform is in the file's coordinates: its translation is moved into the
    // render frame in double, before float32 would round it at survey coordinates.
    glm::dmat4 file;
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) file[c][r] = (*worldFromCamera)[size_t(4 * c + r)];
    file[3] -= glm::dvec4(scene.origin, 0.0);
    glm::mat4 m(file);
    // The rays use the rotation alone: a uniform scale is divided out here.
    for (int c = 0; c < 3; ++c) m[c] = glm::vec4(glm::normalize(glm::vec3(m[c])), 0.0f);
    camera.worldFromCamera = m;
    camera.name += " (pose from cameraTransform)";
    return camera;
}

}  // namespace pf
