// The worker's calls to the server's worker API (api/openapi.yaml, tag "workers"),
// each one HTTP request with the worker's bearer token. A call that could not reach
// the server has status 0; callers decide about retrying.
//
// Every call has a deadline, so a lost link (packets silently dropped) costs a
// timeout, never a hang: connecting takes at most connectSeconds; a call answered at
// once (heartbeat, fail, register) at most callSeconds to send and to answer (and
// to connect, when that is shorter than connectSeconds); a long
// poll its wait plus callSeconds; a transfer callSeconds plus its size at
// minBytesPerSecond. The worker shortens callSeconds to a fraction of the lease time
// while it holds a lease, so a heartbeat cannot outlast the lease it keeps alive.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace httplib {
class Client;
}

namespace pf::service {

struct Reply {
    int status = 0;  // 0: no answer (connection refused, timeout)
    std::string body;
    std::string retryAfter;  // the Retry-After header, if any
    nlohmann::json json() const;  // null unless the body is JSON
};

struct ClientTimeouts {
    double connectSeconds = 3;
    double callSeconds = 10;
    double minBytesPerSecond = 1e6;
};

class ServerClient {
public:
    // url: http:// or https:// (then the server's certificate is verified against
    // caCertFile, or the system's CA store when it is empty).
    ServerClient(const std::string& url, const std::string& token, const std::string& caCertFile = "",
                 ClientTimeouts timeouts = {});
    ~ServerClient();

    void setCallSeconds(double seconds) { m_timeouts.callSeconds = seconds; }
    const ClientTimeouts& timeouts() const { return m_timeouts; }

    Reply registerWorker(const nlohmann::json& body);
    Reply requestLease(const std::string& workerId, int waitSeconds);
    Reply get(const std::string& path);  // scene file, checkpoint
    // passSeconds and photonsPerSecond report the pass just finished, for /metrics.
    Reply heartbeat(const std::string& leaseId, int passes, std::optional<double> errorEstimate,
                    std::optional<double> passSeconds = {}, std::optional<double> photonsPerSecond = {});
    Reply putPreview(const std::string& leaseId, const std::string& png);
    Reply postTiles(const std::string& leaseId, const std::string& tileSet);  // tile_format.h
    Reply putCheckpoint(const std::string& leaseId, const std::string& bytes);
    Reply putResult(const std::string& leaseId, const std::string& exr, const std::string& png,
                    const nlohmann::json& summary);
    Reply fail(const std::string& leaseId, const std::string& message);

private:
    // Read and write deadlines for the next request: callSeconds plus extraSeconds.
    httplib::Client& timed(double extraSeconds = 0);
    double transferSeconds(size_t bytes) const { return double(bytes) / m_timeouts.minBytesPerSecond; }

    std::unique_ptr<httplib::Client> m_http;
    ClientTimeouts m_timeouts;
};

}  // namespace pf::service
