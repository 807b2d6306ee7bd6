// PHOTONFARM_lights_environment (docs/environment_light.md, its schema beside it): light
// from infinity, a constant colour or an equirectangular HDR image, as the root
// extension {"color": [r, g, b], "strength": s, "rotation": radians, "uri": "sky.hdr"}
// (every member optional). The image's URI is checked by the file-access policy like
// any buffer's and resolved against the glTF's folder; its file is read later, outside
// the scene library (image/environment_image.h), so the server never decodes it.
// Malformed input (a wrong type, a negative or non-finite number, an unknown member, a
// data: URI, a URI the policy refuses or that a scene held in memory cannot reach) is a
// SceneError naming the member.
#pragma once

#include "scene/file_access_policy.h"
#include "scene/gltf_context.h"

namespace pf::gltf {

inline constexpr const char* kEnvironmentExtension = "PHOTONFARM_lights_environment";

// Scene::environment from the root extension (left empty without it).
void readEnvironment(Context& ctx, const FileAccessPolicy& policy);

}  // namespace pf::gltf
