// A `photonfarm worker` of the build as a child process (support/child_process.h) for
// the service tests: polling every second, previews every 0.2 s, its cache and log in
// the test's directory. Later flags in `extra` win over these (common/args.h).
// startWorker's child is killed (SIGKILL) when it goes out of scope, as a crash would;
// a WorkerProcess leaves as it would in a farm (SIGTERM: it hands its lease back).
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "support/child_process.h"

namespace pf::test {

inline std::unique_ptr<Child> startWorker(const std::string& url, const std::filesystem::path& dir,
                                          const std::string& name, const std::string& token,
                                          const std::vector<std::string>& extra = {}) {
    std::vector<std::string> args = {std::string(PHOTONFARM_BINARY_DIR) + "/worker/photonfarm",
                                     "worker", "--server", url, "--token", token, "--name", name,
                                     "--cache-dir", (dir / ("cache-" + name)).string(),
                                     "--poll-seconds", "1", "--preview-every", "0.2"};
    args.insert(args.end(), extra.begin(), extra.end());
    return std::make_unique<Child>(args, dir / (name + ".log"));
}

class WorkerProcess {
public:
    WorkerProcess(const std::string& url, const std::filesystem::path& dir, const std::string& name,
                  const std::string& token, const std::vector<std::string>& extra = {})
        : m_child(startWorker(url, dir, name, token, extra)) {}
    ~WorkerProcess() { stop(); }
    WorkerProcess(const WorkerProcess&) = delete;
    WorkerProcess& operator=(const WorkerProcess&) = delete;
    void stop() { m_child->terminate(); }  // SIGTERM, and waits for it
    std::string log() const { return m_child->log(); }

private:
    std::unique_ptr<Child> m_child;
};

}  // namespace pf::test
