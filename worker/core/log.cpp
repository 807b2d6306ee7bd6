#include "core/log.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>

namespace pf::log {
namespace {

Level initialLevel() {
    const char* env = std::getenv("PHOTONFARM_LOG");
    if (!env) return Level::kInfo;
    if (!std::strcmp(env, "error")) return Level::kError;
    if (!std::strcmp(env, "warn")) return Level::kWarn;
    if (!std::strcmp(env, "debug")) return Level::kDebug;
    return Level::kInfo;
}

Level g_level = initialLevel();
std::mutex g_mutex;

const char* name(Level l) {
    switch (l) {
        case Level::kError: return "error";
        case Level::kWarn: return "warn";
        case Level::kInfo: return "info";
        case Level::kDebug: return "debug";
    }
    return "?";
}

}  // namespace

void setLevel(Level level) { g_level = level; }
Level level() { return g_level; }

void write(Level l, const std::string& message) {
    if (static_cast<int>(l) > static_cast<int>(g_level)) return;
    std::lock_guard<std::mutex> lock(g_mutex);
    std::fprintf(stderr, "photonfarm [%s] %s\n", name(l), message.c_str());
}

}  // namespace pf::log
