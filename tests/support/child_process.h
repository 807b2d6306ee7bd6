// What the tests that run real processes share: reading a log, waiting on a condition
// with a deadline (never a bare sleep), and a child process (a server, a worker, the
// CLI) with its stdout and stderr in a log file, killed when it goes out of scope.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace pf::test {

inline std::string readText(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// Polls done() every 20 ms until it holds or timeout passes; its last answer.
inline bool waitFor(const std::function<bool()>& done,
                    std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
        if (done()) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return done();
}

class Child {
public:
    // args[0] is the executable's path; env entries are "NAME=value".
    Child(const std::vector<std::string>& args, const std::filesystem::path& log,
          const std::vector<std::string>& env = {})
        : m_log(log) {
        m_pid = fork();
        if (m_pid == 0) {
            const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
            dup2(fd, 1);
            dup2(fd, 2);
            for (const auto& e : env) putenv(const_cast<char*>(e.c_str()));
            std::vector<char*> argv;
            for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
            argv.push_back(nullptr);
            execv(argv[0], argv.data());
            _exit(127);
        }
    }
    Child(const Child&) = delete;
    Child& operator=(const Child&) = delete;
    ~Child() { kill9(); }

    bool running() const { return m_pid > 0; }
    void kill9() { stop(SIGKILL); }
    // SIGTERM (a graceful stop) and its exit status; -1 when it was not running.
    int terminate() { return stop(SIGTERM); }
    void signal(int sig) const {
        if (m_pid > 0) ::kill(m_pid, sig);  // never kill(-1, ...): that is every process
    }
    // The exit status once it exits by itself within timeout; -1 if it did not.
    int waitExit(std::chrono::milliseconds timeout) {
        if (m_pid <= 0) return -1;
        int status = -1;
        if (!waitFor([&] { return waitpid(m_pid, &status, WNOHANG) == m_pid; }, timeout))
            return -1;
        m_pid = -1;
        return status;
    }
    std::string log() const { return readText(m_log); }

private:
    int stop(int sig) {
        if (m_pid <= 0) return -1;
        ::kill(m_pid, sig);
        int status = -1;
        waitpid(m_pid, &status, 0);
        m_pid = -1;
        return status;
    }

    pid_t m_pid = -1;
    std::filesystem::path m_log;
};

}  // namespace pf::test
