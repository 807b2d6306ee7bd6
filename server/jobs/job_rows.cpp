#include "jobs/job_rows.h"

namespace pf::server::sql {

const char* const kJobColumns =
    "id, scene_id, name, state, priority, settings, passes_done, passes_total, checkpoint_passes, "
    "failures, error_estimate, error_message, worker_id, has_preview, has_result, created_ms, "
    "updated_ms, started_ms, finished_ms, batch_id, frame, labels, owner, interactive, camera, camera_version";

const char* const kBatchColumns =
    "id, scene_id, name, priority, labels, settings, frames, cancelled_ms, created_ms, owner";

JobState jobStateFromSql(const std::string& name) {
    if (auto s = api::parseJobState(name)) return *s;
    throw StoreError("JobRepository: jobs.state '" + name + "' is no job state");
}

LeaseState leaseStateFromSql(const std::string& name) {
    if (auto s = parseLeaseState(name)) return *s;
    throw StoreError("JobRepository: leases.state '" + name + "' is no lease state");
}

JobRecord readJob(const Statement& s) {
    JobRecord j;
    j.id = s.text(0);
    j.sceneId = s.text(1);
    j.name = s.text(2);
    j.state = jobStateFromSql(s.text(3));
    j.priority = int(s.integer(4));
    j.settings = nlohmann::json::parse(s.text(5));
    j.passesDone = int(s.integer(6));
    j.passesTotal = int(s.integer(7));
    j.checkpointPasses = int(s.integer(8));
    j.failures = int(s.integer(9));
    if (!s.isNull(10)) j.errorEstimate = s.real(10);
    j.errorMessage = s.text(11);
    j.workerId = s.text(12);
    j.hasPreview = s.integer(13) != 0;
    j.hasResult = s.integer(14) != 0;
    j.createdMs = s.integer(15);
    j.updatedMs = s.integer(16);
    if (!s.isNull(17)) j.startedMs = s.integer(17);
    if (!s.isNull(18)) j.finishedMs = s.integer(18);
    j.batchId = s.text(19);
    if (!s.isNull(20)) j.frame = int(s.integer(20));
    j.labels = nlohmann::json::parse(s.text(21));
    j.owner = s.text(22);
    j.interactive = s.integer(23) != 0;
    if (!s.isNull(24)) j.camera = nlohmann::json::parse(s.text(24));
    j.cameraVersion = int(s.integer(25));
    return j;
}

BatchRecord readBatch(const Statement& s) {
    BatchRecord b;
    b.id = s.text(0);
    b.sceneId = s.text(1);
    b.name = s.text(2);
    b.priority = int(s.integer(3));
    b.labels = nlohmann::json::parse(s.text(4));
    b.settings = nlohmann::json::parse(s.text(5));
    b.frames = int(s.integer(6));
    if (!s.isNull(7)) b.cancelledMs = s.integer(7);
    b.createdMs = s.integer(8);
    b.owner = s.text(9);
    return b;
}

const char* const kLeaseColumns = "id, job_id, worker_id, state, start_pass, created_ms, expires_ms";

LeaseRecord readLease(const Statement& s) {
    LeaseRecord l;
    l.id = s.text(0);
    l.jobId = s.text(1);
    l.workerId = s.text(2);
    l.state = leaseStateFromSql(s.text(3));
    l.startPass = int(s.integer(4));
    l.createdMs = s.integer(5);
    l.expiresMs = s.integer(6);
    return l;
}

std::map<JobState, int> zeroCounts() {
    std::map<JobState, int> out;
    for (JobState s : api::kAllJobStates) out[s] = 0;
    return out;
}

void finishSummary(BatchSummary& b, int total, std::optional<int64_t> finishedMs) {
    b.state = batchState(b.counts, total);
    const bool live = b.state == BatchState::kQueued || b.state == BatchState::kRunning;
    b.finishedMs = live ? std::nullopt : finishedMs;
}

}  // namespace pf::server::sql
