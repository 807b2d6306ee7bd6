#include "serve_main.h"

#include <cctype>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>

#include "common/args.h"
#include "common/error.h"
#include "common/log.h"
#include "server.h"

namespace pf::server {
namespace {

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
        throw SettingsError(where + " must be NAME=TOKEN (NAME: letters, digits, - _ .)");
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
            throw SettingsError("the token of " + who +
                                " is also given to another client or worker");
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

// Readers of one option into the config: a member as an integer, as megabytes, as
// seconds kept in milliseconds, as a number, as a path.
template <auto kMember>
void integer(const cli::Args& args, const char* flag, ServerConfig& c) {
    c.*kMember = args.integer(flag, c.*kMember);
}
template <auto kMember>
void megabytes(const cli::Args& args, const char* flag, ServerConfig& c) {
    c.*kMember = size_t(args.integer(flag, int(c.*kMember >> 20))) << 20;
}
template <auto kMember>
void secondsAsMs(const cli::Args& args, const char* flag, ServerConfig& c) {
    c.*kMember = int64_t(args.number(flag, double(c.*kMember) / 1000.0) * 1000.0);
}
template <auto kMember>
void number(const cli::Args& args, const char* flag, ServerConfig& c) {
    c.*kMember = args.number(flag, c.*kMember);
}
template <auto kMember>
void path(const cli::Args& args, const char* flag, ServerConfig& c) {
    if (auto v = args.value(flag)) c.*kMember = *v;
}
std::string envOr(const char* name, const std::string& fallback) {
    const char* e = std::getenv(name);
    return e ? e : fallback;
}

// One row per option, in --help's order: its name, the value it takes (nullptr: none),
// what --help says of it (a '\n' continues on the next line, indented), and how it is
// read into the config (nullptr: serveMain reads it itself: --log-format before
// anything is logged, --port-file once the port is bound). The usage text and the
// parser's option sets are both made from this table.
struct ServeOption {
    const char* flag;
    const char* value;
    const char* help;
    void (*read)(const cli::Args& args, const char* flag, ServerConfig& c);
};

const ServeOption kOptions[] = {
    {"--data", "DIR", "data directory: SQLite store and files (PHOTONFARM_DATA_DIR, ./data)",
     [](const cli::Args& a, const char* f, ServerConfig& c) {
         c.dataDir = a.value(f).value_or(envOr("PHOTONFARM_DATA_DIR", "data"));
     }},
    {"--host", "HOST", "listen address (127.0.0.1)",
     [](const cli::Args& a, const char* f, ServerConfig& c) { c.host = a.value(f).value_or(c.host); }},
    {"--port", "N", "listen port (8080; PHOTONFARM_PORT); 0: any free port",
     [](const cli::Args& a, const char* f, ServerConfig& c) {
         const char* env = std::getenv("PHOTONFARM_PORT");
         c.port = a.integer(f, env ? std::atoi(env) : c.port);
     }},
    {"--port-file", "FILE", "write the bound port to FILE once listening", nullptr},
    {"--web", "DIR", "the browser client served at / (PHOTONFARM_WEB_DIR, else the source tree's web/)",
     [](const cli::Args& a, const char*, ServerConfig& c) { c.webDir = webDir(a); }},
    {"--client-token", "NAME=T",
     "client NAME's token (repeatable; PHOTONFARM_CLIENT_TOKENS=\"alice=t1,bob=t2\");\n"
     "a bare T is client \"default\" (also PHOTONFARM_CLIENT_TOKEN, comma-separated)",
     [](const cli::Args& a, const char* f, ServerConfig& c) {
         c.clientTokens = namedTokens(a, f, "PHOTONFARM_CLIENT_TOKENS", "PHOTONFARM_CLIENT_TOKEN");
     }},
    {"--admin-token", "T", "a client token that reads and acts on every client's jobs (PHOTONFARM_ADMIN_TOKEN)",
     [](const cli::Args& a, const char* f, ServerConfig& c) {
         c.adminToken = a.value(f).value_or(envOr("PHOTONFARM_ADMIN_TOKEN", ""));
     }},
    {"--worker-token", "NAME=T",
     "worker group NAME's token (repeatable; PHOTONFARM_WORKER_TOKENS=\"gpu=t1,cpu=t2\");\n"
     "a bare T is group \"default\" (also PHOTONFARM_WORKER_TOKEN, comma-separated);\n"
     "a group's workers reach only their own leases; the admin revokes a group with\n"
     "POST /api/v1/worker-tokens/NAME/revoke",
     [](const cli::Args& a, const char* f, ServerConfig& c) {
         c.workerTokens = namedTokens(a, f, "PHOTONFARM_WORKER_TOKENS", "PHOTONFARM_WORKER_TOKEN");
     }},
    {"--no-auth", nullptr, "no tokens at all (local demos only)",
     [](const cli::Args& a, const char* f, ServerConfig& c) { c.noAuth = a.flag(f); }},
    {"--threads", "N", "HTTP worker threads (32)", integer<&ServerConfig::threads>},
    {"--max-upload-mb", "N", "largest request body (64)", megabytes<&ServerConfig::maxUploadBytes>},
    {"--read-timeout", "S", "socket read timeout (10)", integer<&ServerConfig::readTimeoutSeconds>},
    {"--request-deadline", "S", "a whole request must arrive within S seconds (30)",
     integer<&ServerConfig::requestDeadlineSeconds>},
    {"--max-connections-per-peer", "N", "open connections one address may hold; 0: off, behind an ingress (16)",
     integer<&ServerConfig::maxConnectionsPerPeer>},
    {"--max-unpacked-mb", "N", "what a zip or multipart scene upload may unpack to (256)",
     megabytes<&ServerConfig::maxUnpackedBytes>},
    {"--max-upload-entries", "N", "files in one zip or multipart scene upload (1000)",
     integer<&ServerConfig::maxUploadEntries>},
    {"--max-compression-ratio", "N", "largest inflated:compressed ratio of a zip entry (200)",
     integer<&ServerConfig::maxCompressionRatio>},
    {"--max-active-jobs", "N", "queued+running jobs per client, batch frames too; more get 429 (20000)",
     integer<&ServerConfig::maxActiveJobsPerClient>},
    {"--max-queued-jobs", "N", "queued jobs in all; more get 503 (100000)", integer<&ServerConfig::maxQueuedJobs>},
    {"--drain-seconds", "S", "after SIGTERM, refuse new work with 503 for S seconds, then stop (0)",
     number<&ServerConfig::drainSeconds>},
    {"--tls-cert", "FILE", "serve HTTPS: the PEM certificate chain (with --tls-key)", path<&ServerConfig::tlsCert>},
    {"--tls-key", "FILE", "the PEM key of --tls-cert", path<&ServerConfig::tlsKey>},
    {"--lease-seconds", "S", "lease lifetime after each heartbeat (30)", secondsAsMs<&ServerConfig::leaseMs>},
    {"--retry-limit", "N", "failures before a job fails (3)", integer<&ServerConfig::retryLimit>},
    {"--worker-failure-limit", "N", "failed leases in a row before a worker is quarantined (3)",
     integer<&ServerConfig::workerFailureLimit>},
    {"--quarantine-seconds", "S", "how long a quarantined worker may not lease (600)",
     secondsAsMs<&ServerConfig::quarantineMs>},
    {"--max-batch-frames", "N", "most frames (jobs) in one batch (10000)", integer<&ServerConfig::maxBatchFrames>},
    {"--device-memory-mb", "N", "the smallest worker's device memory: jobs that need more get 422 (0: off)",
     [](const cli::Args& a, const char* f, ServerConfig& c) {
         const int mb = a.integer(f, 0);
         if (mb < 0) throw SettingsError("--device-memory-mb must be 0 (off) or more");
         c.deviceMemoryBytes = size_t(mb) << 20;
     }},
    {"--sweep-interval-ms", "N", "how often expired leases are requeued (1000)",
     integer<&ServerConfig::sweepIntervalMs>},
    {"--preview-interval-ms", "N", "fastest preview and tile upload rate per lease; faster gets 429 (250)",
     integer<&ServerConfig::previewMinIntervalMs>},
    {"--interactive-idle-seconds", "S",
     "an interactive job ends after S seconds without a camera move,\n"
     "or min(S, 15) without any request of its client (300)",
     secondsAsMs<&ServerConfig::interactiveIdleMs>},
    {"--log-format", "text|json", "log lines as text or JSON objects (PHOTONFARM_LOG_FORMAT, text)", nullptr},
};

// --help: "  --flag VALUE" in 24 columns (longer ones take two spaces), then the help;
// its continuation lines are indented under it.
std::string usage() {
    std::string out = "usage: photonfarm-server [options]   (also: photonfarm serve [options])\n";
    constexpr size_t kWidth = 24;
    const std::string indent(2 + kWidth + 1, ' ');
    for (const ServeOption& o : kOptions) {
        std::string label = std::string(o.flag) + (o.value ? std::string(" ") + o.value : "");
        label += label.size() <= kWidth ? std::string(kWidth + 1 - label.size(), ' ') : "  ";
        std::string help = o.help;
        for (size_t at = help.find('\n'); at != std::string::npos; at = help.find('\n', at + 1))
            help.insert(at + 1, indent);
        out += "  " + label + help + "\n";
    }
    return out;
}

cli::Args parseOptions(int argc, char** argv, int first) {
    std::set<std::string> valued, flags;
    for (const ServeOption& o : kOptions) (o.value ? valued : flags).insert(o.flag);
    cli::Args args(argc, argv, first, valued, flags);
    if (!args.positionals().empty())
        throw SettingsError("unexpected argument " + args.positionals()[0]);
    return args;
}

// --log-format, else PHOTONFARM_LOG_FORMAT, else text: set before anything is logged.
void setLogFormat(const cli::Args& args) {
    const std::string name = args.value("--log-format").value_or(envOr("PHOTONFARM_LOG_FORMAT", "text"));
    if (name.empty()) return;
    auto format = log::parseFormat(name);
    if (!format)
        throw SettingsError("--log-format / PHOTONFARM_LOG_FORMAT must be text or json, not " +
                            name);
    log::setFormat(*format);
}

// What the options' values may be together; each refusal names its option.
void checkConfig(const ServerConfig& config) {
    if (!config.webDir.empty() && !std::filesystem::is_directory(config.webDir))
        throw SettingsError("--web " + config.webDir.string() + " is not a directory");
    if (config.workerFailureLimit < 1)
        throw SettingsError("--worker-failure-limit must be at least 1");
    if (config.quarantineMs < 0) throw SettingsError("--quarantine-seconds must be >= 0");
    if (config.maxBatchFrames < 1) throw SettingsError("--max-batch-frames must be at least 1");
    if (config.tlsCert.empty() != config.tlsKey.empty())
        throw SettingsError("give both --tls-cert and --tls-key, or neither");
    if (config.maxActiveJobsPerClient < 1 || config.maxQueuedJobs < 1 || config.maxConnectionsPerPeer < 0 ||
        config.maxUploadEntries < 1 || config.maxCompressionRatio < 1 ||
        config.requestDeadlineSeconds < 1 || config.drainSeconds < 0)
        throw SettingsError("--max-active-jobs, --max-queued-jobs, --max-upload-entries, "
                            "--max-compression-ratio and --request-deadline must be positive, "
                            "--max-connections-per-peer (0: off) and --drain-seconds not negative");
    checkTokensDistinct(config);
    if (config.threads < 2 || config.threads > 1024)
        throw SettingsError("--threads must be in [2, 1024]");
    if (config.leaseMs < 500) throw SettingsError("--lease-seconds must be at least 0.5");
    if (!config.noAuth && (config.clientTokens.empty() || config.workerTokens.empty()))
        throw SettingsError("give --client-token and --worker-token (or PHOTONFARM_CLIENT_TOKEN and "
                            "PHOTONFARM_WORKER_TOKEN), or --no-auth for a local demo");
}

ServerConfig configFrom(const cli::Args& args) {
    ServerConfig config;
    for (const ServeOption& o : kOptions)
        if (o.read) o.read(args, o.flag, config);
    checkConfig(config);
    return config;
}

// Serves until SIGTERM or SIGINT (then drains for config.drainSeconds), writing the
// bound port to portFile first when one is given.
int serveUntilSignalled(const ServerConfig& config, const std::optional<std::string>& portFile) {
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
    if (portFile) {
        std::ofstream(*portFile + ".tmp") << port << "\n";
        std::rename((*portFile + ".tmp").c_str(), portFile->c_str());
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

}  // namespace

int serveMain(int argc, char** argv, int first) {
    if (cli::wantsHelp(argc, argv, first)) {
        std::fputs(usage().c_str(), stdout);
        return 0;
    }
    const cli::Args args = parseOptions(argc, argv, first);
    setLogFormat(args);
    const ServerConfig config = configFrom(args);
    if (config.noAuth) log::warn("server", "--no-auth: every route is open to anyone who can reach " + config.host);
    return serveUntilSignalled(config, args.value("--port-file"));
}

}  // namespace pf::server
