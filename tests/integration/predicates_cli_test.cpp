// `molar predicates bench|failure-map` end to end: the table and its JSON (every predicate × family ×
// backend, statistics that agree with the family), the failure map's files and exit codes, and the
// usage errors (exit code 2).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "cli.hpp"

namespace {

namespace fs = std::filesystem;
using molar::test_support::CliRun;
using PredicatesCli = molar::test_support::CliTest;

TEST_F(PredicatesCli, BenchCoversEveryCellAndItsStatisticsMatchTheFamilies) {
  // One chunk per cell and round: fast, and enough to check the bookkeeping (not the speed).
  const CliRun r = run("predicates bench --calls 1 --max-seconds 0.001 --rounds 2 --json " + path("b.json"));
  ASSERT_EQ(r.code, 0) << r.text();
  const auto j = nlohmann::json::parse(std::ifstream(path("b.json")));
  ASSERT_EQ(j.at("cells").size(), 12u);
  EXPECT_EQ(j.at("order_length").get<int>(), 65536);
  std::set<std::string> seen;
  for (const auto& c : j.at("cells")) {
    const std::string p = c.at("predicate"), f = c.at("family");
    seen.insert(p + "/" + f);
    EXPECT_NE(r.out.find(p), std::string::npos);
    const auto& b = c.at("backends");
    ASSERT_EQ(b.size(), 4u) << p << " " << f;
    EXPECT_DOUBLE_EQ(b.at("floating").at("ratio_to_floating").get<double>(), 1.0);
    for (const auto& [name, cell] : b.items()) {
      EXPECT_GT(cell.at("ns_per_call").get<double>(), 0.0) << name;
      // Two rounds of at least one 4096-call chunk each, all recorded in the statistics.
      EXPECT_GE(cell.at("calls").get<long>(), 2 * 4096) << name;
      EXPECT_EQ(cell.at("stats").at("calls").get<long>(), cell.at("calls").get<long>()) << name;
    }
    const auto& a = b.at("adaptive").at("stats");
    if (f == "degenerate") {
      // Exactly degenerate inputs: every exact backend answers zero every time.
      for (const char* exact : {"adaptive", "exact", "cgal"})
        EXPECT_EQ(b.at(exact).at("stats").at("zeros"), b.at(exact).at("stats").at("calls"))
            << p << " " << exact;
    } else {
      EXPECT_EQ(a.at("zeros").get<long>(), 0) << p << " " << f;
    }
    if (f == "uniform") {  // random inputs are decided by the floating filter almost always
      EXPECT_GT(a.at("stages").at("A").get<double>(), 0.99 * a.at("calls").get<double>()) << p;
    }
    if (f == "near-degenerate") {  // a few ulps from degenerate: the later stages do the work
      EXPECT_LT(a.at("stages").at("A").get<double>(), 0.9 * a.at("calls").get<double>()) << p;
    }
  }
  EXPECT_EQ(seen.size(), 12u);
}

TEST_F(PredicatesCli, FailureMapSeparatesFloatingFromAdaptive) {
  const CliRun f =
      run("predicates failure-map --predicate orient2d --backend floating --size 64 -o " + path("f.pgm"));
  ASSERT_EQ(f.code, 0) << f.text();  // floating is expected to disagree: not a failed check
  EXPECT_EQ(f.out.find("disagreements with exact: 0 "), std::string::npos) << f.out;
  ASSERT_TRUE(fs::exists(path("f.pgm")));
  ASSERT_TRUE(fs::exists(path("f.csv")));
  std::ifstream pgm(path("f.pgm"), std::ios::binary);
  std::string magic;
  int w = 0, h = 0;
  pgm >> magic >> w >> h;
  EXPECT_EQ(magic, "P5");
  EXPECT_EQ(w, 64);
  EXPECT_EQ(h, 64);

  const CliRun a =
      run("predicates failure-map --predicate orient3d --backend adaptive --size 64 -o " + path("a.png"));
  ASSERT_EQ(a.code, 0) << a.text();
  EXPECT_NE(a.out.find("disagreements with exact: 0 "), std::string::npos) << a.out;
  EXPECT_TRUE(fs::exists(path("a.png")));
}

TEST_F(PredicatesCli, UsageErrorsExitTwo) {
  for (const std::string& args :
       {"predicates failure-map --predicate insphere --backend exact -o " + path("x.pgm"),
        "predicates failure-map --backend nosuch -o " + path("x.pgm"),
        "predicates failure-map --backend exact -o " + path("x.jpg"),
        "predicates failure-map --backend exact --size 0 -o " + path("x.pgm"),
        std::string("predicates bench --rounds 0"), std::string("predicates bench --max-seconds -1"),
        std::string("predicates")}) {
    const CliRun r = run(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.text();
    EXPECT_FALSE(r.err.empty()) << args;
  }
  EXPECT_FALSE(fs::exists(path("x.pgm")));
  for (const char* sub : {"predicates", "predicates bench", "predicates failure-map"}) {
    const CliRun h = run(std::string(sub) + " --help");
    EXPECT_EQ(h.code, 0) << sub;
    EXPECT_NE(h.out.find("Usage"), std::string::npos) << sub;
  }
}

}  // namespace
