// The worker's calls to the server's worker API (api/openapi.yaml, tag "workers"),
// each one HTTP request with the worker's bearer token. A call that could not reach
// the server has status 0; callers decide about retrying.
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

class ServerClient {
public:
    // url: http:// or https:// (then the server's certificate is verified against
    // caCertFile, or the system's CA store when it is empty).
    ServerClient(const std::string& url, const std::string& token, const std::string& caCertFile = "");
    ~ServerClient();

    Reply registerWorker(const nlohmann::json& body);
    Reply requestLease(const std::string& workerId, int waitSeconds);
    Reply get(const std::string& path);  // scene file, checkpoint
    Reply heartbeat(const std::string& leaseId, int passes, std::optional<double> errorEstimate);
    Reply putPreview(const std::string& leaseId, const std::string& png);
    Reply putCheckpoint(const std::string& leaseId, const std::string& bytes);
    Reply putResult(const std::string& leaseId, const std::string& exr, const std::string& png,
                    const nlohmann::json& summary);
    Reply fail(const std::string& leaseId, const std::string& message);

private:
    std::unique_ptr<httplib::Client> m_http;
};

}  // namespace pf::service
