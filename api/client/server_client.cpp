#include "api/client/server_client.h"

#include <algorithm>
#include <chrono>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <httplib.h>

#include "api/paths.h"
#include "common/backoff.h"

namespace pf::api {
namespace {

Reply toReply(const httplib::Result& r) {
    Reply out;
    if (!r) {
        out.transportError = httplib::to_string(r.error());
        return out;
    }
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

const char* kJson = "application/json";

}  // namespace

nlohmann::json Reply::json() const {
    nlohmann::json j = nlohmann::json::parse(body, nullptr, false);
    return j.is_discarded() ? nlohmann::json() : j;
}

std::string Reply::errorName() const {
    const nlohmann::json j = json();
    if (!j.is_object() || !j.contains("error") || !j["error"].is_object()) return "";
    auto code = j["error"].find("code");
    return code != j["error"].end() && code->is_string() ? code->get<std::string>() : "";
}

std::optional<ErrorCode> Reply::errorCode() const { return parseErrorCode(errorName()); }

nlohmann::json Reply::errorDetails() const {
    const nlohmann::json j = json();
    const nlohmann::json details = j.is_object() && j.contains("error") && j["error"].is_object()
                                       ? j["error"].value("details", nlohmann::json::object())
                                       : nlohmann::json::object();
    return details.is_object() ? details : nlohmann::json::object();
}

std::string Reply::describe() const {
    if (status == 0) return "no answer from the server (" + transportError + ")";
    const nlohmann::json j = json();
    if (j.is_object() && j.contains("error") && j["error"].is_object())
        return "HTTP " + std::to_string(status) + " " + j["error"].value("code", "") + ": " +
               j["error"].value("message", "");
    return "HTTP " + std::to_string(status);
}

bool ServerClient::usableUrl(const std::string& url) { return httplib::Client(url).is_valid(); }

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

Reply ServerClient::registerWorker(const WorkerRegistration& registration) {
    return toReply(timed().Post(paths::kWorkers, registration.toJson().dump(), kJson));
}

Reply ServerClient::requestLease(const LeaseRequest& request) {
    return toReply(timed(request.waitSeconds).Post(paths::kLeases, request.toJson().dump(), kJson));
}

// A download's size is not known before it starts: the read deadline is per read, so
// callSeconds bounds each stall, not the whole transfer.
Reply ServerClient::get(const std::string& path) { return toReply(timed().Get(path)); }

Reply ServerClient::heartbeat(const std::string& leaseId, const Heartbeat& heartbeat) {
    return toReply(timed().Post(paths::lease(leaseId, "heartbeat"), heartbeat.toJson().dump(), kJson));
}

Reply ServerClient::putPreview(const std::string& leaseId, const std::string& png) {
    return toReply(timed(transferSeconds(png.size())).Put(paths::lease(leaseId, "preview"), png, "image/png"));
}

Reply ServerClient::postTiles(const std::string& leaseId, const std::string& tileSet) {
    return toReply(m_http->Post(paths::lease(leaseId, "tiles"), tileSet, "application/octet-stream"));
}

Reply ServerClient::getCamera(const std::string& leaseId, int afterVersion, int waitSeconds) {
    return toReply(timed(waitSeconds).Get(paths::lease(leaseId, "camera") + "?after=" + std::to_string(afterVersion) +
                                          "&wait=" + std::to_string(waitSeconds)));
}

Reply ServerClient::postFrame(const std::string& leaseId, const std::string& tileSet) {
    return toReply(timed(transferSeconds(tileSet.size()))
                       .Post(paths::lease(leaseId, "frame"), tileSet, "application/octet-stream"));
}

Reply ServerClient::postPick(const std::string& leaseId, const nlohmann::json& answer) {
    return toReply(timed().Post(paths::lease(leaseId, "pick"), answer.dump(), kJson));
}

Reply ServerClient::putView(const std::string& leaseId, const nlohmann::json& view) {
    return toReply(timed().Put(paths::lease(leaseId, "view"), view.dump(), kJson));
}

Reply ServerClient::putCheckpoint(const std::string& leaseId, const std::string& bytes) {
    return toReply(timed(transferSeconds(bytes.size()))
                       .Put(paths::lease(leaseId, "checkpoint"), bytes, "application/octet-stream"));
}

Reply ServerClient::putResult(const std::string& leaseId, const std::string& exr, const std::string& png,
                              const nlohmann::json& summary) {
    httplib::MultipartFormDataItems items = {
        {"exr", exr, "result.exr", "image/x-exr"},
        {"png", png, "result.png", "image/png"},
        {"summary", summary.dump(), "", kJson},
    };
    return toReply(timed(transferSeconds(exr.size() + png.size())).Put(paths::lease(leaseId, "result"), items));
}

Reply ServerClient::fail(const std::string& leaseId, const std::string& message) {
    const nlohmann::json body = {{"message", message}};
    return toReply(timed().Post(paths::lease(leaseId, "fail"), body.dump(), kJson));
}

Reply ServerClient::uploadScene(const std::string& glb) {
    return toReply(timed(transferSeconds(glb.size())).Post(paths::kScenes, glb, "application/octet-stream"));
}

Reply ServerClient::uploadScene(const std::vector<FilePart>& files) {
    httplib::MultipartFormDataItems items;
    size_t bytes = 0;
    for (const FilePart& f : files) {
        items.push_back({f.name, f.content, f.filename, f.contentType});
        bytes += f.content.size();
    }
    return toReply(timed(transferSeconds(bytes)).Post(paths::kScenes, items));
}

Reply ServerClient::create(const std::string& collection, const nlohmann::json& body,
                           const std::string& idempotencyKey) {
    httplib::Headers headers;
    if (!idempotencyKey.empty()) headers.emplace("Idempotency-Key", idempotencyKey);
    return toReply(timed().Post(collection, headers, body.dump(), kJson));
}

Reply ServerClient::follow(const std::string& path, const std::function<void(const SseEvent&)>& onEvent,
                           const Clock& clock, int maxFailures) {
    std::string lastId;
    Reply last;
    Backoff backoff(clock, {250, 5000, 1.0, 250});
    while (backoff.waits() < maxFailures) {
        std::string buffer;
        httplib::Headers headers;
        if (!lastId.empty()) headers.emplace("Last-Event-ID", lastId);
        auto r = timed().Get(path, headers, [&](const char* data, size_t length) {
            buffer.append(data, length);
            size_t end;
            while ((end = buffer.find("\n\n")) != std::string::npos) {
                SseEvent e;
                std::stringstream block(buffer.substr(0, end));
                buffer.erase(0, end + 2);
                std::string line;
                while (std::getline(block, line)) {
                    if (line.rfind("id: ", 0) == 0) e.id = line.substr(4);
                    else if (line.rfind("event: ", 0) == 0) e.type = line.substr(7);
                    else if (line.rfind("data: ", 0) == 0) e.data += line.substr(6);
                }
                if (e.type.empty()) continue;  // a keep-alive comment
                if (!e.id.empty()) lastId = e.id;
                onEvent(e);
            }
            return true;
        });
        last = toReply(r);
        if (last.status == 200 || (last.status >= 400 && last.status < 500)) return last;
        backoff.wait();
    }
    return last;
}

}  // namespace pf::api
