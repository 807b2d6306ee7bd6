// The paths of the REST API (api/openapi.yaml) as the clients spell them: the worker,
// `photonfarm submit` and the tests build URLs here, never by hand.
#pragma once

#include <string>
#include <string_view>

namespace pf::api::paths {

inline constexpr std::string_view kPrefix = "/api/v1";
inline const std::string kScenes = "/api/v1/scenes";
inline const std::string kJobs = "/api/v1/jobs";
inline const std::string kBatches = "/api/v1/batches";
inline const std::string kWorkers = "/api/v1/workers";
inline const std::string kLeases = "/api/v1/leases";

inline std::string scene(const std::string& id) { return kScenes + "/" + id; }
inline std::string sceneFile(const std::string& id) { return scene(id) + "/file"; }
inline std::string job(const std::string& id) { return kJobs + "/" + id; }
inline std::string jobResultExr(const std::string& id) { return job(id) + "/result.exr"; }
inline std::string batch(const std::string& id) { return kBatches + "/" + id; }
inline std::string worker(const std::string& id) { return kWorkers + "/" + id; }
inline std::string workerEnable(const std::string& id) { return worker(id) + "/enable"; }
inline std::string lease(const std::string& id) { return kLeases + "/" + id; }
// what: heartbeat | preview | tiles | checkpoint | result | fail | camera | frame | pick | view
inline std::string lease(const std::string& id, std::string_view what) { return lease(id) + "/" + std::string(what); }
// A job's or a batch's record, given its collection (kJobs or kBatches).
inline std::string item(const std::string& collection, const std::string& id) { return collection + "/" + id; }
inline std::string events(const std::string& self) { return self + "/events"; }

}  // namespace pf::api::paths
