// Test helper: a scratch directory for one test, named by the process and the test, removed at
// the end.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

namespace pw_test {

// <temp>/<prefix><pid>_<test name>, made empty when constructed and removed when destroyed; the
// prefix ("pw_keys_", "pw_csv_", ...) tells one test file's directories from another's.
struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& prefix)
      : path(std::filesystem::temp_directory_path() /
             (prefix + std::to_string(::getpid()) + "_" +
              ::testing::UnitTest::GetInstance()->current_test_info()->name())) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
  // The path of `name` in the directory.
  std::string file(const std::string& name) const { return (path / name).string(); }
  // `text` written to `name` in the directory; its path.
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path / name) << text;
    return file(name);
  }
};

}  // namespace pw_test
