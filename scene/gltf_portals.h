// PHOTONFARM_light_portals (docs/light_portals.md, its schema beside it): openings
// through which directional lights shine into the room the camera stands in.
//   The root extension lists the portals: {"portals": [{"name", "lights": [i, ...]}]},
//   "lights" naming the KHR_lights_punctual lights that shine through the portal
//   (every directional light where absent).
//   A node's extension {"portal": p} makes the node's mesh portal p's quad: one
//   triangle primitive of two triangles whose four corners form a parallelogram (a
//   rectangle, or one sheared by the node's transform). That mesh marks the opening
//   and is not rendered; several nodes may show one portal (each its own opening).
// Malformed input (wrong types, an index out of range, a mesh that is not a planar
// parallelogram) is a SceneError naming the node or portal; what is well formed but
// does nothing (a portal on no node, a light that is not directional, no directional
// light at all) is a warning.
#pragma once

#include <glm/glm.hpp>
#include <optional>
#include <string>
#include <vector>

#include "scene/gltf_context.h"

namespace pf::gltf {

inline constexpr const char* kLightPortalsExtension = "PHOTONFARM_light_portals";

struct PortalDefinition {
    std::string name;
    std::optional<std::vector<int>> gltfLights;  // KHR_lights_punctual indices; nullopt: all
    size_t nodes = 0;                            // nodes that showed it
};

class PortalReader {
public:
    // Reads the root extension's portal list (none without the extension).
    explicit PortalReader(const Context& ctx);

    bool empty() const { return m_portals.empty(); }
    // The portal a node shows (its extension's "portal"), nullopt where it has none.
    std::optional<int> nodePortal(const Context& ctx, int node) const;
    // The node's portal quad into Scene::portals, `worldFromNode` in the render frame.
    void appendNode(Context& ctx, int node, int portal, const glm::dmat4& worldFromNode);
    // After every light is placed: each portal's light list as Scene::lights entries,
    // and the warnings for portals and lights that do nothing.
    void resolveLights(Context& ctx) const;

private:
    std::vector<PortalDefinition> m_portals;
    std::vector<int> m_shown;  // per Scene::portals entry, its definition
};

}  // namespace pf::gltf
