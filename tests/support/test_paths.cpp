#include "support/test_paths.h"

#include <gtest/gtest.h>

namespace pf::test {

std::filesystem::path sourceDir() { return PHOTONFARM_SOURCE_DIR; }

std::filesystem::path scenePath(const std::string& name) {
    return sourceDir() / "scenes" / name;
}

std::filesystem::path scratchDir(const std::string& name) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string test = info ? std::string(info->test_suite_name()) + "." + info->name() : "none";
    auto dir = std::filesystem::path(PHOTONFARM_BINARY_DIR) / "test-scratch" / test / name;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

}  // namespace pf::test
