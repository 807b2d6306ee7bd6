// Where tests find the repository's files and a scratch directory of their own.
#pragma once

#include <filesystem>
#include <string>

namespace pf::test {

std::filesystem::path sourceDir();                    // repository root
std::filesystem::path scenePath(const std::string& name);  // scenes/<name>
// A fresh, empty directory for the calling test, removed and recreated each call.
std::filesystem::path scratchDir(const std::string& name);

}  // namespace pf::test
