// A small leveled logger on stderr, in one of two formats.
//
// text (the default, for a terminal):
//   photonfarm [info] worker: leased a job job=job_... lease=lease_... startPass=3
// json (--log-format json or PHOTONFARM_LOG_FORMAT=json, for a log collector): one
// object a line,
//   {"time":"2026-12-12T18:56:26.123Z","level":"info","component":"worker",
//    "message":"leased a job","job":"job_...","lease":"lease_...","startPass":3}
//
// Ids go in fields (job, lease, worker, ...), not only in the message, so a collector
// can filter on them. The one-argument calls take their component from a leading
// "Component: " in the message (the engine's "EglContext: ..."). Verbosity comes
// from PHOTONFARM_LOG (error|warn|info|debug), default info. Anything that looks like
// a bearer token is masked before a line is written: tokens are never logged.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pf::log {

enum class Level { kError = 0, kWarn = 1, kInfo = 2, kDebug = 3 };
enum class Format { kText, kJson };

// One field of a line: a string, or a number (or boolean) written bare in JSON.
struct Field {
    Field(std::string k, std::string v) : key(std::move(k)), value(std::move(v)) {}
    Field(std::string k, const char* v) : key(std::move(k)), value(v ? v : "") {}
    Field(std::string k, bool v) : key(std::move(k)), value(v ? "true" : "false"), number(true) {}
    Field(std::string k, int v) : key(std::move(k)), value(std::to_string(v)), number(true) {}
    Field(std::string k, int64_t v) : key(std::move(k)), value(std::to_string(v)), number(true) {}
    Field(std::string k, double v);  // non-finite: null in JSON
    std::string key, value;
    bool number = false;
};
using Fields = std::vector<Field>;

// One line before formatting (the formatters are public for the unit test).
struct Record {
    int64_t timeMs = 0;  // Unix epoch, UTC
    Level level = Level::kInfo;
    std::string component, message;
    Fields fields;
};

void setLevel(Level level);
Level level();
void setFormat(Format format);
Format format();
// "text" | "json"; nullopt for anything else.
std::optional<Format> parseFormat(std::string_view name);

std::string formatText(const Record& record);
std::string formatJson(const Record& record);
// "2026-12-12T18:56:26.123Z"
std::string rfc3339(int64_t unixMs);
// The text with "Bearer <token>" masked as "Bearer [redacted]".
std::string redactTokens(std::string text);

void write(Level level, const std::string& message);
void write(Level level, std::string_view component, const std::string& message, const Fields& fields);

inline void error(const std::string& m) { write(Level::kError, m); }
inline void warn(const std::string& m) { write(Level::kWarn, m); }
inline void info(const std::string& m) { write(Level::kInfo, m); }
inline void debug(const std::string& m) { write(Level::kDebug, m); }
inline void error(std::string_view c, const std::string& m, const Fields& f = {}) { write(Level::kError, c, m, f); }
inline void warn(std::string_view c, const std::string& m, const Fields& f = {}) { write(Level::kWarn, c, m, f); }
inline void info(std::string_view c, const std::string& m, const Fields& f = {}) { write(Level::kInfo, c, m, f); }
inline void debug(std::string_view c, const std::string& m, const Fields& f = {}) { write(Level::kDebug, c, m, f); }

}  // namespace pf::log
