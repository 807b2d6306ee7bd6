// SQLite behind a small RAII layer: one connection in WAL mode with a busy timeout,
// prepared statements with positional binding, transactions as scope guards, and a
// versioned schema applied by migrations (migrations.cpp). Failures raise StoreError
// with SQLite's message and the statement that failed.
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

namespace pf::server {

class StoreError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

using SqlValue = std::variant<std::nullptr_t, int64_t, double, std::string>;

class Statement {
public:
    Statement(sqlite3* db, const std::string& sql);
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
    sqlite3_stmt* m_stmt = nullptr;
    std::string m_sql;
};

class Database {
public:
    // Opens (creating) the file, sets WAL, synchronous=NORMAL, foreign keys and the busy
    // timeout, then applies any migration the file has not seen.
    explicit Database(const std::filesystem::path& file, int busyTimeoutMs = 5000);
    ~Database();
    Database(const Database&) = delete;
    Database& operator=(const Database&) = delete;

    Statement prepare(const std::string& sql) { return Statement(m_db, sql); }
    void exec(const std::string& sql);
    // Runs sql with the parameters; returns how many rows it changed.
    int execute(const std::string& sql, const std::vector<SqlValue>& params = {});
    int schemaVersion();
    static int latestSchemaVersion();  // how many migrations this build has
    std::string journalMode();

    // Serialises all use of the connection; a Transaction holds it.
    std::recursive_mutex& mutex() { return m_mutex; }

private:
    void migrate();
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
