#include "server.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>

#include <httplib.h>
#include <sys/socket.h>

#include "common/log.h"
#include "handlers/api_error.h"
#include "job_state_machine.h"
#include "connection_guard.h"
#include "router.h"
#include "store/catalog.h"
#include "store/database.h"
#include "store/file_store.h"
#include "worker_tokens.h"

namespace pf::server {
namespace {

// One line per request: method, path and status only, never headers (tokens) or
// query strings, with the lease or job id of the path as a field. Refusals of a
// worker's call (409, 410) and errors are info and up; the rest is debug.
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

}  // namespace

Server::Server(ServerConfig config, const Clock& clock) : m_config(std::move(config)), m_clock(clock) {
    std::filesystem::create_directories(m_config.dataDir);
    m_db = std::make_unique<Database>(m_config.dataDir / "photonfarm.db",
                                      BusyRetry::Policy{std::min(50, m_config.storeBusyWaitMs), m_config.storeBusyWaitMs});
    m_files = std::make_unique<FileStore>(m_config.dataDir);
    m_catalog = std::make_unique<Catalog>(*m_db, m_clock);
    m_jobs = std::make_unique<JobStateMachine>(
        *m_db, m_clock, JobStateMachine::Options{m_config.leaseMs, m_config.retryLimit, m_config.workerFailureLimit,
                                                   m_config.quarantineMs});
    m_workerTokens = std::make_unique<WorkerTokens>(m_config.workerTokens);
    m_workerTokens->markRevoked(m_jobs->revokedTokenFingerprints());  // revoked before a restart stay revoked
    m_context.reset(new Context{m_config, m_clock, *m_db, *m_jobs, *m_catalog, *m_files, *m_workerTokens});
    // HTTPS with a certificate and key (PEM), through the OpenSSL support Debian's
    // cpp-httplib is built with; a plain-HTTP request to that port fails its handshake.
    if (!m_config.tlsCert.empty()) {
        auto tls = std::make_unique<httplib::SSLServer>(m_config.tlsCert.c_str(), m_config.tlsKey.c_str());
        if (!tls->is_valid())
            throw std::runtime_error("Server: cannot use the TLS certificate " + m_config.tlsCert.string() + " and key " +
                                     m_config.tlsKey.string());
        m_http = std::move(tls);
    } else {
        m_http = std::make_unique<httplib::Server>();
    }

    // Limits are explicit (STYLE.md rule 10).
    httplib::Server& http = *m_http;
    http.set_payload_max_length(m_config.maxUploadBytes);
    http.set_read_timeout(m_config.readTimeoutSeconds, 0);
    http.set_write_timeout(m_config.writeTimeoutSeconds, 0);
    http.set_keep_alive_max_count(100);
    http.set_tcp_nodelay(true);  // replies go out in pieces: no 40 ms Nagle / delayed-ACK stall each
    // cpp-httplib listens with a backlog of 5 (compiled into Debian's library): a burst
    // of connections (workers racing for a lease, a load test) overflows it, and some
    // clients see their connection drop. The listening socket is remembered here and
    // listen() is called again after binding with a backlog for bursts.
    http.set_socket_options([this](socket_t sock) {
        int yes = 1;
        setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
        m_listenSocket = sock;
    });
    const int threads = m_config.threads;
    http.new_task_queue = [threads] { return new httplib::ThreadPool(size_t(threads)); };
    http.set_logger([this](const httplib::Request& req, const httplib::Response& res) {
        if (m_guard) m_guard->responseSent(req.remote_addr, req.remote_port);
        logRequest(req, res);  // method, path and status only: never headers (tokens) or queries
    });
    // A body declared far over the limit (more than 4 times) is refused from its headers,
    // before any of it is read. A client still writing such a body may see its
    // connection reset instead of the 413; so a body only somewhat over the limit is left
    // to cpp-httplib, which reads and discards it and then answers 413 (through the
    // error handler), which such a client does read.
    const size_t maxBody = m_config.maxUploadBytes;
    http.set_pre_routing_handler([this, maxBody](const httplib::Request& req, httplib::Response& res) {
        const std::string length = req.get_header_value("Content-Length");
        // cpp-httplib reads a body only for POST, PUT, PATCH, and DELETE with a length: any
        // other request carrying one leaves it on the wire, where it would be parsed as the
        // next request, so its connection is closed after the answer.
        const bool readsBody = req.method == "POST" || req.method == "PUT" || req.method == "PATCH" ||
                               (req.method == "DELETE" && !length.empty());
        if (!readsBody && ((!length.empty() && length != "0") || req.has_header("Transfer-Encoding")) && m_guard)
            m_guard->closeAfterResponse(req.remote_addr, req.remote_port);
        if (length.empty()) return httplib::Server::HandlerResponse::Unhandled;
        char* end = nullptr;
        errno = 0;
        const unsigned long long n = std::strtoull(length.c_str(), &end, 10);
        if (*end == '\0' && errno == 0 && n <= maxBody * 4) return httplib::Server::HandlerResponse::Unhandled;
        sendError(res, 413, ErrorCode::kTooLarge, "the request body may be at most " + std::to_string(maxBody) + " bytes",
                  {{"limit", maxBody}});
        return httplib::Server::HandlerResponse::Handled;
    });
    http.set_error_handler([this](const httplib::Request& req, httplib::Response& res) {
        if (!res.body.empty()) return;
        // A route's path with a method it does not serve (cpp-httplib answers 404, or 400
        // for methods it has no dispatch for, such as TRACE): 405 with Allow.
        if (res.status == 404 || res.status == 400)
            if (const std::string allow = m_router ? m_router->allowedMethods(req.path) : "";
                !allow.empty() && (", " + allow + ",").find(", " + req.method + ",") == std::string::npos) {
                res.set_header("Allow", allow);
                sendError(res, 405, ErrorCode::kMethodNotAllowed, req.method.substr(0, 16) + " is not served here; allowed: " + allow);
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
    });
    http.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr) {
        sendError(res, 500, ErrorCode::kInternal, "internal error");
    });

    // The browser client: static files under webDir at "/" (index.html for "/"). File
    // requests are tried before the API routes, and a path with ".." is refused.
    if (!m_config.webDir.empty()) {
        if (!http.set_mount_point("/", m_config.webDir.string()))
            throw std::runtime_error("Server: cannot serve the web client from " + m_config.webDir.string());
        http.set_file_extension_and_mimetype_mapping("mjs", "text/javascript");
        http.set_file_request_handler([](const httplib::Request&, httplib::Response& res) {
            res.set_header("Cache-Control", "no-cache");
            res.set_header("X-Content-Type-Options", "nosniff");
        });
    }

    m_router = std::make_unique<Router>(http, *m_context);
    m_router->onRequest = [this](const httplib::Request& req) {
        if (m_guard) m_guard->requestArrived(req.remote_addr, req.remote_port);
    };
    // The settings schema (api/render_settings.schema.json, embedded at build time):
    // the web client builds its settings form and validation messages from it.
    m_router->add("GET", "/api/v1/schema/render-settings", Scope::kPublic, [](const auto&, auto& res) {
        static const char* const kSchema =
#include "render_settings_schema.inc"
            ;
        res.set_content(kSchema, "application/schema+json");
    });
    registerSceneRoutes(*m_router);
    registerJobRoutes(*m_router);
    registerBatchRoutes(*m_router);
    registerWorkerRoutes(*m_router);
    registerWorkerTokenRoutes(*m_router);
    registerEventRoutes(*m_router);
    registerTileRoutes(*m_router);
    registerInteractiveRoutes(*m_router);
    registerHealthRoutes(*m_router);
}

Server::~Server() { stop(); }

int Server::bind() {
    if (m_config.port == 0) m_port = m_http->bind_to_any_port(m_config.host);
    else m_port = m_http->bind_to_port(m_config.host, m_config.port) ? m_config.port : -1;
    if (m_port < 0) throw std::runtime_error("Server::bind(): cannot listen on " + m_config.host + ":" + std::to_string(m_config.port));
    if (m_listenSocket >= 0) ::listen(m_listenSocket, 1024);
    m_guard = std::make_unique<ConnectionGuard>(m_port, std::chrono::seconds(m_config.requestDeadlineSeconds),
                                                m_config.maxConnectionsPerPeer);
    return m_port;
}

void Server::start() {
    if (m_port < 0) bind();
    m_sweeper = std::thread([this] { sweepLoop(); });
    m_listener = std::thread([this] { m_http->listen_after_bind(); });
    while (!m_http->is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

void Server::run() {
    if (m_port < 0) bind();
    m_sweeper = std::thread([this] { sweepLoop(); });
    m_http->listen_after_bind();
    stop();
}

void Server::drain(double seconds) {
    m_context->draining = true;
    m_context->notifyQueue();
    if (seconds > 0) {
        log::info("server: draining for " + std::to_string(seconds) + " s: new work gets 503");
        std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
    }
}

void Server::stop() {
    std::lock_guard lock(m_stopMutex);
    m_context->stopping = true;
    m_context->notifyQueue();
    m_http->stop();
    if (m_listener.joinable()) m_listener.join();
    if (m_sweeper.joinable()) m_sweeper.join();
}

std::string Server::url() const { return (m_config.tlsCert.empty() ? "http://" : "https://") + m_config.host + ":" + std::to_string(m_port); }

std::vector<std::string> Server::routes() const { return m_router->routes(); }

void Server::sweepLoop() {
    using namespace std::chrono;
    auto next = steady_clock::now();
    while (!m_context->stopping) {
        if (steady_clock::now() >= next) {
            try {
                if (int n = m_jobs->sweep(); n > 0) {
                    log::info("server", "requeued job(s) with expired leases", {{"count", n}});
                    m_context->notifyQueue();
                }
                // Interactive jobs whose client left or stopped steering free their worker.
                const int64_t now = m_context->clock.nowMs();
                for (const std::string& id : m_context->interactive.idleJobs(now, m_config.interactiveDisconnectMs(),
                                                                              m_config.interactiveIdleMs)) {
                    m_jobs->cancel(id);
                    m_context->interactive.forget(id);
                    log::info("server", "interactive job ended: its client is idle or gone", {{"job", id}});
                }
            } catch (const std::exception& e) {
                log::error("server", std::string("sweeper: ") + e.what());
            }
            next = steady_clock::now() + milliseconds(m_config.sweepIntervalMs);
        }
        std::this_thread::sleep_for(milliseconds(50));
    }
}

}  // namespace pf::server
