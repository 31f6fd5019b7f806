// `molar bench delaunay` end to end on a small run: the table has its documented columns and one
// row per family with positive times and ratios that agree with the JSON rows, both sides built
// the same triangulation (its size checked against CGAL run here on the same family), and bad
// options exit 2.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cgal_oracle.hpp"
#include "cli.hpp"
#include "molar/experiments/families.hpp"

namespace fs = std::filesystem;

namespace {

using molar::test_support::CliRun;
using BenchCli = molar::test_support::CliTest;

std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> w;
  for (std::string s; in >> s;) w.push_back(s);
  return w;
}

/// The bench's table: the words of each non-empty line of its standard output.
std::vector<std::vector<std::string>> table_rows(const std::string& out) {
  std::istringstream in(out);
  std::vector<std::vector<std::string>> rows;
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) rows.push_back(words(l));
  return rows;
}

TEST_F(BenchCli, DelaunayTableAndJson) {
  const fs::path json = dir_ / "bench.json";
  const CliRun r =
      run("bench delaunay --points 2000 --repeat 1 --families uniform --seed 1 --threads 1 --json " +
          json.string());
  ASSERT_EQ(r.code, 0) << r.text();

  // The table: a header with the twelve columns, then one row for the one family.
  const std::vector<std::vector<std::string>> lines = table_rows(r.out);
  ASSERT_EQ(lines.size(), 2u) << r.out;
  const std::vector<std::string> header = {"family", "points", "molar", "s",    "CGAL",   "s",    "ratio",
                                           "cpu",    "ratio",  "molar", "B/pt", "CGAL",   "B/pt", "mem",
                                           "molar",  "Mc/s",   "CGAL",  "Mc/s", "threads"};
  EXPECT_EQ(lines[0], header) << r.out;
  const auto& row = lines[1];
  ASSERT_EQ(row.size(), 12u) << r.out;
  EXPECT_EQ(row[11], "1/1");  // both sides build with one thread
  EXPECT_EQ(row[0], "uniform");
  EXPECT_EQ(row[1], "2000");
  std::vector<double> v;
  for (std::size_t k = 2; k < 11; ++k) v.push_back(std::stod(row[k]));
  // molar s, CGAL s (printed to 3 decimals: at least 0), then ratio, cpu ratio, B/pt, B/pt, mem.
  EXPECT_GE(v[0], 0.0);
  EXPECT_GE(v[1], 0.0);
  for (std::size_t k = 2; k < v.size(); ++k) EXPECT_GT(v[k], 0.0) << header[k] << "\n" << r.out;

  // The JSON rows: the same numbers unrounded.
  ASSERT_TRUE(fs::exists(json));
  const auto j = nlohmann::json::parse(std::ifstream(json));
  ASSERT_TRUE(j.is_array());
  ASSERT_EQ(j.size(), 1u);
  const auto& x = j[0];
  EXPECT_EQ(x["family"], "uniform");
  EXPECT_EQ(x["points"], 2000);
  const double molar_s = x["molar"]["median_seconds"], cgal_s = x["cgal"]["median_seconds"];
  EXPECT_GT(molar_s, 0.0);
  EXPECT_GT(cgal_s, 0.0);
  EXPECT_EQ(x["molar"]["seconds"].size(), 1u);  // --repeat 1
  EXPECT_EQ(x["cgal"]["seconds"].size(), 1u);
  EXPECT_DOUBLE_EQ(x["time_ratio"].get<double>(), molar_s / cgal_s);
  EXPECT_GT(x["cpu_ratio"].get<double>(), 0.0);
  EXPECT_NEAR(v[2], molar_s / cgal_s, 0.0005 + 1e-9) << "table ratio vs JSON";
  EXPECT_NEAR(v[0], molar_s, 0.0005 + 1e-9);
  EXPECT_NEAR(v[1], cgal_s, 0.0005 + 1e-9);
  // Cells per second: the side's tetrahedra over its median time, in millions in the table.
  for (const char* side : {"molar", "cgal"}) {
    const double cps = x[side]["cells_per_second"];
    EXPECT_DOUBLE_EQ(cps, x[side]["tetrahedra"].get<double>() / x[side]["median_seconds"].get<double>())
        << side;
    EXPECT_EQ(x[side]["threads"], 1) << side;
  }
  EXPECT_NEAR(v[7], 1e-6 * x["molar"]["cells_per_second"].get<double>(), 0.0005 + 1e-9);
  EXPECT_NEAR(v[8], 1e-6 * x["cgal"]["cells_per_second"].get<double>(), 0.0005 + 1e-9);
  for (const char* side : {"molar", "cgal"}) {
    EXPECT_GT(x[side]["peak_rss_bytes"].get<double>(), 0.0) << side;
    EXPECT_GE(x[side]["peak_rss_bytes"].get<double>(), x[side]["base_rss_bytes"].get<double>()) << side;
  }
  EXPECT_DOUBLE_EQ(x["memory_ratio"].get<double>(),
                   x["molar"]["peak_rss_bytes"].get<double>() / x["cgal"]["peak_rss_bytes"].get<double>());
  // Both sides triangulated the same points: uniform random points have one Delaunay
  // triangulation, whose size CGAL gives here too.
  const auto expected =
      molar::test_support::cgal_delaunay(molar::experiments::family("uniform", 2000, 1)).size();
  EXPECT_EQ(x["molar"]["tetrahedra"].get<std::size_t>(), expected);
  EXPECT_EQ(x["cgal"]["tetrahedra"].get<std::size_t>(), expected);
}

/// --threads 2: molar inserts in parallel (adaptive/symbolic) and CGAL runs its Parallel_tag
/// triangulation; both report 2 threads and build the one Delaunay triangulation of the points.
TEST_F(BenchCli, TwoThreadsOnBothSides) {
  const fs::path json = dir_ / "bench.json";
  const CliRun r =
      run("bench delaunay --points 3000 --repeat 1 --families uniform --seed 2 --threads 2 --json " +
          json.string());
  ASSERT_EQ(r.code, 0) << r.text();
  const std::vector<std::vector<std::string>> lines = table_rows(r.out);
  ASSERT_EQ(lines.size(), 2u) << r.out;
  ASSERT_EQ(lines[1].size(), 12u) << r.out;
  EXPECT_EQ(lines[1][11], "2/2") << r.out;
  const auto j = nlohmann::json::parse(std::ifstream(json));
  const auto expected =
      molar::test_support::cgal_delaunay(molar::experiments::family("uniform", 3000, 2)).size();
  for (const char* side : {"molar", "cgal"}) {
    EXPECT_EQ(j[0][side]["threads"], 2) << side;
    EXPECT_EQ(j[0][side]["tetrahedra"].get<std::size_t>(), expected) << side;
  }
  // A sequential setup says so.
  const CliRun seq =
      run("bench delaunay --points 3000 --repeat 1 --families uniform --threads 2 --strategy none");
  ASSERT_EQ(seq.code, 0) << seq.text();
  EXPECT_NE(seq.out.find("1/2"), std::string::npos) << seq.out;
}

TEST_F(BenchCli, BadOptionsExitTwo) {
  EXPECT_EQ(run("bench delaunay --help").code, 0);
  EXPECT_EQ(run("bench delaunay --points 100 --repeat 0").code, 2);
  EXPECT_EQ(run("bench delaunay --points 100 --repeat 1 --families nosuch").code, 2);
  EXPECT_EQ(run("bench delaunay --points 100 --repeat 1 --predicates quad").code, 2);
}

}  // namespace
