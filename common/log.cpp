#include "common/log.h"

#include <chrono>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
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

Format initialFormat() {
    const char* env = std::getenv("PHOTONFARM_LOG_FORMAT");
    return env ? parseFormat(env).value_or(Format::kText) : Format::kText;
}

Level g_level = initialLevel();
Format g_format = initialFormat();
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

// Length of the valid UTF-8 sequence at s[i], or 0 when it is not one (overlong,
// surrogate, beyond U+10FFFF or cut short).
size_t utf8Length(std::string_view s, size_t i) {
    const auto b = [&](size_t k) { return static_cast<unsigned char>(s[k]); };
    const unsigned char c = b(i);
    size_t n = c >= 0xf0 ? 4 : c >= 0xe0 ? 3 : c >= 0xc2 ? 2 : 0;
    if (c >= 0xf5 || n == 0 || i + n > s.size()) return 0;
    for (size_t k = 1; k < n; ++k)
        if ((b(i + k) & 0xc0) != 0x80) return 0;
    if (n == 3 && ((c == 0xe0 && b(i + 1) < 0xa0) || (c == 0xed && b(i + 1) >= 0xa0))) return 0;
    if (n == 4 && ((c == 0xf0 && b(i + 1) < 0x90) || (c == 0xf4 && b(i + 1) >= 0x90))) return 0;
    return n;
}

// A JSON string literal: quotes, backslashes and control characters escaped, and
// bytes that are not UTF-8 replaced by U+FFFD so every line stays valid JSON.
void appendJsonString(std::string& out, std::string_view s) {
    out += '"';
    for (size_t i = 0; i < s.size();) {
        const unsigned char c = static_cast<unsigned char>(s[i]);
        if (c < 0x80) {
            switch (c) {
                case '"': out += "\\\""; break;
                case '\\': out += "\\\\"; break;
                case '\n': out += "\\n"; break;
                case '\r': out += "\\r"; break;
                case '\t': out += "\\t"; break;
                default:
                    if (c < 0x20 || c == 0x7f) {
                        char buf[8];
                        std::snprintf(buf, sizeof buf, "\\u%04x", c);
                        out += buf;
                    } else {
                        out += char(c);
                    }
            }
            ++i;
        } else if (const size_t n = utf8Length(s, i)) {
            out.append(s.substr(i, n));
            i += n;
        } else {
            out += "\xef\xbf\xbd";
            ++i;
        }
    }
    out += '"';
}

bool reserved(const std::string& key) {
    return key == "time" || key == "level" || key == "component" || key == "message";
}

// "EglContext: found 1 device" → component "EglContext", message "found 1 device";
// no component when the line does not start with one.
void splitComponent(const std::string& line, std::string& component, std::string& message) {
    const size_t colon = line.find(": ");
    bool word = colon != std::string::npos && colon > 0 && colon <= 32;
    for (size_t i = 0; word && i < colon; ++i) {
        const char c = line[i];
        word = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    }
    component = word ? line.substr(0, colon) : "";
    message = word ? line.substr(colon + 2) : line;
}

int64_t nowMs() {
    using namespace std::chrono;
    return duration_cast<milliseconds>(system_clock::now().time_since_epoch()).count();
}

}  // namespace

Field::Field(std::string k, double v) : key(std::move(k)), number(true) {
    if (!std::isfinite(v)) {
        value = "null";
        return;
    }
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    value = buf;
}

void setLevel(Level level) { g_level = level; }
Level level() { return g_level; }
void setFormat(Format format) { g_format = format; }
Format format() { return g_format; }

std::optional<Format> parseFormat(std::string_view name) {
    if (name == "text") return Format::kText;
    if (name == "json") return Format::kJson;
    return std::nullopt;
}

std::string rfc3339(int64_t unixMs) {
    const std::time_t seconds = std::time_t(unixMs / 1000 - (unixMs % 1000 < 0));
    const int ms = int(((unixMs % 1000) + 1000) % 1000);
    std::tm tm{};
    gmtime_r(&seconds, &tm);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900, tm.tm_mon + 1,
                  tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, ms);
    return buf;
}

std::string redactTokens(std::string text) {
    static const std::string kBearer = "bearer ";
    for (size_t at = 0; at + kBearer.size() <= text.size(); ++at) {
        bool match = true;
        for (size_t k = 0; match && k < kBearer.size(); ++k)
            match = std::tolower(static_cast<unsigned char>(text[at + k])) == kBearer[k];
        if (!match) continue;
        const size_t start = at + kBearer.size();
        size_t end = start;
        while (end < text.size() && !std::isspace(static_cast<unsigned char>(text[end])) && text[end] != '"' &&
               text[end] != ',')
            ++end;
        if (end == start) continue;
        text.replace(start, end - start, "[redacted]");
        at = start;
    }
    return text;
}

std::string formatText(const Record& r) {
    std::string out = std::string("photonfarm [") + name(r.level) + "] ";
    if (!r.component.empty()) out += r.component + ": ";
    out += r.message;
    for (const Field& f : r.fields) {
        const bool quote = f.value.empty() || f.value.find_first_of(" \"=\t\n") != std::string::npos;
        out += " " + f.key + "=";
        if (quote) appendJsonString(out, f.value);
        else out += f.value;
    }
    return out;
}

std::string formatJson(const Record& r) {
    std::string out = "{\"time\":\"" + rfc3339(r.timeMs) + "\",\"level\":\"" + name(r.level) + "\",\"component\":";
    appendJsonString(out, r.component.empty() ? "photonfarm" : r.component);
    out += ",\"message\":";
    appendJsonString(out, r.message);
    for (const Field& f : r.fields) {
        out += ',';
        appendJsonString(out, reserved(f.key) ? "field_" + f.key : f.key);
        out += ':';
        if (f.number) out += f.value;
        else appendJsonString(out, f.value);
    }
    out += '}';
    return out;
}

void write(Level l, const std::string& message) {
    if (static_cast<int>(l) > static_cast<int>(g_level)) return;
    std::string component, text;
    splitComponent(message, component, text);
    write(l, component, text, {});
}

void write(Level l, std::string_view component, const std::string& message, const Fields& fields) {
    if (static_cast<int>(l) > static_cast<int>(g_level)) return;
    Record r{nowMs(), l, std::string(component), redactTokens(message), fields};
    for (Field& f : r.fields)
        if (!f.number) f.value = redactTokens(f.value);
    const std::string line = (g_format == Format::kJson ? formatJson(r) : formatText(r)) + "\n";
    std::lock_guard<std::mutex> lock(g_mutex);
    std::fwrite(line.data(), 1, line.size(), stderr);
    std::fflush(stderr);
}

}  // namespace pf::log
