#include "scene/gltf_values.h"

#include <climits>
#include <cmath>

namespace pf::gltf {

const tinygltf::Value* findExtension(const tinygltf::ExtensionMap& extensions,
                                     const std::string& name) {
    auto it = extensions.find(name);
    return it != extensions.end() && it->second.IsObject() ? &it->second : nullptr;
}

bool hasMember(const tinygltf::Value* object, const char* key) {
    return object && object->IsObject() && object->Has(key);
}

std::optional<double> numberMember(const tinygltf::Value* object, const char* key) {
    if (!hasMember(object, key)) return std::nullopt;
    const tinygltf::Value& v = object->Get(key);
    if (!v.IsNumber()) return std::nullopt;
    return v.GetNumberAsDouble();
}

double numberOr(const tinygltf::Value* object, const char* key, double fallback) {
    return numberMember(object, key).value_or(fallback);
}

std::optional<int> indexMember(const tinygltf::Value* object, const char* key) {
    std::optional<double> n = numberMember(object, key);
    if (!n || !(*n >= 0.0) || *n > double(INT_MAX) || std::floor(*n) != *n)
        return std::nullopt;
    return static_cast<int>(*n);
}

nlohmann::json toJson(const tinygltf::Value& value) {
    switch (value.Type()) {
        case tinygltf::BOOL_TYPE:
            return value.Get<bool>();
        case tinygltf::INT_TYPE:
            return value.Get<int>();
        case tinygltf::REAL_TYPE:
            return value.Get<double>();
        case tinygltf::STRING_TYPE:
            return value.Get<std::string>();
        case tinygltf::ARRAY_TYPE: {
            nlohmann::json array = nlohmann::json::array();
            for (size_t i = 0; i < value.ArrayLen(); ++i)
                array.push_back(toJson(value.Get(int(i))));
            return array;
        }
        case tinygltf::OBJECT_TYPE: {
            nlohmann::json object = nlohmann::json::object();
            for (const std::string& key : value.Keys())
                object[key] = toJson(value.Get(key));
            return object;
        }
        default:
            return nlohmann::json::object();
    }
}

}  // namespace pf::gltf
