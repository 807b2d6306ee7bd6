#include "connection_guard.h"

#include <arpa/inet.h>
#include <dirent.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <vector>

#include "common/log.h"

namespace pf::server {
namespace {

std::string key(const std::string& addr, int port) { return addr + ":" + std::to_string(port); }

// The peer of an accepted socket on localPort, as "addr:port"; empty for anything else
// (the listener, client sockets, files).
std::string acceptedPeer(int fd, int localPort) {
    sockaddr_storage local{}, peer{};
    socklen_t localLen = sizeof local, peerLen = sizeof peer;
    if (getsockname(fd, reinterpret_cast<sockaddr*>(&local), &localLen) != 0) return {};
    int port = -1;
    if (local.ss_family == AF_INET) port = ntohs(reinterpret_cast<sockaddr_in*>(&local)->sin_port);
    else if (local.ss_family == AF_INET6) port = ntohs(reinterpret_cast<sockaddr_in6*>(&local)->sin6_port);
    if (port != localPort) return {};
    if (getpeername(fd, reinterpret_cast<sockaddr*>(&peer), &peerLen) != 0) return {};
    char text[INET6_ADDRSTRLEN] = {};
    if (peer.ss_family == AF_INET) {
        auto* p = reinterpret_cast<sockaddr_in*>(&peer);
        inet_ntop(AF_INET, &p->sin_addr, text, sizeof text);
        return key(text, ntohs(p->sin_port));
    }
    auto* p = reinterpret_cast<sockaddr_in6*>(&peer);
    inet_ntop(AF_INET6, &p->sin6_addr, text, sizeof text);
    return key(text, ntohs(p->sin6_port));
}

std::string addressOf(const std::string& peerKey) { return peerKey.substr(0, peerKey.rfind(':')); }

}  // namespace

ConnectionGuard::ConnectionGuard(int port, std::chrono::milliseconds deadline, int perPeerCap)
    : m_port(port), m_deadline(deadline), m_cap(perPeerCap), m_thread([this] { loop(); }) {}

ConnectionGuard::~ConnectionGuard() {
    m_stop = true;
    m_thread.join();
}

void ConnectionGuard::requestArrived(const std::string& addr, int port) {
    std::lock_guard lock(m_mutex);
    // Possibly before the scan has seen the connection: the scan fills in its fd.
    auto [it, added] = m_connections.try_emplace(key(addr, port));
    if (added) it->second.waitingSince = std::chrono::steady_clock::now();
    it->second.inHandler = true;
}

void ConnectionGuard::responseSent(const std::string& addr, int port) {
    const std::string peer = key(addr, port);
    {
        std::lock_guard lock(m_mutex);
        auto it = m_connections.find(peer);
        if (it == m_connections.end()) return;
        it->second.inHandler = false;
        it->second.waitingSince = std::chrono::steady_clock::now();
        if (!it->second.closeAfterResponse) return;
    }
    // The connection's fd, looked up now (the scan may not have seen it yet).
    if (DIR* dir = opendir("/proc/self/fd")) {
        while (dirent* e = readdir(dir)) {
            if (e->d_name[0] == '.') continue;
            const int fd = std::atoi(e->d_name);
            if (fd != dirfd(dir) && acceptedPeer(fd, m_port) == peer) ::shutdown(fd, SHUT_RDWR);
        }
        closedir(dir);
    }
}

void ConnectionGuard::closeAfterResponse(const std::string& addr, int port) {
    std::lock_guard lock(m_mutex);
    auto [it, added] = m_connections.try_emplace(key(addr, port));
    if (added) it->second.waitingSince = std::chrono::steady_clock::now();
    it->second.closeAfterResponse = true;
}

void ConnectionGuard::loop() {
    while (!m_stop) {
        try {
            scan();
        } catch (const std::exception& e) {
            log::error(std::string("server: connection guard: ") + e.what());
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
}

void ConnectionGuard::scan() {
    const auto now = std::chrono::steady_clock::now();
    std::vector<std::pair<std::string, int>> open;  // peer, fd
    if (DIR* dir = opendir("/proc/self/fd")) {
        while (dirent* e = readdir(dir)) {
            if (e->d_name[0] == '.') continue;
            const int fd = std::atoi(e->d_name);
            if (fd == dirfd(dir)) continue;
            if (std::string peer = acceptedPeer(fd, m_port); !peer.empty()) open.emplace_back(peer, fd);
        }
        closedir(dir);
    }
    std::vector<std::pair<std::string, int>> cut;  // peer, fd
    {
        std::lock_guard lock(m_mutex);
        for (auto& [peer, c] : m_connections) c.seen = false;
        std::map<std::string, std::vector<std::pair<std::chrono::steady_clock::time_point, std::string>>> byAddress;
        for (const auto& [peer, fd] : open) {
            auto [it, added] = m_connections.try_emplace(peer);
            if (added || (it->second.fd != -1 && it->second.fd != fd)) it->second = Connection{fd, now, false, true};
            it->second.fd = fd;
            it->second.seen = true;
            byAddress[addressOf(peer)].emplace_back(it->second.waitingSince, peer);
            if (!it->second.inHandler && now - it->second.waitingSince > m_deadline) {
                cut.emplace_back(peer, fd);
                ++m_cutDeadline;
            }
        }
        if (m_cap > 0)
            for (auto& [address, peers] : byAddress) {
                if (int(peers.size()) <= m_cap) continue;
                std::sort(peers.begin(), peers.end());  // oldest first: the newest are cut
                for (size_t i = size_t(m_cap); i < peers.size(); ++i) {
                    const Connection& c = m_connections[peers[i].second];
                    if (c.inHandler) continue;
                    cut.emplace_back(peers[i].second, c.fd);
                    ++m_cutCap;
                }
            }
        // Gone, unless it was just announced by requestArrived() and not scanned yet.
        std::erase_if(m_connections, [&](const auto& entry) {
            const Connection& c = entry.second;
            return !c.seen && (c.fd != -1 || now - c.waitingSince > m_deadline);
        });
    }
    // Checked again just before: the fd may have been closed and reused meanwhile.
    for (const auto& [peer, fd] : cut)
        if (acceptedPeer(fd, m_port) == peer) ::shutdown(fd, SHUT_RDWR);
}

}  // namespace pf::server
