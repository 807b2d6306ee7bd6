// What nodes carry besides meshes.
//   KHR_lights_punctual: point, spot and directional lights; color x intensity / 683
//   turns glTF's candela (point, spot) and lux (directional) into W/sr and W/m^2, as
//   Blender's importer does. Position and direction come from the node's world
//   transform; a light shines down its local -z. range is ignored (the renderer uses
//   inverse-square falloff) with a warning.
//   Cameras: perspective cameras in node traversal order, worldFromCamera being the
//   node's world transform with scale and shear removed; orthographic ones are skipped
//   with a warning.
#pragma once

#include <glm/glm.hpp>

#include "scene/gltf_context.h"

namespace pf::gltf {

constexpr float kLumensPerWatt = 683.0f;

void appendNodeLight(Context& ctx, int node, const glm::dmat4& worldFromNode);
void appendNodeCamera(Context& ctx, int node, const glm::dmat4& worldFromNode);

// The rotation+translation part of a transform (columns orthonormalised, right-handed,
// -z kept as the view direction); false when the transform is degenerate.
bool rigidPart(const glm::dmat4& m, glm::mat4* out);

}  // namespace pf::gltf
