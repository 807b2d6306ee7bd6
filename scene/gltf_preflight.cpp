#include "scene/gltf_preflight.h"

#include <nlohmann/json.hpp>
#include <string>

#include "common/error.h"
#include "scene/file_access_policy.h"

namespace pf {
namespace {

using nlohmann::json;

nlohmann::json parseWithDepthLimit(std::span<const uint8_t> text) {
    json::parser_callback_t limitDepth = [](int depth, json::parse_event_t, json&) {
        if (depth > kMaxJsonDepth) {
            throw SceneError("GltfLoader::preflightGltfJson(): JSON nested deeper than " +
                             std::to_string(kMaxJsonDepth) + " levels");
        }
        return true;
    };
    try {
        return json::parse(text.begin(), text.end(), limitDepth);
    } catch (const json::exception& e) {
        throw SceneError(
            std::string("GltfLoader::preflightGltfJson(): malformed JSON: ") + e.what());
    }
}

const json* arrayMember(const json& root, const char* name) {
    auto it = root.find(name);
    return it != root.end() && it->is_array() ? &*it : nullptr;
}

// tinygltf reads integer properties as int64 and truncates them to int; mirror that,
// so that we check the very index it will use.
bool tinygltfInt(const json& object, const char* name, int* value) {
    auto it = object.find(name);
    if (it == object.end() || !it->is_number_integer()) return false;
    *value = static_cast<int>(it->get<int64_t>());
    return true;
}

bool tinygltfUnsigned(const json& object, const char* name, uint64_t* value) {
    auto it = object.find(name);
    if (it == object.end() || !it->is_number_unsigned()) return false;
    *value = it->get<uint64_t>();
    return true;
}

void checkUris(const json& root, const FileAccessPolicy& policy) {
    for (const char* section : {"buffers", "images"}) {
        const json* array = arrayMember(root, section);
        if (!array) continue;
        for (const json& entry : *array) {
            if (!entry.is_object()) continue;
            auto uri = entry.find("uri");
            if (uri != entry.end() && uri->is_string())
                policy.resolveUri(uri->get<std::string>());
        }
    }
}

void checkImageBufferView(const json& root, size_t imageIndex, int viewIndex) {
    const json* views = arrayMember(root, "bufferViews");
    const json* buffers = arrayMember(root, "buffers");
    // Indices out of range, or entries of the wrong type, tinygltf refuses itself.
    if (!views || viewIndex < 0 || size_t(viewIndex) >= views->size()) return;
    const json& view = (*views)[size_t(viewIndex)];
    int bufferIndex = -1;
    uint64_t viewLength = 0, bufferLength = 0;
    if (!view.is_object() || !tinygltfInt(view, "buffer", &bufferIndex) ||
        !tinygltfUnsigned(view, "byteLength", &viewLength) || !buffers ||
        bufferIndex < 0 || size_t(bufferIndex) >= buffers->size() ||
        !(*buffers)[size_t(bufferIndex)].is_object() ||
        !tinygltfUnsigned((*buffers)[size_t(bufferIndex)], "byteLength", &bufferLength)) {
        return;
    }
    uint64_t viewOffset = 0;
    tinygltfUnsigned(view, "byteOffset", &viewOffset);
    if (viewOffset > bufferLength || viewLength > bufferLength - viewOffset) {
        throw SceneError("GltfLoader::preflightGltfJson(): image " +
                         std::to_string(imageIndex) + ": bufferView " +
                         std::to_string(viewIndex) + " (bytes " +
                         std::to_string(viewOffset) + " + " + std::to_string(viewLength) +
                         ") exceeds buffer " + std::to_string(bufferIndex) + " of " +
                         std::to_string(bufferLength) + " bytes");
    }
}

// PHOTONFARM_light_portals (scene/gltf_portals.h): tinygltf drops an empty array, so a
// portal's "lights": [] would read as no list at all (every directional light); refuse
// it here, where the JSON still says what was written.
void checkPortalLightLists(const json& root) {
    const auto extensions = root.find("extensions");
    if (extensions == root.end() || !extensions->is_object()) return;
    const auto portals = extensions->find("PHOTONFARM_light_portals");
    if (portals == extensions->end() || !portals->is_object()) return;
    const json* list = arrayMember(*portals, "portals");
    if (!list) return;
    for (size_t i = 0; i < list->size(); ++i) {
        const json& portal = (*list)[i];
        if (!portal.is_object()) continue;
        const auto lights = portal.find("lights");
        if (lights != portal.end() && lights->is_array() && lights->empty()) {
            throw SceneError("GltfLoader::preflightGltfJson(): PHOTONFARM_light_portals: portals[" +
                             std::to_string(i) +
                             "].lights is empty: a portal passes at least one light (leave 'lights' out "
                             "for every directional light)");
        }
    }
}

}  // namespace

void preflightGltfJson(std::span<const uint8_t> text, const FileAccessPolicy& policy) {
    const json root = parseWithDepthLimit(text);
    if (!root.is_object()) return;  // tinygltf refuses it with its own message
    checkUris(root, policy);
    checkPortalLightLists(root);
    if (const json* images = arrayMember(root, "images")) {
        for (size_t i = 0; i < images->size(); ++i) {
            int view = -1;
            if ((*images)[i].is_object() &&
                tinygltfInt((*images)[i], "bufferView", &view))
                checkImageBufferView(root, i, view);
        }
    }
}

}  // namespace pf
