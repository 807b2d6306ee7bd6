// Route registration with the contract's path templates. Each route is registered
// with the path exactly as api/openapi.yaml writes it ("/api/v1/jobs/{id}"), which
// becomes a cpp-httplib regex; the router remembers the (method, template) pairs so a
// test can check them against the spec. Every handler is wrapped: auth by scope, then
// any exception → the error body (500 for anything that is not an ApiError).
#pragma once

#include <atomic>
#include <condition_variable>
#include <functional>
#include <map>
#include <mutex>
#include <regex>
#include <string>
#include <vector>

#include <httplib.h>

#include "common/clock.h"
#include "handlers/lease_rate_limit.h"
#include "farm_metrics.h"
#include "interactive_hub.h"
#include "job_state_machine.h"
#include "server_config.h"
#include "store/catalog.h"
#include "store/file_store.h"
#include "worker_tokens.h"

namespace pf::server {

// Who sent a request, from its bearer token (router.cpp): a named client, the admin
// (a client that may act on every client's jobs), or a worker of a named group. Never
// holds the token.
struct Caller {
    std::string client;  // the client's name; empty for a worker or no valid token
    bool admin = false, worker = false;
    std::string workerGroup;      // a worker's group (worker_tokens.h); empty otherwise
    bool everyGroup = false;      // --no-auth: a worker caller acts for every group
    bool revokedWorker = false;   // a worker token that was revoked (then worker is false)
    // Whether this caller may see and act on something the named client owns.
    bool owns(const std::string& owner) const { return admin || (!client.empty() && client == owner); }
    // Whether this caller is a worker of the group (that registered a worker, say).
    bool inGroup(const std::string& group) const { return worker && (everyGroup || group == workerGroup); }
};
Caller identify(const ServerConfig& config, const WorkerTokens& workerTokens, const httplib::Request& req);

// What the handlers share.
struct Context {
    const ServerConfig& config;
    const Clock& clock;
    const Database& db;  // for its busy-retry counts (/metrics); the store's use goes through jobs and catalog
    JobStateMachine& jobs;
    Catalog& catalog;
    FileStore& files;
    WorkerTokens& workerTokens;
    std::atomic<bool> stopping{false};
    // Shutting down: new work is refused with 503 and Retry-After (server.cpp).
    std::atomic<bool> draining{false};
    Caller caller(const httplib::Request& req) const { return identify(config, workerTokens, req); }

    // Wakes long-polling lease requests when a job may have become available.
    std::mutex queueMutex;
    std::condition_variable queueChanged;
    void notifyQueue() { queueChanged.notify_all(); }

    LeaseRateLimit previewRate{clock, api::ErrorCode::kTooManyPreviews, "previews"};

    std::atomic<uint64_t> requests{0}, uploadBytes{0};
    std::atomic<uint64_t> unwritableAnswers{0};  // 507s: the data directory refused a write
    FarmMetrics farm;  // workers seen, pass times, photon rates (handlers/health.cpp)
    InteractiveHub interactive;  // interactive jobs' frames, picks and clients (issue 15)
};

enum class Scope {
    kPublic,  // no token: health, readiness, metrics
    kClient,  // client token
    kWorker,  // worker token
    kAny,     // either kind (scene downloads)
    kAdmin,   // the admin token (worker groups)
};

class Router {
public:
    using Handler = std::function<void(const httplib::Request&, httplib::Response&)>;

    Router(httplib::Server& server, Context& context) : m_server(server), m_context(context) {}

    void add(const std::string& method, const std::string& pathTemplate, Scope scope, Handler handler);
    // "GET /api/v1/jobs/{id}", sorted.
    std::vector<std::string> routes() const;
    // The methods some route serves at this path ("GET, DELETE"); empty: no route.
    std::string allowedMethods(const std::string& path) const;
    Context& context() { return m_context; }
    // Called with every request that reached a route, before its token is checked.
    std::function<void(const httplib::Request&)> onRequest;

private:
    bool authorize(const httplib::Request& req, httplib::Response& res, Scope scope) const;

    httplib::Server& m_server;
    Context& m_context;
    std::vector<std::string> m_routes;
    std::vector<std::pair<std::string, std::regex>> m_patterns;  // method, path regex
};

// The path parameter n (1-based) of a matched route, checked by a validator.
std::string pathId(const httplib::Request& req, int n, bool (*valid)(std::string_view), const char* what);

// One registration function per handler file (handlers/*.cpp).
void registerSceneRoutes(Router& router);
void registerJobRoutes(Router& router);
void registerBatchRoutes(Router& router);
void registerWorkerRoutes(Router& router);
void registerWorkerTokenRoutes(Router& router);
void registerEventRoutes(Router& router);
void registerTileRoutes(Router& router);
void registerInteractiveRoutes(Router& router);
void registerHealthRoutes(Router& router);

}  // namespace pf::server
