#include "common/args.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "common/error.h"

namespace pf::cli {

bool wantsHelp(int argc, char** argv, int first) {
    for (int i = first; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--help" || a == "-h") return true;
    }
    return false;
}

Args::Args(int argc, char** argv, int first, const std::set<std::string>& valued,
           const std::set<std::string>& flags) {
    for (int i = first; i < argc; ++i) {
        std::string a = argv[i];
        if (a.size() < 2 || a[0] != '-') {
            m_positionals.push_back(a);
            continue;
        }
        std::string name = a, inlineValue;
        bool hasInline = false;
        if (auto eq = a.find('='); a.rfind("--", 0) == 0 && eq != std::string::npos) {
            name = a.substr(0, eq);
            inlineValue = a.substr(eq + 1);
            hasInline = true;
        }
        if (flags.count(name)) {
            if (hasInline) throw SettingsError("option " + name + " takes no value");
            m_flags.insert(name);
        } else if (valued.count(name)) {
            if (hasInline) {
                m_values.emplace(name, inlineValue);
            } else {
                if (i + 1 >= argc) throw SettingsError("option " + name + " needs a value");
                m_values.emplace(name, argv[++i]);
            }
        } else {
            throw SettingsError("unknown option " + name + " (see --help)");
        }
    }
}

std::optional<std::string> Args::value(const std::string& name) const {
    auto range = m_values.equal_range(name);
    if (range.first == range.second) return std::nullopt;
    return std::prev(range.second)->second;  // the last one given wins
}

std::vector<std::string> Args::values(const std::string& name) const {
    std::vector<std::string> out;
    auto range = m_values.equal_range(name);
    for (auto it = range.first; it != range.second; ++it) out.push_back(it->second);
    return out;
}

int Args::integer(const std::string& name, int fallback) const {
    auto v = value(name);
    if (!v) return fallback;
    errno = 0;
    char* end = nullptr;
    long n = std::strtol(v->c_str(), &end, 10);
    if (v->empty() || *end != '\0' || errno == ERANGE || n < INT32_MIN || n > INT32_MAX)
        throw SettingsError("option " + name + " needs an integer, got '" + *v + "'");
    return static_cast<int>(n);
}

double Args::number(const std::string& name, double fallback) const {
    auto v = value(name);
    if (!v) return fallback;
    char* end = nullptr;
    double d = std::strtod(v->c_str(), &end);
    if (v->empty() || *end != '\0' || !std::isfinite(d))
        throw SettingsError("option " + name + " needs a finite number, got '" + *v + "'");
    return d;
}

}  // namespace pf::cli
