// photonfarm worker --server URL [options]: serve render jobs from a photonfarm server
// (worker/service/worker_service.h).
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <cstdlib>
#include <unistd.h>

#include "common/args.h"
#include "cli/commands.h"
#include "common/error.h"
#include "common/log.h"
#include "service/worker_service.h"

namespace pf::cli {
namespace {

service::WorkerService* g_worker = nullptr;

void onSignal(int) {
    if (g_worker) g_worker->stop();  // only sets an atomic flag
}

const char* kUsage =
    "usage: photonfarm worker --server URL [options]\n"
    "  render jobs leased from a photonfarm server (worker/service/worker_service.h)\n"
    "  --server URL               the server, http:// or https://\n"
    "  --token T                  worker token (PHOTONFARM_WORKER_TOKEN)\n"
    "  --ca-cert FILE             PEM CA certificates for an https:// server (PHOTONFARM_CA_CERT; else the system's)\n"
    "  --name NAME                shown in GET /api/v1/workers (host:pid)\n"
    "  --require-gpu              refuse a software renderer (llvmpipe)\n"
    "  --egl-device N             the EGL device (PHOTONFARM_EGL_DEVICE)\n"
    "  --checkpoint-every S       upload a checkpoint every S seconds; 0: after every pass (30)\n"
    "  --preview-every S          previews and progressive tiles at most every S seconds (0.5)\n"
    "  --tile-size N              progressive tiles of N x N pixels, even, 8..512 (64)\n"
    "  --tile-threshold X         skip a tile whose mean relative change is below X, 0..1 (0.01)\n"
    "  --poll-seconds S           long-poll wait per lease request, 0..30 (10)\n"
    "  --max-jobs N               exit after N jobs; 0: never (0)\n"
    "  --cache-dir DIR            scene cache and scratch files (the system's temp folder)\n"
    "  --log-format text|json     log lines as text or JSON objects (PHOTONFARM_LOG_FORMAT, text)\n";

}  // namespace

int workerCommand(int argc, char** argv) {
    if (wantsHelp(argc, argv, 2)) {
        std::fputs(kUsage, stdout);
        return kExitOk;
    }
    Args args(argc, argv, 2,
              {"--server", "--token", "--name", "--checkpoint-every", "--preview-every", "--poll-seconds", "--max-jobs",
               "--cache-dir", "--egl-device", "--tile-size", "--tile-threshold", "--log-format", "--ca-cert"},
              {"--require-gpu"});
    const char* formatEnv = std::getenv("PHOTONFARM_LOG_FORMAT");
    if (auto name = args.value("--log-format").value_or(formatEnv ? formatEnv : "text"); !name.empty()) {
        auto format = log::parseFormat(name);
        if (!format)
            throw SettingsError("photonfarm worker: --log-format / PHOTONFARM_LOG_FORMAT must be text or json, not " +
                                name);
        log::setFormat(*format);
    }
    service::WorkerOptions options;
    options.serverUrl = args.value("--server").value_or("");
    if (options.serverUrl.empty()) throw SettingsError("usage: photonfarm worker --server URL [--token T] [--name N] "
                                                       "[--require-gpu] [--checkpoint-every SECONDS]");
    const char* envToken = std::getenv("PHOTONFARM_WORKER_TOKEN");
    options.token = args.value("--token").value_or(envToken ? envToken : "");
    char host[256] = "worker";
    gethostname(host, sizeof host - 1);
    options.name = args.value("--name").value_or(std::string(host) + ":" + std::to_string(getpid()));
    options.requireGpu = args.flag("--require-gpu");
    options.checkpointEverySeconds = args.number("--checkpoint-every", options.checkpointEverySeconds);
    options.previewEverySeconds = args.number("--preview-every", options.previewEverySeconds);
    options.pollSeconds = args.integer("--poll-seconds", options.pollSeconds);
    options.maxJobs = args.integer("--max-jobs", options.maxJobs);
    options.eglDevice = args.integer("--egl-device", options.eglDevice);
    if (auto dir = args.value("--cache-dir")) options.cacheDir = *dir;
    options.tileSize = args.integer("--tile-size", options.tileSize);
    options.tileThreshold = args.number("--tile-threshold", options.tileThreshold);
    if (options.tileSize < 8 || options.tileSize > 512 || options.tileSize % 2 != 0)
        throw SettingsError("photonfarm worker: --tile-size must be even and in [8, 512]");
    if (!(options.tileThreshold >= 0 && options.tileThreshold <= 1))
        throw SettingsError("photonfarm worker: --tile-threshold must be in [0, 1]");
    // https:// servers: their certificate is checked against --ca-cert (PEM), else the
    // system's CA store.
    const char* envCa = std::getenv("PHOTONFARM_CA_CERT");
    options.caCertFile = args.value("--ca-cert").value_or(envCa ? envCa : "");
    if (!options.caCertFile.empty() && !std::filesystem::is_regular_file(options.caCertFile))
        throw SettingsError("photonfarm worker: --ca-cert " + options.caCertFile + " is not a file");
    if (options.checkpointEverySeconds < 0) throw SettingsError("photonfarm worker: --checkpoint-every must be >= 0");
    if (options.pollSeconds < 0 || options.pollSeconds > 30)
        throw SettingsError("photonfarm worker: --poll-seconds must be in [0, 30]");

    service::WorkerService worker(options);
    g_worker = &worker;
    std::signal(SIGTERM, onSignal);
    std::signal(SIGINT, onSignal);
    std::signal(SIGPIPE, SIG_IGN);
    const int code = worker.run();
    g_worker = nullptr;
    return code;
}

}  // namespace pf::cli
