// `molar experiment` end to end: --help everywhere, config errors (exit 2, file:line), the shipped
// quick grid (CI's run: its records validate against the schema, every backend × strategy and peer
// is there, the exact combinations are valid), and the same grid through GNU parallel and through a
// real single-node Slurm cluster started here (slurmctld + slurmd + munged on localhost with a
// generated slurm.conf), whose merged records must equal the local `-j 2` run's apart from
// provenance and times. The cluster tests skip, saying why, when not root or the programs are missing.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "cli.hpp"
#include "markdown_table.hpp"
#include "molar/experiments/grid.hpp"
#include "temp_dir.hpp"

namespace fs = std::filesystem;
using molar::test_support::run_molar;
using molar::test_support::slurp;
using molar::test_support::TempDir;

namespace {

#if defined(__SANITIZE_ADDRESS__)
// The cluster tests check job plumbing, not memory safety: the release pass runs them (CI time).
constexpr bool sanitized = true;
#else
constexpr bool sanitized = false;
#endif

const std::string source_dir = std::string(MOLAR_TEST_DATA_DIR) + "/..";
const std::string quick = source_dir + "/experiments/configs/quick.toml";

int sh(const std::string& cmd) {
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
bool have(const std::string& program) { return sh("command -v " + program + " >/dev/null 2>&1") == 0; }

std::vector<nlohmann::json> read(const fs::path& f) { return molar::experiments::read_records(f); }

/// The records by cell id, without what differs between two runs of the same cells: provenance
/// (date, host), times, memory and the isolation payload's wall time.
std::map<std::string, nlohmann::json> comparable(const std::vector<nlohmann::json>& rs) {
  std::map<std::string, nlohmann::json> m;
  for (auto r : rs) {
    r.erase("provenance");
    r.erase("seconds");
    r.erase("peak_rss_bytes");
    const std::string id = r["cell"]["id"];
    EXPECT_TRUE(m.emplace(id, r).second) << "cell " << id << " twice";
  }
  return m;
}

/// The quick grid run once locally with -j 2, shared by the tests below.
class ExperimentCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() / ("molar_experiment_cli_" + std::to_string(::getpid())));
    fs::remove_all(*dir_);
    fs::create_directories(*dir_);
    const auto t0 = std::chrono::steady_clock::now();
    run_ = new molar::test_support::CliRun(
        run_molar("experiment run '" + quick + "' -j 2 --out '" + (*dir_ / "local").string() + "'", *dir_));
    seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << "quick grid: " << seconds_ << " s\n" << run_->err;
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
    delete run_;
  }
  static fs::path local() { return *dir_ / "local" / "records.jsonl"; }
  static fs::path* dir_;
  static molar::test_support::CliRun* run_;
  static double seconds_;
};
fs::path* ExperimentCli::dir_ = nullptr;
molar::test_support::CliRun* ExperimentCli::run_ = nullptr;
double ExperimentCli::seconds_ = 0;

TEST(ExperimentCommand, HelpOnEverySubcommand) {
  TempDir dir;
  for (const std::string sub : {"experiment", "experiment run", "experiment emit-jobs", "experiment merge"}) {
    const auto r = run_molar(sub + " --help", dir.path());
    EXPECT_EQ(r.code, 0) << sub;
    EXPECT_NE(r.out.find("Usage:"), std::string::npos) << sub;
  }
  const auto r = run_molar("experiment run --help", dir.path());
  for (const char* option : {"--jobs", "--out", "--chunk", "--list"})
    EXPECT_NE(r.out.find(option), std::string::npos) << option;
}

TEST(ExperimentCommand, ABadConfigIsExitCodeTwoNamingTheLine) {
  TempDir dir;
  const fs::path f = dir / "bad.toml";
  std::ofstream(f)
      << "name = \"bad\"\n[[grid]]\nfamilies = [\"grid\"]\nsizes = [27]\npredicates = [\"adaptiv\"]\n";
  const auto r =
      run_molar("experiment run '" + f.string() + "' --out '" + (dir / "o").string() + "'", dir.path());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(f.string() + ":5: unknown predicates 'adaptiv'"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "o" / "records.jsonl"));
  EXPECT_EQ(run_molar("experiment emit-jobs '" + f.string() + "' --parallel x.txt", dir.path()).code, 2);
  EXPECT_EQ(run_molar("experiment emit-jobs '" + quick + "'", dir.path()).code, 2);  // neither output
}

TEST(ExperimentCommand, DelaunayStatsFilesValidateAgainstTheSameSchema) {
  TempDir dir;
  const auto ok =
      run_molar("delaunay --random-points 300 --stats '" + (dir / "a.json").string() + "'", dir.path());
  ASSERT_EQ(ok.code, 0) << ok.text();
  const auto isolated = run_molar(
      "delaunay --random-points 300 --family grid --predicates floating --strategy none "
      "--isolate --stats '" +
          (dir / "b.json").string() + "'",
      dir.path());
  ASSERT_TRUE(fs::exists(dir / "b.json")) << isolated.text();
  for (const char* f : {"a.json", "b.json"}) {
    EXPECT_EQ(sh("/usr/bin/python3 '" + source_dir + "/experiments/validate_records.py' '" +
                 (dir / f).string() + "'"),
              0)
        << f;
    const auto j = nlohmann::json::parse(slurp(dir / f));
    EXPECT_EQ(j["schema"], 2);
    EXPECT_FALSE(j.contains("cell"));
  }
}

TEST_F(ExperimentCli, QuickGridRecordsValidateAndCoverEveryCombination) {
  ASSERT_EQ(run_->code, 0) << run_->err;
  const auto rs = read(local());
  const auto config = molar::experiments::load_config(quick);
  ASSERT_EQ(rs.size(), config.cells.size());
  EXPECT_EQ(
      sh("/usr/bin/python3 '" + source_dir + "/experiments/validate_records.py' '" + local().string() + "'"),
      0);
  std::set<std::string> combos, families;
  std::map<std::string, std::size_t> outcomes;
  for (const auto& r : rs) {
    const auto& c = r["cell"];
    families.insert(c["family"].get<std::string>());
    ++outcomes[r["outcome"].get<std::string>()];
    if (r["tool"] == "molar") {
      combos.insert(c["predicates"].get<std::string>() + "/" + c["strategy"].get<std::string>());
      // An exact backend with symbolic perturbation is the unique Delaunay triangulation, always.
      if (c["predicates"] != "floating" && c["strategy"] == "symbolic") {
        EXPECT_EQ(r["outcome"], "valid-delaunay") << r.dump();
      }
    } else {
      combos.insert(r["tool"].get<std::string>());
      if (r["tool"] == "cgal") {
        EXPECT_EQ(r["outcome"], "valid-delaunay") << r.dump();
      }
      EXPECT_TRUE(r["cell"]["predicates"].is_null());
      EXPECT_FALSE(r["options"].value("command", std::string()).empty());
    }
    EXPECT_EQ(r["cell"]["config"], "quick");
  }
  EXPECT_EQ(combos.size(), 4u * 5 + 3) << "every backend × strategy and the three peers";
  EXPECT_EQ(families.size(), 7u);
  // floating-point Watson without a cure breaks on the degenerate families: the study's point
  EXPECT_GT(outcomes["invalid"] + outcomes["failed"] + outcomes["valid-not-delaunay"], 0u);
  for (const auto& [k, v] : outcomes) std::cout << "outcome " << k << ": " << v << "\n";
  // a rerun skips every cell
  const auto again =
      run_molar("experiment run '" + quick + "' -j 2 --out '" + local().parent_path().string() + "'",
                local().parent_path());
  EXPECT_EQ(again.code, 0);
  EXPECT_NE(again.err.find(std::to_string(rs.size()) + " already recorded, 0 run"), std::string::npos)
      << again.err;
  EXPECT_EQ(read(local()).size(), rs.size());
}

TEST_F(ExperimentCli, PapersRegeneratesTheCureComparisonFromTheQuickGridsRecords) {
  // scripts/papers on the quick grid's own records: one cure table per family with a row per
  // backend × strategy, its outcome shares recomputed here (Wilson), and the scaling figure.
  ASSERT_EQ(run_->code, 0) << run_->err;
  const fs::path out = *dir_ / "papers";
  ASSERT_EQ(sh("'" + source_dir + "/scripts/papers' '" + local().string() + "' -o '" + out.string() +
               "' --no-pdf > '" + (*dir_ / "papers.log").string() + "' 2>&1"),
            0)
      << slurp(*dir_ / "papers.log");
  EXPECT_TRUE(fs::exists(out / "figures" / "scaling.png")) << slurp(*dir_ / "papers.log");
  const auto rs = read(local());
  using molar::test_support::cell;
  using molar::test_support::column;
  for (const std::string family :
       {"uniform", "grid", "lattice-sphere", "sphere", "contours", "gen:pythagorean", "gen:kettner"}) {
    std::string stem = family;
    std::replace(stem.begin(), stem.end(), ':', '_');
    std::replace(stem.begin(), stem.end(), '-', '_');
    const std::string md = slurp(out / "tables" / ("cure_" + stem + ".md"));
    ASSERT_FALSE(md.empty()) << "no cure table for " << family;
    for (const std::string b : {"floating", "adaptive", "exact", "cgal"})
      for (const std::string s : {"none", "symbolic", "reject", "perturb", "steiner"}) {
        // the default hull/locate/order cells (the quick grid's box/scan/input runs are on grid only)
        int n = 0, valid = 0;
        for (const auto& r : rs)
          if (r["tool"] == "molar" && r["cell"]["family"] == family && r["cell"]["predicates"] == b &&
              r["cell"]["strategy"] == s && r["options"]["hull"] == "infinite") {
            ++n;
            valid += r["outcome"] == "valid-delaunay";
          }
        ASSERT_GT(n, 0) << family << " " << b << "/" << s;
        std::string row;
        std::istringstream lines(md);
        for (std::string line; std::getline(lines, line);)
          if (line.rfind("| " + b + " | " + s + " |", 0) == 0 &&
              line.find("| infinite |") != std::string::npos)
            row = line;
        if (row.empty()) row = molar::test_support::row_of(md, {b, s, std::to_string(n)});
        ASSERT_FALSE(row.empty()) << family << " " << b << "/" << s << " missing from\n" << md;
        const auto k = column(md, "valid-delaunay");
        ASSERT_NE(k, 999u) << md;
        EXPECT_EQ(cell(row, k), molar::test_support::wilson_text(valid, n)) << family << " " << row;
      }
  }
}

TEST_F(ExperimentCli, MergeListsMissingCellsWithExitCodeOne) {
  ASSERT_EQ(run_->code, 0);
  TempDir dir;
  auto rs = read(local());
  const std::string dropped = rs[5]["cell"]["id"];
  rs.erase(rs.begin() + 5);
  {
    std::ofstream out(dir / "part.jsonl");
    for (const auto& r : rs) out << r.dump() << '\n';
  }
  const auto r = run_molar("experiment merge '" + (dir / "part.jsonl").string() + "' --config '" + quick +
                               "' -o '" + (dir / "all.jsonl").string() + "'",
                           dir.path());
  EXPECT_EQ(r.code, 1) << r.text();
  EXPECT_NE(r.out.find("1 of " + std::to_string(rs.size() + 1) + " cells missing"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("\"id\":\"" + dropped + "\""), std::string::npos) << r.out;
  EXPECT_EQ(read(dir / "all.jsonl").size(), rs.size());
  // the local run's directory holds its manifest: complete
  const auto full = run_molar(
      "experiment merge '" + local().parent_path().string() + "' -o '" + (dir / "full.jsonl").string() + "'",
      dir.path());
  EXPECT_EQ(full.code, 0) << full.text();
  EXPECT_NE(full.out.find("0 of " + std::to_string(rs.size() + 1) + " cells missing"), std::string::npos);
}

TEST_F(ExperimentCli, GnuParallelRecordsEqualTheLocalRun) {
  ASSERT_EQ(run_->code, 0);
  if (sanitized) GTEST_SKIP() << "the GNU parallel test runs in the release pass only";
  if (!have("parallel") || sh("parallel --version 2>/dev/null | grep -q 'GNU parallel'") != 0)
    GTEST_SKIP() << "GNU parallel is not installed (Debian package 'parallel'; scripts/setup installs it)";
  TempDir dir;
  const auto e = run_molar(
      "experiment emit-jobs '" + quick + "' --parallel '" + (dir / "jobs.txt").string() + "'", dir.path());
  ASSERT_EQ(e.code, 0) << e.text();
  ASSERT_EQ(
      sh("cd '" + dir.path().string() + "' && parallel --will-cite -j 2 < jobs.txt > parallel.log 2>&1"), 0)
      << slurp(dir / "parallel.log");
  const auto m = run_molar(
      "experiment merge '" + (dir / "records").string() + "' -o '" + (dir / "all.jsonl").string() + "'",
      dir.path());
  EXPECT_EQ(m.code, 0) << m.text();
  EXPECT_EQ(comparable(read(dir / "all.jsonl")), comparable(read(local())));
}

/// A single-node Slurm cluster on localhost for one test: munged with its own key and socket,
/// slurmctld and slurmd in the foreground as children of this process, a generated slurm.conf.
class LocalSlurm {
 public:
  explicit LocalSlurm(const fs::path& dir) : dir_(dir) {
    fs::create_directories(dir / "state");
    fs::create_directories(dir / "spool");
    const std::string d = dir.string();
    char host[256] = {};
    ::gethostname(host, sizeof host - 1);
    std::string name = host;
    name = name.substr(0, name.find('.'));
    const int port = 20000 + ::getpid() % 20000;
    std::ofstream(dir / "slurm.conf")
        << "ClusterName=molartest\nSlurmctldHost=" << name << "(127.0.0.1)\nSlurmUser=root\nSlurmdUser=root\n"
        << "AuthType=auth/munge\nCredType=cred/munge\nAuthInfo=socket=" << d << "/munge.sock\n"
        << "StateSaveLocation=" << d << "/state\nSlurmdSpoolDir=" << d << "/spool\n"
        << "SlurmctldPidFile=" << d << "/slurmctld.pid\nSlurmdPidFile=" << d << "/slurmd.pid\n"
        << "SlurmctldPort=" << port << "\nSlurmdPort=" << port + 1 << "\n"
        << "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\nSchedulerType=sched/backfill\n"
        << "SelectType=select/"
           "cons_tres\nSelectTypeParameters=CR_Core_Memory\nReturnToService=2\nMpiDefault=none\n"
        << "SlurmctldLogFile=" << d << "/slurmctld.log\nSlurmdLogFile=" << d << "/slurmd.log\n"
        << "JobCompType=jobcomp/none\nAccountingStorageType=accounting_storage/none\n"
        << "JobAcctGatherType=jobacct_gather/none\n"
        << "NodeName=" << name << " NodeAddr=127.0.0.1 CPUs=2 RealMemory=8000 State=UNKNOWN\n"
        << "PartitionName=molar Nodes=ALL Default=YES MaxTime=INFINITE State=UP\n";
    conf_ = "SLURM_CONF='" + d + "/slurm.conf' ";
    ok_ = sh("mungekey -c -k '" + d + "/munge.key' && chmod 600 '" + d + "/munge.key'") == 0;
    if (ok_)
      munged_ = spawn({"munged", "--foreground", "--force", "-S", d + "/munge.sock", "--key-file",
                       d + "/munge.key", "--pid-file", d + "/munged.pid", "--log-file", d + "/munged.log",
                       "--seed-file", d + "/munge.seed"});
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    ctld_ = spawn({"slurmctld", "-D", "-f", d + "/slurm.conf"});
    std::this_thread::sleep_for(std::chrono::seconds(1));
    slurmd_ = spawn({"slurmd", "-D", "-f", d + "/slurm.conf"});
    // Up when the node is idle.
    for (int i = 0; i < 60 && ok_; ++i) {
      if (sh(conf_ + "sinfo -h -o %t 2>/dev/null | grep -q idle") == 0) {
        up_ = true;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
    }
  }
  ~LocalSlurm() {
    for (const pid_t p : {slurmd_, ctld_, munged_})
      if (p > 0) {
        ::kill(p, SIGTERM);
        for (int i = 0; i < 50 && ::waitpid(p, nullptr, WNOHANG) == 0; ++i)
          std::this_thread::sleep_for(std::chrono::milliseconds(100));
        ::kill(p, SIGKILL);
        ::waitpid(p, nullptr, WNOHANG);
      }
  }
  bool up() const { return up_; }
  const std::string& env() const { return conf_; }
  std::string logs() const { return slurp(dir_ / "slurmctld.log") + slurp(dir_ / "slurmd.log"); }

 private:
  static pid_t spawn(std::vector<std::string> argv) {
    const pid_t pid = ::fork();
    if (pid == 0) {
      ::setpgid(0, 0);
      std::vector<char*> args;
      for (auto& a : argv) args.push_back(a.data());
      args.push_back(nullptr);
      std::freopen("/dev/null", "w", stdout);
      ::execvp(args[0], args.data());
      ::_exit(127);
    }
    return pid;
  }
  fs::path dir_;
  std::string conf_;
  bool ok_ = false, up_ = false;
  pid_t munged_ = -1, ctld_ = -1, slurmd_ = -1;
};

TEST_F(ExperimentCli, SlurmJobArrayRecordsEqualTheLocalRun) {
  ASSERT_EQ(run_->code, 0);
  if (sanitized) GTEST_SKIP() << "the Slurm test runs in the release pass only";
  if (::geteuid() != 0) GTEST_SKIP() << "the Slurm test starts slurmctld/slurmd as root: not root";
  for (const char* p : {"slurmctld", "slurmd", "sbatch", "sinfo", "munged", "mungekey"})
    if (!have(p))
      GTEST_SKIP() << p
                   << " is not installed (Debian packages slurm-wlm and munge; scripts/setup installs them)";
  TempDir dir;
  LocalSlurm slurm(dir / "cluster");
  ASSERT_TRUE(slurm.up()) << "the local Slurm cluster did not come up:\n" << slurm.logs();
  const auto e =
      run_molar("experiment emit-jobs '" + quick + "' --slurm '" + (dir / "jobs").string() + "'", dir.path());
  ASSERT_EQ(e.code, 0) << e.text();
  const fs::path script = dir / "jobs" / "quick.sbatch";
  const std::string text = slurp(script);
  EXPECT_NE(text.find("#SBATCH --time=00:10:00"), std::string::npos) << text;  // from quick.toml's [slurm]
  EXPECT_NE(text.find("#SBATCH --mem=2560M"), std::string::npos) << text;      // memory_mb + 512
  EXPECT_NE(text.find("#SBATCH --array=0-"), std::string::npos) << text;
  ASSERT_EQ(sh(slurm.env() + "sbatch --wait '" + script.string() + "' > '" + (dir / "sbatch.log").string() +
               "' 2>&1"),
            0)
      << slurp(dir / "sbatch.log") << slurm.logs();
  const auto m = run_molar("experiment merge '" + (dir / "jobs" / "records").string() + "' -o '" +
                               (dir / "all.jsonl").string() + "'",
                           dir.path());
  EXPECT_EQ(m.code, 0) << m.text();
  const auto config = molar::experiments::load_config(quick);
  std::size_t task_files = 0;
  for (const auto& f : fs::directory_iterator(dir / "jobs" / "records"))
    task_files += f.path().extension() == ".jsonl";
  EXPECT_EQ(task_files,
            (config.cells.size() + config.slurm.cells_per_task - 1) / config.slurm.cells_per_task);
  EXPECT_EQ(comparable(read(dir / "all.jsonl")), comparable(read(local())));
}

}  // namespace
