#include "interactive_hub.h"

#include <algorithm>

namespace pf::server {
namespace {

// Waiters re-check at least this often, so a stopping server never waits long.
constexpr auto kRecheck = std::chrono::milliseconds(250);

}  // namespace

void InteractiveHub::putFrame(const std::string& jobId, std::string tileSet) {
    {
        std::lock_guard lock(m_mutex);
        Job& j = m_jobs[jobId];
        const uint64_t number = ++j.frames;
        for (int b = 0; b < 4 && tileSet.size() >= 28; ++b) tileSet[size_t(24 + b)] = char((number >> (8 * b)) & 0xff);
        j.frame = Frame{number, std::move(tileSet)};
    }
    m_changed.notify_all();
}

std::optional<InteractiveHub::Frame> InteractiveHub::waitFrame(const std::string& jobId, uint64_t after,
                                                               Deadline deadline, const std::atomic<bool>& stop) {
    std::unique_lock lock(m_mutex);
    while (true) {
        auto it = m_jobs.find(jobId);
        if (it != m_jobs.end() && it->second.frame && it->second.frame->number > after) return it->second.frame;
        const auto now = std::chrono::steady_clock::now();
        if (now >= deadline || stop) return std::nullopt;
        m_changed.wait_for(lock, std::min<std::chrono::steady_clock::duration>(deadline - now, kRecheck));
    }
}

void InteractiveHub::cameraChanged(const std::string& jobId) {
    {
        std::lock_guard lock(m_mutex);
        ++m_jobs[jobId].changes;
    }
    m_changed.notify_all();
}

uint64_t InteractiveHub::changes(const std::string& jobId) {
    std::lock_guard lock(m_mutex);
    auto it = m_jobs.find(jobId);
    return it == m_jobs.end() ? 0 : it->second.changes;
}

uint64_t InteractiveHub::waitChange(const std::string& jobId, uint64_t seen, Deadline deadline,
                                    const std::atomic<bool>& stop) {
    std::unique_lock lock(m_mutex);
    while (true) {
        const uint64_t now = m_jobs[jobId].changes;
        const auto t = std::chrono::steady_clock::now();
        if (now != seen || t >= deadline || stop) return now;
        m_changed.wait_for(lock, std::min<std::chrono::steady_clock::duration>(deadline - t, kRecheck));
    }
}

uint64_t InteractiveHub::addPick(const std::string& jobId, double x, double y) {
    uint64_t id;
    {
        std::lock_guard lock(m_mutex);
        Job& j = m_jobs[jobId];
        id = j.nextPick++;
        j.pending.push_back({id, x, y});
        ++j.changes;
    }
    m_changed.notify_all();
    return id;
}

std::vector<InteractiveHub::Pick> InteractiveHub::pendingPicks(const std::string& jobId) {
    std::lock_guard lock(m_mutex);
    auto it = m_jobs.find(jobId);
    return it == m_jobs.end() ? std::vector<Pick>{} : it->second.pending;
}

bool InteractiveHub::answerPick(const std::string& jobId, uint64_t pickId, Hit hit) {
    {
        std::lock_guard lock(m_mutex);
        auto it = m_jobs.find(jobId);
        if (it == m_jobs.end()) return false;
        auto& pending = it->second.pending;
        auto p = std::find_if(pending.begin(), pending.end(), [&](const Pick& q) { return q.id == pickId; });
        if (p == pending.end()) return false;
        pending.erase(p);
        it->second.answers[pickId] = hit;
    }
    m_changed.notify_all();
    return true;
}

std::optional<InteractiveHub::Hit> InteractiveHub::waitPick(const std::string& jobId, uint64_t pickId,
                                                            Deadline deadline, const std::atomic<bool>& stop) {
    std::unique_lock lock(m_mutex);
    while (true) {
        Job& j = m_jobs[jobId];
        if (auto a = j.answers.find(pickId); a != j.answers.end()) {
            const Hit hit = a->second;
            j.answers.erase(a);
            return hit;
        }
        const auto t = std::chrono::steady_clock::now();
        if (t >= deadline || stop) {
            std::erase_if(j.pending, [&](const Pick& q) { return q.id == pickId; });
            return std::nullopt;
        }
        m_changed.wait_for(lock, std::min<std::chrono::steady_clock::duration>(deadline - t, kRecheck));
    }
}

void InteractiveHub::touch(const std::string& jobId, int64_t nowMs, bool moved) {
    std::lock_guard lock(m_mutex);
    Job& j = m_jobs[jobId];
    j.seenMs = std::max(j.seenMs, nowMs);
    if (moved || j.movedMs == 0) j.movedMs = std::max(j.movedMs, nowMs);
}

void InteractiveHub::watch(const std::string& jobId, int64_t nowMs) {
    std::lock_guard lock(m_mutex);
    Job& j = m_jobs[jobId];
    if (j.seenMs == 0) j.seenMs = j.movedMs = nowMs;
}

std::vector<std::string> InteractiveHub::idleJobs(int64_t nowMs, int64_t disconnectMs, int64_t idleMs) {
    std::lock_guard lock(m_mutex);
    std::vector<std::string> out;
    for (const auto& [id, j] : m_jobs)
        if (j.seenMs > 0 && (nowMs - j.seenMs > disconnectMs || nowMs - j.movedMs > idleMs)) out.push_back(id);
    return out;
}

void InteractiveHub::setView(const std::string& jobId, nlohmann::json view) {
    std::lock_guard lock(m_mutex);
    m_jobs[jobId].view = std::move(view);
}

nlohmann::json InteractiveHub::view(const std::string& jobId) {
    std::lock_guard lock(m_mutex);
    auto it = m_jobs.find(jobId);
    return it == m_jobs.end() ? nlohmann::json() : it->second.view;
}

void InteractiveHub::forget(const std::string& jobId) {
    {
        std::lock_guard lock(m_mutex);
        m_jobs.erase(jobId);
    }
    m_changed.notify_all();
}

}  // namespace pf::server
