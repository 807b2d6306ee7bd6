// What the tests that talk to a server share: an HTTP client with a bearer token and
// deadlines, and the tiny render settings that keep a job quick on llvmpipe.
#pragma once

#include <memory>
#include <string>

#include <httplib.h>
#include <nlohmann/json.hpp>

namespace pf::test {

// A client of a test server on loopback: token (none when empty) as bearer, connect
// within 5 s, each read within readSeconds.
inline std::unique_ptr<httplib::Client> client(const std::string& url, const std::string& token, int readSeconds = 30) {
    auto c = std::make_unique<httplib::Client>(url);
    if (!token.empty()) c->set_bearer_token_auth(token.c_str());
    c->set_connection_timeout(5, 0);
    c->set_read_timeout(readSeconds, 0);
    return c;
}

// 32 x 24, few photons, a fixed seed.
inline nlohmann::json tinySettings(int passes) {
    return {{"width", 32}, {"height", 24}, {"passes", passes}, {"photons", 2000}, {"seed", 7}};
}

}  // namespace pf::test
