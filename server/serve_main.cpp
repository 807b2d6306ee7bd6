#include "serve_main.h"

#include <cctype>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include "common/args.h"
#include "common/error.h"
#include "common/log.h"
#include "server.h"

namespace pf::server {
namespace {

const char* kUsage =
    "usage: photonfarm-server [options]   (also: photonfarm serve [options])\n"
    "  --data DIR               data directory: SQLite store and files (PHOTONFARM_DATA_DIR, ./data)\n"
    "  --host HOST --port N     listen address (127.0.0.1:8080; PHOTONFARM_PORT); port 0: any free port\n"
    "  --port-file FILE         write the bound port to FILE once listening\n"
    "  --web DIR                the browser client served at / (PHOTONFARM_WEB_DIR, else the source tree's web/)\n"
    "  --client-token NAME=T    client NAME's token (repeatable; PHOTONFARM_CLIENT_TOKENS=\"alice=t1,bob=t2\");\n"
    "                           a bare T is client \"default\" (also PHOTONFARM_CLIENT_TOKEN, comma-separated)\n"
    "  --admin-token T          a client token that reads and acts on every client's jobs (PHOTONFARM_ADMIN_TOKEN)\n"
    "  --worker-token NAME=T    worker group NAME's token (repeatable; PHOTONFARM_WORKER_TOKENS=\"gpu=t1,cpu=t2\");\n"
    "                           a bare T is group \"default\" (also PHOTONFARM_WORKER_TOKEN, comma-separated);\n"
    "                           a group's workers reach only their own leases; the admin revokes a group with\n"
    "                           POST /api/v1/worker-tokens/NAME/revoke\n"
    "  --no-auth                no tokens at all (local demos only)\n"
    "  --threads N              HTTP worker threads (32)\n"
    "  --max-upload-mb N        largest request body (64)\n"
    "  --read-timeout S         socket read timeout (10)\n"
    "  --request-deadline S     a whole request must arrive within S seconds (30)\n"
    "  --max-connections-per-peer N  open connections one address may hold; 0: off, behind an ingress (16)\n"
    "  --max-unpacked-mb N      what a zip or multipart scene upload may unpack to (256)\n"
    "  --max-upload-entries N   files in one zip or multipart scene upload (1000)\n"
    "  --max-compression-ratio N  largest inflated:compressed ratio of a zip entry (200)\n"
    "  --max-active-jobs N      queued+running jobs per client, batch frames too; more get 429 (20000)\n"
    "  --max-queued-jobs N      queued jobs in all; more get 503 (100000)\n"
    "  --drain-seconds S        after SIGTERM, refuse new work with 503 for S seconds, then stop (0)\n"
    "  --tls-cert FILE --tls-key FILE  serve HTTPS (PEM certificate chain and key)\n"
    "  --lease-seconds S        lease lifetime after each heartbeat (30)\n"
    "  --retry-limit N          failures before a job fails (3)\n"
    "  --worker-failure-limit N failed leases in a row before a worker is quarantined (3)\n"
    "  --quarantine-seconds S   how long a quarantined worker may not lease (600)\n"
    "  --max-batch-frames N     most frames (jobs) in one batch (10000)\n"
    "  --device-memory-mb N     the smallest worker's device memory: jobs that need more get 422 (0: off)\n"
    "  --sweep-interval-ms N    how often expired leases are requeued (1000)\n"
    "  --preview-interval-ms N  fastest preview and tile upload rate per lease; faster gets 429 (250)\n"
    "  --interactive-idle-seconds S  an interactive job ends after S seconds without a camera move,\n"
    "                           or min(S, 15) without any request of its client (300)\n"
    "  --log-format text|json   log lines as text or JSON objects (PHOTONFARM_LOG_FORMAT, text)\n";

std::vector<std::string> commaList(const char* text) {
    std::vector<std::string> out;
    std::stringstream s(text ? text : "");
    std::string t;
    while (std::getline(s, t, ','))
        if (!t.empty()) out.push_back(t);
    return out;
}

bool validTokenName(const std::string& name) {
    if (name.empty() || name.size() > 64) return false;
    for (char c : name)
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.') return false;
    return true;
}

// "NAME=TOKEN" names its client (or worker group); a bare token (no '=') is "default".
// Error messages name the client or the position, never the token.
ServerConfig::NamedToken namedToken(const std::string& text, bool named, const std::string& where) {
    const size_t eq = text.find('=');
    if (!named && eq == std::string::npos) return {"default", text};
    const std::string name = eq == std::string::npos ? "" : text.substr(0, eq);
    if (!validTokenName(name) || eq + 1 >= text.size())
        throw SettingsError("photonfarm-server: " + where + " must be NAME=TOKEN (NAME: letters, digits, - _ .)");
    return {name, text.substr(eq + 1)};
}

// The flag (NAME=T or a bare T), the named list variable and the single-name variable
// (every token in it is "default", '=' or not): PHOTONFARM_CLIENT_TOKENS and
// PHOTONFARM_CLIENT_TOKEN for --client-token, the same with WORKER for --worker-token.
std::vector<ServerConfig::NamedToken> namedTokens(const cli::Args& args, const char* flag, const char* namedEnv,
                                                  const char* singleEnv) {
    std::vector<ServerConfig::NamedToken> out;
    for (const auto& t : args.values(flag)) out.push_back(namedToken(t, false, flag));
    for (const auto& t : commaList(std::getenv(namedEnv)))
        out.push_back(namedToken(t, true, std::string("each entry of ") + namedEnv));
    for (const auto& t : commaList(std::getenv(singleEnv))) out.push_back({"default", t});
    return out;
}

// One token, one identity: a token shared by two clients, or by a client and a worker,
// would make ownership ambiguous.
void checkTokensDistinct(const ServerConfig& c) {
    std::set<std::string> seen;
    auto add = [&seen](const std::string& token, const std::string& who) {
        if (!seen.insert(token).second)
            throw SettingsError("photonfarm-server: the token of " + who + " is also given to another client or worker");
    };
    for (const auto& t : c.clientTokens) add(t.token, "client " + t.name);
    if (!c.adminToken.empty()) add(c.adminToken, "the admin");
    for (const auto& t : c.workerTokens) add(t.token, "worker group " + t.name);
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
    if (cli::wantsHelp(argc, argv, first)) {
        std::fputs(kUsage, stdout);
        return 0;
    }
    cli::Args args(argc, argv, first,
                   {"--data", "--host", "--port", "--port-file", "--web", "--client-token", "--worker-token", "--threads",
                    "--max-upload-mb", "--read-timeout", "--lease-seconds", "--retry-limit", "--worker-failure-limit",
                    "--quarantine-seconds", "--max-batch-frames", "--device-memory-mb", "--sweep-interval-ms",
                    "--preview-interval-ms", "--log-format", "--admin-token", "--request-deadline",
                    "--max-connections-per-peer", "--max-unpacked-mb", "--max-upload-entries", "--max-compression-ratio",
                    "--max-active-jobs", "--max-queued-jobs", "--drain-seconds", "--tls-cert", "--tls-key",
                    "--interactive-idle-seconds"},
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
    config.clientTokens = namedTokens(args, "--client-token", "PHOTONFARM_CLIENT_TOKENS", "PHOTONFARM_CLIENT_TOKEN");
    const char* adminEnv = std::getenv("PHOTONFARM_ADMIN_TOKEN");
    config.adminToken = args.value("--admin-token").value_or(adminEnv ? adminEnv : "");
    config.workerTokens = namedTokens(args, "--worker-token", "PHOTONFARM_WORKER_TOKENS", "PHOTONFARM_WORKER_TOKEN");
    config.noAuth = args.flag("--no-auth");
    config.threads = args.integer("--threads", config.threads);
    config.maxUploadBytes = size_t(args.integer("--max-upload-mb", int(config.maxUploadBytes >> 20))) << 20;
    config.readTimeoutSeconds = args.integer("--read-timeout", config.readTimeoutSeconds);
    config.leaseMs = int64_t(args.number("--lease-seconds", double(config.leaseMs) / 1000.0) * 1000.0);
    config.retryLimit = args.integer("--retry-limit", config.retryLimit);
    config.workerFailureLimit = args.integer("--worker-failure-limit", config.workerFailureLimit);
    config.quarantineMs = int64_t(args.number("--quarantine-seconds", double(config.quarantineMs) / 1000.0) * 1000.0);
    config.maxBatchFrames = args.integer("--max-batch-frames", config.maxBatchFrames);
    const int deviceMemoryMb = args.integer("--device-memory-mb", 0);
    if (deviceMemoryMb < 0) throw SettingsError("photonfarm-server: --device-memory-mb must be 0 (off) or more");
    config.deviceMemoryBytes = size_t(deviceMemoryMb) << 20;
    if (config.workerFailureLimit < 1) throw SettingsError("photonfarm-server: --worker-failure-limit must be at least 1");
    if (config.quarantineMs < 0) throw SettingsError("photonfarm-server: --quarantine-seconds must be >= 0");
    if (config.maxBatchFrames < 1) throw SettingsError("photonfarm-server: --max-batch-frames must be at least 1");
    config.sweepIntervalMs = args.integer("--sweep-interval-ms", config.sweepIntervalMs);
    config.previewMinIntervalMs = args.integer("--preview-interval-ms", config.previewMinIntervalMs);
    config.interactiveIdleMs =
        int64_t(1000 * args.number("--interactive-idle-seconds", double(config.interactiveIdleMs) / 1000.0));
    config.requestDeadlineSeconds = args.integer("--request-deadline", config.requestDeadlineSeconds);
    config.maxConnectionsPerPeer = args.integer("--max-connections-per-peer", config.maxConnectionsPerPeer);
    config.maxUnpackedBytes =
        size_t(args.integer("--max-unpacked-mb", int(config.maxUnpackedBytes >> 20))) << 20;
    config.maxUploadEntries = args.integer("--max-upload-entries", config.maxUploadEntries);
    config.maxCompressionRatio = args.integer("--max-compression-ratio", config.maxCompressionRatio);
    config.maxActiveJobsPerClient = args.integer("--max-active-jobs", config.maxActiveJobsPerClient);
    config.maxQueuedJobs = args.integer("--max-queued-jobs", config.maxQueuedJobs);
    config.drainSeconds = args.number("--drain-seconds", config.drainSeconds);
    config.tlsCert = args.value("--tls-cert").value_or("");
    config.tlsKey = args.value("--tls-key").value_or("");
    if (config.tlsCert.empty() != config.tlsKey.empty())
        throw SettingsError("photonfarm-server: give both --tls-cert and --tls-key, or neither");
    if (config.maxActiveJobsPerClient < 1 || config.maxQueuedJobs < 1 || config.maxConnectionsPerPeer < 0 ||
        config.maxUploadEntries < 1 || config.maxCompressionRatio < 1 ||
        config.requestDeadlineSeconds < 1 || config.drainSeconds < 0)
        throw SettingsError("photonfarm-server: --max-active-jobs, --max-queued-jobs, --max-upload-entries, "
                            "--max-compression-ratio and --request-deadline must be positive, "
                            "--max-connections-per-peer (0: off) and --drain-seconds not negative");
    checkTokensDistinct(config);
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

    // Leases and deadlines must not jump with the system clock (common/clock.h).
    const SystemClock wall;
    const SteadyClock steady;
    const SteadyWallClock clock(wall, steady);
    Server server(config, clock);
    const int port = server.bind();
    if (auto file = args.value("--port-file")) {
        std::ofstream(*file + ".tmp") << port << "\n";
        std::rename((*file + ".tmp").c_str(), file->c_str());
    }
    log::info("server", "listening on " + server.url(),
              {{"url", server.url()}, {"data", config.dataDir.string()}, {"web", config.webDir.string()},
               {"leaseSeconds", double(config.leaseMs) / 1000.0}});
    std::thread waiter([&server, signals, drainSeconds = config.drainSeconds] {
        int sig = 0;
        sigwait(&signals, &sig);
        log::info("server", std::string(sig == SIGTERM ? "SIGTERM" : "SIGINT") + ", stopping");
        server.drain(drainSeconds);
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
