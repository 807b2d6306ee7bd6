// A small command-line parser: `--name value`, `--name=value`, `-o value`, flags and
// positionals. Unknown options are errors (SettingsError naming them), so a typo
// never silently renders with a default.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace pf::cli {

// Whether argv[first..] asks for --help (or -h): the command prints its usage on
// stdout and exits 0 before it parses anything else.
bool wantsHelp(int argc, char** argv, int first);

class Args {
public:
    // `valued` lists options that take a value ("--width"), `flags` those that do not.
    Args(int argc, char** argv, int first, const std::set<std::string>& valued,
         const std::set<std::string>& flags);

    bool flag(const std::string& name) const { return m_flags.count(name) > 0; }
    std::optional<std::string> value(const std::string& name) const;
    std::vector<std::string> values(const std::string& name) const;
    const std::vector<std::string>& positionals() const { return m_positionals; }

    int integer(const std::string& name, int fallback) const;
    double number(const std::string& name, double fallback) const;

private:
    std::multimap<std::string, std::string> m_values;
    std::set<std::string> m_flags;
    std::vector<std::string> m_positionals;
};

}  // namespace pf::cli
