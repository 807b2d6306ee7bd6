#include "serve_main.h"

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "cli/args.h"
#include "core/error.h"
#include "core/log.h"
#include "server.h"

namespace pf::server {
namespace {

const char* kUsage =
    "usage: photonfarm-server [options]   (also: photonfarm serve [options])\n"
    "  --data DIR               data directory: SQLite store and files (PHOTONFARM_DATA_DIR, ./data)\n"
    "  --host HOST --port N     listen address (127.0.0.1:8080; PHOTONFARM_PORT); port 0: any free port\n"
    "  --port-file FILE         write the bound port to FILE once listening\n"
    "  --web DIR                the browser client served at / (PHOTONFARM_WEB_DIR, else the source tree's web/)\n"
    "  --client-token T         a client token (repeatable; PHOTONFARM_CLIENT_TOKEN, comma-separated)\n"
    "  --worker-token T         a worker token (repeatable; PHOTONFARM_WORKER_TOKEN, comma-separated)\n"
    "  --no-auth                no tokens at all (local demos only)\n"
    "  --threads N              HTTP worker threads (16)\n"
    "  --max-upload-mb N        largest request body (64)\n"
    "  --read-timeout S         socket read timeout (10)\n"
    "  --lease-seconds S        lease lifetime after each heartbeat (30)\n"
    "  --retry-limit N          failures before a job fails (3)\n"
    "  --worker-failure-limit N failed leases in a row before a worker is quarantined (3)\n"
    "  --quarantine-seconds S   how long a quarantined worker may not lease (600)\n"
    "  --max-batch-frames N     most frames (jobs) in one batch (10000)\n"
    "  --sweep-interval-ms N    how often expired leases are requeued (1000)\n"
    "  --preview-interval-ms N  fastest preview and tile upload rate per lease; faster gets 429 (250)\n"
    "  --log-format text|json   log lines as text or JSON objects (PHOTONFARM_LOG_FORMAT, text)\n";

std::vector<std::string> tokens(const cli::Args& args, const char* flag, const char* env) {
    std::vector<std::string> out = args.values(flag);
    if (const char* e = std::getenv(env)) {
        std::stringstream s(e);
        std::string t;
        while (std::getline(s, t, ','))
            if (!t.empty()) out.push_back(t);
    }
    return out;
}

// --web, PHOTONFARM_WEB_DIR, else the web/ folder of the source tree this was built
// from (when it exists), else none.
std::filesystem::path webDir(const cli::Args& args) {
    if (auto dir = args.value("--web")) return *dir;
    if (const char* e = std::getenv("PHOTONFARM_WEB_DIR"); e && *e) return e;
#ifdef PHOTONFARM_SOURCE_DIR
    const std::filesystem::path source = std::filesystem::path(PHOTONFARM_SOURCE_DIR) / "web";
    if (std::filesystem::is_directory(source)) return source;
#endif
    return {};
}

}  // namespace

int serveMain(int argc, char** argv, int first) {
    for (int i = first; i < argc; ++i)
        if (std::string(argv[i]) == "--help") {
            std::fputs(kUsage, stdout);
            return 0;
        }
    cli::Args args(argc, argv, first,
                   {"--data", "--host", "--port", "--port-file", "--web", "--client-token", "--worker-token", "--threads",
                    "--max-upload-mb", "--read-timeout", "--lease-seconds", "--retry-limit", "--worker-failure-limit",
                    "--quarantine-seconds", "--max-batch-frames", "--sweep-interval-ms",
                    "--preview-interval-ms", "--log-format"},
                   {"--no-auth"});
    if (!args.positionals().empty()) throw SettingsError("photonfarm-server: unexpected argument " + args.positionals()[0]);
    const char* formatEnv = std::getenv("PHOTONFARM_LOG_FORMAT");
    if (auto name = args.value("--log-format").value_or(formatEnv ? formatEnv : "text"); !name.empty()) {
        auto format = log::parseFormat(name);
        if (!format)
            throw SettingsError("photonfarm-server: --log-format / PHOTONFARM_LOG_FORMAT must be text or json, not " + name);
        log::setFormat(*format);
    }
    ServerConfig config;
    const char* dataEnv = std::getenv("PHOTONFARM_DATA_DIR");
    config.dataDir = args.value("--data").value_or(dataEnv ? dataEnv : "data");
    config.host = args.value("--host").value_or(config.host);
    const char* portEnv = std::getenv("PHOTONFARM_PORT");
    config.port = args.integer("--port", portEnv ? std::atoi(portEnv) : config.port);
    config.webDir = webDir(args);
    if (!config.webDir.empty() && !std::filesystem::is_directory(config.webDir))
        throw SettingsError("photonfarm-server: --web " + config.webDir.string() + " is not a directory");
    config.clientTokens = tokens(args, "--client-token", "PHOTONFARM_CLIENT_TOKEN");
    config.workerTokens = tokens(args, "--worker-token", "PHOTONFARM_WORKER_TOKEN");
    config.noAuth = args.flag("--no-auth");
    config.threads = args.integer("--threads", config.threads);
    config.maxUploadBytes = size_t(args.integer("--max-upload-mb", int(config.maxUploadBytes >> 20))) << 20;
    config.readTimeoutSeconds = args.integer("--read-timeout", config.readTimeoutSeconds);
    config.leaseMs = int64_t(args.number("--lease-seconds", double(config.leaseMs) / 1000.0) * 1000.0);
    config.retryLimit = args.integer("--retry-limit", config.retryLimit);
    config.workerFailureLimit = args.integer("--worker-failure-limit", config.workerFailureLimit);
    config.quarantineMs = int64_t(args.number("--quarantine-seconds", double(config.quarantineMs) / 1000.0) * 1000.0);
    config.maxBatchFrames = args.integer("--max-batch-frames", config.maxBatchFrames);
    if (config.workerFailureLimit < 1) throw SettingsError("photonfarm-server: --worker-failure-limit must be at least 1");
    if (config.quarantineMs < 0) throw SettingsError("photonfarm-server: --quarantine-seconds must be >= 0");
    if (config.maxBatchFrames < 1) throw SettingsError("photonfarm-server: --max-batch-frames must be at least 1");
    config.sweepIntervalMs = args.integer("--sweep-interval-ms", config.sweepIntervalMs);
    config.previewMinIntervalMs = args.integer("--preview-interval-ms", config.previewMinIntervalMs);
    if (config.threads < 2 || config.threads > 1024) throw SettingsError("photonfarm-server: --threads must be in [2, 1024]");
    if (config.leaseMs < 500) throw SettingsError("photonfarm-server: --lease-seconds must be at least 0.5");
    if (!config.noAuth && (config.clientTokens.empty() || config.workerTokens.empty()))
        throw SettingsError("photonfarm-server: give --client-token and --worker-token (or PHOTONFARM_CLIENT_TOKEN and "
                            "PHOTONFARM_WORKER_TOKEN), or --no-auth for a local demo");
    if (config.noAuth) log::warn("server", "--no-auth: every route is open to anyone who can reach " + config.host);

    // Signals are taken by a thread with sigwait, so stop() never runs in a handler.
    sigset_t signals;
    sigemptyset(&signals);
    sigaddset(&signals, SIGTERM);
    sigaddset(&signals, SIGINT);
    pthread_sigmask(SIG_BLOCK, &signals, nullptr);
    std::signal(SIGPIPE, SIG_IGN);

    SystemClock clock;
    Server server(config, clock);
    const int port = server.bind();
    if (auto file = args.value("--port-file")) {
        std::ofstream(*file + ".tmp") << port << "\n";
        std::rename((*file + ".tmp").c_str(), file->c_str());
    }
    log::info("server", "listening on " + server.url(),
              {{"url", server.url()}, {"data", config.dataDir.string()}, {"web", config.webDir.string()},
               {"leaseSeconds", double(config.leaseMs) / 1000.0}});
    std::thread waiter([&server, signals] {
        int sig = 0;
        sigwait(&signals, &sig);
        log::info("server", std::string(sig == SIGTERM ? "SIGTERM" : "SIGINT") + ", stopping");
        server.stop();
    });
    server.run();
    // run() returned: either a signal stopped it, or the listener failed; wake the waiter.
    pthread_kill(waiter.native_handle(), SIGTERM);
    waiter.join();
    log::info("server", "stopped");
    return 0;
}

}  // namespace pf::server
