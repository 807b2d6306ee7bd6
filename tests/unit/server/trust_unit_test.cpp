// The trust pieces without a server: job owners and limits in the state machine, the
// rules for upload file names, the canonical hash of a file set, and .gltf → .glb
// packing (checked by loading the result with the engine's loader).
#include <gtest/gtest.h>

#include "handlers/api_error.h"
#include "job_state_machine.h"
#include "scene/gltf_loader.h"
#include "store/catalog.h"
#include "store/database.h"
#include "support/child_process.h"
#include "support/test_paths.h"
#include "uploads/glb_packer.h"
#include "uploads/upload_files.h"

namespace pf::server {
namespace {

using test::readText;

TEST(JobOwners, ListsAndLimitsAreByOwnerAndTheQueueLimitIsGlobal) {
    const auto dir = test::scratchDir("job_owners");
    ManualClock clock;
    Database db(dir / "photonfarm.db");
    Catalog catalog(db, clock);
    JobStateMachine jobs(db, clock, {10'000, 3});
    SceneRecord s;
    s.id = std::string(64, 'b');
    s.format = "glb";
    catalog.addScene(s);
    auto make = [&](const std::string& owner, int maxActive, int maxQueued, const std::string& key = "") {
        NewJob n{s.id, "j", 0, {{"passes", 1}}, 1, key};
        n.owner = owner;
        n.maxActiveForOwner = maxActive;
        n.maxQueued = maxQueued;
        return jobs.create(n);
    };
    EXPECT_EQ(make("alice", 2, 10, "k").first.owner, "alice");
    make("alice", 2, 10);
    EXPECT_THROW(make("alice", 2, 10), JobLimitError);
    EXPECT_FALSE(make("alice", 2, 10, "k").second) << "a replayed key is not a new job, so not over the limit";
    make("bob", 2, 3);
    try {
        make("bob", 2, 3);
        ADD_FAILURE() << "the queue is full";
    } catch (const JobLimitError& e) {
        EXPECT_TRUE(e.queueFull);
    }
    EXPECT_EQ(jobs.list(std::nullopt, 10, 0, "alice").size(), 2u);
    EXPECT_EQ(jobs.list(std::nullopt, 10, 0, "bob").size(), 1u);
    EXPECT_EQ(jobs.list(std::nullopt, 10, 0).size(), 3u);
    catalog.addSceneOwner(s.id, "alice");
    EXPECT_TRUE(catalog.sceneOwnedBy(s.id, "alice"));
    EXPECT_FALSE(catalog.sceneOwnedBy(s.id, "bob"));
    EXPECT_EQ(catalog.scenes("bob", 10, 0).size(), 0u);
    EXPECT_EQ(catalog.scenes("", 10, 0).size(), 1u);
}

TEST(UploadFiles, NamesOutsideTheFolderAreRefusedAndTheHashIgnoresOrder) {
    for (const char* bad : {"", "/a.gltf", "../a.gltf", "a/../b", "a\\b", "C:/a", "c:a", "a//b", "./a", "a/", "a\nb"})
        EXPECT_THROW(checkUploadPath(bad), ApiError) << bad;
    for (const char* good : {"a.gltf", "textures/wood.png", "x..y.bin", ".hidden/a.bin", "a b.png"})
        EXPECT_EQ(checkUploadPath(good), good);
    UnpackLimits limits{100, 3, 10};
    std::vector<UploadFile> files;
    addUploadFile(files, "top/a.gltf", "{}", limits);
    addUploadFile(files, "top/b.bin", "xyz", limits);
    EXPECT_THROW(addUploadFile(files, "top/b.bin", "again", limits), ApiError);
    EXPECT_THROW(addUploadFile(files, "top/c.bin", std::string(200, 'x'), limits), ApiError);
    const std::string hash = canonicalUploadHash(files);
    std::reverse(files.begin(), files.end());
    EXPECT_EQ(canonicalUploadHash(files), hash);
    stripCommonTopFolder(files);
    EXPECT_EQ(files[0].path, "b.bin");
    EXPECT_NE(canonicalUploadHash(files), hash) << "paths are part of the hash";
}

TEST(GlbPacker, AFolderSceneBecomesOneGlbWithTheSameSceneAndImageBytes) {
    const auto dir = test::sourceDir() / "scenes";
    const std::string gltf = readText(dir / "textured_plane.gltf");
    const std::string glb = packGlb(gltf, [&](const std::string& uri) -> std::optional<std::string> {
        if (uri.find('/') != std::string::npos) return std::nullopt;
        return readText(dir / uri);
    });
    ASSERT_EQ(glb.substr(0, 4), "glTF");
    const Scene packed =
        loadSceneFromMemory(std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(glb.data()), glb.size()), {});
    const Scene folder = loadScene(dir / "textured_plane.gltf");
    EXPECT_EQ(packed.triangleCount(), folder.triangleCount());
    EXPECT_EQ(packed.materials.size(), folder.materials.size());
    EXPECT_EQ(packed.warnings, folder.warnings);
    EXPECT_NE(glb.find(readText(dir / "textured_plane_checker.png")), std::string::npos);
    EXPECT_THROW(packGlb(gltf, [](const std::string&) { return std::nullopt; }), ApiError);
}

}  // namespace
}  // namespace pf::server
