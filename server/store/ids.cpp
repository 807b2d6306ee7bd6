#include "store/ids.h"

#include <random>

namespace pf::server {

std::string newId(std::string_view prefix, int hexDigits) {
    static thread_local std::mt19937_64 rng{std::random_device{}()};
    static const char* kHex = "0123456789abcdef";
    std::string id(prefix);
    for (int i = 0; i < hexDigits; ++i) id += kHex[rng() & 15];
    return id;
}

bool isHexId(std::string_view id, std::string_view prefix, size_t hexDigits) {
    if (id.size() != prefix.size() + hexDigits || id.substr(0, prefix.size()) != prefix) return false;
    for (char c : id.substr(prefix.size()))
        if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
    return true;
}

}  // namespace pf::server
