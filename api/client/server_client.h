// The one typed client of the REST API (api/openapi.yaml): the worker's calls (tag
// "workers") and what `photonfarm submit` needs (scenes, jobs and batches, their
// event streams, downloads), each one HTTP request with a bearer token. A call that
// could not reach the server has status 0; callers decide about retrying. Bodies are
// the api/ types (worker_protocol.h, tile_set.h, checkpoint.h); paths are api/paths.h.
//
// Every call has a deadline, so a lost link (packets silently dropped) costs a
// timeout, never a hang: connecting takes at most connectSeconds; a call answered at
// once (heartbeat, fail, register) at most callSeconds to send and to answer (and
// to connect, when that is shorter than connectSeconds); a long
// poll its wait plus callSeconds; a transfer callSeconds plus its size at
// minBytesPerSecond. The worker shortens callSeconds to a fraction of the lease time
// while it holds a lease, so a heartbeat cannot outlast the lease it keeps alive.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/error_code.h"
#include "api/worker_protocol.h"
#include "common/clock.h"

namespace httplib {
class Client;
}

namespace pf::api {

struct Reply {
    int status = 0;  // 0: no answer (connection refused, timeout)
    std::string body;
    std::string retryAfter;  // the Retry-After header, if any
    std::string transportError;  // why there was no answer (status 0)
    nlohmann::json json() const;  // null unless the body is JSON
    // The error body's code ({"error": {"code": ...}}): its name, "" when none.
    std::string errorName() const;
    std::optional<ErrorCode> errorCode() const;
    // The error body's details, or an empty object.
    nlohmann::json errorDetails() const;
    // "HTTP 422 invalid_scene: message", "HTTP 500", or why there was no answer.
    std::string describe() const;
};

struct ClientTimeouts {
    double connectSeconds = 3;
    double callSeconds = 10;
    double minBytesPerSecond = 1e6;
};

// One part of a multipart/form-data upload.
struct FilePart {
    std::string name, content, filename, contentType;
};

// One server-sent event.
struct SseEvent {
    std::string id, type, data;
};

// The worker's side of the API, as an interface so that the worker's loop is tested
// against a fake server without processes (tests/unit/service).
class WorkerApi {
public:
    virtual ~WorkerApi() = default;
    virtual void setCallSeconds(double seconds) = 0;
    virtual double callSeconds() const = 0;
    virtual Reply registerWorker(const WorkerRegistration& registration) = 0;
    virtual Reply requestLease(const LeaseRequest& request) = 0;
    virtual Reply get(const std::string& path) = 0;  // the scene file, the checkpoint
    virtual Reply heartbeat(const std::string& leaseId, const Heartbeat& heartbeat) = 0;
    virtual Reply putPreview(const std::string& leaseId, const std::string& png) = 0;
    virtual Reply postTiles(const std::string& leaseId, const std::string& tileSet) = 0;  // api/tile_set.h
    virtual Reply putCheckpoint(const std::string& leaseId, const std::string& bytes) = 0;  // api/checkpoint.h
    virtual Reply putResult(const std::string& leaseId, const std::string& exr, const std::string& png,
                            const nlohmann::json& summary) = 0;
    virtual Reply fail(const std::string& leaseId, const std::string& message) = 0;
    // Interactive jobs (issue 15): the camera poll (200 InteractiveCamera or 204 after
    // waitSeconds), a frame after each pass (a TileSet of every tile, view = camera
    // version) and the answer to a pick ({"id", "hit"}).
    virtual Reply getCamera(const std::string& leaseId, int afterVersion, int waitSeconds) = 0;
    virtual Reply postFrame(const std::string& leaseId, const std::string& tileSet) = 0;
    virtual Reply postPick(const std::string& leaseId, const nlohmann::json& answer) = 0;
    // Where the view starts (InteractiveView), for the client's orbit controls.
    virtual Reply putView(const std::string& leaseId, const nlohmann::json& view) = 0;
};

class ServerClient final : public WorkerApi {
public:
    // url: http:// or https:// (then the server's certificate is verified against
    // caCertFile, or the system's CA store when it is empty). Throws std::runtime_error
    // for a URL it cannot use (usableUrl says so beforehand).
    ServerClient(const std::string& url, const std::string& token, const std::string& caCertFile = "",
                 ClientTimeouts timeouts = {});
    ~ServerClient();
    static bool usableUrl(const std::string& url);

    void setCallSeconds(double seconds) override { m_timeouts.callSeconds = seconds; }
    double callSeconds() const override { return m_timeouts.callSeconds; }
    const ClientTimeouts& timeouts() const { return m_timeouts; }

    // Workers.
    Reply registerWorker(const WorkerRegistration& registration) override;
    Reply requestLease(const LeaseRequest& request) override;
    Reply heartbeat(const std::string& leaseId, const Heartbeat& heartbeat) override;
    Reply putPreview(const std::string& leaseId, const std::string& png) override;
    Reply postTiles(const std::string& leaseId, const std::string& tileSet) override;
    Reply putCheckpoint(const std::string& leaseId, const std::string& bytes) override;
    Reply putResult(const std::string& leaseId, const std::string& exr, const std::string& png,
                    const nlohmann::json& summary) override;
    Reply fail(const std::string& leaseId, const std::string& message) override;
    Reply getCamera(const std::string& leaseId, int afterVersion, int waitSeconds) override;
    Reply postFrame(const std::string& leaseId, const std::string& tileSet) override;
    Reply postPick(const std::string& leaseId, const nlohmann::json& answer) override;
    Reply putView(const std::string& leaseId, const nlohmann::json& view) override;

    // Clients.
    Reply uploadScene(const std::string& glb);                  // a .glb's bytes
    Reply uploadScene(const std::vector<FilePart>& files);      // a .gltf and its files
    // POST a job or batch (collection: paths::kJobs or paths::kBatches).
    Reply create(const std::string& collection, const nlohmann::json& body, const std::string& idempotencyKey = "");

    // Any GET (a scene file, a checkpoint, a record).
    Reply get(const std::string& path) override;
    // Follows one event stream to its end, reconnecting with Last-Event-ID when the
    // connection drops; onEvent sees every event once. Returns when the server ends
    // the stream (the job or batch is finished) with its final reply; after
    // maxFailures dropped connections in a row, or a 4xx, that reply. Reconnects wait
    // 250 ms more each time, up to 5 s (common/backoff.h), on clock.
    Reply follow(const std::string& path, const std::function<void(const SseEvent&)>& onEvent,
                 const Clock& clock = steadyClock(), int maxFailures = 30);

private:
    // Read and write deadlines for the next request: callSeconds plus extraSeconds.
    httplib::Client& timed(double extraSeconds = 0);
    double transferSeconds(size_t bytes) const { return double(bytes) / m_timeouts.minBytesPerSecond; }

    std::unique_ptr<httplib::Client> m_http;
    ClientTimeouts m_timeouts;
};

}  // namespace pf::api
