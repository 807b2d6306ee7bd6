// Worker tokens by group (issue 16). Each --worker-token NAME=T gives group NAME a
// token (a bare T is group "default"); the workers a token registers belong to its
// group, and a worker token reaches only its group's leases and the scenes of those
// leases (handlers/worker_scope.h). The admin revokes a group
// (POST /api/v1/worker-tokens/{name}/revoke): every token the group holds now stops
// working at once, its workers' leases go back to the queue (JobStateMachine::
// revokeWorkerGroup), and the revocation is stored by each token's SHA-256, so a
// restart with the same flags keeps them revoked while a new token for the group works.
#pragma once

#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "server_config.h"

namespace pf::server {

// Equal in time that depends on the lengths only, so a wrong token's prefix is not
// timed out (router.cpp compares client tokens with it too).
bool sameToken(const std::string& a, const std::string& b);

class WorkerTokens {
public:
    explicit WorkerTokens(std::vector<ServerConfig::WorkerToken> tokens);

    struct Match {
        std::string group;
        bool revoked = false;
    };
    // The group of a configured token, and whether it was revoked; none for any other
    // token. Every token is compared (no early exit).
    std::optional<Match> match(const std::string& token) const;

    // The fingerprints (hex SHA-256) of every token the group holds now; empty: no such group.
    std::vector<std::string> fingerprints(const std::string& group) const;
    // From now on the tokens with these fingerprints are refused.
    void markRevoked(const std::vector<std::string>& fingerprints);

    struct Group {
        std::string name;
        int tokens = 0, revoked = 0;
    };
    std::vector<Group> groups() const;  // by name

private:
    std::vector<ServerConfig::WorkerToken> m_tokens;
    std::vector<std::string> m_fingerprints;  // of m_tokens, in order
    mutable std::mutex m_mutex;
    std::set<std::string> m_revoked;  // fingerprints
};

}  // namespace pf::server
