// The photonfarm executable as a user runs it: exit codes, messages, output files.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>

#include <nlohmann/json.hpp>

#include "image/image_io.h"
#include "support/test_paths.h"

namespace pf {
namespace {

struct CliRun {
    int exitCode = -1;
    std::string out;  // stdout and stderr together
};

// `env`: assignments before the command ("NAME=value "), for settings only the
// environment carries.
CliRun photonfarm(const std::string& args, const std::string& env = "") {
    const std::string cmd = env + std::string(PHOTONFARM_BINARY_DIR) + "/worker/photonfarm " + args + " 2>&1";
    CliRun r;
    FILE* p = popen(cmd.c_str(), "r");
    if (!p) return r;
    std::array<char, 4096> buf;
    size_t n;
    while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
    int status = pclose(p);
    r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

std::string scene(const std::string& name) { return test::scenePath(name).string(); }

}  // namespace

TEST(Cli, RendersExrAndPngWithJsonSummary) {
    auto dir = test::scratchDir("out");
    CliRun r = photonfarm("render " + scene("cornell_box.gltf") + " -o " + (dir / "a.exr").string() + " -o " +
                       (dir / "a.png").string() + " --width 32 --height 24 --passes 2 --json --quiet");
    ASSERT_EQ(r.exitCode, 0) << r.out;
    auto json = nlohmann::json::parse(r.out.substr(r.out.find("{\n")));
    EXPECT_EQ(json["passes"], 2);
    EXPECT_TRUE(json["gpuMs"]["stages"].contains("render: intersect"));
    EXPECT_TRUE(json["gpuMs"]["stages"].contains("render: shade"));
    EXPECT_GT(json["rays"]["eye"].get<double>(), 32 * 24 * 2 - 1);
    ImageMetadata meta;
    Image img = readImage(dir / "a.exr", &meta);
    EXPECT_EQ(img.width, 32);
    EXPECT_EQ(meta["passes"], "2");
    EXPECT_EQ(meta["sceneHash"], json["sceneHash"]);
    EXPECT_TRUE(std::filesystem::exists(dir / "a.png"));
}

TEST(Cli, InfoDescribesTheScene) {
    CliRun r = photonfarm("info " + scene("glass_mirror_box.gltf") + " --json");
    ASSERT_EQ(r.exitCode, 0) << r.out;
    EXPECT_NE(r.out.find("solid"), std::string::npos) << r.out;
}

// info says which lights emit through what (issue 32): a line per light, in the text
// and under plan.lightEmission in the JSON, following the settings.
TEST(Cli, InfoSaysHowEachLightEmits) {
    auto json = [](const CliRun& r) { return nlohmann::json::parse(r.out.substr(r.out.find("{\n"))); };
    auto has = [](const CliRun& r, const std::string& text) { return r.out.find(text) != std::string::npos; };
    // The sun room: one directional light, guided by default, its caustic photons aimed
    // at the glass sphere by a guide of their own.
    CliRun r = photonfarm("info " + scene("sun_room.gltf"));
    ASSERT_EQ(r.exitCode, 0) << r.out;
    EXPECT_TRUE(has(r, "light emission:\n  - directional 'sun' (4 W/m^2, ")) << r.out;
    EXPECT_TRUE(has(r, "W through the scene, 100% of the photons): emission guide over its emission disc")) << r.out;
    EXPECT_TRUE(has(r, "emissionGuide auto: 70% of its photons where eye paths read the maps")) << r.out;
    EXPECT_TRUE(has(r, "caustic photons aimed at the bounding sphere of the mirrors and glass")) << r.out;
    EXPECT_TRUE(has(r, "by their own emission guide")) << r.out;
    r = photonfarm("info " + scene("sun_room.gltf") + " --json");
    ASSERT_EQ(r.exitCode, 0) << r.out;
    const nlohmann::json info = json(r);
    nlohmann::json lights = info["plan"]["lightEmission"];
    ASSERT_EQ(lights.size(), 1u) << lights.dump(2);
    EXPECT_EQ(lights[0]["type"], "directional");
    EXPECT_EQ(lights[0]["name"], "sun");
    EXPECT_EQ(lights[0]["guided"], true);
    EXPECT_EQ(lights[0]["causticPhotons"], "aimed");
    EXPECT_EQ(lights[0]["photonShare"], 1.0);
    // E pi R^2 with R the scene's bounding radius (the light table's selection power).
    const nlohmann::json& bounds = info["bounds"];
    double r2 = 0;
    for (int a = 0; a < 3; ++a) {
        const double e = bounds["max"][a].get<double>() - bounds["min"][a].get<double>();
        r2 += 0.25 * e * e;
    }
    EXPECT_NEAR(lights[0]["power"].get<double>(), 4.0 * 3.14159265 * r2, 1e-3 * lights[0]["power"].get<double>());
    r = photonfarm("info " + scene("sun_room.gltf") + " --emission-guide off --json");
    ASSERT_EQ(r.exitCode, 0) << r.out;
    lights = json(r)["plan"]["lightEmission"];
    EXPECT_EQ(lights[0]["guided"], false);
    EXPECT_EQ(lights[0]["emission"].get<std::string>().rfind("uniform over its emission disc", 0), 0u) << lights;
    EXPECT_TRUE(lights[0]["caustic"].get<std::string>().find("guide") == std::string::npos) << lights;
    r = photonfarm("info " + scene("sun_room.gltf") + " --photons 0 --json");
    ASSERT_EQ(r.exitCode, 0) << r.out;
    lights = json(r)["plan"]["lightEmission"];
    EXPECT_EQ(lights[0]["causticPhotons"], "none");
    EXPECT_EQ(lights[0]["emission"], "no photons (photons = 0): it lights by shadow rays alone");

    // The caustic ring: a point light, uniform by default (emissionGuide auto guides suns
    // only), guided with "all"; caustic photons from the regular ones with causticPhotons 0,
    // into the global map without a caustic map.
    r = photonfarm("info " + scene("caustic_ring.gltf"));
    ASSERT_EQ(r.exitCode, 0) << r.out;
    EXPECT_TRUE(has(r, "  - point 'point' (20 W/sr, 251.3 W, 100% of the photons): uniform over the sphere of "
                       "directions (emissionGuide auto guides suns only; 'all' guides it too); caustic photons aimed "
                       "at the bounding sphere of the mirrors and glass (radius ")) << r.out;
    r = photonfarm("info " + scene("caustic_ring.gltf") + " --emission-guide all --caustic-photons 0 --json");
    ASSERT_EQ(r.exitCode, 0) << r.out;
    lights = json(r)["plan"]["lightEmission"];
    ASSERT_EQ(lights.size(), 1u) << lights.dump(2);
    EXPECT_EQ(lights[0]["type"], "point");
    EXPECT_EQ(lights[0]["guided"], true);
    EXPECT_EQ(lights[0]["emission"].get<std::string>().rfind("emission guide over the sphere of directions, "
                                                            "emissionGuide all", 0), 0u) << lights;
    EXPECT_EQ(lights[0]["causticPhotons"], "regular");
    r = photonfarm("info " + scene("caustic_ring.gltf") + " --caustic-map off --json");
    ASSERT_EQ(r.exitCode, 0) << r.out;
    EXPECT_EQ(json(r)["plan"]["lightEmission"][0]["causticPhotons"], "global");

    // An area light: its material's triangles, cosine-weighted and unguided.
    r = photonfarm("info " + scene("cornell_box.gltf") + " --emission-guide all --json");
    ASSERT_EQ(r.exitCode, 0) << r.out;
    lights = json(r)["plan"]["lightEmission"];
    ASSERT_EQ(lights.size(), 1u) << lights.dump(2);
    EXPECT_EQ(lights[0]["type"], "emissive");
    EXPECT_EQ(lights[0]["guided"], false);
    EXPECT_EQ(lights[0]["causticPhotons"], "none");
    EXPECT_NE(lights[0]["strength"].get<std::string>().find("2 triangles"), std::string::npos) << lights;
}

// info says which lights emit through which light portals (issue 32; PHOTONFARM_light_
// portals, docs/light_portals.md): the sun room with its window marked as the sun's
// portal emits through it, with the power that crosses it (E x area x cos).
TEST(Cli, InfoSaysWhichPortalsASunEmitsThrough) {
    auto json = [](const CliRun& r) { return nlohmann::json::parse(r.out.substr(r.out.find("{\n"))); };
    CliRun r = photonfarm("info " + scene("sun_room_portal.gltf"));
    ASSERT_EQ(r.exitCode, 0) << r.out;
    EXPECT_NE(r.out.find("  - directional 'sun' (4 W/m^2, 3.177 W through its portals, 100% of the photons): "
                         "emission guide over its light portal 'window' (1 m^2, 0.7943 m^2 across its direction; "
                         "photons start upstream of the scene and are traced through them)"),
              std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("warnings: 0"), std::string::npos) << r.out;
    r = photonfarm("info " + scene("sun_room_portal.gltf") + " --emission-guide off --json");
    ASSERT_EQ(r.exitCode, 0) << r.out;
    const nlohmann::json info = json(r);
    const nlohmann::json& portals = info["lights"]["portals"];
    ASSERT_EQ(portals.size(), 1u) << portals.dump(2);
    EXPECT_EQ(portals[0]["name"], "window");
    EXPECT_EQ(portals[0]["lights"], nlohmann::json::array({"sun"}));
    EXPECT_NEAR(portals[0]["area"].get<double>(), 1.0, 1e-5);
    const nlohmann::json& sun = info["plan"]["lightEmission"][0];
    EXPECT_EQ(sun["portals"], nlohmann::json::array({"window"}));
    EXPECT_EQ(sun["emission"].get<std::string>().rfind("uniform over its light portal 'window'", 0), 0u) << sun;
    // The window faces +x: the power through it is E x 1 m^2 x |direction.x|.
    const double dx = info["lights"]["list"][0]["direction"][0].get<double>();
    EXPECT_NEAR(sun["power"].get<double>(), 4.0 * std::abs(dx), 1e-4) << sun;
    // The room without the portal: the same sun over its emission disc.
    r = photonfarm("info " + scene("sun_room.gltf") + " --json");
    ASSERT_EQ(r.exitCode, 0) << r.out;
    EXPECT_EQ(json(r)["plan"]["lightEmission"][0]["portals"], nlohmann::json::array());
    EXPECT_EQ(json(r)["lights"]["portals"], nlohmann::json::array());
}

// The device bytes info reports are the packed arrays' sizes, the memory plan's scene
// part is their sum, and render --json reports the same plan's total for the same settings.
TEST(Cli, InfoAndRenderReportTheDeviceBytesAndTheMemoryPlan) {
    CliRun r = photonfarm("info " + scene("cornell_box.gltf") + " --width 64 --height 48 --json");
    ASSERT_EQ(r.exitCode, 0) << r.out;
    const auto info = nlohmann::json::parse(r.out.substr(r.out.find("{\n")));
    const auto& bytes = info["deviceSceneBytes"];
    const double sceneBytes = bytes["triangles"].get<double>() + bytes["shading"].get<double>() +
                              bytes["vertices"].get<double>() + bytes["bvhNodes"].get<double>();
    const double triangles = info["triangles"].get<double>();
    ASSERT_GT(triangles, 0);
    EXPECT_NEAR(info["deviceBytesPerTriangle"].get<double>(), sceneBytes / triangles, 0.05);
    EXPECT_EQ(bytes["triangles"].get<double>(), 48 * triangles);
    EXPECT_EQ(info["deviceMemory"]["parts"]["the scene's triangles and BVH"].get<double>(), sceneBytes);
    double total = 0;
    for (const auto& [part, n] : info["deviceMemory"]["parts"].items()) total += n.get<double>();
    EXPECT_EQ(info["deviceMemory"]["totalBytes"].get<double>(), total);

    auto dir = test::scratchDir("plan");
    r = photonfarm("render " + scene("cornell_box.gltf") + " -o " + (dir / "a.exr").string() +
                   " --width 64 --height 48 --passes 1 --json --quiet");
    ASSERT_EQ(r.exitCode, 0) << r.out;
    const auto render = nlohmann::json::parse(r.out.substr(r.out.find("{\n")));
    EXPECT_EQ(render["plannedDeviceBytes"], info["deviceMemory"]["totalBytes"]);
    EXPECT_NEAR(render["deviceBytesPerTriangle"].get<double>(), info["deviceBytesPerTriangle"].get<double>(), 0.05);
}

// A render the device cannot hold is refused before upload, naming the part, its size
// and the setting that shrinks it (PHOTONFARM_DEVICE_MEMORY_MB: the budget llvmpipe's
// host memory would otherwise set).
TEST(Cli, ARenderTooBigForTheDeviceIsRefusedUpFront) {
    auto dir = test::scratchDir("too_big");
    CliRun r = photonfarm("render " + scene("cornell_box.gltf") + " -o " + (dir / "a.exr").string() +
                              " --width 4096 --height 4096 --photons 10000 --estimator progressive --passes 1",
                          "PHOTONFARM_DEVICE_MEMORY_MB=256 ");
    EXPECT_EQ(r.exitCode, 2) << r.out;
    EXPECT_NE(r.out.find("the image buffers 640 MiB (a smaller --width/--height)"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("more than the 256 MiB PHOTONFARM_DEVICE_MEMORY_MB allows"), std::string::npos) << r.out;
    EXPECT_FALSE(std::filesystem::exists(dir / "a.exr"));
}

TEST(Cli, BadUsageExitsTwoWithAMessage) {
    CliRun r = photonfarm("render " + scene("cornell_box.gltf") + " -o x.exr --widht 3");
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.out.find("unknown option --widht"), std::string::npos) << r.out;
    r = photonfarm("render " + scene("cornell_box.gltf") + " -o x.exr --width -5");
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.out.find("/width must be in [1, 16384]"), std::string::npos) << r.out;
    r = photonfarm("render " + scene("cornell_box.gltf") + " -o x.exr --passes nan");
    EXPECT_EQ(r.exitCode, 2) << r.out;
    r = photonfarm("render " + scene("cornell_box.gltf") + " -o x.tiff");
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.out.find(".exr or .png"), std::string::npos) << r.out;
    r = photonfarm("frobnicate");
    EXPECT_EQ(r.exitCode, 2);
}

// --render-passes writes Blender's multilayer EXR (docs/render_passes.md); an unknown
// pass, or passes with no EXR to hold them, exit 2 naming why; a PNG beside is warned.
TEST(Cli, RenderPassesGoIntoTheExr) {
    auto dir = test::scratchDir("passes");
    const std::string exr = (dir / "p.exr").string(), png = (dir / "p.png").string();
    CliRun r = photonfarm("render " + scene("cornell_box.gltf") + " -o " + exr + " -o " + png +
                          " --width 16 --height 12 --passes 1 --quiet --render-passes depth,objectIndex");
    ASSERT_EQ(r.exitCode, 0) << r.out;
    EXPECT_NE(r.out.find("'" + png + "' holds the image alone"), std::string::npos) << r.out;
    std::set<std::string> names;
    for (const auto& [name, plane] : readChannels(exr, nullptr, nullptr)) names.insert(name);
    EXPECT_EQ(names, (std::set<std::string>{"ViewLayer.Combined.R", "ViewLayer.Combined.G", "ViewLayer.Combined.B",
                                            "ViewLayer.Combined.A", "ViewLayer.Depth.Z", "ViewLayer.IndexOB.X"}));
    r = photonfarm("render " + scene("cornell_box.gltf") + " -o " + png + " --render-passes depth");
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.out.find("--render-passes needs an .exr output"), std::string::npos) << r.out;
    r = photonfarm("render " + scene("cornell_box.gltf") + " -o " + exr + " --render-passes depth,mist");
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.out.find("/renderPasses/1 must be one of"), std::string::npos) << r.out;
}

// A refused server setting names the program once: photonfarm-server's main and
// `photonfarm serve` put their own name before the message (it printed
// "photonfarm-server: photonfarm-server: ..." before).
TEST(Cli, ARefusedServerSettingNamesTheProgramOnce) {
    // (Without tokens from the environment, which would let it start.)
    const std::string noTokens = "env -u PHOTONFARM_CLIENT_TOKEN -u PHOTONFARM_WORKER_TOKEN ";
    const std::string server = noTokens + PHOTONFARM_BINARY_DIR + "/server/photonfarm-server --port 0 2>&1";
    CliRun r;
    FILE* p = popen(server.c_str(), "r");
    ASSERT_NE(p, nullptr);
    std::array<char, 4096> buf;
    size_t n;
    while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
    const int status = pclose(p);
    EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 2) << r.out;
    EXPECT_EQ(r.out.rfind("photonfarm-server: give --client-token", 0), 0u) << r.out;
    EXPECT_EQ(r.out.find("photonfarm-server: photonfarm-server"), std::string::npos) << r.out;
    r = photonfarm("serve --port 0", noTokens);
    EXPECT_EQ(r.exitCode, 2) << r.out;
    EXPECT_EQ(r.out.rfind("photonfarm: give --client-token", 0), 0u) << r.out;
}

TEST(Cli, BadSceneExitsThreeWithAMessage) {
    auto dir = test::scratchDir("bad");
    std::ofstream(dir / "garbage.glb") << "glTF this is not a real file";
    CliRun r = photonfarm("render " + (dir / "garbage.glb").string() + " -o " + (dir / "x.exr").string());
    EXPECT_EQ(r.exitCode, 3) << r.out;
    EXPECT_FALSE(std::filesystem::exists(dir / "x.exr"));
    r = photonfarm("info " + (dir / "missing.gltf").string());
    EXPECT_EQ(r.exitCode, 3) << r.out;
}

TEST(Cli, MissingDeviceExitsFourWithOneLine) {
    CliRun r = photonfarm("render " + scene("cornell_box.gltf") + " -o x.exr --egl-device 99 --quiet");
    EXPECT_EQ(r.exitCode, 4) << r.out;
    EXPECT_NE(r.out.find("EGL device 99 requested"), std::string::npos) << r.out;
}

TEST(Cli, FrameFlagsPoseTheScene) {
    auto json = [](const CliRun& r) { return nlohmann::json::parse(r.out.substr(r.out.find("{\n"))); };
    CliRun r = photonfarm("info " + scene("animated_box.gltf") + " --frame 12 --fps 24 --json");
    ASSERT_EQ(r.exitCode, 0) << r.out;
    nlohmann::json j = json(r);
    EXPECT_EQ(j["pose"]["time"], 0.5);
    ASSERT_EQ(j["animations"].size(), 1u);
    EXPECT_EQ(j["animations"][0]["name"], "frames");
    EXPECT_EQ(j["animations"][0]["duration"], 2.0);
    EXPECT_EQ(j["animations"][0]["channels"], 3);
    r = photonfarm("info " + scene("animated_box.gltf") + " --frame 6 --json");  // 24 fps
    ASSERT_EQ(r.exitCode, 0) << r.out;
    EXPECT_EQ(json(r)["pose"]["time"], 0.25);
    r = photonfarm("info " + scene("animated_box.gltf") + " --time 1.5 --animation 0 --json");
    ASSERT_EQ(r.exitCode, 0) << r.out;
    EXPECT_EQ(json(r)["pose"]["time"], 1.5);

    r = photonfarm("info " + scene("animated_box.gltf") + " --time 1 --animation 3");
    EXPECT_EQ(r.exitCode, 3) << r.out;
    EXPECT_NE(r.out.find("animation 3 is out of range: the scene has 1 animation"), std::string::npos) << r.out;
    r = photonfarm("info " + scene("animated_box.gltf") + " --time -1");
    EXPECT_EQ(r.exitCode, 2) << r.out;
    EXPECT_NE(r.out.find("/time must be in [0"), std::string::npos) << r.out;
    r = photonfarm("info " + scene("animated_box.gltf") + " --frame 2 --fps 0");
    EXPECT_EQ(r.exitCode, 2) << r.out;
    EXPECT_NE(r.out.find("--fps needs frames per second"), std::string::npos) << r.out;
    r = photonfarm("info " + scene("animated_box.gltf") + " --frame 2 --time 1");
    EXPECT_EQ(r.exitCode, 2) << r.out;
    r = photonfarm("info " + scene("animated_box.gltf") + " --frame 1.5");
    EXPECT_EQ(r.exitCode, 2) << r.out;
    EXPECT_NE(r.out.find("whole frame number"), std::string::npos) << r.out;
}

TEST(Cli, CameraTransformFlagTakesSixteenNumbersOrAFile) {
    const std::string pose = "\"1 0 0 0  0 1 0 0  0 0 1 0  0 1 3.9 1\"";
    CliRun r = photonfarm("info " + scene("cornell_box.gltf") + " --camera-transform " + pose);
    EXPECT_EQ(r.exitCode, 0) << r.out;
    auto dir = test::scratchDir("pose");
    std::ofstream(dir / "pose.json") << R"({"matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,1,3.9,1]})";
    r = photonfarm("info " + scene("cornell_box.gltf") + " --camera-transform @" + (dir / "pose.json").string());
    EXPECT_EQ(r.exitCode, 0) << r.out;
    r = photonfarm("info " + scene("cornell_box.gltf") + " --camera-transform \"1 0 0 0 0 1 0 0 0 0 1 0\"");
    EXPECT_EQ(r.exitCode, 2) << r.out;
    EXPECT_NE(r.out.find("/cameraTransform must have 16 numbers"), std::string::npos) << r.out;
    r = photonfarm("info " + scene("cornell_box.gltf") + " --camera-transform \"2 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1\"");
    EXPECT_EQ(r.exitCode, 2) << r.out;
    EXPECT_NE(r.out.find("scales its axes unequally"), std::string::npos) << r.out;
    r = photonfarm("info " + scene("cornell_box.gltf") + " --camera-transform @" + (dir / "missing.json").string());
    EXPECT_EQ(r.exitCode, 2) << r.out;
}

TEST(Cli, TimeLimitStopsEarly) {
    auto dir = test::scratchDir("time");
    CliRun r = photonfarm("render " + scene("cornell_box.gltf") + " -o " + (dir / "t.exr").string() +
                       " --width 16 --height 16 --passes 100000 --time-limit 1 --json --quiet");
    ASSERT_EQ(r.exitCode, 0) << r.out;
    auto json = nlohmann::json::parse(r.out.substr(r.out.find("{\n")));
    EXPECT_LT(json["passes"].get<int>(), 100000);
    EXPECT_GE(json["passes"].get<int>(), 1);
}

}  // namespace pf
