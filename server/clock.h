// Time as the server sees it. Everything that waits or expires (leases, the sweeper)
// takes a Clock&, so tests move time by hand with ManualClock (STYLE.md rule 13).
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>

namespace pf::server {

class Clock {
public:
    virtual ~Clock() = default;
    // Milliseconds since the Unix epoch; stored in SQLite, so it survives restarts.
    virtual int64_t nowMs() const = 0;
};

class SystemClock final : public Clock {
public:
    int64_t nowMs() const override {
        using namespace std::chrono;
        return duration_cast<milliseconds>(system_clock::now().time_since_epoch()).count();
    }
};

class ManualClock final : public Clock {
public:
    explicit ManualClock(int64_t startMs = 1'700'000'000'000) : m_now(startMs) {}
    int64_t nowMs() const override { return m_now.load(); }
    void advanceMs(int64_t ms) { m_now += ms; }

private:
    std::atomic<int64_t> m_now;
};

}  // namespace pf::server
