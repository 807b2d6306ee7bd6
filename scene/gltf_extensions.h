// Warnings for what a file uses that the loader does not model: extensions it lists
// in extensionsUsed / extensionsRequired (one warning each, never silent), skins, and
// the repairs counted while flattening meshes. (Animations: gltf_animation.h.)
#pragma once

#include "scene/gltf_context.h"

namespace pf::gltf {

// True for the extensions the loader reads (KHR_materials_*, KHR_lights_punctual,
// PHOTONFARM_light_portals).
bool isSupportedExtension(const std::string& name);

void warnAboutExtensions(Context& ctx);
void warnAboutRepairs(Context& ctx);

}  // namespace pf::gltf
