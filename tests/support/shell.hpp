#pragma once
/// \file shell.hpp
/// Running the real tools (python3 with meshio, gmsh, tetgen) from a test: a shell command with its
/// output and exit status.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

/// A tool a test needs is missing: skipped on a developer's machine, a failure where the tools
/// are meant to be installed (MOLAR_REQUIRE_TOOLS=1, e.g. CI after scripts/setup).
#define MOLAR_NEED_TOOL(present, message)                                        \
  do {                                                                           \
    if (!(present)) {                                                            \
      if (std::getenv("MOLAR_REQUIRE_TOOLS")) FAIL() << message;                 \
      GTEST_SKIP() << message << " (set MOLAR_REQUIRE_TOOLS=1 to make it fail)"; \
    }                                                                            \
  } while (0)

namespace molar::test_support {

struct CommandResult {
  int status = -1;  ///< pclose's status (0 = exit code 0)
  std::string out;  ///< stdout with stderr folded in, so failures explain themselves
};

inline CommandResult run_shell(const std::string& command) {
  CommandResult r;
  FILE* p = ::popen((command + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  r.status = ::pclose(p);
  return r;
}

/// Single-quoted for the shell (the tests' temporary paths hold no quote characters).
/// Built by appending: GCC 12 reports a false -Wrestrict on `"'" + string + "'"` (GCC bug 105329).
inline std::string quote(const std::filesystem::path& p) {
  std::string q(1, '\'');
  q.append(p.string()).push_back('\'');
  return q;
}

}  // namespace molar::test_support
