#include "render/frame_constants.h"

#include <cmath>

namespace pf {

gpu::GpuFrame makeFrame(const Camera& camera, const RenderSettings& settings, const PackedScene& scene,
                        uint32_t pass) {
    gpu::GpuFrame f{};
    f.worldFromCamera = camera.worldFromCamera;
    f.camera = glm::vec4(std::tan(0.5f * camera.yfov), float(settings.width) / float(settings.height),
                         float(scene.lights.totalPower), float(scene.lights.environment + 1));
    f.image = glm::uvec4(settings.width, settings.height, pass, settings.seed);
    f.counts = glm::uvec4(scene.triangles.size(), scene.lights.lights.size(), settings.maxDepth,
                          scene.nodes.size());
    const glm::vec3 lo = scene.bounds.empty() ? glm::vec3(-1) : scene.bounds.min;
    const glm::vec3 hi = scene.bounds.empty() ? glm::vec3(1) : scene.bounds.max;
    f.sceneBoundsMin = glm::vec4(lo, 0.0f);
    f.sceneBoundsMax = glm::vec4(hi, scene.sceneScale);
    return f;
}

}  // namespace pf
