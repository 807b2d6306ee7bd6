// glTF materials to the photon mapper's model (scene.h, Material; docs/materials.md):
//   metallicFactor            continuous weight of the GGX conductor (Schlick Fresnel
//                              to baseColor); below Material::kSmoothRoughness a
//                              perfect mirror of reflectance baseColor
//   KHR_materials_transmission smooth dielectric with KHR_materials_ior (default 1.5);
//                              solid (refracts) when KHR_materials_volume has
//                              thicknessFactor > 0, else glTF's thin wall
//   otherwise                  GGX specular layer (F0 from KHR_materials_ior and
//                              KHR_materials_specular) over Lambertian albedo baseColor
//                              (x its texture); specularFactor 0 is plain Lambertian
//   emission                   emissiveFactor x KHR_materials_emissive_strength
// Everything else is reported as a warning naming the material: alpha, smooth lobes
// rendered as mirrors, rough transmission, textures other than baseColor, KHR_texture_transform,
// volume attenuation.
// A default grey Lambertian material is appended last, for primitives without one
// (glTF's own default is a rough white metal).
#pragma once

#include "scene/gltf_context.h"

namespace pf::gltf {

constexpr float kDefaultGrey = 0.8f;

// Fills ctx.scene.materials, ctx.uvSets, ctx.defaultMaterial and textures.
void convertMaterials(Context& ctx);

}  // namespace pf::gltf
