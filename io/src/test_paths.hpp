// Paths the io and CLI tests use: the source tree, the optional real-data
// folder (../shared/data, or $VSONAR_DATA_DIR) and a fresh scratch folder.
#pragma once

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace vsonar::testing {

inline std::string sourceDir() { return VSONAR_SOURCE_DIR; }

// The real-data folder, or "" when it is absent (tests then skip).
inline std::string dataDir() {
  const char* env = std::getenv("VSONAR_DATA_DIR");
  const std::string dir = env != nullptr ? env : VSONAR_DATA_DIR;
  return std::filesystem::is_directory(dir) ? dir : "";
}

// A new empty folder for one test, removed when it goes out of scope.
class ScratchDir {
 public:
  ScratchDir() {
    // In a test, named after it; outside one (a suite's set-up), after the suite.
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    const auto* suite = ::testing::UnitTest::GetInstance()->current_test_suite();
    const std::string name = info != nullptr
                                 ? std::string(info->test_suite_name()) + "_" + info->name()
                             : suite != nullptr ? std::string(suite->name()) + "_suite"
                                                : std::string("none");
    path_ = std::filesystem::temp_directory_path() /
            ("vsonar_test_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() { std::filesystem::remove_all(path_); }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  std::string operator/(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace vsonar::testing
