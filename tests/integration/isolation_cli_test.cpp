// Process isolation (experiments/isolation.hpp) and `molar delaunay --isolate`: a crash or a hang of
// the child becomes an outcome, and the parent still writes the stats JSON. Also the usage errors of
// the strategy options (exit code 2).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli.hpp"
#include "molar/experiments/isolation.hpp"

namespace fs = std::filesystem;

namespace {

#if defined(__SANITIZE_ADDRESS__)
// ASan turns SIGSEGV into its own report and exit code, and reserves far more address space than any
// RLIMIT_AS a test would set.
constexpr bool sanitized = true;
#else
constexpr bool sanitized = false;
#endif

using molar::experiments::IsolatedRun;
using molar::experiments::IsolationLimits;
using molar::experiments::run_isolated;

TEST(Isolation, ReturnsTheJobsCodeAndPayload) {
  const IsolatedRun r = run_isolated(
      [](std::string& payload) {
        payload = std::string(200000, 'x') + "end";  // larger than a pipe buffer
        return 7;
      },
      {});
  EXPECT_EQ(r.end, IsolatedRun::End::returned);
  EXPECT_EQ(r.exit_code, 7);
  EXPECT_EQ(r.payload.size(), 200003u);
  EXPECT_EQ(r.payload.substr(r.payload.size() - 3), "end");
}

TEST(Isolation, ACrashIsClassifiedWithItsSignal) {
  const IsolatedRun r = run_isolated([](std::string&) -> int { std::abort(); }, {});
  EXPECT_EQ(r.end, IsolatedRun::End::crashed);
  EXPECT_EQ(r.signal, SIGABRT);
  EXPECT_EQ(r.signal_name, "SIGABRT");
  if (!sanitized) {
    const IsolatedRun s = run_isolated(
        [](std::string&) -> int {
          ::raise(SIGSEGV);
          return 0;
        },
        {});
    EXPECT_EQ(s.end, IsolatedRun::End::crashed);
    EXPECT_EQ(s.signal_name, "SIGSEGV");
  }
}

TEST(Isolation, AHangIsKilledAtTheTimeout) {
  IsolationLimits limits;
  limits.timeout_seconds = 0.3;
  const IsolatedRun r = run_isolated(
      [](std::string& payload) -> int {
        payload = "started";
        volatile unsigned long spin = 0;
        for (;;) spin = spin + 1;  // volatile: a loop with a side effect, not UB
      },
      limits);
  EXPECT_EQ(r.end, IsolatedRun::End::timeout);
  EXPECT_GE(r.seconds, 0.3);
  EXPECT_LT(r.seconds, 10.0);
}

TEST(Isolation, AnExceptionAndTheMemoryLimit) {
  const IsolatedRun e = run_isolated([](std::string&) -> int { throw std::runtime_error("boom"); }, {});
  EXPECT_EQ(e.end, IsolatedRun::End::returned);
  EXPECT_EQ(e.exit_code, 70);
  EXPECT_EQ(e.payload, "boom");
  if (sanitized) GTEST_SKIP() << "RLIMIT_AS and AddressSanitizer do not mix";
  IsolationLimits limits;
  limits.memory_mb = 256;
  const IsolatedRun m = run_isolated(
      [](std::string& payload) {
        std::vector<char> big(std::size_t(1) << 31, 1);  // 2 GiB: beyond the limit
        payload = std::to_string(big.size());
        return 0;
      },
      limits);
  EXPECT_EQ(m.end, IsolatedRun::End::returned);
  EXPECT_EQ(m.exit_code, 70);  // std::bad_alloc escaped the job
}

// ---- the command line ----------------------------------------------------------------------------

using molar::test_support::CliRun;

class IsolationCli : public molar::test_support::CliTest {
 protected:
  nlohmann::json stats(const fs::path& p) { return nlohmann::json::parse(std::ifstream(p)); }
};

const std::string default_input = std::string(MOLAR_TEST_DATA_DIR) + "/../data/default.xyz";

TEST_F(IsolationCli, IsolatedRunGivesTheSameResultAsInProcess) {
  const fs::path a = dir_ / "a.tets", b = dir_ / "b.tets", sa = dir_ / "a.json", sb = dir_ / "b.json";
  const CliRun plain =
      run("delaunay " + default_input + " --quiet -o " + a.string() + " --stats " + sa.string());
  const CliRun isolated =
      run("delaunay " + default_input + " --isolate --quiet -o " + b.string() + " --stats " + sb.string());
  ASSERT_EQ(plain.code, 0) << plain.text();
  ASSERT_EQ(isolated.code, 0) << isolated.text();
  std::ifstream ia(a), ib(b);
  const std::string ta((std::istreambuf_iterator<char>(ia)), {}),
      tb((std::istreambuf_iterator<char>(ib)), {});
  EXPECT_FALSE(ta.empty());
  EXPECT_EQ(ta, tb);
  const auto j = stats(sb);
  EXPECT_EQ(j["outcome"], "valid-delaunay");
  EXPECT_EQ(j["options"]["isolate"], true);
  EXPECT_EQ(j["tetrahedra"], stats(sa)["tetrahedra"]);
  EXPECT_TRUE(j.contains("check"));
  EXPECT_TRUE(j["seconds"].contains("total"));
}

TEST_F(IsolationCli, ATimeoutStillWritesTheStats) {
  const fs::path s = dir_ / "t.json", out = dir_ / "t.tets";
  const CliRun r = run("delaunay --random-points 1500000 --timeout 0.2 --quiet -o " + out.string() +
                       " --stats " + s.string());
  EXPECT_EQ(r.code, 1) << r.text();
  ASSERT_TRUE(fs::exists(s)) << r.text();
  const auto j = stats(s);
  EXPECT_EQ(j["outcome"], "timeout");
  EXPECT_EQ(j["options"]["timeout"], 0.2);
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(IsolationCli, OutOfMemoryInTheChildIsAClassifiedFailure) {
  if (sanitized) GTEST_SKIP() << "RLIMIT_AS and AddressSanitizer do not mix";
  const fs::path s = dir_ / "m.json";
  const CliRun r = run("delaunay --random-points 3000000 --memory-limit 150 --quiet --stats " + s.string());
  EXPECT_EQ(r.code, 1) << r.text();
  ASSERT_TRUE(fs::exists(s)) << r.text();
  const auto j = stats(s);
  const std::string outcome = j["outcome"];
  // An allocation that fails under the limit is the outcome out-of-memory (schema 2); an allocation
  // inside a noexcept path aborts instead.
  EXPECT_TRUE(outcome == "out-of-memory" || outcome == "crashed") << outcome;
  if (outcome == "out-of-memory") {
    EXPECT_NE(j["failure"].get<std::string>().find("memory"), std::string::npos);
  }
}

TEST_F(IsolationCli, BadInputInTheChildIsStillExitTwo) {
  const fs::path in = dir_ / "flat.xyz", s = dir_ / "f.json";
  {
    std::ofstream o(in);
    for (int i = 0; i < 5; ++i)
      for (int k = 0; k < 5; ++k) o << i << " " << k << " 0\n";
  }
  const CliRun r = run("delaunay " + in.string() + " --isolate --stats " + s.string());
  EXPECT_EQ(r.code, 2) << r.text();
  EXPECT_NE(r.text().find(in.string()), std::string::npos) << r.text();
  EXPECT_NE(r.text().find("coplanar"), std::string::npos) << r.text();
  EXPECT_FALSE(fs::exists(s));
}

TEST_F(IsolationCli, StrategyOptionsOutOfRangeAreUsageErrors) {
  for (const char* bad :
       {"--retries -1", "--retries 51", "--perturbation 0", "--perturbation 1", "--perturbation -0.1",
        "--steiner-offset 0", "--steiner-offset 2", "--timeout -1"}) {
    const fs::path s = dir_ / "u.json";
    const CliRun r =
        run("delaunay " + default_input + " --strategy reject " + bad + " --stats " + s.string());
    EXPECT_EQ(r.code, 2) << bad << ": " << r.text();
    EXPECT_FALSE(fs::exists(s)) << bad;
  }
  const fs::path s = dir_ / "ok.json";
  const CliRun ok =
      run("delaunay " + default_input +
          " --strategy steiner --retries 3 --perturbation 1e-4 --strategy-seed 9 --steiner-offset 0.01 "
          "--quiet --stats " +
          s.string());
  EXPECT_EQ(ok.code, 0) << ok.text();
  const auto j = stats(s);
  EXPECT_EQ(j["options"]["retries"], 3);
  EXPECT_EQ(j["options"]["perturbation"], 1e-4);
  EXPECT_EQ(j["options"]["strategy_seed"], 9);
  EXPECT_EQ(j["options"]["steiner_offset"], 0.01);
  EXPECT_EQ(j["strategy"]["options"]["retries"], 3);
  const CliRun help = run("delaunay --help");
  for (const char* flag : {"--retries", "--perturbation", "--strategy-seed", "--steiner-offset", "--isolate",
                           "--timeout", "--memory-limit"})
    EXPECT_NE(help.text().find(flag), std::string::npos) << flag;
}

}  // namespace
