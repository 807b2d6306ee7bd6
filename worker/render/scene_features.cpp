#include "render/scene_features.h"

#include "scene/material_lobes.h"

namespace pf {

bool readsSecondUvSet(const Scene& scene, const Material& m) {
    for (int t : {m.baseColorTexture, m.metallicRoughnessTexture, m.normalTexture, m.emissiveTexture,
                  m.transmissionTexture, m.specularTexture, m.specularColorTexture})
        if (t >= 0 && scene.textures[size_t(t)].secondUvSet) return true;
    return false;
}

SceneFeatures featuresOf(const Scene& scene, const LightTable& lights) {
    SceneFeatures f;
    std::vector<bool> used(scene.materials.size(), false);
    for (uint32_t m : scene.materialIndex) used[m] = true;
    for (size_t i = 0; i < scene.materials.size(); ++i) {
        if (!used[i]) continue;
        const Material& m = scene.materials[i];
        const MaterialLobes lobes = lobesOf(m);
        f.mirror |= lobes.mirror;
        f.glass |= lobes.glass;
        f.microfacet |= lobes.microfacet;
        f.volume |= lobes.volume;
        f.textures |= m.baseColorTexture >= 0 || m.metallicRoughnessTexture >= 0 || m.normalTexture >= 0 ||
                      m.emissiveTexture >= 0 || m.transmissionTexture >= 0 || m.specularTexture >= 0 ||
                      m.specularColorTexture >= 0;
        f.emissiveTexture |= m.emissiveTexture >= 0;
        f.secondUvSet |= readsSecondUvSet(scene, m);
        f.normalMap |= m.normalTexture >= 0;
        f.alphaMask |= m.alphaTested();
    }
    f.lights = !lights.lights.empty();
    double punctualShare = 0;  // params.x: the light's share of the emitted power
    for (const gpu::GpuLight& l : lights.lights)
        if (l.meta.x != LIGHT_TRIANGLE && l.meta.x != LIGHT_ENVIRONMENT) punctualShare += l.params.x;
    f.pointLit = punctualShare >= 0.5;
    f.guidedLights = lights.guidedLights > 0;
    f.directionalLights = lights.directionalLights > 0;
    return f;
}

gl::Defines SceneFeatures::defines() const {
    return {{"HAS_MIRROR", mirror ? "1" : "0"},
            {"HAS_GLASS", glass ? "1" : "0"},
            {"HAS_TEXTURES", textures ? "1" : "0"},
            {"HAS_LIGHTS", lights ? "1" : "0"},
            {"HAS_MICROFACET", microfacet ? "1" : "0"},
            {"HAS_VOLUME", volume ? "1" : "0"},
            {"HAS_NORMAL_MAP", normalMap ? "1" : "0"},
            {"HAS_ALPHA_MASK", alphaMask ? "1" : "0"},
            {"HAS_EMISSIVE_TEXTURE", emissiveTexture ? "1" : "0"},
            {"HAS_SECOND_UV_SET", secondUvSet ? "1" : "0"}};
}

}  // namespace pf
