// PHOTONFARM_light_portals in the loader (scene/gltf_portals.h): a node's quad
// becomes a LightPortal (not geometry), its light list the Scene::lights it passes, and
// malformed extensions are refused with a message that says what is wrong.
#include <gtest/gtest.h>

#include "gltf_test_builder.h"
#include "scene/gltf_loader.h"
#include "scene/scene_summary.h"

namespace pf {
namespace {

using test::GltfBuilder;
using test::loadText;

// A scene with a sun (light 0), a point light (light 1), a floor triangle and the root
// extension's portal list; portal nodes are added by the tests.
GltfBuilder roomWithLights(nlohmann::json portals) {
    GltfBuilder b;
    b.addTriangles(test::unitTriangle());
    b.doc()["extensionsUsed"] = {"KHR_lights_punctual", "PHOTONFARM_light_portals"};
    b.doc()["extensions"]["KHR_lights_punctual"]["lights"] = {
        {{"type", "directional"}, {"name", "sun"}, {"intensity", 683.0}},
        {{"type", "point"}, {"name", "bulb"}, {"intensity", 683.0}}};
    b.addNode({{"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
    b.addNode({{"extensions", {{"KHR_lights_punctual", {{"light", 1}}}}}});
    b.doc()["extensions"]["PHOTONFARM_light_portals"] = {{"portals", portals}};
    return b;
}

// A 1 x 2 quad in the node's xy plane, two indexed triangles (a, b, c), (a, c, d).
int quadMesh(GltfBuilder& b, int mode = 4) {
    const int position = b.addVec3({{0, 0, 0}, {1, 0, 0}, {1, 2, 0}, {0, 2, 0}});
    return b.addMesh(position, b.addIndices({0, 1, 2, 0, 2, 3}), -1, mode);
}

nlohmann::json portalNode(int mesh, nlohmann::json extension, nlohmann::json more = nlohmann::json::object()) {
    more["mesh"] = mesh;
    more["extensions"] = {{"PHOTONFARM_light_portals", extension}};
    return more;
}

TEST(GltfPortals, NodeQuadBecomesAPortalAndIsNotGeometry) {
    GltfBuilder b = roomWithLights({{{"name", "window"}}});
    const int mesh = quadMesh(b);
    // Sheared and moved by its node: still a parallelogram.
    b.addNode(portalNode(mesh, {{"portal", 0}},
                         {{"matrix", {1, 0, 0, 0, 0.5, 1, 0, 0, 0, 0, 1, 0, 3, 4, 5, 1}}}));
    const Scene scene = loadText(b.gltfEmbedded());
    EXPECT_EQ(scene.triangleCount(), 1u);  // the floor only: the quad marks an opening
    ASSERT_EQ(scene.portals.size(), 1u);
    const LightPortal& p = scene.portals[0];
    EXPECT_EQ(p.name, "window");
    EXPECT_FALSE(p.lights.has_value());  // no list: every directional light
    EXPECT_TRUE(p.passes(0));
    EXPECT_NEAR(p.area(), 2.0f, 1e-5);
    EXPECT_NEAR(p.projectedArea({0, 0, -1}), 2.0f, 1e-5);
    EXPECT_NEAR(p.projectedArea({1, 0, 0}), 0.0f, 1e-5);
    // The transformed quad's centre (0.5, 1, 0) -> (4, 5, 5) in the file, whatever
    // edge is the diagonal.
    const glm::dvec3 centre = scene.inFile(p.corner + 0.5f * (p.edgeU + p.edgeV));
    EXPECT_NEAR(glm::length(centre - glm::dvec3(4, 5, 5)), 0.0, 1e-4);
    EXPECT_FALSE(test::hasWarning(scene, "PHOTONFARM_light_portals"));
}

TEST(GltfPortals, LightListNamesTheSunsThatShineThrough) {
    GltfBuilder b = roomWithLights({{{"name", "a"}, {"lights", {0, 1}}}, {{"name", "b"}, {"lights", {1}}}});
    const int mesh = quadMesh(b);
    b.addNode(portalNode(mesh, {{"portal", 0}}));
    b.addNode(portalNode(mesh, {{"portal", 1}}));
    const Scene scene = loadText(b.gltfEmbedded());
    ASSERT_EQ(scene.portals.size(), 2u);
    ASSERT_TRUE(scene.portals[0].lights.has_value());
    EXPECT_EQ(*scene.portals[0].lights, std::vector<uint32_t>{0});  // the sun; the bulb is no sun
    EXPECT_TRUE(scene.portals[1].lights->empty());
    // What `photonfarm info` lists under lights.portals: each opening and the suns it passes.
    const nlohmann::json portals = describeScene(scene)["lights"]["portals"];
    ASSERT_EQ(portals.size(), 2u) << portals.dump();
    EXPECT_EQ(portals[0]["name"], "a");
    EXPECT_EQ(portals[0]["lights"], nlohmann::json::array({"sun"}));
    EXPECT_NEAR(portals[0]["area"].get<double>(), 2.0, 1e-5);
    EXPECT_EQ(portals[1]["lights"], nlohmann::json::array());
    EXPECT_TRUE(test::hasWarning(scene, "portal 'b': light 1 is point, and only directional lights shine through"));
}

TEST(GltfPortals, PortalOnNoNodeAndNoSunAreWarnings) {
    GltfBuilder b;
    b.addTriangles(test::unitTriangle());
    b.doc()["extensions"]["PHOTONFARM_light_portals"] = {{"portals", {{{"name", "door"}}, {{"name", "unused"}}}}};
    b.addNode(portalNode(quadMesh(b), {{"portal", 0}}));
    const Scene scene = loadText(b.gltfEmbedded());
    EXPECT_EQ(scene.portals.size(), 1u);
    EXPECT_TRUE(test::hasWarning(scene, "portal 'unused' is shown by no node"));
    EXPECT_FALSE(test::hasWarning(scene, "portal 'door' is shown by no node"));
    EXPECT_TRUE(test::hasWarning(scene, "the scene has no directional light"));
    EXPECT_FALSE(test::hasWarning(scene, "is not supported"));
}

TEST(GltfPortals, MalformedExtensionsAreRefused) {
    auto load = [](GltfBuilder& b) { return loadText(b.gltfEmbedded()); };
    {
        GltfBuilder b = roomWithLights({{{"name", "w"}}});
        b.doc()["extensions"]["PHOTONFARM_light_portals"] = {{"portals", "window"}};
        EXPECT_SCENE_ERROR(load(b), "the root extension needs a 'portals' array");
    }
    {
        GltfBuilder b = roomWithLights({{{"name", 3}}});
        EXPECT_SCENE_ERROR(load(b), "portals[0].name is not a string");
    }
    {
        GltfBuilder b = roomWithLights({{{"lights", 0}}});
        EXPECT_SCENE_ERROR(load(b), "portals[0].lights is not an array");
    }
    {
        GltfBuilder b = roomWithLights({{{"lights", {0, 7}}}});
        EXPECT_SCENE_ERROR(load(b), "portals[0].lights[1] is not a KHR_lights_punctual light index (the file has 2");
    }
    {
        GltfBuilder b = roomWithLights(nlohmann::json::array());
        EXPECT_SCENE_ERROR(load(b), "the root extension needs a 'portals' array of at least one portal");
    }
    {  // tinygltf would read it as no list (every sun): refused before it parses
        GltfBuilder b = roomWithLights({{{"name", "shut"}, {"lights", nlohmann::json::array()}}});
        EXPECT_SCENE_ERROR(load(b), "portals[0].lights is empty: a portal passes at least one light");
    }
    {
        GltfBuilder b = roomWithLights({{{"size", 2}}});
        EXPECT_SCENE_ERROR(load(b), "portals[0] has the unknown member 'size'");
    }
    {
        GltfBuilder b = roomWithLights({{{"name", "w"}}});
        b.addNode(portalNode(quadMesh(b), {{"portal", 1}}));
        EXPECT_SCENE_ERROR(load(b), "'portal' is missing or not a portal index (the root extension lists 1 portals)");
    }
    {
        GltfBuilder b = roomWithLights({{{"name", "w"}}});
        b.addNode(portalNode(quadMesh(b), {{"portal", "0"}}));
        EXPECT_SCENE_ERROR(load(b), "'portal' is missing or not a portal index");
    }
    {
        GltfBuilder b = roomWithLights({{{"name", "w"}}});
        b.addNode({{"extensions", {{"PHOTONFARM_light_portals", {{"portal", 0}}}}}});
        EXPECT_SCENE_ERROR(load(b), "shows portal 'w' but has no mesh");
    }
}

TEST(GltfPortals, AMeshThatIsNotAPlanarParallelogramIsRefused) {
    const char* notQuad = "must be one triangle primitive of two triangles whose corners form a planar parallelogram";
    auto withMesh = [](const std::vector<glm::vec3>& corners, const std::vector<uint32_t>& indices, int mode = 4) {
        GltfBuilder b = roomWithLights({{{"name", "w"}}});
        const int mesh = b.addMesh(b.addVec3(corners), b.addIndices(indices), -1, mode);
        b.addNode(portalNode(mesh, {{"portal", 0}}));
        return b;
    };
    {  // not planar: one corner lifted out of the plane
        GltfBuilder b = withMesh({{0, 0, 0}, {1, 0, 0}, {1, 2, 0.5f}, {0, 2, 0}}, {0, 1, 2, 0, 2, 3});
        EXPECT_SCENE_ERROR(loadText(b.gltfEmbedded()), notQuad);
    }
    {  // planar, but a trapezoid
        GltfBuilder b = withMesh({{0, 0, 0}, {2, 0, 0}, {1.5f, 1, 0}, {0.5f, 1, 0}}, {0, 1, 2, 0, 2, 3});
        EXPECT_SCENE_ERROR(loadText(b.gltfEmbedded()), notQuad);
    }
    {  // one triangle
        GltfBuilder b = withMesh({{0, 0, 0}, {1, 0, 0}, {1, 2, 0}}, {0, 1, 2});
        EXPECT_SCENE_ERROR(loadText(b.gltfEmbedded()), "it has 1 triangles");
    }
    {  // two triangles that share no edge
        GltfBuilder b =
            withMesh({{0, 0, 0}, {1, 0, 0}, {1, 2, 0}, {5, 5, 0}, {6, 5, 0}, {6, 6, 0}}, {0, 1, 2, 3, 4, 5});
        EXPECT_SCENE_ERROR(loadText(b.gltfEmbedded()), notQuad);
    }
    {  // lines, not triangles
        GltfBuilder b = withMesh({{0, 0, 0}, {1, 0, 0}, {1, 2, 0}, {0, 2, 0}}, {0, 1, 2, 0, 2, 3}, 1);
        EXPECT_SCENE_ERROR(loadText(b.gltfEmbedded()), notQuad);
    }
    {  // an index past the vertices
        GltfBuilder b = withMesh({{0, 0, 0}, {1, 0, 0}, {1, 2, 0}, {0, 2, 0}}, {0, 1, 2, 0, 2, 9});
        EXPECT_SCENE_ERROR(loadText(b.gltfEmbedded()), "indices of node");
    }
}

}  // namespace
}  // namespace pf
