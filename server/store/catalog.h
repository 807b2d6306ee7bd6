// The records that are not job state: uploaded scenes and registered workers.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/clock.h"
#include "store/database.h"

namespace pf::server {

struct SceneRecord {
    std::string id, format;  // id: hex SHA-256; format: glb | gltf
    int64_t bytes = 0;
    int triangles = 0, materials = 0, lights = 0, cameras = 0;
    std::vector<std::string> warnings;
    int64_t createdMs = 0;
};

struct WorkerRecord {
    std::string id, name, eglDevice, glRenderer;
    bool software = false;
    int64_t registeredMs = 0, lastSeenMs = 0;
    int failures = 0;
    int consecutiveFailures = 0;                 // failed leases in a row (a success resets it)
    std::optional<int64_t> quarantinedUntilMs;   // set once it reached the failure limit
    std::string group = "default";               // the group of the worker token that registered it
};

class Catalog {
public:
    Catalog(Database& db, const Clock& clock) : m_db(db), m_clock(clock) {}

    // Inserts unless a scene with the id exists; returns true when it was new.
    bool addScene(const SceneRecord& scene);
    std::optional<SceneRecord> scene(const std::string& id);
    // Scenes are shared by content, but each client sees only those it uploaded.
    void addSceneOwner(const std::string& sceneId, const std::string& owner);
    bool sceneOwnedBy(const std::string& sceneId, const std::string& owner);
    // Newest first; owner empty: every client's.
    std::vector<SceneRecord> scenes(const std::string& owner, int limit, int offset);
    // The scene a file set (canonicalUploadHash) was packed into before.
    std::optional<std::string> sceneOfUpload(const std::string& uploadHash);
    void addSceneUpload(const std::string& uploadHash, const std::string& sceneId);

    WorkerRecord addWorker(WorkerRecord worker);
    std::optional<WorkerRecord> worker(const std::string& id);
    int workerCount();
    std::vector<WorkerRecord> workers();  // by registration, newest first

private:
    Database& m_db;
    const Clock& m_clock;
};

}  // namespace pf::server
