// glTF materials to the photon mapper's model (scene.h, Material):
//   metallic >= 0.5           perfect mirror / metal, reflectance baseColor
//   KHR_materials_transmission smooth dielectric with KHR_materials_ior (default 1.5);
//                              solid (refracts) when KHR_materials_volume has
//                              thicknessFactor > 0, else glTF's thin wall
//   otherwise                  Lambertian, albedo baseColor (x its texture)
//   emission                   emissiveFactor x KHR_materials_emissive_strength
// Everything else is reported as a warning naming the material: alpha, rough metal
// (rendered as a mirror), smooth non-metals (their specular coat is not modelled),
// textures other than baseColor, KHR_texture_transform, volume attenuation.
// A default grey Lambertian material is appended last, for primitives without one
// (glTF's own default is a rough white metal, which we could only show as a mirror).
#pragma once

#include "scene/gltf_context.h"

namespace pf::gltf {

constexpr float kMirrorRoughnessLimit = 0.2f;  // rougher metals are warned about
constexpr float kDefaultGrey = 0.8f;

// Fills ctx.scene.materials, ctx.baseColorTexCoord, ctx.defaultMaterial and textures.
void convertMaterials(Context& ctx);

}  // namespace pf::gltf
