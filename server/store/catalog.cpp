#include "store/catalog.h"

#include "store/ids.h"

namespace pf::server {

bool Catalog::addScene(const SceneRecord& s) {
    return m_db.execute("INSERT OR IGNORE INTO scenes(id, format, bytes, triangles, materials, lights, cameras, "
                        "warnings, created_ms) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)",
                        {s.id, s.format, s.bytes, int64_t(s.triangles), int64_t(s.materials), int64_t(s.lights),
                         int64_t(s.cameras), nlohmann::json(s.warnings).dump(), m_clock.nowMs()}) > 0;
}

std::optional<SceneRecord> Catalog::scene(const std::string& id) {
    std::lock_guard lock(m_db.mutex());
    Statement s = m_db.prepare("SELECT id, format, bytes, triangles, materials, lights, cameras, warnings, created_ms "
                               "FROM scenes WHERE id = ?");
    s.bind(1, id);
    if (!s.step()) return std::nullopt;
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

WorkerRecord Catalog::addWorker(WorkerRecord w) {
    w.id = newWorkerId();
    w.registeredMs = w.lastSeenMs = m_clock.nowMs();
    m_db.execute("INSERT INTO workers(id, name, egl_device, gl_renderer, software, registered_ms, last_seen_ms) "
                 "VALUES (?, ?, ?, ?, ?, ?, ?)",
                 {w.id, w.name, w.eglDevice, w.glRenderer, int64_t(w.software), w.registeredMs, w.lastSeenMs});
    return w;
}

namespace {

const char* kWorkerColumns = "id, name, egl_device, gl_renderer, software, registered_ms, last_seen_ms, failures, "
                             "consecutive_failures, quarantined_until_ms";

WorkerRecord readWorker(const Statement& s) {
    WorkerRecord w{s.text(0), s.text(1), s.text(2), s.text(3), s.integer(4) != 0,
                   s.integer(5), s.integer(6), int(s.integer(7))};
    w.consecutiveFailures = int(s.integer(8));
    if (!s.isNull(9)) w.quarantinedUntilMs = s.integer(9);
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
