#include "http_policy.h"

#include <cerrno>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <utility>

#include "common/log.h"
#include "connection_guard.h"
#include "handlers/api_error.h"
#include "router.h"

namespace pf::server {

std::unique_ptr<httplib::Server> makeHttpServer(const ServerConfig& config) {
    if (config.tlsCert.empty()) return std::make_unique<httplib::Server>();
    // A plain-HTTP request to an HTTPS port fails its handshake.
    auto tls = std::make_unique<httplib::SSLServer>(config.tlsCert.c_str(), config.tlsKey.c_str());
    if (!tls->is_valid())
        throw std::runtime_error("Server: cannot use the TLS certificate " + config.tlsCert.string() + " and key " +
                                 config.tlsKey.string());
    return tls;
}

void applyLimits(httplib::Server& http, const ServerConfig& config) {
    http.set_payload_max_length(config.maxUploadBytes);
    http.set_read_timeout(config.readTimeoutSeconds, 0);
    http.set_write_timeout(config.writeTimeoutSeconds, 0);
    http.set_keep_alive_max_count(100);
    http.set_tcp_nodelay(true);  // replies go out in pieces: no 40 ms Nagle / delayed-ACK stall each
    const int threads = config.threads;
    http.new_task_queue = [threads] { return new httplib::ThreadPool(size_t(threads)); };
}

httplib::Server::HandlerResponse refuseBody(const httplib::Request& req, httplib::Response& res, size_t maxBody,
                                            ConnectionGuard* guard) {
    const std::string length = req.get_header_value("Content-Length");
    // cpp-httplib reads a body only for POST, PUT, PATCH, and DELETE with a length: any
    // other request carrying one leaves it on the wire.
    const bool readsBody = req.method == "POST" || req.method == "PUT" || req.method == "PATCH" ||
                           (req.method == "DELETE" && !length.empty());
    if (!readsBody && ((!length.empty() && length != "0") || req.has_header("Transfer-Encoding")) && guard)
        guard->closeAfterResponse(req.remote_addr, req.remote_port);
    if (length.empty()) return httplib::Server::HandlerResponse::Unhandled;
    char* end = nullptr;
    errno = 0;
    const unsigned long long n = std::strtoull(length.c_str(), &end, 10);
    if (*end == '\0' && errno == 0 && n <= maxBody * 4) return httplib::Server::HandlerResponse::Unhandled;
    sendError(res, 413, ErrorCode::kTooLarge, "the request body may be at most " + std::to_string(maxBody) + " bytes",
              {{"limit", maxBody}});
    return httplib::Server::HandlerResponse::Handled;
}

void answerHttpError(const httplib::Request& req, httplib::Response& res, const Router* router) {
    if (!res.body.empty()) return;
    if (res.status == 404 || res.status == 400)
        if (const std::string allow = router ? router->allowedMethods(req.path) : "";
            !allow.empty() && (", " + allow + ",").find(", " + req.method + ",") == std::string::npos) {
            res.set_header("Allow", allow);
            sendError(res, 405, ErrorCode::kMethodNotAllowed,
                      req.method.substr(0, 16) + " is not served here; allowed: " + allow);
            return;
        }
    const int s = res.status;
    const ErrorCode code = s == 404   ? ErrorCode::kNotFound
                           : s == 413 ? ErrorCode::kTooLarge
                           : s == 400 ? ErrorCode::kBadRequest
                                      : ErrorCode::kHttpError;
    const std::string message = s == 404   ? "no such route"
                                : s == 413 ? "the request body is too large"
                                           : "the request was refused (HTTP " + std::to_string(s) + ")";
    sendError(res, s, code, message);
}

void logRequest(const httplib::Request& req, const httplib::Response& res) {
    const int s = res.status;
    const bool refused = s == 401 || s == 403 || s == 409 || s == 410;
    const log::Level level = s >= 500 ? log::Level::kWarn : refused ? log::Level::kInfo : log::Level::kDebug;
    if (static_cast<int>(level) > static_cast<int>(log::level())) return;
    log::Fields fields = {{"method", req.method}, {"path", req.path}, {"status", s}};
    for (const auto& [prefix, key] : {std::pair{"/api/v1/leases/", "lease"}, std::pair{"/api/v1/jobs/", "job"}}) {
        const std::string p = prefix;
        if (req.path.compare(0, p.size(), p) == 0 && req.path.size() > p.size())
            fields.emplace_back(key, req.path.substr(p.size(), req.path.find('/', p.size()) - p.size()));
    }
    log::write(level, "http", req.method + " " + req.path + " " + std::to_string(s), fields);
}

void mountWebClient(httplib::Server& http, const std::filesystem::path& webDir) {
    if (!http.set_mount_point("/", webDir.string()))
        throw std::runtime_error("Server: cannot serve the web client from " + webDir.string());
    http.set_file_extension_and_mimetype_mapping("mjs", "text/javascript");
    http.set_file_request_handler([](const httplib::Request&, httplib::Response& res) {
        res.set_header("Cache-Control", "no-cache");
        res.set_header("X-Content-Type-Options", "nosniff");
    });
}

}  // namespace pf::server
