// The run pipeline and its typed record (experiments/run.hpp, experiments/records.md).
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "molar/experiments/families.hpp"
#include "molar/experiments/run.hpp"
#include "molar/predicates/stats.hpp"

namespace {

using namespace molar;
using experiments::RunOptions;
using experiments::RunRecord;
using triangulation::Outcome;

// Catches: a field written but not read back (or read under another key), which would lose it when a
// record crosses the isolation pipe or is merged from a grid's files.
TEST(RunRecord, JsonRoundTripIsExact) {
  RunOptions o;
  o.delaunay.predicates = "exact";
  o.delaunay.strategy = "reject";
  o.delaunay.hull = triangulation::HullMode::box;
  o.delaunay.order = triangulation::InsertionOrder::hilbert;
  o.delaunay.strategy_options.retries = 5;
  o.delaunay.seed = 11;
  RunRecord r = experiments::run_delaunay(experiments::grid(4), "grid:64", o);
  ASSERT_FALSE(r.input_error);
  ASSERT_TRUE(r.check);
  ASSERT_TRUE(r.box);
  r.signal = "SIGSEGV";  // not produced by this run, but a field like the others
  const nlohmann::json j = r;
  const RunRecord back = j.get<RunRecord>();
  EXPECT_EQ(nlohmann::json(back), j);
  EXPECT_EQ(back.outcome, r.outcome);
  EXPECT_EQ(back.options.delaunay.strategy, "reject");
  EXPECT_EQ(back.options.delaunay.hull, triangulation::HullMode::box);
  EXPECT_EQ(back.options.delaunay.order, triangulation::InsertionOrder::hilbert);
  EXPECT_EQ(back.options.delaunay.strategy_options.retries, 5);
  EXPECT_EQ(back.counts.tetrahedra, r.counts.tetrahedra);
  EXPECT_EQ(back.check->non_delaunay_faces, r.check->non_delaunay_faces);
  EXPECT_EQ(back.box->true_tetrahedra, r.box->true_tetrahedra);
}

// Catches: keys the schema documents but the record does not carry (or the reverse): the schema in
// experiments/records.md is what grids and papers/ read.
TEST(RunRecord, KeysAreTheDocumentedOnes) {
  RunRecord r = experiments::run_delaunay(experiments::uniform_cube(200, 3), "uniform:200", {});
  r.failure = "x";
  r.signal = "y";
  r.input_error = experiments::InputErrorInfo{"f", 1, "z"};
  r.box = experiments::BoxComparison{};
  const nlohmann::json j = r;
  std::ifstream doc(std::string(MOLAR_TEST_DATA_DIR) + "/../experiments/records.md");
  ASSERT_TRUE(doc) << "experiments/records.md";
  const std::string text((std::istreambuf_iterator<char>(doc)), {});
  std::set<std::string> documented;
  const std::regex row(R"(^\| ([^|]+) \|)");
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("### ", 0) == 0) break;  // the grid lines' own keys follow (tool, cell)
    std::smatch m;
    if (!std::regex_search(line, m, row)) continue;
    const std::regex key("`([a-z_]+)`");
    const std::string cell = m[1];
    for (auto it = std::sregex_iterator(cell.begin(), cell.end(), key); it != std::sregex_iterator(); ++it)
      documented.insert((*it)[1]);
  }
  for (const auto& [k, v] : j.items()) EXPECT_TRUE(documented.count(k)) << "undocumented key " << k;
  for (const auto& k : documented) EXPECT_TRUE(j.contains(k)) << "documented key missing: " << k;
  EXPECT_EQ(j["schema"], RunRecord::schema_version);
  EXPECT_EQ(j["outcome"], "valid-delaunay");
  EXPECT_EQ(j["provenance"]["commit"].get<std::string>().size(), 40u) << "a build outside git?";
}

// Catches: an input with no 3D triangulation escaping as an exception (or as text) instead of the
// typed field the command line turns into exit code 2, in process and across the isolation pipe.
TEST(RunRecord, DegenerateInputIsATypedField) {
  triangulation::PointSet flat;
  for (int i = 0; i < 5; ++i)
    for (int k = 0; k < 5; ++k) flat.push_back(i, k, 0);
  for (bool isolate : {false, true}) {
    RunOptions o;
    o.isolate = isolate;
    const RunRecord r = experiments::run_delaunay(flat, "flat.xyz", o);
    ASSERT_TRUE(r.input_error) << isolate;
    EXPECT_EQ(r.input_error->file, "flat.xyz");
    EXPECT_EQ(r.input_error->reason, "all points are coplanar");
    EXPECT_EQ(r.outcome, Outcome::failed);
  }
}

// Catches: the isolated path returning a different record from the in-process one.
TEST(RunRecord, IsolatedRecordEqualsInProcess) {
  const auto points = experiments::stacked_contours(5, 30);
  RunOptions o;
  const RunRecord here = experiments::run_delaunay(points, "c", o);
  o.isolate = true;
  const RunRecord there = experiments::run_delaunay(points, "c", o);
  EXPECT_EQ(there.outcome, here.outcome);
  EXPECT_EQ(nlohmann::json(there.counts), nlohmann::json(here.counts));
  EXPECT_EQ(nlohmann::json(*there.check), nlohmann::json(*here.check));
  EXPECT_EQ(there.predicates, here.predicates);
  EXPECT_EQ(there.strategy, here.strategy);
  EXPECT_GT(there.seconds.child, 0);
}

// Catches: statistics that are process globals — a second run would report the sum of both.
TEST(RunRecord, PredicateStatisticsAreTheRunsOwn) {
  if (!MOLAR_STATS) GTEST_SKIP() << "built with MOLAR_STATS=OFF: nothing is counted";
  const auto points = experiments::uniform_cube(500, 9);
  const RunRecord a = experiments::run_delaunay(points, "u", {});
  const RunRecord b = experiments::run_delaunay(points, "u", {});
  ASSERT_TRUE(a.predicates.contains("insphere"));
  EXPECT_GT(a.predicates["insphere"]["calls"].get<std::uint64_t>(), 0u);
  EXPECT_EQ(a.predicates, b.predicates);
}

}  // namespace
