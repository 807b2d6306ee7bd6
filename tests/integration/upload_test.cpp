// Scene uploads with their files against the real server process: a .gltf folder as
// multipart parts and as a zip is validated by the loader, packed into one .glb (stored
// once, found again by its file list), and renders like the folder does with the CLI;
// a URI outside the upload is refused naming it; hostile zips (a high-ratio bomb, a
// declared-size lie, too many entries, traversal names, a symlink, a nested archive,
// duplicates) each get a clear 413/422 while inflating, and the server keeps serving.
#include <random>

#include "image/image_io.h"
#include "scene/gltf_loader.h"
#include "service_harness.h"
#include "support/image_compare.h"
#include "zip_builder.h"

namespace pf::test {
namespace {

const std::string kToken = "upload-client-tok";

httplib::MultipartFormDataItems folderParts(const std::vector<std::string>& names) {
    httplib::MultipartFormDataItems items;
    for (const auto& n : names) items.push_back({"file", readText(scenePath(n)), n, "application/octet-stream"});
    return items;
}

const std::vector<std::string> kTexturedPlane = {"textured_plane.gltf", "textured_plane.bin",
                                                 "textured_plane_checker.png"};

std::string zipOf(const std::vector<std::string>& names, const std::string& top) {
    std::vector<ZipEntry> entries;
    if (!top.empty()) entries.push_back({top + "/", "", false});
    for (const auto& n : names) entries.push_back({top.empty() ? n : top + "/" + n, readText(scenePath(n))});
    return buildZip(entries);
}

httplib::Result postZip(httplib::Client& c, const std::string& zip) {
    return c.Post("/api/v1/scenes", zip, "application/zip");
}

TEST(Upload, GltfFolderAsPartsOrZipIsPackedIntoOneGlbThatRendersLikeTheFolder) {
    auto dir = scratchDir("upload_folder");
    auto server = startServer(dir, {"--client-token", kToken});
    auto c = client(server.url, kToken);

    auto r = c->Post("/api/v1/scenes", folderParts(kTexturedPlane));
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 201) << r->body;
    const nlohmann::json scene = body(r);
    const Scene direct = loadScene(scenePath("textured_plane.gltf"));
    EXPECT_EQ(scene["format"], "glb");
    EXPECT_EQ(scene["triangles"], direct.triangleCount());
    EXPECT_EQ(scene["materials"], direct.materials.size());
    EXPECT_EQ(scene["cameras"], direct.cameras.size());
    EXPECT_EQ(scene["warnings"], nlohmann::json(direct.warnings));

    // One self-contained file for workers: it loads with no folder at all.
    auto file = c->Get(("/api/v1/scenes/" + std::string(scene["id"]) + "/file").c_str());
    ASSERT_EQ(file->status, 200);
    EXPECT_EQ(file->body.substr(0, 4), "glTF");
    const Scene packed = loadSceneFromMemory(
        std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(file->body.data()), file->body.size()), {});
    EXPECT_EQ(packed.triangleCount(), direct.triangleCount());
    // The image bytes are carried over as they are, not re-encoded.
    EXPECT_NE(file->body.find(readText(scenePath("textured_plane_checker.png"))), std::string::npos);

    // The same files in another order, and as zips (with and without a top folder):
    // the same scene, not stored again.
    auto again = c->Post("/api/v1/scenes", folderParts({kTexturedPlane[2], kTexturedPlane[0], kTexturedPlane[1]}));
    EXPECT_EQ(statusAndCode(again), "200");
    EXPECT_EQ(body(again)["id"], scene["id"]);
    for (const std::string top : {"", "textured_plane"}) {
        auto zipped = postZip(*c, zipOf(kTexturedPlane, top));
        EXPECT_EQ(statusAndCode(zipped), "200") << (zipped ? zipped->body : "");
        EXPECT_EQ(body(zipped)["id"], scene["id"]);
    }
    size_t stored = 0;
    for (const auto& e : std::filesystem::directory_iterator(server.dataDir / "scenes")) {
        EXPECT_EQ(e.path().extension(), ".glb") << e.path();  // no unpack folder is left
        ++stored;
    }
    EXPECT_EQ(stored, 1u);
    auto listed = body(c->Get("/api/v1/scenes"));
    ASSERT_EQ(listed["scenes"].size(), 1u);
    EXPECT_EQ(listed["scenes"][0]["id"], scene["id"]);

    // A zip of cornell_box.gltf + .bin is a second scene, with its own counts.
    auto cornell = postZip(*c, zipOf({"cornell_box.gltf", "cornell_box.bin"}, "box"));
    ASSERT_EQ(statusAndCode(cornell), "201");
    EXPECT_EQ(body(cornell)["triangles"], loadScene(scenePath("cornell_box.gltf")).triangleCount());

    // A worker renders the packed scene exactly as the CLI renders the folder.
    const nlohmann::json settings = tinySettings(3);
    const std::string job = submit(*c, scene["id"], settings);
    auto worker = startWorker(server.url, dir, "w1", kWorkerToken);
    ASSERT_TRUE(waitFor([&] { return jobState(*c, job) == "done"; }, 90s)) << worker->log() << server.log();
    auto exr = c->Get(("/api/v1/jobs/" + job + "/result.exr").c_str());
    ASSERT_EQ(exr->status, 200);
    std::ofstream(dir / "service.exr", std::ios::binary) << exr->body;
    std::ofstream(dir / "settings.json") << settings.dump();
    const std::string cmd = kBin + "/worker/photonfarm render " + scenePath("textured_plane.gltf").string() + " -o " +
                            (dir / "cli.exr").string() + " --settings " + (dir / "settings.json").string() +
                            " --quiet > " + (dir / "cli.log").string() + " 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << readText(dir / "cli.log");
    EXPECT_LT(relativeDifference(readImage(dir / "service.exr"), readImage(dir / "cli.exr")), 1e-4);
    worker->terminate();
}

TEST(Upload, AFileSetMustHoldOneSceneAndEveryUriInsideIt) {
    auto dir = scratchDir("upload_uris");
    auto server = startServer(dir, {"--client-token", kToken});
    auto c = client(server.url, kToken);
    nlohmann::json gltf = nlohmann::json::parse(readText(scenePath("cornell_box.gltf")));
    gltf["buffers"][0]["uri"] = "../outside.bin";
    httplib::MultipartFormDataItems outside = {{"file", gltf.dump(), "scene/box.gltf", ""},
                                               {"file", readText(scenePath("cornell_box.bin")), "outside.bin", ""}};
    auto r = c->Post("/api/v1/scenes", outside);
    EXPECT_EQ(statusAndCode(r), "422 invalid_scene");
    EXPECT_NE(r->body.find("../outside.bin"), std::string::npos) << r->body;

    gltf["buffers"][0]["uri"] = "missing.bin";
    r = postZip(*c, buildZip({{"box.gltf", gltf.dump()}}));
    EXPECT_EQ(statusAndCode(r), "422 invalid_scene");
    EXPECT_NE(r->body.find("missing.bin"), std::string::npos) << r->body;

    EXPECT_EQ(statusAndCode(c->Post("/api/v1/scenes", folderParts({"cornell_box.bin"}))), "422 no_scene_file");
    EXPECT_EQ(statusAndCode(c->Post("/api/v1/scenes", folderParts({"cornell_box.gltf", "textured_plane.gltf",
                                                                    "cornell_box.bin"}))),
              "422 several_scene_files");
    httplib::MultipartFormDataItems wrongPart = {{"scene", readText(scenePath("cornell_box.glb")), "a.glb", ""}};
    EXPECT_EQ(statusAndCode(c->Post("/api/v1/scenes", wrongPart)), "400 unknown_field");
    // A .glb among the parts is taken as it is.
    auto glb = c->Post("/api/v1/scenes", folderParts({"cornell_box.glb"}));
    EXPECT_EQ(statusAndCode(glb), "201");
    EXPECT_EQ(body(glb)["id"], body(c->Post("/api/v1/scenes", readText(scenePath("cornell_box.glb")),
                                            "model/gltf-binary"))["id"]);
}

TEST(Upload, HostileZipsGetAClear4xxWhileInflatingAndTheServerKeepsServing) {
    auto dir = scratchDir("upload_hostile");
    auto server = startServer(dir, {"--client-token", kToken, "--max-upload-mb", "32", "--max-unpacked-mb", "16",
                                    "--max-upload-entries", "50"});
    auto c = client(server.url, kToken);
    const std::string gltf = readText(scenePath("cornell_box.gltf")), bin = readText(scenePath("cornell_box.bin"));
    auto timed = [&](const std::string& zip) {
        const auto t0 = std::chrono::steady_clock::now();
        auto r = postZip(*c, zip);
        EXPECT_LT(std::chrono::steady_clock::now() - t0, 10s);
        return statusAndCode(r);
    };

    // 42.zip-style: 1 GiB of zeros would deflate to ~1 MB; 64 MiB here (64 KiB zipped).
    const std::string zeros(64u << 20, '\0');
    EXPECT_EQ(timed(buildZip({{"scene.gltf", gltf}, {"zeros.bin", zeros}})), "413 compression_ratio");
    // The declared size says 100 bytes; inflating finds out.
    std::mt19937 random(5);
    std::string chunk(16 << 10, '\0');
    for (char& ch : chunk) ch = char(random());
    std::string repeated;
    while (repeated.size() < (20u << 20)) repeated += chunk;  // compresses ~60:1, under the ratio
    const std::string lie = timed(buildZip({{"scene.gltf", gltf}, {"big.bin", repeated, true, false, 100u}}));
    EXPECT_TRUE(lie == "413 too_large" || lie == "422 invalid_zip") << lie;
    // Many entries under the ratio, past the total.
    std::vector<ZipEntry> many = {{"scene.gltf", gltf}};
    for (int i = 0; i < 20; ++i) many.push_back({"part" + std::to_string(i) + ".bin", repeated.substr(0, 1 << 20)});
    EXPECT_EQ(timed(buildZip(many)), "413 too_large");
    std::vector<ZipEntry> tooMany = {{"scene.gltf", gltf}};
    for (int i = 0; i < 60; ++i) tooMany.push_back({"f" + std::to_string(i) + ".txt", "x"});
    EXPECT_EQ(timed(buildZip(tooMany)), "413 too_many_files");

    for (const std::string name : {"../scene.gltf", "/etc/scene.gltf", "dir\\scene.gltf", "C:/scene.gltf",
                                   "a/../../scene.gltf", "a//scene.gltf", "./scene.gltf"})
        EXPECT_EQ(timed(buildZip({{name, gltf}, {"cornell_box.bin", bin}})), "422 invalid_path") << name;
    EXPECT_EQ(timed(buildZip({{"scene.gltf", gltf}, {"cornell_box.bin", bin}, {"cornell_box.bin", bin}})),
              "422 invalid_path");
    EXPECT_EQ(timed(buildZip({{"scene.gltf", gltf}, {"cornell_box.bin", "/etc/passwd", false, true}})), "422 symlink");
    const std::string inner = buildZip({{"scene.gltf", gltf}, {"cornell_box.bin", bin}});
    EXPECT_EQ(timed(buildZip({{"inner.zip", inner}})), "422 nested_archive");
    EXPECT_EQ(timed(buildZip({{"scene.gltf", gltf}, {"cornell_box.bin", bin}, {"data.dat", inner}})),
              "422 nested_archive");
    EXPECT_EQ(timed("PK\x03\x04 this is no zip at all"), "422 invalid_zip");
    std::string truncated = inner.substr(0, inner.size() - 30);
    EXPECT_EQ(timed(truncated), "422 invalid_zip");
    // Multipart file names follow the same rules.
    httplib::MultipartFormDataItems traversal = {{"file", gltf, "scene.gltf", ""},
                                                 {"file", bin, "../cornell_box.bin", ""}};
    EXPECT_EQ(statusAndCode(c->Post("/api/v1/scenes", traversal)), "422 invalid_path");

    // Still serving, nothing left behind, and a good zip is accepted.
    EXPECT_EQ(c->Get("/healthz")->status, 200);
    EXPECT_EQ(timed(buildZip({{"scene.gltf", gltf}, {"cornell_box.bin", bin}})), "201");
    for (const auto& e : std::filesystem::directory_iterator(server.dataDir / "scenes"))
        EXPECT_EQ(e.path().extension(), ".glb") << e.path();
}

}  // namespace
}  // namespace pf::test
