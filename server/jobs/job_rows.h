// The rows of the job store's tables as records (records.h) and back, shared by the
// files of JobRepository (job_repository*.cpp): the column lists, the readers, and the
// SQL boundary of the state enums. Nothing outside server/jobs/ includes this.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "jobs/records.h"
#include "store/database.h"

namespace pf::server::sql {

// The columns readJob, readBatch and readLease read, in their order.
extern const char* const kJobColumns;
extern const char* const kBatchColumns;
extern const char* const kLeaseColumns;

JobRecord readJob(const Statement& s);
BatchRecord readBatch(const Statement& s);
LeaseRecord readLease(const Statement& s);

// A name the file holds that no enum knows is damage (or a newer schema): StoreError,
// never some default state.
JobState jobStateFromSql(const std::string& name);
LeaseState leaseStateFromSql(const std::string& name);
inline std::string sqlName(JobState s) { return std::string(api::toString(s)); }
inline std::string sqlName(LeaseState s) { return std::string(toString(s)); }

// "" and none as NULL.
inline SqlValue optionalText(const std::string& v) { return v.empty() ? SqlValue(nullptr) : SqlValue(v); }
inline SqlValue optionalReal(std::optional<double> v) { return v ? SqlValue(*v) : SqlValue(nullptr); }

// Every job state with 0.
std::map<JobState, int> zeroCounts();
// A batch summary's state from its counts, and its end (none while a frame is live).
void finishSummary(BatchSummary& b, int total, std::optional<int64_t> finishedMs);

}  // namespace pf::server::sql
