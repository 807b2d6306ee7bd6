// A committed scene loaded as if its file placed it at survey coordinates: the scene's
// root nodes go under one new root node with the given translation (cameras, lights
// and animated nodes included, as a CAD or GIS export does; issue 20). The committed
// scenes/cornell_box_at_*.gltf are the same for the Cornell box; this reaches any scene
// and any offset.
#pragma once

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "scene/gltf_loader.h"
#include "support/test_paths.h"

namespace pf::test {

inline std::string translatedGltf(const std::string& name, const glm::dvec3& offset) {
    std::ifstream in(scenePath(name));
    nlohmann::json doc = nlohmann::json::parse(in);
    const int scene = doc.value("scene", 0);
    nlohmann::json& roots = doc["scenes"][size_t(scene)]["nodes"];
    doc["nodes"].push_back({{"name", "survey_offset"},
                            {"translation", {offset.x, offset.y, offset.z}},
                            {"children", roots}});
    roots = nlohmann::json::array({doc["nodes"].size() - 1});
    return doc.dump();
}

inline Scene loadTranslated(const std::string& name, const glm::dvec3& offset, const LoadOptions& options = {}) {
    const std::string text = translatedGltf(name, offset);
    return loadSceneFromMemory({reinterpret_cast<const uint8_t*>(text.data()), text.size()},
                               scenePath(name).parent_path(), options);
}

}  // namespace pf::test
