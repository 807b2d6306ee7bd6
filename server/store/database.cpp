#include "store/database.h"

#include <cerrno>

namespace pf::server {

bool StoreError::unwritable() const {
    const int primary = m_code & 0xff;
    return primary == SQLITE_FULL || primary == SQLITE_IOERR || primary == SQLITE_READONLY || m_errno == ENOSPC ||
           m_errno == EDQUOT || m_errno == EIO || m_errno == EROFS;
}
namespace {

// Schema migrations, in order; the migrations table records which ran. Append only:
// a released migration is never edited, a change is a new entry.
const char* const kMigrations[] = {
    // 1: the first schema.
    R"sql(
    CREATE TABLE scenes (
        id TEXT PRIMARY KEY,            -- hex SHA-256 of the uploaded bytes
        format TEXT NOT NULL,           -- glb | gltf
        bytes INTEGER NOT NULL,
        triangles INTEGER NOT NULL,
        materials INTEGER NOT NULL,
        lights INTEGER NOT NULL,
        cameras INTEGER NOT NULL,
        warnings TEXT NOT NULL,         -- JSON array of strings
        created_ms INTEGER NOT NULL);
    CREATE TABLE workers (
        id TEXT PRIMARY KEY,
        name TEXT NOT NULL,
        egl_device TEXT NOT NULL,
        gl_renderer TEXT NOT NULL,
        software INTEGER NOT NULL,
        registered_ms INTEGER NOT NULL,
        last_seen_ms INTEGER NOT NULL,
        failures INTEGER NOT NULL DEFAULT 0);
    CREATE TABLE jobs (
        id TEXT PRIMARY KEY,
        seq INTEGER NOT NULL UNIQUE,    -- creation order, for listing and fairness
        scene_id TEXT NOT NULL REFERENCES scenes(id),
        name TEXT NOT NULL,
        priority INTEGER NOT NULL,
        settings TEXT NOT NULL,         -- RenderSettings::toJson()
        state TEXT NOT NULL,            -- queued|leased|running|done|failed|cancelled
        passes_done INTEGER NOT NULL DEFAULT 0,
        passes_total INTEGER NOT NULL,
        error_estimate REAL,
        checkpoint_passes INTEGER NOT NULL DEFAULT 0,
        failures INTEGER NOT NULL DEFAULT 0,
        error_message TEXT,
        worker_id TEXT,
        idempotency_key TEXT UNIQUE,
        has_preview INTEGER NOT NULL DEFAULT 0,
        has_result INTEGER NOT NULL DEFAULT 0,
        created_ms INTEGER NOT NULL,
        started_ms INTEGER,
        finished_ms INTEGER,
        updated_ms INTEGER NOT NULL);
    CREATE INDEX jobs_queue ON jobs(state, priority DESC, seq);
    CREATE TABLE leases (
        id TEXT PRIMARY KEY,
        job_id TEXT NOT NULL,
        worker_id TEXT NOT NULL,
        state TEXT NOT NULL,            -- active|expired|released|done|failed|cancelled
        start_pass INTEGER NOT NULL,    -- the checkpoint it resumes from (0: none)
        created_ms INTEGER NOT NULL,
        expires_ms INTEGER NOT NULL);
    CREATE INDEX leases_active ON leases(state, expires_ms);
    CREATE TABLE events (
        id INTEGER PRIMARY KEY AUTOINCREMENT,  -- the SSE id: increasing, never reused
        job_id TEXT NOT NULL,
        type TEXT NOT NULL,             -- state|progress|tile
        data TEXT NOT NULL,             -- JSON
        created_ms INTEGER NOT NULL);
    CREATE INDEX events_job ON events(job_id, id);
    )sql",
    // 2: batches (one job per frame), job labels, fair leasing across batches, and
    // worker quarantine after repeated failures.
    R"sql(
    CREATE TABLE batches (
        id TEXT PRIMARY KEY,
        seq INTEGER NOT NULL UNIQUE,    -- creation order, for listing
        scene_id TEXT NOT NULL REFERENCES scenes(id),
        name TEXT NOT NULL,
        priority INTEGER NOT NULL,
        labels TEXT NOT NULL,           -- JSON object of strings
        settings TEXT NOT NULL,         -- the request's settings, before each frame's override
        frames INTEGER NOT NULL,
        idempotency_key TEXT UNIQUE,
        cancelled_ms INTEGER,
        created_ms INTEGER NOT NULL,
        -- Its jobs added up, kept by the state machine with every change, so a frame's
        -- progress event costs O(1) however big the batch: jobs by state, passes done
        -- (a done frame counts all its passes), first start, last finish.
        n_queued INTEGER NOT NULL DEFAULT 0,
        n_leased INTEGER NOT NULL DEFAULT 0,
        n_running INTEGER NOT NULL DEFAULT 0,
        n_done INTEGER NOT NULL DEFAULT 0,
        n_failed INTEGER NOT NULL DEFAULT 0,
        n_cancelled INTEGER NOT NULL DEFAULT 0,
        passes_done INTEGER NOT NULL DEFAULT 0,
        passes_total INTEGER NOT NULL DEFAULT 0,
        started_ms INTEGER,
        finished_ms INTEGER);
    ALTER TABLE jobs ADD COLUMN batch_id TEXT;
    ALTER TABLE jobs ADD COLUMN frame INTEGER;
    ALTER TABLE jobs ADD COLUMN labels TEXT NOT NULL DEFAULT '{}';
    -- leaseNext walks the batches with queued work at the top priority and takes each
    -- one's oldest queued job (jobs_queue_batch; batch_id NULL: jobs outside a batch),
    -- and counts a batch's active jobs (jobs_batch): O(batches · log jobs), not O(jobs).
    CREATE INDEX jobs_queue_batch ON jobs(state, priority, batch_id, seq);
    CREATE INDEX jobs_batch ON jobs(batch_id, state, frame);
    ALTER TABLE workers ADD COLUMN consecutive_failures INTEGER NOT NULL DEFAULT 0;
    ALTER TABLE workers ADD COLUMN quarantined_until_ms INTEGER;
    )sql",
    // 3: owners and upload sets (trust): every job and every scene upload records the named
    // client that made it (jobs made before this migration belong to client "default");
    // a .gltf upload with its files is remembered by the hash of its canonical file list,
    // so the same folder uploaded again answers the scene it was packed into.
    R"sql(
    ALTER TABLE jobs ADD COLUMN owner TEXT NOT NULL DEFAULT 'default';
    CREATE INDEX jobs_owner ON jobs(owner, state);
    CREATE TABLE scene_owners (
        scene_id TEXT NOT NULL REFERENCES scenes(id),
        owner TEXT NOT NULL,
        created_ms INTEGER NOT NULL,
        PRIMARY KEY (scene_id, owner));
    INSERT INTO scene_owners(scene_id, owner, created_ms) SELECT id, 'default', created_ms FROM scenes;
    ALTER TABLE batches ADD COLUMN owner TEXT NOT NULL DEFAULT 'default';
    CREATE TABLE scene_uploads (
        upload_hash TEXT PRIMARY KEY,   -- hex SHA-256 of the sorted "path sha256" lines
        scene_id TEXT NOT NULL REFERENCES scenes(id));
    )sql",
    // 4: worker groups (worker token scope): every worker records the group of the token
    // that registered it (workers before this migration: group "default", the bare
    // token's), and revoked worker tokens are remembered by their SHA-256, never the
    // token itself, so a restart with the same flags keeps them revoked.
    R"sql(
    ALTER TABLE workers ADD COLUMN token_group TEXT NOT NULL DEFAULT 'default';
    CREATE TABLE revoked_worker_tokens (
        fingerprint TEXT PRIMARY KEY,   -- hex SHA-256 of the token
        token_group TEXT NOT NULL,
        revoked_ms INTEGER NOT NULL);
    )sql",
    // 5: interactive jobs (issue 15): the client steers the camera; the newest camera
    // is kept (each move overwrites it) with its version, so a worker that takes over
    // a dead one's lease starts from the last camera.
    R"sql(
    ALTER TABLE jobs ADD COLUMN interactive INTEGER NOT NULL DEFAULT 0;
    ALTER TABLE jobs ADD COLUMN camera TEXT;              -- CameraUpdate JSON; NULL: the settings' camera
    ALTER TABLE jobs ADD COLUMN camera_version INTEGER NOT NULL DEFAULT 0;
    )sql",
};

}  // namespace

Statement::Statement(sqlite3* db, BusyRetry& retry, const std::string& sql) : m_db(db), m_retry(retry), m_sql(sql) {
    // Preparing reads the schema, which a busy store can refuse too.
    const int rc = m_retry.run([&] {
        sqlite3_finalize(m_stmt);
        m_stmt = nullptr;
        return sqlite3_prepare_v2(db, sql.c_str(), -1, &m_stmt, nullptr);
    });
    if (rc != SQLITE_OK)
        throw StoreError("Statement: prepare failed: " + std::string(sqlite3_errmsg(db)) + " in: " + sql,
                         sqlite3_extended_errcode(db));
}

Statement::~Statement() { sqlite3_finalize(m_stmt); }

Statement& Statement::bind(int index, const SqlValue& value) {
    int rc = SQLITE_OK;
    if (std::holds_alternative<std::nullptr_t>(value)) rc = sqlite3_bind_null(m_stmt, index);
    else if (auto* i = std::get_if<int64_t>(&value)) rc = sqlite3_bind_int64(m_stmt, index, *i);
    else if (auto* d = std::get_if<double>(&value)) rc = sqlite3_bind_double(m_stmt, index, *d);
    else {
        const auto& s = std::get<std::string>(value);
        rc = sqlite3_bind_text(m_stmt, index, s.data(), int(s.size()), SQLITE_TRANSIENT);
    }
    if (rc != SQLITE_OK) throw StoreError("Statement: bind failed: " + std::string(sqlite3_errmsg(m_db)), rc);
    return *this;
}

bool Statement::step() {
    // Busy before the first row: the statement did nothing yet, so it is reset and run again.
    const int rc = m_gaveRows ? sqlite3_step(m_stmt) : m_retry.run([this] {
        const int r = sqlite3_step(m_stmt);
        if (BusyRetry::isBusy(r)) sqlite3_reset(m_stmt);
        return r;
    });
    if (rc == SQLITE_ROW) {
        m_gaveRows = true;
        return true;
    }
    if (rc == SQLITE_DONE) return false;
    throw StoreError("Statement: " + std::string(sqlite3_errmsg(m_db)) + " in: " + m_sql,
                     sqlite3_extended_errcode(m_db));
}

bool Statement::isNull(int c) const { return sqlite3_column_type(m_stmt, c) == SQLITE_NULL; }
int64_t Statement::integer(int c) const { return sqlite3_column_int64(m_stmt, c); }
double Statement::real(int c) const { return sqlite3_column_double(m_stmt, c); }
std::string Statement::text(int c) const {
    const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(m_stmt, c));
    return p ? std::string(p, size_t(sqlite3_column_bytes(m_stmt, c))) : std::string();
}

Database::Database(const std::filesystem::path& file, BusyRetry::Policy busy, const Clock& clock)
    : m_busy(busy, clock) {
    const int flags = SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX;
    if (sqlite3_open_v2(file.c_str(), &m_db, flags, nullptr) != SQLITE_OK) {
        std::string why = m_db ? sqlite3_errmsg(m_db) : "out of memory";
        sqlite3_close(m_db);
        throw StoreError("Database: cannot open " + file.string() + ": " + why);
    }
    sqlite3_extended_result_codes(m_db, 1);
    sqlite3_busy_timeout(m_db, busy.sqliteTimeoutMs);
    exec("PRAGMA journal_mode=WAL");
    // NORMAL in WAL mode: a committed transaction survives a killed process (the WAL
    // is in the OS cache); only a power loss may drop the last ones.
    exec("PRAGMA synchronous=NORMAL");
    exec("PRAGMA foreign_keys=ON");
    migrate();
}

Database::~Database() { sqlite3_close(m_db); }

void Database::exec(const std::string& sql) {
    // BEGIN IMMEDIATE and COMMIT are where a second writer is met: either did nothing
    // when busy, so it is run again.
    std::string why;
    const int rc = m_busy.run([&] {
        char* err = nullptr;
        const int r = sqlite3_exec(m_db, sql.c_str(), nullptr, nullptr, &err);
        why = err ? err : "unknown error";
        sqlite3_free(err);
        return r;
    });
    if (rc != SQLITE_OK)
        throw StoreError("Database::exec(): " + why + " in: " + sql.substr(0, 80), sqlite3_extended_errcode(m_db));
}

int Database::execute(const std::string& sql, const std::vector<SqlValue>& params) {
    std::lock_guard lock(m_mutex);
    Statement s = prepare(sql);
    for (size_t i = 0; i < params.size(); ++i) s.bind(int(i) + 1, params[i]);
    s.run();
    return sqlite3_changes(m_db);
}

int Database::latestSchemaVersion() { return int(std::size(kMigrations)); }

int Database::schemaVersion() {
    std::lock_guard lock(m_mutex);
    Statement s = prepare("SELECT COALESCE(MAX(version), 0) FROM migrations");
    s.step();
    return int(s.integer(0));
}

std::string Database::journalMode() {
    std::lock_guard lock(m_mutex);
    Statement s = prepare("PRAGMA journal_mode");
    s.step();
    return s.text(0);
}

void Database::migrate() {
    exec("CREATE TABLE IF NOT EXISTS migrations (version INTEGER PRIMARY KEY, applied_ms INTEGER NOT NULL)");
    const int have = schemaVersion();
    const int want = int(std::size(kMigrations));
    for (int v = have + 1; v <= want; ++v) {
        Transaction t(*this);
        exec(kMigrations[v - 1]);
        execute("INSERT INTO migrations(version, applied_ms) VALUES (?, strftime('%s','now') * 1000)", {int64_t(v)});
        t.commit();
    }
}

Transaction::Transaction(Database& db) : m_db(db), m_lock(db.mutex()) { m_db.exec("BEGIN IMMEDIATE"); }

Transaction::~Transaction() {
    if (!m_done) {
        try {
            m_db.exec("ROLLBACK");
        } catch (...) {
        }
    }
}

void Transaction::commit() {
    m_db.exec("COMMIT");
    m_done = true;
}

}  // namespace pf::server
