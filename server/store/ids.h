// Identifiers: made here, and checked here before any is used in SQL or a path.
//   job_<16 hex>, lease_<24 hex>, wkr_<16 hex>, batch_<16 hex>; scenes are <64 hex> (SHA-256).
#pragma once

#include <string>
#include <string_view>

namespace pf::server {

std::string newId(std::string_view prefix, int hexDigits);
inline std::string newJobId() { return newId("job_", 16); }
inline std::string newLeaseId() { return newId("lease_", 24); }
inline std::string newWorkerId() { return newId("wkr_", 16); }
inline std::string newBatchId() { return newId("batch_", 16); }

bool isHexId(std::string_view id, std::string_view prefix, size_t hexDigits);
inline bool isJobId(std::string_view id) { return isHexId(id, "job_", 16); }
inline bool isLeaseId(std::string_view id) { return isHexId(id, "lease_", 24); }
inline bool isWorkerId(std::string_view id) { return isHexId(id, "wkr_", 16); }
inline bool isBatchId(std::string_view id) { return isHexId(id, "batch_", 16); }
inline bool isSceneId(std::string_view id) { return isHexId(id, "", 64); }

}  // namespace pf::server
