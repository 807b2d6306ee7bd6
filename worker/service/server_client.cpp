#include "service/server_client.h"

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

}  // namespace

nlohmann::json Reply::json() const {
    nlohmann::json j = nlohmann::json::parse(body, nullptr, false);
    return j.is_discarded() ? nlohmann::json() : j;
}

ServerClient::ServerClient(const std::string& url, const std::string& token, const std::string& caCertFile)
    : m_http(std::make_unique<httplib::Client>(url)) {
    if (!m_http->is_valid()) throw std::runtime_error("worker: cannot use the server URL " + url);
    if (!caCertFile.empty()) m_http->set_ca_cert_path(caCertFile.c_str());
    m_http->enable_server_certificate_verification(true);
    if (!token.empty()) m_http->set_bearer_token_auth(token.c_str());
    m_http->set_connection_timeout(5, 0);
    m_http->set_read_timeout(60, 0);
    m_http->set_write_timeout(30, 0);
    m_http->set_keep_alive(true);
}

ServerClient::~ServerClient() = default;

Reply ServerClient::registerWorker(const nlohmann::json& body) {
    return toReply(m_http->Post("/api/v1/workers", body.dump(), "application/json"));
}

Reply ServerClient::requestLease(const std::string& workerId, int waitSeconds) {
    const nlohmann::json body = {{"worker", workerId}, {"waitSeconds", waitSeconds}};
    return toReply(m_http->Post("/api/v1/leases", body.dump(), "application/json"));
}

Reply ServerClient::get(const std::string& path) { return toReply(m_http->Get(path.c_str())); }

Reply ServerClient::heartbeat(const std::string& leaseId, int passes, std::optional<double> errorEstimate) {
    nlohmann::json body = {{"passes", passes}};
    body["errorEstimate"] = errorEstimate ? nlohmann::json(*errorEstimate) : nlohmann::json();
    return toReply(m_http->Post(("/api/v1/leases/" + leaseId + "/heartbeat").c_str(), body.dump(), "application/json"));
}

Reply ServerClient::putPreview(const std::string& leaseId, const std::string& png) {
    return toReply(m_http->Put(("/api/v1/leases/" + leaseId + "/preview").c_str(), png, "image/png"));
}

Reply ServerClient::putCheckpoint(const std::string& leaseId, const std::string& bytes) {
    return toReply(
        m_http->Put(("/api/v1/leases/" + leaseId + "/checkpoint").c_str(), bytes, "application/octet-stream"));
}

Reply ServerClient::putResult(const std::string& leaseId, const std::string& exr, const std::string& png,
                              const nlohmann::json& summary) {
    httplib::MultipartFormDataItems items = {
        {"exr", exr, "result.exr", "image/x-exr"},
        {"png", png, "result.png", "image/png"},
        {"summary", summary.dump(), "", "application/json"},
    };
    return toReply(m_http->Put(("/api/v1/leases/" + leaseId + "/result").c_str(), items));
}

Reply ServerClient::fail(const std::string& leaseId, const std::string& message) {
    const nlohmann::json body = {{"message", message}};
    return toReply(m_http->Post(("/api/v1/leases/" + leaseId + "/fail").c_str(), body.dump(), "application/json"));
}

}  // namespace pf::service
