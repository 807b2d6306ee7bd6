// What the steps that turn a parsed tinygltf::Model into a Scene share (internal to
// scene/): the model, the options, the Scene being filled, and counters for repairs
// that are reported once each, with their count, when the conversion ends.
#pragma once

#include <glm/glm.hpp>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "scene/gltf_loader.h"
#include "scene/tiny_gltf_config.h"

namespace pf::gltf {

struct RepairCounts {
    size_t nonFiniteTriangles = 0;  // dropped: a NaN/Inf vertex
    size_t zeroAreaTriangles = 0;   // dropped: degenerate
    size_t invalidNormals = 0;      // vertex normals replaced by the geometric normal
    size_t pointOrLinePrimitives = 0;
    size_t unknownModePrimitives = 0;
    size_t primitivesWithoutPosition = 0;
    size_t primitivesWithoutMaterial = 0;
    size_t primitivesMissingTexCoord = 0;
    size_t morphTargetPrimitives = 0;
    size_t vertexColorPrimitives = 0;
};

struct Context {
    const tinygltf::Model& model;
    const LoadOptions& options;
    Scene& scene;

    // Per glTF material: the TEXCOORD sets its textures read, in the order its first
    // textures name them (baseColor first), -1 for none. Slot 0 becomes Scene::uvs,
    // slot 1 Scene::uvs1; a texture reading slot 1 has Texture::secondUvSet.
    std::vector<std::array<int, 2>> uvSets;
    uint32_t defaultMaterial = 0;  // index of the appended default material
    size_t trianglesBeforeDrops = 0;
    RepairCounts repairs;
    // Per node: its local transform as posed by the animations, std::nullopt where
    // unanimated (its own transform); empty for the scene at rest.
    std::vector<std::optional<glm::dmat4>> nodePose;

    void warn(std::string message) { scene.warnings.push_back(std::move(message)); }
};

// "mesh 'Box'" or "mesh 3": how messages name things that may be unnamed.
inline std::string named(const char* kind, int index, const std::string& name) {
    return std::string(kind) +
           (name.empty() ? " " + std::to_string(index) : " '" + name + "'");
}

}  // namespace pf::gltf
