// What a scene uses, so that shader variants are compiled with only these features and
// the render plan (render_plan.h) chooses its passes: one rule, featuresOf, which
// packing (scene_packing.h), `photonfarm info` and the renderer's plan all read. A
// material's part is its lobes (scene/material_lobes.h, which info's material kinds
// are made from too); the lights' part is the light table's (light_table.h), whose
// entries already say which lights emit and how much.
#pragma once

#include "gl/shader_library.h"
#include "render/light_table.h"
#include "scene/scene.h"

namespace pf {

struct SceneFeatures {
    bool mirror = false;  // a used material's mirror lobe (MaterialLobes::mirror)
    bool glass = false;   // a used material's glass lobe (MaterialLobes::glass)
    // A used material reads a texture (base colour, metallic-roughness, normal, emissive,
    // transmission, specular or specular colour).
    bool textures = false;
    bool lights = false;  // the light table has an entry: something emits
    // A GGX lobe or a dielectric specular layer (MaterialLobes::microfacet): the BRDF of
    // lib/gltf_brdf.glsl, glossy photon estimates and MIS direct light are compiled.
    bool microfacet = false;
    // A solid glass with KHR_materials_volume attenuation (Beer-Lambert inside it).
    bool volume = false;
    // A material with a normalTexture: shading normals perturbed in the tangent frame.
    bool normalMap = false;
    // A material with alphaMode MASK or BLEND: every ray's traversal tests alpha.
    bool alphaMask = false;
    // An emitter with an emissiveTexture: light samples and photons read the texel.
    bool emissiveTexture = false;
    // A material whose textures read two uv sets: corners carry the second (GpuVertex).
    bool secondUvSet = false;
    // Punctual lights (point, spot, directional) emit at least half the power: caustics
    // as sharp as the optics make them, where an area light's extent blurs them.
    bool pointLit = false;
    // Punctual or directional lights: their photons can be emitted by an emission guide
    // (photons/emission_guide.h).
    bool guidedLights = false;
    bool directionalLights = false;  // of those, directional ones (guided by default)
    gl::Defines defines() const;
};

// A material reads the second uv set when one of its textures does.
bool readsSecondUvSet(const Scene& scene, const Material& m);

// The features of the materials some triangle uses and of `lights`, the scene's light
// table (buildLightTable).
SceneFeatures featuresOf(const Scene& scene, const LightTable& lights);

}  // namespace pf
