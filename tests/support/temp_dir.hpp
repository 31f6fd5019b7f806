#pragma once
/// \file temp_dir.hpp
/// A fresh directory per test, removed afterwards: its name carries the process id and the test's
/// name, so tests running in parallel (ctest -j) never share one.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <string>

namespace molar::test_support {

/// `<temp>/<prefix><pid>_<suite>_<test>`, one path component: a parameterised test's names
/// ("Formats/CheckBroken", "Case/0") carry '/', which would otherwise nest the directory and
/// leave its parent behind in the temporary directory after the test removes its own.
inline std::filesystem::path test_scratch_path(const std::string& prefix) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = prefix;  // appended piece by piece, as in shell.hpp's quote()
  name.append(std::to_string(::getpid())).append("_").append(info->test_suite_name());
  name.append("_").append(info->name());
  std::replace(name.begin(), name.end(), '/', '_');
  return std::filesystem::temp_directory_path() / name;
}

class TempDir {
 public:
  TempDir() : path_(test_scratch_path("molar_")) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }
  const std::filesystem::path& path() const noexcept { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace molar::test_support
