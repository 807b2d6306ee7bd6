#include "worker_tokens.h"

#include <map>

#include "common/sha256.h"

namespace pf::server {

bool sameToken(const std::string& a, const std::string& b) {
    if (a.size() != b.size()) return false;
    unsigned char diff = 0;
    for (size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
    return diff == 0;
}

WorkerTokens::WorkerTokens(std::vector<ServerConfig::WorkerToken> tokens) : m_tokens(std::move(tokens)) {
    for (const auto& t : m_tokens) {
        Sha256 h;
        h.update(t.token);
        m_fingerprints.push_back(h.finishHex());
    }
}

std::optional<WorkerTokens::Match> WorkerTokens::match(const std::string& token) const {
    std::optional<size_t> found;
    for (size_t i = 0; i < m_tokens.size(); ++i)
        if (sameToken(m_tokens[i].token, token) && !found) found = i;
    if (!found) return std::nullopt;
    std::lock_guard lock(m_mutex);
    return Match{m_tokens[*found].name, m_revoked.count(m_fingerprints[*found]) > 0};
}

std::vector<std::string> WorkerTokens::fingerprints(const std::string& group) const {
    std::vector<std::string> out;
    for (size_t i = 0; i < m_tokens.size(); ++i)
        if (m_tokens[i].name == group) out.push_back(m_fingerprints[i]);
    return out;
}

void WorkerTokens::markRevoked(const std::vector<std::string>& fingerprints) {
    std::lock_guard lock(m_mutex);
    m_revoked.insert(fingerprints.begin(), fingerprints.end());
}

std::vector<WorkerTokens::Group> WorkerTokens::groups() const {
    std::lock_guard lock(m_mutex);
    std::map<std::string, Group> byName;
    for (size_t i = 0; i < m_tokens.size(); ++i) {
        Group& g = byName[m_tokens[i].name];
        g.name = m_tokens[i].name;
        ++g.tokens;
        if (m_revoked.count(m_fingerprints[i])) ++g.revoked;
    }
    std::vector<Group> out;
    for (auto& [name, g] : byName) out.push_back(g);
    return out;
}

}  // namespace pf::server
