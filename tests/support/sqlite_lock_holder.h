// A second connection to a store's SQLite file that holds the write lock (BEGIN
// IMMEDIATE), as an operator's sqlite3 shell or a backup would, until release(), a
// timed release, or its end. For the busy-store tests (store/busy_retry.h).
#pragma once

#include <sqlite3.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <thread>

#include <gtest/gtest.h>

namespace pf::test {

class SqliteLockHolder {
public:
    explicit SqliteLockHolder(const std::filesystem::path& file) {
        EXPECT_EQ(sqlite3_open(file.c_str(), &m_db), SQLITE_OK);
        sqlite3_busy_timeout(m_db, 10'000);  // the server may hold the lock for a moment
        EXPECT_EQ(sqlite3_exec(m_db, "BEGIN IMMEDIATE", nullptr, nullptr, nullptr), SQLITE_OK);
    }
    ~SqliteLockHolder() {
        if (m_thread.joinable()) m_thread.join();
        release();
        sqlite3_close(m_db);
    }
    SqliteLockHolder(const SqliteLockHolder&) = delete;
    SqliteLockHolder& operator=(const SqliteLockHolder&) = delete;

    void release() {
        if (m_held.exchange(false)) sqlite3_exec(m_db, "COMMIT", nullptr, nullptr, nullptr);
    }
    void releaseAfter(std::chrono::milliseconds delay) {
        m_thread = std::thread([this, delay] {
            std::this_thread::sleep_for(delay);
            release();
        });
    }

private:
    sqlite3* m_db = nullptr;
    std::atomic<bool> m_held{true};
    std::thread m_thread;
};

}  // namespace pf::test
