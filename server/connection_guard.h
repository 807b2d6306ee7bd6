// Slow clients (slow-loris): cpp-httplib gives every connection a pool thread for as
// long as it trickles bytes, and its read timeout restarts with each byte, so a few
// dozen connections sending a byte a second would hold every thread. The guard watches
// the server's accepted sockets (found in /proc/self/fd by their local port) and shuts
// down, which wakes the thread blocked on it:
//   - a connection whose current request has not reached a handler within the whole-
//     request deadline (headers and body; measured from accept or from the end of the
//     previous response on a kept-alive connection), and
//   - the newest connections of a peer address holding more than its cap at once,
// so one address cannot take more than its cap of threads, and nothing holds a thread
// for longer than the deadline before its request is whole. A request inside a handler
// (an upload being validated, a long poll, an event stream) is not cut.
//
// Residual risk, accepted: many addresses each under the cap can still fill the pool
// for up to the deadline; behind an ingress every connection has the ingress's address,
// so set the cap to 0 (off) there and let the ingress limit clients.
#pragma once

#include <atomic>
#include <chrono>
#include <map>
#include <mutex>
#include <string>
#include <thread>

namespace pf::server {

class ConnectionGuard {
public:
    // port: the server's listening port; cap 0: no per-peer cap.
    ConnectionGuard(int port, std::chrono::milliseconds deadline, int perPeerCap);
    ~ConnectionGuard();

    // From the route wrapper (the request is whole) and the logger (answered).
    void requestArrived(const std::string& addr, int port);
    void responseSent(const std::string& addr, int port);

    // Shuts the connection down once its response is sent: for a request whose body
    // cpp-httplib does not read (GET, OPTIONS... with a body), so the unread bytes are
    // never parsed as a next request; cpp-httplib 0.11 ignores "Connection: close" set
    // by a handler.
    void closeAfterResponse(const std::string& addr, int port);

    uint64_t cutByDeadline() const { return m_cutDeadline; }
    uint64_t cutByCap() const { return m_cutCap; }

private:
    struct Connection {
        int fd = -1;
        std::chrono::steady_clock::time_point waitingSince;
        bool inHandler = false;
        bool seen = false;  // in the latest scan
        bool closeAfterResponse = false;
    };
    void loop();
    void scan();

    int m_port;
    std::chrono::milliseconds m_deadline;
    int m_cap;
    std::mutex m_mutex;
    std::map<std::string, Connection> m_connections;  // "addr:port" of the peer
    std::atomic<bool> m_stop{false};
    std::atomic<uint64_t> m_cutDeadline{0}, m_cutCap{0};
    std::thread m_thread;
};

}  // namespace pf::server
