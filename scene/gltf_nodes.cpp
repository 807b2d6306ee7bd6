#include "scene/gltf_nodes.h"

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include "common/error.h"

namespace pf::gltf {
namespace {

[[noreturn]] void fail(const std::string& why) {
    throw SceneError("GltfLoader::flattenNodes(): " + why);
}

std::string nodeName(const tinygltf::Model& model, int index) {
    return named("node", index, model.nodes[size_t(index)].name);
}

void checkNodeIndex(const tinygltf::Model& model, int index, const std::string& where) {
    if (index < 0 || size_t(index) >= model.nodes.size()) {
        fail(where + " names node " + std::to_string(index) +
             ", out of range (the file has " + std::to_string(model.nodes.size()) +
             " nodes)");
    }
}

bool allFinite(const std::vector<double>& v) {
    for (double x : v) {
        if (!std::isfinite(x)) return false;
    }
    return true;
}

std::vector<int> rootNodes(const Context& ctx, int* sceneIndex) {
    const tinygltf::Model& model = ctx.model;
    *sceneIndex = -1;
    if (model.defaultScene >= 0) {
        if (size_t(model.defaultScene) >= model.scenes.size()) {
            fail("default scene " + std::to_string(model.defaultScene) +
                 " out of range (the file has " + std::to_string(model.scenes.size()) +
                 " scenes)");
        }
        *sceneIndex = model.defaultScene;
    } else if (!model.scenes.empty()) {
        *sceneIndex = 0;
    }
    if (*sceneIndex >= 0) {
        const tinygltf::Scene& scene = model.scenes[size_t(*sceneIndex)];
        for (int root : scene.nodes)
            checkNodeIndex(model, root, "scene " + std::to_string(*sceneIndex));
        return scene.nodes;
    }
    // No scenes: every node without a parent is a root.
    std::vector<bool> isChild(model.nodes.size(), false);
    for (size_t i = 0; i < model.nodes.size(); ++i) {
        for (int child : model.nodes[i].children) {
            checkNodeIndex(model, child, nodeName(model, int(i)));
            isChild[size_t(child)] = true;
        }
    }
    std::vector<int> roots;
    for (size_t i = 0; i < model.nodes.size(); ++i) {
        if (!isChild[i]) roots.push_back(int(i));
    }
    return roots;
}

struct Walker {
    const tinygltf::Model& model;
    const std::vector<std::optional<glm::dmat4>>& pose;
    std::vector<bool> onPath;
    std::vector<NodeInstance> out;

    void visit(int index, const glm::dmat4& parent, int depth) {
        if (onPath[size_t(index)])
            fail("node cycle: " + nodeName(model, index) + " is its own ancestor");
        if (depth > kMaxNodeDepth)
            fail("node hierarchy deeper than " + std::to_string(kMaxNodeDepth) +
                 " levels");
        if (out.size() >= kMaxNodeInstances) {
            fail("node hierarchy expands to more than " +
                 std::to_string(kMaxNodeInstances) + " node instances");
        }
        const tinygltf::Node& node = model.nodes[size_t(index)];
        const glm::dmat4 own = localTransform(node, index);  // validates it, posed or not
        const bool posed = size_t(index) < pose.size() && pose[size_t(index)].has_value();
        const glm::dmat4 world = parent * (posed ? *pose[size_t(index)] : own);
        out.push_back({index, world});
        onPath[size_t(index)] = true;
        for (int child : node.children) {
            checkNodeIndex(model, child, nodeName(model, index));
            visit(child, world, depth + 1);
        }
        onPath[size_t(index)] = false;
    }
};

}  // namespace

glm::dmat4 localTransform(const tinygltf::Node& node, int index) {
    auto where = [&] { return named("node", index, node.name); };
    if (!allFinite(node.matrix) || !allFinite(node.translation) ||
        !allFinite(node.rotation) || !allFinite(node.scale)) {
        fail(where() + " has a non-finite transform");
    }
    if (!node.matrix.empty()) {
        if (node.matrix.size() != 16) fail(where() + ": matrix must have 16 numbers");
        glm::dmat4 m;
        for (int c = 0; c < 4; ++c) {
            for (int r = 0; r < 4; ++r)
                m[c][r] = node.matrix[size_t(4 * c + r)];  // column-major
        }
        return m;
    }
    glm::dmat4 t(1.0), r(1.0), s(1.0);
    if (!node.translation.empty()) {
        if (node.translation.size() != 3)
            fail(where() + ": translation must have 3 numbers");
        t[3] = glm::dvec4(node.translation[0], node.translation[1], node.translation[2],
                          1.0);
    }
    if (!node.rotation.empty()) {
        if (node.rotation.size() != 4) fail(where() + ": rotation must have 4 numbers");
        glm::dquat q(node.rotation[3], node.rotation[0], node.rotation[1],
                     node.rotation[2]);
        const double length = glm::length(q);
        if (!(length > 1e-12)) fail(where() + ": rotation is a zero quaternion");
        r = glm::mat4_cast(q / length);
    }
    if (!node.scale.empty()) {
        if (node.scale.size() != 3) fail(where() + ": scale must have 3 numbers");
        s = glm::scale(glm::dmat4(1.0),
                       glm::dvec3(node.scale[0], node.scale[1], node.scale[2]));
    }
    return t * r * s;
}

FlattenedNodes flattenNodes(const Context& ctx) {
    FlattenedNodes result;
    const std::vector<int> roots = rootNodes(ctx, &result.sceneIndex);
    Walker walker{ctx.model, ctx.nodePose, std::vector<bool>(ctx.model.nodes.size(), false), {}};
    for (int root : roots) walker.visit(root, glm::dmat4(1.0), 0);
    result.instances = std::move(walker.out);
    return result;
}

}  // namespace pf::gltf
