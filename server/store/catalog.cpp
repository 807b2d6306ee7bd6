#include "store/catalog.h"

#include "store/ids.h"

namespace pf::server {

bool Catalog::addScene(const SceneRecord& s) {
    return m_db.execute("INSERT OR IGNORE INTO scenes(id, format, bytes, triangles, materials, lights, cameras, "
                        "warnings, created_ms) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)",
                        {s.id, s.format, s.bytes, int64_t(s.triangles), int64_t(s.materials), int64_t(s.lights),
                         int64_t(s.cameras), nlohmann::json(s.warnings).dump(), m_clock.nowMs()}) > 0;
}

namespace {

const char* kSceneColumns = "id, format, bytes, triangles, materials, lights, cameras, warnings, created_ms";

SceneRecord readScene(const Statement& s) {
    SceneRecord r;
    r.id = s.text(0);
    r.format = s.text(1);
    r.bytes = s.integer(2);
    r.triangles = int(s.integer(3));
    r.materials = int(s.integer(4));
    r.lights = int(s.integer(5));
    r.cameras = int(s.integer(6));
    r.warnings = nlohmann::json::parse(s.text(7)).get<std::vector<std::string>>();
    r.createdMs = s.integer(8);
    return r;
}

}  // namespace

std::optional<SceneRecord> Catalog::scene(const std::string& id) {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare(std::string("SELECT ") + kSceneColumns + " FROM scenes WHERE id = ?");
    s.bind(1, id);
    if (!s.step()) return std::nullopt;
    return readScene(s);
}

void Catalog::addSceneOwner(const std::string& sceneId, const std::string& owner) {
    m_db.execute("INSERT OR IGNORE INTO scene_owners(scene_id, owner, created_ms) VALUES (?, ?, ?)",
                 {sceneId, owner, m_clock.nowMs()});
}

bool Catalog::sceneOwnedBy(const std::string& sceneId, const std::string& owner) {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare("SELECT 1 FROM scene_owners WHERE scene_id = ? AND owner = ?");
    s.bind(1, sceneId).bind(2, owner);
    return s.step();
}

std::vector<SceneRecord> Catalog::scenes(const std::string& owner, int limit, int offset) {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare(std::string("SELECT ") + kSceneColumns +
                               " FROM scenes WHERE ? = '' OR id IN (SELECT scene_id FROM scene_owners WHERE owner = ?) "
                               "ORDER BY created_ms DESC, id LIMIT ? OFFSET ?");
    s.bind(1, owner).bind(2, owner).bind(3, int64_t(limit)).bind(4, int64_t(offset));
    std::vector<SceneRecord> out;
    while (s.step()) out.push_back(readScene(s));
    return out;
}

std::optional<std::string> Catalog::sceneOfUpload(const std::string& uploadHash) {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare("SELECT scene_id FROM scene_uploads WHERE upload_hash = ?");
    s.bind(1, uploadHash);
    if (!s.step()) return std::nullopt;
    return s.text(0);
}

void Catalog::addSceneUpload(const std::string& uploadHash, const std::string& sceneId) {
    m_db.execute("INSERT OR IGNORE INTO scene_uploads(upload_hash, scene_id) VALUES (?, ?)", {uploadHash, sceneId});
}

WorkerRecord Catalog::addWorker(WorkerRecord w) {
    w.id = newWorkerId();
    w.registeredMs = w.lastSeenMs = m_clock.nowMs();
    m_db.execute("INSERT INTO workers(id, name, egl_device, gl_renderer, software, registered_ms, last_seen_ms, "
                 "token_group) VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
                 {w.id, w.name, w.eglDevice, w.glRenderer, int64_t(w.software), w.registeredMs, w.lastSeenMs, w.group});
    return w;
}

namespace {

const char* kWorkerColumns = "id, name, egl_device, gl_renderer, software, registered_ms, last_seen_ms, failures, "
                             "consecutive_failures, quarantined_until_ms, token_group";

WorkerRecord readWorker(const Statement& s) {
    WorkerRecord w{s.text(0), s.text(1), s.text(2), s.text(3), s.integer(4) != 0,
                   s.integer(5), s.integer(6), int(s.integer(7))};
    w.consecutiveFailures = int(s.integer(8));
    if (!s.isNull(9)) w.quarantinedUntilMs = s.integer(9);
    w.group = s.text(10);
    return w;
}

}  // namespace

std::optional<WorkerRecord> Catalog::worker(const std::string& id) {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare(std::string("SELECT ") + kWorkerColumns + " FROM workers WHERE id = ?");
    s.bind(1, id);
    if (!s.step()) return std::nullopt;
    return readWorker(s);
}

std::vector<WorkerRecord> Catalog::workers() {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare(std::string("SELECT ") + kWorkerColumns +
                               " FROM workers ORDER BY registered_ms DESC, id LIMIT 1000");
    std::vector<WorkerRecord> out;
    while (s.step()) out.push_back(readWorker(s));
    return out;
}

int Catalog::workerCount() {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare("SELECT COUNT(*) FROM workers");
    s.step();
    return int(s.integer(0));
}

}  // namespace pf::server
