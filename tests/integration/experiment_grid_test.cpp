// The experiment grid (experiments/grid.hpp) in this process: config errors name the line; cells of
// deliberately faulty backends (registered here the one-file way, so they exist only in this test
// binary) are recorded as crashed, timeout and out-of-memory without stopping the grid; records
// validate against experiments/records.schema.json; resumption skips finished cells, an interrupted
// run resumes without duplicates, a record of another dirty flag is not taken for this build's; merge
// finds a missing cell; the build's dirty-tree marking follows `git status`.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <thread>

#include "cli.hpp"
#include "molar/degeneracy/registry.hpp"
#include "molar/degeneracy/registry_entry.hpp"
#include "molar/experiments/grid.hpp"
#include "molar/io/error.hpp"
#include "molar/predicates/adaptive.hpp"
#include "temp_dir.hpp"

namespace fs = std::filesystem;
namespace xp = molar::experiments;
using molar::test_support::slurp;
using molar::test_support::TempDir;

namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool sanitized = true;  // no RLIMIT_AS under ASan (isolation.hpp)
#else
constexpr bool sanitized = false;
#endif

using molar::predicates::Sign;

/// `adaptive` that aborts at its first orient3d (a crash: SIGABRT, which ASan leaves alone).
struct CrashingBackend : molar::predicates::Adaptive {
  static constexpr std::string_view name = "test-crash";
  static Sign orient3d(const double*, const double*, const double*, const double*) noexcept { std::abort(); }
};
/// `adaptive` that never returns from its first orient3d (a hang).
struct HangingBackend : molar::predicates::Adaptive {
  static constexpr std::string_view name = "test-hang";
  static Sign orient3d(const double* a, const double* b, const double* c, const double* d) noexcept {
    for (;;) ::pause();
    return molar::predicates::Adaptive::orient3d(a, b, c, d);
  }
};
/// `adaptive` whose first orient3d takes all the address space the limit leaves (never freed), so the
/// core's next allocation fails: an exhausted memory limit.
struct HungryBackend : molar::predicates::Adaptive {
  static constexpr std::string_view name = "test-oom";
  static Sign orient3d(const double* a, const double* b, const double* c, const double* d) noexcept {
    static bool done = false;
    if (!done) {
      done = true;
      for (std::size_t chunk = std::size_t{1} << 26; chunk >= 4096; chunk /= 2)
        while (void* p = std::malloc(chunk)) static_cast<volatile char*>(p)[0] = 1;
    }
    return molar::predicates::Adaptive::orient3d(a, b, c, d);
  }
};
/// `adaptive` that sleeps 0.3 s per run (cells slow enough to interrupt a grid between them).
struct SleepyBackend : molar::predicates::Adaptive {
  static constexpr std::string_view name = "test-sleep";
  static Sign orient3d(const double* a, const double* b, const double* c, const double* d) noexcept {
    static bool done = false;
    if (!done) {
      done = true;
      ::usleep(300000);
    }
    return molar::predicates::Adaptive::orient3d(a, b, c, d);
  }
};

const bool registered =
    molar::degeneracy::register_backend(molar::degeneracy::backend_entry<CrashingBackend>("test: aborts")) &&
    molar::degeneracy::register_backend(molar::degeneracy::backend_entry<HangingBackend>("test: hangs")) &&
    molar::degeneracy::register_backend(
        molar::degeneracy::backend_entry<HungryBackend>("test: exhausts memory")) &&
    molar::degeneracy::register_backend(
        molar::degeneracy::backend_entry<SleepyBackend>("test: sleeps 0.3 s"));

xp::GridConfig config_from(const TempDir& dir, const std::string& text) {
  const fs::path f = dir / "grid.toml";
  std::ofstream(f) << text;
  return xp::load_config(f);
}

std::string error_of(const TempDir& dir, const std::string& text) {
  try {
    config_from(dir, text);
  } catch (const molar::io::InputError& e) {
    return e.what();
  }
  return "no error";
}

std::vector<nlohmann::json> records_in(const fs::path& f) { return xp::read_records(f); }

std::map<std::string, std::string> outcome_by_backend(const std::vector<nlohmann::json>& rs) {
  std::map<std::string, std::string> m;
  for (const auto& r : rs) m[r["cell"]["predicates"].get<std::string>()] = r["outcome"];
  return m;
}

int validate(const fs::path& records) {
  const std::string cmd = std::string("/usr/bin/python3 '") + MOLAR_TEST_DATA_DIR +
                          "/../experiments/validate_records.py' '" + records.string() + "' >&2";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

const char* small_grid = R"(name = "small"
timeout = 20
memory_mb = 1024
[[grid]]
predicates = ["floating", "adaptive"]
strategies = ["none", "symbolic"]
families = ["grid", "uniform"]
sizes = [27]
seeds = 2
)";

TEST(ExperimentConfig, ErrorsNameTheFileAndLine) {
  ASSERT_TRUE(registered);
  TempDir dir;
  const std::string f = (dir / "grid.toml").string();
  // an unknown key, in the grid table and at the top
  EXPECT_EQ(
      error_of(dir, "name = \"x\"\n[[grid]]\nfamilies = [\"grid\"]\nsizes = [8]\npredicate = [\"exact\"]\n")
          .rfind(f + ":5: unknown key 'predicate'", 0),
      0u);
  EXPECT_EQ(
      error_of(dir, "name = \"x\"\ntimeout = 5\nmemroy_mb = 5\n").rfind(f + ":3: unknown key 'memroy_mb'", 0),
      0u);
  // an unknown value: the line of the element
  EXPECT_EQ(error_of(dir,
                     "[[grid]]\nfamilies = [\"grid\"]\nsizes = [8]\npredicates = [\"exact\",\n"
                     "  \"floatng\"]\n")
                .rfind(f + ":5: unknown predicates 'floatng'", 0),
            0u);
  EXPECT_EQ(error_of(dir, "[[grid]]\npredicates = \"exact\"\nfamilies = [\"grid\", \"gird\"]\nsizes = [8]\n")
                .rfind(f + ":3: unknown family 'gird'", 0),
            0u);
  EXPECT_EQ(error_of(dir, "[[grid]]\npredicates = \"exact\"\nfamilies = \"gen:nope\"\nsizes = [8]\n")
                .rfind(f + ":3: unknown generator family", 0),
            0u);
  EXPECT_EQ(
      error_of(dir, "[[grid]]\npredicates = \"exact\"\nfamilies = \"grid\"\nsizes = [8]\nhull = \"boxx\"\n")
          .rfind(f + ":5: unknown hull 'boxx'", 0),
      0u);
  // a wrong type, an out-of-range value, TOML syntax
  EXPECT_EQ(error_of(dir, "[[grid]]\npredicates = \"exact\"\nfamilies = \"grid\"\nsizes = [\"8\"]\n")
                .rfind(f + ":4: size: expected an integer", 0),
            0u);
  EXPECT_EQ(
      error_of(dir,
               "[[grid]]\npredicates = \"exact\"\nfamilies = \"grid\"\nsizes = [8]\nperturbation = 2.0\n")
          .rfind(f + ":5: perturbation must be in (0, 1)", 0),
      0u);
  EXPECT_EQ(error_of(dir, "name = \"x\"\n\n[[grid]\n").rfind(f + ":3:", 0), 0u);
  EXPECT_EQ(error_of(dir, "name = \"x\"\n").rfind(f + ":", 0), 0u);  // no grid
}

TEST(ExperimentConfig, CrossesTheAxesWithStableIds) {
  TempDir dir;
  const auto c = config_from(dir, small_grid);
  ASSERT_EQ(c.cells.size(), 2u * 2 * 2 * 1 * 2);
  std::set<std::string> ids;
  for (const auto& cell : c.cells) {
    EXPECT_EQ(cell.id.size(), 16u);
    ids.insert(cell.id);
    EXPECT_TRUE(cell.varied.empty()) << "only the fixed axes vary here";
  }
  EXPECT_EQ(ids.size(), c.cells.size());
  // The same parameters give the same id in another config file; another option another id.
  const auto again = config_from(dir, std::string(small_grid) + "hull = [\"infinite\", \"box\"]\n");
  ASSERT_EQ(again.cells.size(), 2 * c.cells.size());
  std::size_t same = 0;
  for (const auto& cell : again.cells) {
    same += ids.count(cell.id);
    EXPECT_TRUE(cell.varied.contains("hull"));
  }
  EXPECT_EQ(same, c.cells.size());
}

TEST(ExperimentGrid, FaultyCellsAreRecordedOutcomesAndTheGridGoesOn) {
  TempDir dir;
  // Without a memory limit (ASan) the hungry backend would take the machine's memory: left out there.
  const auto c = config_from(dir, std::string(R"(name = "faulty"
timeout = 2
memory_mb = 512
[[grid]]
families = ["uniform"]
sizes = [200]
predicates = ["test-crash", "test-hang", "adaptive")") +
                                      (sanitized ? "]\n" : ", \"test-oom\"]\n"));
  xp::GridRunOptions o;
  o.out_dir = dir.path();
  o.jobs = 2;
  const auto s = xp::run_grid(c, o);
  EXPECT_EQ(s.ran, c.cells.size());
  const auto rs = records_in(dir / "records.jsonl");
  ASSERT_EQ(rs.size(), c.cells.size());
  const auto m = outcome_by_backend(rs);
  EXPECT_EQ(m.at("test-crash"), "crashed");
  EXPECT_EQ(m.at("test-hang"), "timeout");
  if (!sanitized) {
    EXPECT_EQ(m.at("test-oom"), "out-of-memory");
  }
  EXPECT_EQ(m.at("adaptive"), "valid-delaunay");
  for (const auto& r : rs)
    if (r["outcome"] == "crashed") {
      EXPECT_EQ(r["signal"], "SIGABRT");
    }
  EXPECT_EQ(validate(dir / "records.jsonl"), 0);
}

TEST(ExperimentGrid, ResumptionSkipsFinishedCellsAndRunsOnlyTheRest) {
  TempDir dir;
  const auto c = config_from(dir, small_grid);
  xp::GridRunOptions o;
  o.out_dir = dir.path();
  EXPECT_EQ(xp::run_grid(c, o).ran, c.cells.size());
  const fs::path f = dir / "records.jsonl";
  const std::string first = slurp(f);
  auto again = xp::run_grid(c, o);
  EXPECT_EQ(again.ran, 0u);
  EXPECT_EQ(again.skipped, c.cells.size());
  EXPECT_EQ(slurp(f), first);
  // Drop the last three lines and cut the one before short (a killed writer): three rerun, and the
  // partial line is gone.
  std::vector<std::string> lines;
  std::istringstream in(first);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  {
    std::ofstream out(f);
    for (std::size_t i = 0; i + 4 < lines.size(); ++i) out << lines[i] << '\n';
    out << lines[lines.size() - 4].substr(0, 40);
  }
  again = xp::run_grid(c, o);
  EXPECT_EQ(again.ran, 4u);
  const auto rs = records_in(f);
  EXPECT_EQ(rs.size(), c.cells.size());
  std::set<std::string> ids;
  for (const auto& r : rs) ids.insert(r["cell"]["id"]);
  EXPECT_EQ(ids.size(), c.cells.size());
}

TEST(ExperimentGrid, ARecordOfAnotherDirtyFlagIsNotThisBuilds) {
  TempDir dir;
  const auto c = config_from(dir, small_grid);
  xp::GridRunOptions o;
  o.out_dir = dir.path();
  xp::run_grid(c, o);
  const bool dirty = xp::current_provenance().dirty;
  auto rs = records_in(dir / "records.jsonl");
  for (const auto& r : rs) EXPECT_EQ(r["provenance"]["dirty"], dirty);
  rs[0]["provenance"]["dirty"] = !dirty;  // as made by the same commit with(out) local changes
  {
    std::ofstream out(dir / "records.jsonl");
    for (const auto& r : rs) out << r.dump() << '\n';
  }
  const auto s = xp::run_grid(c, o);
  EXPECT_EQ(s.ran, 1u);
}

TEST(ExperimentGrid, AnInterruptedRunResumesWithoutDuplicates) {
  TempDir dir;
  const auto c = config_from(dir, R"(name = "slow"
timeout = 20
memory_mb = 1024
[[grid]]
predicates = ["test-sleep"]
strategies = ["none", "symbolic", "reject", "perturb"]
families = ["uniform"]
sizes = [50]
seeds = 3
)");
  ASSERT_EQ(c.cells.size(), 12u);
  const fs::path f = dir / "records.jsonl";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    xp::GridRunOptions o;
    o.out_dir = dir.path();
    o.jobs = 2;
    xp::run_grid(c, o);
    ::_exit(0);
  }
  // Kill the whole run (parent, workers, cells) once a few cells are recorded, mid-grid.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (records_in(f).size() < 3 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // workers die with their parent
  const std::size_t before = records_in(f).size();
  EXPECT_GE(before, 3u);
  EXPECT_LT(before, c.cells.size()) << "the run finished before it was interrupted";
  xp::GridRunOptions o;
  o.out_dir = dir.path();
  o.jobs = 2;
  const auto s = xp::run_grid(c, o);
  EXPECT_EQ(s.skipped, before);
  const auto rs = records_in(f);
  EXPECT_EQ(rs.size(), c.cells.size());
  std::set<std::string> ids;
  for (const auto& r : rs) ids.insert(r["cell"]["id"]);
  EXPECT_EQ(ids.size(), c.cells.size()) << "a cell was recorded twice";
}

TEST(ExperimentGrid, MergeDropsDuplicatesAndFindsAMissingCell) {
  TempDir dir;
  const auto c = config_from(dir, small_grid);
  xp::GridRunOptions o;
  o.out_dir = dir / "a";
  xp::run_grid(c, o);
  xp::write_manifest(c, dir / "a");
  auto rs = records_in(dir / "a" / "records.jsonl");
  const std::string dropped = rs.back()["cell"]["id"];
  rs.pop_back();
  fs::create_directories(dir / "b");
  {
    std::ofstream out(dir / "b" / "part.jsonl");
    for (const auto& r : rs) out << r.dump() << '\n';
  }
  fs::remove(dir / "a" / "records.jsonl");
  {
    std::ofstream out(dir / "a" / "records.jsonl");
    for (const auto& r : rs) out << r.dump() << '\n';
  }
  // the manifest in a/ names every cell
  const auto m = xp::merge_records({dir / "a", dir / "b"}, nullptr);
  EXPECT_EQ(m.records, 2 * rs.size());
  EXPECT_EQ(m.duplicates, rs.size());
  EXPECT_EQ(m.merged.size(), rs.size());
  EXPECT_EQ(m.expected, c.cells.size());
  ASSERT_EQ(m.missing.size(), 1u);
  EXPECT_EQ(m.missing[0]["id"], dropped);
  // the config alone finds it too
  const auto m2 = xp::merge_records({dir / "b"}, &c);
  ASSERT_EQ(m2.missing.size(), 1u);
  EXPECT_EQ(m2.missing[0]["id"], dropped);
}

TEST(ExperimentProvenance, TheDirtyFlagFollowsGitStatus) {
  // cmake/WriteBuildInfo.cmake (run at every build) on a scratch repository: clean, then a tracked
  // file changed.
  TempDir dir;
  const std::string repo = (dir / "repo").string(), out = (dir / "info.hpp").string();
  const std::string script = std::string(MOLAR_TEST_DATA_DIR) + "/../cmake/WriteBuildInfo.cmake";
  auto sh = [](const std::string& cmd) { return std::system(cmd.c_str()); };
  ASSERT_EQ(sh("git init -q '" + repo + "' && cd '" + repo +
               "' && echo a > f && git add f && git -c user.email=t@t -c user.name=t commit -qm init"),
            0);
  const std::string write = "cmake -DSOURCE_DIR='" + repo + "' -DOUT='" + out + "' -P '" + script + "'";
  ASSERT_EQ(sh(write), 0);
  EXPECT_NE(slurp(out).find("git_dirty = false"), std::string::npos);
  ASSERT_EQ(sh("echo b >> '" + repo + "/f'"), 0);
  ASSERT_EQ(sh(write), 0);
  EXPECT_NE(slurp(out).find("git_dirty = true"), std::string::npos);
}

}  // namespace
