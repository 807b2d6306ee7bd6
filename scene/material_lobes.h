// Which lobes a material's shading can take, by the renderer's rules (lib/specular.glsl,
// docs/materials.md): the one per-material rule that the shader variant
// (render/scene_features.h: featuresOf ORs it over the used materials) and
// `photonfarm info`'s material kinds (scene_summary.h) are both made from, so a
// material is never called one thing and compiled as another.
#pragma once

#include <glm/glm.hpp>

#include "scene/scene.h"

namespace pf {

struct MaterialLobes {
    // A perfect reflection: a metal lobe or a dielectric specular layer (KHR_materials_
    // specular) whose roughness is below Material::kSmoothRoughness somewhere (a
    // metallic-roughness texture may make a rough factor smooth: maybeSmooth). A smooth
    // plastic has one: its layer reflects as a mirror with its Schlick reflectance.
    bool mirror = false;
    // Transmission (refraction, or a thin wall's straight transmission) that a full
    // metal does not hide.
    bool glass = false;
    // A GGX lobe: a rough metal, a dielectric specular layer (rough, or smooth where a
    // texel is rough), or rough glass (Material::hasMicrofacet).
    bool microfacet = false;
    // Beer-Lambert attenuation inside a solid glass (KHR_materials_volume).
    bool volume = false;
};

inline MaterialLobes lobesOf(const Material& m) {
    MaterialLobes l;
    const bool dielectricLayer = m.metallic < 1 && m.transmission < 1 && m.specular > 0;
    l.mirror = (m.metallic > 0 || dielectricLayer) && m.maybeSmooth();
    l.glass = m.metallic < 1 && m.transmission > 0;
    l.microfacet = m.hasMicrofacet();
    l.volume = l.glass && !m.thinWalled && glm::any(glm::greaterThan(m.attenuation, glm::vec3(0.0f)));
    return l;
}

// The kind `photonfarm info` lists a material under, from its lobes, the first that
// applies: "glass" (a glass lobe), "mirror" (a perfect reflection, whether metal or a
// smooth specular layer over a diffuse base), "glossy" (GGX alone), "diffuse".
inline const char* kindOf(const MaterialLobes& l) {
    return l.glass ? "glass" : l.mirror ? "mirror" : l.microfacet ? "glossy" : "diffuse";
}

}  // namespace pf
