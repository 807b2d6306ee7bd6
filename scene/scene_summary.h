// The human-readable summary `photonfarm info` prints (and the server can return on
// upload): what the loader made of a file, in the photon mapper's terms.
//   {"source", "contentHash", "triangles", "emissiveTriangles",
//    "bounds": {"min": [x,y,z], "max": [x,y,z]}, "renderOrigin": [x,y,z],
//    "materials": [{"name", "kind", "triangles", ...}],
//    "materialKinds": {"diffuse": [names], "mirror": [...], "glossy": [...],
//                      "glassSolid": [...], "glassThinWalled": [...], "emissive": [...]},
//    "lights": {"point": n, "spot": n, "directional": n, "list": [...],
//               "portals": [{"name", "corner", "edges", "area", "lights"}]},
//    "cameras": [...], "textures": [...], "warnings": [...]}
// Material kinds, from the lobes the renderer compiles for the material
// (scene/material_lobes.h, kindOf): "glass" (with "glass": "solid (refracts, ...)" or
// "thin-walled (...)"), "mirror" (a perfect reflection: a smooth metal, or a smooth
// specular layer over a diffuse base), "glossy" (GGX alone), else "diffuse"; emissive
// is listed besides the kind. Materials
// no triangle uses (the default grey, usually) are left out. Positions and bounds are
// in the file's coordinates; renderOrigin is where the renderer's float frame is
// centred (scene_origin.h).
#pragma once

#include <nlohmann/json.hpp>

#include "scene/scene.h"

namespace pf {

inline constexpr const char* kGlassSolidText =
    "solid (refracts, KHR_materials_volume thickness > 0)";
inline constexpr const char* kGlassThinText = "thin-walled (transmits without bending)";

nlohmann::json describeScene(const Scene& scene);

}  // namespace pf
