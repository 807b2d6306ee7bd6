// photonfarm worker --server URL [options]: serve render jobs from a photonfarm server
// (worker/service/worker_service.h).
#include <csignal>
#include <filesystem>
#include <cstdlib>
#include <unistd.h>

#include "cli/args.h"
#include "cli/commands.h"
#include "core/error.h"
#include "service/worker_service.h"

namespace pf::cli {
namespace {

service::WorkerService* g_worker = nullptr;

void onSignal(int) {
    if (g_worker) g_worker->stop();  // only sets an atomic flag
}

}  // namespace

int workerCommand(int argc, char** argv) {
    Args args(argc, argv, 2,
              {"--server", "--token", "--name", "--checkpoint-every", "--preview-every", "--poll-seconds",
               "--max-jobs", "--cache-dir", "--egl-device", "--ca-cert"},
              {"--require-gpu"});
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
