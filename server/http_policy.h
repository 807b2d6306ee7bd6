// The server's HTTP policy, apart from its routes: which front end (HTTPS with a
// certificate, else HTTP), its limits, which bodies are refused before they are read,
// how cpp-httplib's own refusals are answered (405 with Allow, the typed Error body),
// the request log line and the browser client's static files. Server::Server puts
// them together (server.cpp).
#pragma once

#include <filesystem>
#include <memory>

#include <httplib.h>

#include "server_config.h"

namespace pf::server {

class ConnectionGuard;
class Router;

// HTTPS through the OpenSSL support Debian's cpp-httplib is built with when the config
// names a certificate and key (PEM), else plain HTTP. Throws when the pair is unusable.
std::unique_ptr<httplib::Server> makeHttpServer(const ServerConfig& config);

// The explicit limits (STYLE.md rule 10): body size, read and write timeouts, keep-alive
// count, TCP_NODELAY, and the request thread pool.
void applyLimits(httplib::Server& http, const ServerConfig& config);

// The pre-routing check of a request's body. A body declared far over the limit (more
// than 4 times maxBody) is refused from its headers with 413, before any of it is read;
// one only somewhat over is left to cpp-httplib, which reads and discards it and then
// answers 413 (answerHttpError), which a client still writing does read. A request whose
// method cpp-httplib reads no body for but that carries one has its connection closed
// after the answer (the guard, when there is one), so the body is never parsed as the
// next request.
httplib::Server::HandlerResponse refuseBody(const httplib::Request& req, httplib::Response& res, size_t maxBody,
                                            ConnectionGuard* guard);

// cpp-httplib's own refusals, as the typed Error body: a route's path with a method it
// does not serve (cpp-httplib says 404, or 400 for a method it cannot dispatch such as
// TRACE) is 405 with Allow (from the router, when there is one); else 404 no such route,
// 413 too large, 400 bad request, or the status as http_error. A body a handler wrote is
// left alone.
void answerHttpError(const httplib::Request& req, httplib::Response& res, const Router* router);

// One log line per request: method, path and status only, never headers (tokens) or
// query strings, with the lease or job id of the path as a field. Refusals of a
// worker's call (401, 403, 409, 410) are info, errors warn, the rest debug.
void logRequest(const httplib::Request& req, const httplib::Response& res);

// The browser client: static files under webDir at "/" (index.html for "/"), tried
// before the API routes; cpp-httplib refuses a path with "..". Throws when the folder
// cannot be served.
void mountWebClient(httplib::Server& http, const std::filesystem::path& webDir);

}  // namespace pf::server
