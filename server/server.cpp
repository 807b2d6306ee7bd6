#include "server.h"

#include <algorithm>
#include <chrono>

#include <httplib.h>
#include <sys/socket.h>

#include "common/log.h"
#include "handlers/api_error.h"
#include "http_policy.h"
#include "job_state_machine.h"
#include "connection_guard.h"
#include "router.h"
#include "store/catalog.h"
#include "store/database.h"
#include "store/file_store.h"
#include "worker_tokens.h"

namespace pf::server {

Server::Server(ServerConfig config, const Clock& clock) : m_config(std::move(config)), m_clock(clock) {
    openStore();
    m_http = makeHttpServer(m_config);
    applyLimits(*m_http, m_config);
    applyPolicy();
    if (!m_config.webDir.empty()) mountWebClient(*m_http, m_config.webDir);
    m_router = std::make_unique<Router>(*m_http, *m_context);
    m_router->onRequest = [this](const httplib::Request& req) {
        if (m_guard) m_guard->requestArrived(req.remote_addr, req.remote_port);
    };
    registerRoutes(*m_router);
}

// The data directory's SQLite store and files, the job state machine on them, the
// worker groups' tokens, and the Context every handler reads.
void Server::openStore() {
    std::filesystem::create_directories(m_config.dataDir);
    m_db =
        std::make_unique<Database>(m_config.dataDir / "photonfarm.db",
                                   BusyRetry::Policy{std::min(50, m_config.storeBusyWaitMs), m_config.storeBusyWaitMs});
    m_files = std::make_unique<FileStore>(m_config.dataDir);
    m_catalog = std::make_unique<Catalog>(*m_db, m_clock);
    m_jobs = std::make_unique<JobStateMachine>(
        *m_db, m_clock, JobStateMachine::Options{m_config.leaseMs, m_config.retryLimit, m_config.workerFailureLimit,
                                                   m_config.quarantineMs});
    m_workerTokens = std::make_unique<WorkerTokens>(m_config.workerTokens);
    m_workerTokens->markRevoked(m_jobs->revokedTokenFingerprints());  // revoked before a restart stay revoked
    m_context.reset(new Context{m_config, m_clock, *m_db, *m_jobs, *m_catalog, *m_files, *m_workerTokens});
}

// The HTTP policy (http_policy.h) on this server's connection guard and router, which
// exist only once bound and built: the listening socket, the log line, body refusal
// before routing, cpp-httplib's refusals and a handler's exception.
void Server::applyPolicy() {
    httplib::Server& http = *m_http;
    // cpp-httplib listens with a backlog of 5 (compiled into Debian's library): a burst
    // of connections (workers racing for a lease, a load test) overflows it, and some
    // clients see their connection drop. The listening socket is remembered here and
    // listen() is called again after binding with a backlog for bursts.
    http.set_socket_options([this](socket_t sock) {
        int yes = 1;
        setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
        m_listenSocket = sock;
    });
    http.set_logger([this](const httplib::Request& req, const httplib::Response& res) {
        if (m_guard) m_guard->responseSent(req.remote_addr, req.remote_port);
        logRequest(req, res);
    });
    http.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
        return refuseBody(req, res, m_config.maxUploadBytes, m_guard.get());
    });
    http.set_error_handler(
        [this](const httplib::Request& req, httplib::Response& res) { answerHttpError(req, res, m_router.get()); });
    http.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr) {
        sendError(res, 500, ErrorCode::kInternal, "internal error");
    });
}

void Server::registerRoutes(Router& router) {
    // The settings schema (api/render_settings.schema.json, embedded at build time):
    // the web client builds its settings form and validation messages from it.
    router.add("GET", "/api/v1/schema/render-settings", Scope::kPublic, [](const auto&, auto& res) {
        static const char* const kSchema =
#include "render_settings_schema.inc"
            ;
        res.set_content(kSchema, "application/schema+json");
    });
    registerSceneRoutes(router);
    registerJobRoutes(router);
    registerBatchRoutes(router);
    registerWorkerRoutes(router);
    registerWorkerTokenRoutes(router);
    registerEventRoutes(router);
    registerTileRoutes(router);
    registerInteractiveRoutes(router);
    registerHealthRoutes(router);
}

Server::~Server() { stop(); }

int Server::bind() {
    if (m_config.port == 0) m_port = m_http->bind_to_any_port(m_config.host);
    else m_port = m_http->bind_to_port(m_config.host, m_config.port) ? m_config.port : -1;
    if (m_port < 0)
        throw std::runtime_error("Server::bind(): cannot listen on " + m_config.host + ":" +
                                 std::to_string(m_config.port));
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

std::string Server::url() const {
    return (m_config.tlsCert.empty() ? "http://" : "https://") + m_config.host + ":" + std::to_string(m_port);
}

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
