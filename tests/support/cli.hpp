#pragma once
/// \file cli.hpp
/// Running the real `molar` executable (MOLAR_BINARY) from integration tests: exit code, stdout and
/// stderr captured separately (through files, so neither pipe can fill and block), and a fixture
/// with a fresh scratch directory per test.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "temp_dir.hpp"

namespace molar::test_support {

struct CliRun {
  int code;                                       ///< exit code, −1 if the process did not exit normally
  std::string out;                                ///< stdout
  std::string err;                                ///< stderr
  std::string text() const { return out + err; }  ///< both, for messages that may go to either
};

inline std::string slurp(const std::filesystem::path& f) {
  std::ifstream in(f);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Runs `molar <args>` (args are shell words, quoted by the caller where needed); the captured
/// streams go through files in `scratch`.
inline CliRun run_molar(const std::string& args, const std::filesystem::path& scratch) {
  const auto out = scratch / ".cli_stdout", err = scratch / ".cli_stderr";
  const std::string cmd =
      std::string("'") + MOLAR_BINARY + "' " + args + " >'" + out.string() + "' 2>'" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  CliRun r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

/// A test with its own scratch directory, removed afterwards.
class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test_scratch_path("molar_cli_");
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  CliRun run(const std::string& args) const { return run_molar(args, dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    const auto p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }

  std::filesystem::path dir_;
};

}  // namespace molar::test_support
