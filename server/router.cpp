#include "router.h"

#include <algorithm>
#include <regex>

#include "common/log.h"
#include "handlers/api_error.h"

namespace pf::server {
namespace {

// "/api/v1/jobs/{id}/events" → "/api/v1/jobs/([^/]+)/events"
std::string toRegex(const std::string& pathTemplate) {
    static const std::regex param(R"(\{[A-Za-z]+\})");
    std::string out = std::regex_replace(pathTemplate, param, "([^/]+)");
    // A literal dot (preview.png) must not match any character.
    std::string escaped;
    for (char c : out) escaped += c == '.' ? std::string("\\.") : std::string(1, c);
    return escaped;
}

std::string bearerToken(const httplib::Request& req) {
    const std::string header = req.get_header_value("Authorization");
    const std::string prefix = "Bearer ";
    return header.compare(0, prefix.size(), prefix) == 0 ? header.substr(prefix.size()) : std::string();
}

// Routes that start new work are refused while the server drains: clients and workers
// retry them (Retry-After) against the server that replaces this one. Reads, and the
// calls that let running leases finish, are still answered.
bool startsWork(const std::string& method, Scope scope, const std::string& pathTemplate) {
    if (scope == Scope::kClient) return method != "GET";
    return method == "POST" && (pathTemplate == "/api/v1/leases" || pathTemplate == "/api/v1/workers");
}

}  // namespace

Caller identify(const ServerConfig& config, const WorkerTokens& workerTokens, const httplib::Request& req) {
    Caller caller;
    if (config.noAuth) {
        caller.client = "default";
        caller.admin = caller.worker = caller.everyGroup = true;
        return caller;
    }
    const std::string token = bearerToken(req);
    if (token.empty()) return caller;
    // Every token is compared (no early exit), so timing does not tell which matched.
    for (const auto& c : config.clientTokens)
        if (sameToken(c.token, token) && caller.client.empty()) caller.client = c.name;
    if (!config.adminToken.empty() && sameToken(config.adminToken, token)) {
        caller.client = "admin";
        caller.admin = true;
    }
    if (auto match = workerTokens.match(token)) {
        caller.worker = !match->revoked;
        caller.revokedWorker = match->revoked;
        caller.workerGroup = match->group;
    }
    return caller;
}

bool Router::authorize(const httplib::Request& req, httplib::Response& res, Scope scope) const {
    const ServerConfig& config = m_context.config;
    if (scope == Scope::kPublic || config.noAuth) return true;
    if (bearerToken(req).empty()) {
        res.set_header("WWW-Authenticate", "Bearer");
        sendError(res, 401, ErrorCode::kUnauthorized, "a bearer token is required (Authorization: Bearer <token>)");
        return false;
    }
    const Caller caller = m_context.caller(req);
    const bool client = !caller.client.empty(), worker = caller.worker;
    if (!client && !worker) {
        res.set_header("WWW-Authenticate", "Bearer error=\"invalid_token\"");
        sendError(res, 401, ErrorCode::kUnauthorized,
                  caller.revokedWorker ? "the worker token was revoked" : "the bearer token is not valid");
        return false;
    }
    const bool allowed = scope == Scope::kAny || (scope == Scope::kClient && client) ||
                         (scope == Scope::kWorker && worker) || (scope == Scope::kAdmin && caller.admin);
    if (!allowed) {
        sendError(res, 403, ErrorCode::kForbidden,
                  scope == Scope::kClient   ? "this route needs a client token, not a worker token"
                  : scope == Scope::kWorker ? "this route needs a worker token, not a client token"
                                            : "this route needs the admin token");
        return false;
    }
    return true;
}

void Router::add(const std::string& method, const std::string& pathTemplate, Scope scope, Handler handler) {
    m_routes.push_back(method + " " + pathTemplate);
    const bool refusedWhileDraining = startsWork(method, scope, pathTemplate);
    auto wrapped = [this, scope, refusedWhileDraining, handler = std::move(handler)](const httplib::Request& req,
                                                                                    httplib::Response& res) {
        ++m_context.requests;
        if (onRequest) onRequest(req);
        try {
            if (!authorize(req, res, scope)) return;
            if (refusedWhileDraining && m_context.draining) {
                res.set_header("Retry-After", "5");
                sendError(res, 503, ErrorCode::kShuttingDown,
                          "the server is shutting down; retry against its replacement");
                return;
            }
            handler(req, res);
        } catch (const ApiError& e) {
            sendError(res, e.status(), e.code(), e.what(), e.details());
        } catch (const StoreError& e) {
            log::error("server", "store: " + std::string(e.what()), {{"method", req.method}, {"path", req.path}});
            if (e.unwritable()) {
                // A full, failing or read-only data directory: this request changed
                // nothing; reads are still served and the same request succeeds once
                // the disk takes writes again.
                ++m_context.unwritableAnswers;
                res.set_header("Retry-After", "10");
                sendError(res, 507, ErrorCode::kInsufficientStorage,
                          "the data directory cannot be written now (full, failing or read-only); nothing was changed, "
                          "retry later",
                          {{"sqliteCode", e.sqliteCode()}, {"errno", e.errnoValue()}});
                return;
            }
            // Busy by SQLite's result code, after store/busy_retry.h waited it out.
            const bool busy = e.busy();
            if (busy) res.set_header("Retry-After", "1");
            sendError(res, busy ? 503 : 500, busy ? ErrorCode::kStoreBusy : ErrorCode::kInternal,
                      busy ? "the store is busy" : "internal error");
        } catch (const std::exception& e) {
            log::error("server", e.what(), {{"method", req.method}, {"path", req.path}});
            sendError(res, 500, ErrorCode::kInternal, "internal error");
        } catch (...) {
            log::error("server", "unknown exception", {{"method", req.method}, {"path", req.path}});
            sendError(res, 500, ErrorCode::kInternal, "internal error");
        }
    };
    const std::string pattern = toRegex(pathTemplate);
    m_patterns.emplace_back(method, std::regex(pattern));
    if (method == "GET") m_server.Get(pattern, wrapped);
    else if (method == "POST") m_server.Post(pattern, wrapped);
    else if (method == "PUT") m_server.Put(pattern, wrapped);
    else if (method == "DELETE") m_server.Delete(pattern, wrapped);
    else throw std::logic_error("Router::add(): method " + method);
}

std::string Router::allowedMethods(const std::string& path) const {
    std::string out;
    for (const auto& [method, pattern] : m_patterns)
        if (std::regex_match(path, pattern) && out.find(method) == std::string::npos)
            out += (out.empty() ? "" : ", ") + method;
    return out;
}

std::vector<std::string> Router::routes() const {
    std::vector<std::string> r = m_routes;
    std::sort(r.begin(), r.end());
    return r;
}

std::string pathId(const httplib::Request& req, int n, bool (*valid)(std::string_view), const char* what) {
    const std::string id = size_t(n) < req.matches.size() ? std::string(req.matches[n]) : std::string();
    if (!valid(id))
        throw ApiError(404, ErrorCode::kNotFound, std::string("no such ") + what, {{"id", id.substr(0, 80)}});
    return id;
}

}  // namespace pf::server
