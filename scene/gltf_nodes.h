// The node hierarchy of the scene to render, flattened (posed by Context::nodePose): each node instance with its
// world transform, in glTF traversal order (depth first, parents before children,
// roots and children in file order). The scene is the file's default scene, else
// scene 0, else every node that is nobody's child. Guards: a node that is its own
// ancestor (a cycle) and hierarchies deeper than kMaxNodeDepth are SceneErrors, and so
// is a hierarchy that expands to more than kMaxNodeInstances instances (shared
// children can make a small file exponential).
#pragma once

#include <glm/glm.hpp>
#include <vector>

#include "scene/gltf_context.h"

namespace pf::gltf {

constexpr int kMaxNodeDepth = 128;
constexpr size_t kMaxNodeInstances = size_t(1) << 20;

struct NodeInstance {
    int node = -1;
    glm::dmat4 worldFromNode{1.0};
};

struct FlattenedNodes {
    int sceneIndex = -1;  // -1: the file has no scenes, its root nodes were used
    std::vector<NodeInstance> instances;
};

FlattenedNodes flattenNodes(const Context& ctx);

// A node's local transform: its matrix, or translation * rotation * scale.
glm::dmat4 localTransform(const tinygltf::Node& node, int index);

}  // namespace pf::gltf
