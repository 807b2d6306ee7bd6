// The photonfarm server: the store (SQLite + files in the data directory), the job
// state machine, the HTTP routes of api/openapi.yaml on cpp-httplib, and the sweeper
// that requeues expired leases. Tests run it in-process on port 0; main.cpp runs it
// until SIGTERM/SIGINT.
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "common/clock.h"
#include "server_config.h"

namespace httplib {
class Server;
}

namespace pf::server {

class Database;
class Catalog;
class FileStore;
class JobStateMachine;
class Router;
class ConnectionGuard;
class WorkerTokens;
struct Context;

class Server {
public:
    Server(ServerConfig config, const Clock& clock);
    ~Server();  // stops and joins

    // Binds (config.port, or any free port when it is 0) and returns the port.
    int bind();
    // Serves on a background thread and returns once the listener runs.
    void start();
    // Serves on this thread until stop().
    void run();
    void stop();
    // Refuses new work with 503 (Retry-After) for seconds, then returns; stop() follows.
    void drain(double seconds);

    int port() const { return m_port; }
    std::string url() const;
    std::vector<std::string> routes() const;  // "GET /api/v1/jobs/{id}", sorted
    JobStateMachine& jobs() { return *m_jobs; }

private:
    void openStore();
    void applyPolicy();
    static void registerRoutes(Router& router);
    void sweepLoop();

    ServerConfig m_config;
    const Clock& m_clock;
    std::unique_ptr<Database> m_db;
    std::unique_ptr<FileStore> m_files;
    std::unique_ptr<Catalog> m_catalog;
    std::unique_ptr<JobStateMachine> m_jobs;
    std::unique_ptr<WorkerTokens> m_workerTokens;
    std::unique_ptr<Context> m_context;
    std::unique_ptr<httplib::Server> m_http;
    std::unique_ptr<Router> m_router;
    std::unique_ptr<ConnectionGuard> m_guard;
    std::thread m_listener, m_sweeper;
    int m_port = -1;
    int m_listenSocket = -1;
    std::mutex m_stopMutex;
};

}  // namespace pf::server
