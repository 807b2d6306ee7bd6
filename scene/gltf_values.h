// Reading tinygltf::Value trees (extensions, extras) without trusting their shape:
// every lookup checks the type, and numbers are converted without undefined casts.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "scene/tiny_gltf_config.h"

namespace pf::gltf {

// The extension's object, or nullptr when absent (or not an object).
const tinygltf::Value* findExtension(const tinygltf::ExtensionMap& extensions,
                                     const std::string& name);

// object[key] as a number; nullopt when object is null, not an object, or key is
// missing or not a number.
std::optional<double> numberMember(const tinygltf::Value* object, const char* key);
double numberOr(const tinygltf::Value* object, const char* key, double fallback);
bool hasMember(const tinygltf::Value* object, const char* key);

// object[key] as an index: an integral number in [0, INT_MAX]; nullopt otherwise.
std::optional<int> indexMember(const tinygltf::Value* object, const char* key);

// The Value as JSON (for Scene::extrasJson). Null becomes an empty object.
nlohmann::json toJson(const tinygltf::Value& value);

}  // namespace pf::gltf
