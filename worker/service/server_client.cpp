#include "service/server_client.h"

#include <algorithm>

#include <httplib.h>

#include <stdexcept>

namespace pf::service {
namespace {

Reply toReply(const httplib::Result& r) {
    Reply out;
    if (!r) return out;
    out.status = r->status;
    out.body = r->body;
    out.retryAfter = r->get_header_value("Retry-After");
    return out;
}

// seconds → (seconds, microseconds) for cpp-httplib.
std::pair<time_t, time_t> split(double seconds) {
    const auto us = int64_t(std::max(seconds, 0.001) * 1e6);
    return {time_t(us / 1'000'000), time_t(us % 1'000'000)};
}

}  // namespace

nlohmann::json Reply::json() const {
    nlohmann::json j = nlohmann::json::parse(body, nullptr, false);
    return j.is_discarded() ? nlohmann::json() : j;
}

ServerClient::ServerClient(const std::string& url, const std::string& token, const std::string& caCertFile,
                           ClientTimeouts timeouts)
    : m_http(std::make_unique<httplib::Client>(url)), m_timeouts(timeouts) {
    if (!m_http->is_valid()) throw std::runtime_error("worker: cannot use the server URL " + url);
    if (!caCertFile.empty()) m_http->set_ca_cert_path(caCertFile.c_str());
    m_http->enable_server_certificate_verification(true);
    if (!token.empty()) m_http->set_bearer_token_auth(token.c_str());
    m_http->set_keep_alive(true);
    // A request is written in pieces (headers, then body): without TCP_NODELAY, Nagle's
    // algorithm holds the body for the server's delayed ACK, some 40 ms a call.
    m_http->set_tcp_nodelay(true);
}

ServerClient::~ServerClient() = default;

httplib::Client& ServerClient::timed(double extraSeconds) {
    // A call that must reconnect (after a failed one the socket is closed) may not
    // spend longer connecting than it may spend waiting for its answer.
    const auto [cs, cus] = split(std::min(m_timeouts.connectSeconds, m_timeouts.callSeconds));
    m_http->set_connection_timeout(cs, cus);
    const auto [s, us] = split(m_timeouts.callSeconds + extraSeconds);
    m_http->set_read_timeout(s, us);
    m_http->set_write_timeout(s, us);
    return *m_http;
}

Reply ServerClient::registerWorker(const nlohmann::json& body) {
    return toReply(timed().Post("/api/v1/workers", body.dump(), "application/json"));
}

Reply ServerClient::requestLease(const std::string& workerId, int waitSeconds) {
    const nlohmann::json body = {{"worker", workerId}, {"waitSeconds", waitSeconds}};
    return toReply(timed(waitSeconds).Post("/api/v1/leases", body.dump(), "application/json"));
}

// A download's size is not known before it starts: the read deadline is per read, so
// callSeconds bounds each stall, not the whole transfer.
Reply ServerClient::get(const std::string& path) { return toReply(timed().Get(path.c_str())); }

Reply ServerClient::heartbeat(const std::string& leaseId, int passes, std::optional<double> errorEstimate,
                              std::optional<double> passSeconds, std::optional<double> photonsPerSecond) {
    nlohmann::json body = {{"passes", passes}};
    body["errorEstimate"] = errorEstimate ? nlohmann::json(*errorEstimate) : nlohmann::json();
    if (passSeconds) body["passSeconds"] = *passSeconds;
    if (photonsPerSecond) body["photonsPerSecond"] = *photonsPerSecond;
    return toReply(timed().Post(("/api/v1/leases/" + leaseId + "/heartbeat").c_str(), body.dump(), "application/json"));
}

Reply ServerClient::putPreview(const std::string& leaseId, const std::string& png) {
    return toReply(
        timed(transferSeconds(png.size())).Put(("/api/v1/leases/" + leaseId + "/preview").c_str(), png, "image/png"));
}

Reply ServerClient::postTiles(const std::string& leaseId, const std::string& tileSet) {
    return toReply(m_http->Post(("/api/v1/leases/" + leaseId + "/tiles").c_str(), tileSet, "application/octet-stream"));
}

Reply ServerClient::putCheckpoint(const std::string& leaseId, const std::string& bytes) {
    return toReply(timed(transferSeconds(bytes.size()))
                       .Put(("/api/v1/leases/" + leaseId + "/checkpoint").c_str(), bytes, "application/octet-stream"));
}

Reply ServerClient::putResult(const std::string& leaseId, const std::string& exr, const std::string& png,
                              const nlohmann::json& summary) {
    httplib::MultipartFormDataItems items = {
        {"exr", exr, "result.exr", "image/x-exr"},
        {"png", png, "result.png", "image/png"},
        {"summary", summary.dump(), "", "application/json"},
    };
    return toReply(
        timed(transferSeconds(exr.size() + png.size())).Put(("/api/v1/leases/" + leaseId + "/result").c_str(), items));
}

Reply ServerClient::fail(const std::string& leaseId, const std::string& message) {
    const nlohmann::json body = {{"message", message}};
    return toReply(timed().Post(("/api/v1/leases/" + leaseId + "/fail").c_str(), body.dump(), "application/json"));
}

}  // namespace pf::service
