#include "scene/scene.h"

#include <algorithm>

#include "scene/material_lobes.h"

namespace pf {
namespace {

// Which materials some kept triangle uses: only those decide what the renderer builds.
std::vector<bool> usedMaterials(const Scene& scene) {
    std::vector<bool> used(scene.materials.size(), false);
    for (uint32_t m : scene.materialIndex) {
        if (m < used.size()) used[m] = true;
    }
    return used;
}

template <typename Predicate>
bool anyUsed(const Scene& scene, Predicate predicate) {
    const std::vector<bool> used = usedMaterials(scene);
    for (size_t i = 0; i < used.size(); ++i) {
        if (used[i] && predicate(scene.materials[i])) return true;
    }
    return false;
}

}  // namespace

size_t Scene::emissiveTriangleCount() const {
    size_t count = 0;
    for (uint32_t m : materialIndex) {
        if (m < materials.size() && materials[m].isEmissive()) ++count;
    }
    return count;
}

// By the lobes the renderer compiles (material_lobes.h): glass is the lobe taken when
// the metal lobe is not (a full metal hides its transmission).
bool Scene::hasGlass() const {
    return anyUsed(*this, [](const Material& m) { return lobesOf(m).glass; });
}

bool LightPortal::passes(uint32_t light) const {
    return !lights || std::find(lights->begin(), lights->end(), light) != lights->end();
}

// A perfect reflection somewhere: a smooth metal or smooth specular layer (a rough
// metal is glossy, not a mirror).
bool Scene::hasMirror() const {
    return anyUsed(*this, [](const Material& m) { return lobesOf(m).mirror; });
}

}  // namespace pf
