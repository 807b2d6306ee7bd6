// Time as photonfarm sees it. Everything that waits or expires (leases, the sweeper,
// the worker's heartbeats and back-offs) takes a Clock&, so tests move time by hand
// with ManualClock (STYLE.md rule 13) instead of sleeping.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <thread>

namespace pf {

class Clock {
public:
    virtual ~Clock() = default;
    // Milliseconds since the clock's epoch. SystemClock: the Unix epoch (stored in
    // SQLite, so it survives restarts); SteadyClock: an arbitrary start.
    virtual int64_t nowMs() const = 0;
    // Blocks for ms milliseconds (ManualClock: moves its time on instead).
    virtual void sleepMs(int64_t ms) const {
        if (ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(ms));
    }
};

class SystemClock final : public Clock {
public:
    int64_t nowMs() const override {
        using namespace std::chrono;
        return duration_cast<milliseconds>(system_clock::now().time_since_epoch()).count();
    }
};

// Never jumps with the wall clock: for durations (how long since a heartbeat was confirmed).
class SteadyClock final : public Clock {
public:
    int64_t nowMs() const override {
        using namespace std::chrono;
        return duration_cast<milliseconds>(steady_clock::now().time_since_epoch()).count();
    }
};

// The process's steady clock, for what has no clock of its own to be given (a default).
inline const Clock& steadyClock() {
    static const SteadyClock clock;
    return clock;
}

// The wall clock's reading at construction, carried on by a steady clock: Unix
// milliseconds (stored in SQLite, readable after a restart) that never jump when the
// system clock is set back or forward while the process runs, so that a jump neither
// expires every lease at once nor keeps a dead worker's lease alive. The server's
// clock. After a restart it starts again from the wall clock of that moment.
class SteadyWallClock final : public Clock {
public:
    SteadyWallClock(const Clock& wall, const Clock& steady)
        : m_steady(steady), m_offset(wall.nowMs() - steady.nowMs()) {}
    int64_t nowMs() const override { return m_offset + m_steady.nowMs(); }
    void sleepMs(int64_t ms) const override { m_steady.sleepMs(ms); }

private:
    const Clock& m_steady;
    const int64_t m_offset;
};

class ManualClock final : public Clock {
public:
    explicit ManualClock(int64_t startMs = 1'700'000'000'000) : m_now(startMs) {}
    int64_t nowMs() const override { return m_now.load(); }
    void sleepMs(int64_t ms) const override {
        if (ms > 0) m_now += ms;
    }
    void advanceMs(int64_t ms) { m_now += ms; }

private:
    mutable std::atomic<int64_t> m_now;
};

}  // namespace pf
