// SQLite behind a small RAII layer: one connection in WAL mode with a busy timeout,
// prepared statements with positional binding, transactions as scope guards, and a
// versioned schema applied by migrations (the list in database.cpp). Failures raise
// StoreError with SQLite's message, its result code and the statement that failed; a
// busy or locked answer is retried first (store/busy_retry.h).
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <filesystem>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "store/busy_retry.h"

namespace pf::server {

// A failure of the store: SQLite's (with its extended result code) or of a file of the
// data directory (with errno).
class StoreError : public std::runtime_error {
public:
    explicit StoreError(const std::string& what, int sqliteCode = 0, int errnoValue = 0)
        : std::runtime_error(what), m_code(sqliteCode), m_errno(errnoValue) {}
    int sqliteCode() const { return m_code; }  // 0: not from SQLite
    int errnoValue() const { return m_errno; }  // 0: not from a system call
    // Another connection held the lock past every retry: try again later (503).
    bool busy() const { return BusyRetry::isBusy(m_code); }
    // The data directory cannot be written now: full (SQLITE_FULL, ENOSPC, EDQUOT), an
    // I/O error (SQLITE_IOERR, EIO) or read-only (SQLITE_READONLY, EROFS). Nothing was
    // changed (transactions roll back, files are replaced whole or not at all), and the
    // same request succeeds once the disk is writable again (507, server/router.cpp).
    bool unwritable() const;

private:
    int m_code, m_errno;
};

using SqlValue = std::variant<std::nullptr_t, int64_t, double, std::string>;

class Statement {
public:
    Statement(sqlite3* db, BusyRetry& retry, const std::string& sql);
    ~Statement();
    Statement(const Statement&) = delete;
    Statement& operator=(const Statement&) = delete;

    Statement& bind(int index, const SqlValue& value);  // 1-based, as SQLite counts
    bool step();                                        // true while a row is ready
    void run() { while (step()) {} }

    bool isNull(int column) const;
    int64_t integer(int column) const;
    double real(int column) const;
    std::string text(int column) const;

private:
    sqlite3* m_db;
    BusyRetry& m_retry;
    sqlite3_stmt* m_stmt = nullptr;
    std::string m_sql;
    bool m_gaveRows = false;  // a busy answer after a row cannot be retried
};

class Database {
public:
    // Opens (creating) the file, sets WAL, synchronous=NORMAL, foreign keys and the busy
    // timeout, then applies any migration the file has not seen.
    // clock: what a busy statement's back-off waits on (busy_retry.h).
    explicit Database(const std::filesystem::path& file, BusyRetry::Policy busy = {},
                      const Clock& clock = steadyClock());
    ~Database();
    Database(const Database&) = delete;
    Database& operator=(const Database&) = delete;

    Statement prepare(const std::string& sql) { return Statement(m_db, m_busy, sql); }
    void exec(const std::string& sql);
    // Runs sql with the parameters; returns how many rows it changed.
    int execute(const std::string& sql, const std::vector<SqlValue>& params = {});
    int schemaVersion();
    static int latestSchemaVersion();  // how many migrations this build has
    std::string journalMode();

    // Serialises all use of the connection; a Transaction holds it.
    std::recursive_mutex& mutex() { return m_mutex; }
    BusyRetry::Stats busyStats() const { return m_busy.stats(); }

private:
    void migrate();
    BusyRetry m_busy;
    sqlite3* m_db = nullptr;
    std::recursive_mutex m_mutex;
};

// BEGIN IMMEDIATE on construction, ROLLBACK on destruction unless commit() ran.
class Transaction {
public:
    explicit Transaction(Database& db);
    ~Transaction();
    void commit();

private:
    Database& m_db;
    std::unique_lock<std::recursive_mutex> m_lock;
    bool m_done = false;
};

}  // namespace pf::server
