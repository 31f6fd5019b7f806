// `molar delaunay` end to end: exit codes, outputs, stats and the bad-input contract of DESIGN.md
// (one message naming the file and line, exit code 2, nothing written).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "box_oracle.hpp"
#include "cli.hpp"
#include "molar/experiments/families.hpp"
#include "molar/io/io.hpp"

namespace fs = std::filesystem;

namespace {

using molar::test_support::CliRun;
using DelaunayCli = molar::test_support::CliTest;

const std::string default_input = std::string(MOLAR_TEST_DATA_DIR) + "/../data/default.xyz";

TEST_F(DelaunayCli, DefaultInputIsValidDelaunayWithStats) {
  const fs::path out = dir_ / "d.tets", stats = dir_ / "d.json";
  const CliRun r = run("delaunay " + default_input + " -o " + out.string() + " --stats " + stats.string());
  ASSERT_EQ(r.code, 0) << r.text();
  EXPECT_NE(r.text().find("valid-delaunay"), std::string::npos) << r.text();
  ASSERT_TRUE(fs::exists(out));
  const auto j = nlohmann::json::parse(std::ifstream(stats));
  EXPECT_EQ(j["points"], 3000);
  EXPECT_EQ(j["vertices"], 3000);
  EXPECT_EQ(j["outcome"], "valid-delaunay");
  for (const char* k :
       {"duplicates", "tetrahedra", "check", "seconds", "peak_rss_bytes", "predicates", "strategy"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_TRUE(j["seconds"].contains("build"));
  EXPECT_GT(j["predicates"]["insphere"]["calls"].get<long>(), 0);
  // The .tets has as many lines as tetrahedra and is canonical: ascending indices per line, lines
  // in lexicographic order of their index tuples.
  std::ifstream in(out);
  std::array<long, 4> t{}, previous{-1, -1, -1, -1};
  std::size_t lines = 0;
  while (in >> t[0] >> t[1] >> t[2] >> t[3]) {
    ++lines;
    EXPECT_TRUE(t[0] < t[1] && t[1] < t[2] && t[2] < t[3]);
    EXPECT_LT(previous, t);
    previous = t;
  }
  EXPECT_EQ(lines, j["tetrahedra"].get<std::size_t>());
  // And the independent checker agrees.
  const CliRun c = run("check " + default_input + " " + out.string());
  EXPECT_EQ(c.code, 0) << c.text();
}

/// --threads: with symbolic and an exact backend the .tets of 2 threads are byte-identical to one
/// thread's, on a cospherical family too; --help says which setups stay sequential.
TEST_F(DelaunayCli, TwoThreadsWriteTheOneThreadFile) {
  for (const std::string family : {"uniform", "grid", "rings", "contours"}) {
    std::string files[2];
    for (int t = 1; t <= 2; ++t) {
      files[t - 1] = path(family + std::to_string(t) + ".tets");
      const std::string stats = path(family + std::to_string(t) + ".json");
      const CliRun r = run("delaunay --random-points 4000 --family " + family + " --seed 5 --threads " +
                           std::to_string(t) + " --quiet -o " + files[t - 1] + " --stats " + stats);
      ASSERT_EQ(r.code, 0) << family << r.text();
      const auto j = nlohmann::json::parse(std::ifstream(stats));
      EXPECT_EQ(j["threads"], t) << family;
      EXPECT_EQ(j["outcome"], "valid-delaunay") << family;
    }
    const std::string one = molar::test_support::slurp(files[0]);
    EXPECT_FALSE(one.empty()) << family;
    EXPECT_TRUE(one == molar::test_support::slurp(files[1])) << family << ": --threads 2 wrote another file";
  }
  const CliRun help = run("delaunay --help");
  EXPECT_NE(help.out.find("--threads"), std::string::npos);
  EXPECT_NE(help.out.find("insert sequentially"), std::string::npos) << help.out;
}

/// Without --threads the policy (thread_policy.hpp) decides: a sphere and uniform points insert on
/// every core, a thin column (2 × 2 × 1000, 9000 points: slabs under two spacings thick at any core
/// count) on one thread; --threads N is N whatever the input.
TEST_F(DelaunayCli, WithoutThreadsTheInputDecides) {
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const fs::path column = dir_ / "column.xyz";
  {
    std::ofstream o(column);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int i = 0; i < 9000; ++i)
      o << 2 * unit(rng) << ' ' << 2 * unit(rng) << ' ' << 1000 * unit(rng) << '\n';
  }
  const std::vector<std::string> inputs{"--random-points 20000 --family sphere",
                                        "--random-points 20000 --family uniform", column.string()};
  for (const std::string& input : inputs) {
    for (const std::string given : {"", " --threads 2"}) {
      const std::string stats = path("policy.json");
      const CliRun r = run("delaunay " + input + given + " --quiet --stats " + stats);
      ASSERT_EQ(r.code, 0) << input << r.text();
      const auto j = nlohmann::json::parse(std::ifstream(stats));
      const unsigned expected = !given.empty() ? 2u : input == column.string() ? 1u : cores;
      EXPECT_EQ(j["options"]["threads"], expected) << input << given;
      EXPECT_EQ(j["threads"], expected) << input << given;
    }
  }
  const CliRun help = run("delaunay --help");
  EXPECT_NE(help.out.find("two point spacings"), std::string::npos) << help.out;
}

TEST_F(DelaunayCli, EveryExactBackendGivesTheSameFile) {
  std::string first;
  for (const char* b : {"adaptive", "exact", "cgal"}) {
    const fs::path out = dir_ / (std::string(b) + ".tets");
    const CliRun r = run("delaunay " + default_input + " --quiet --predicates " + b + " -o " + out.string());
    ASSERT_EQ(r.code, 0) << b << ": " << r.text();
    std::ifstream in(out);
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    if (first.empty()) first = text;
    EXPECT_EQ(text, first) << b;
  }
}

TEST_F(DelaunayCli, RandomPointsBoxAndScanModes) {
  const fs::path stats = dir_ / "b.json";
  CliRun r = run("delaunay --random-points 300 --seed 4 --hull box --quiet --stats " + stats.string());
  // Box mode may lose hull points (then invalid, exit 1) but always reports what it lost.
  const auto j = nlohmann::json::parse(std::ifstream(stats));
  ASSERT_TRUE(j.contains("box"));
  EXPECT_EQ(r.code, j["box"]["lost_points"].get<long>() == 0 ? 0 : 1) << r.text();
  EXPECT_EQ(j["check"]["missing_points"], j["box"]["lost_points"]);
  EXPECT_EQ(j["box"]["lost_tetrahedra"].get<long>(),
            j["box"]["true_tetrahedra"].get<long>() - j["tetrahedra"].get<long>());
  EXPECT_EQ(j["box"]["extra_tetrahedra"], 0);
  r = run("delaunay --random-points 200 --locate scan --order input --quiet");
  EXPECT_EQ(r.code, 0) << r.text();
}

/// `molar delaunay --hull box` on a fixed input file, every box count against box_oracle.hpp
/// (CGAL's triangulation of the points and the 8 corners, without the corner tetrahedra).
void expect_box_counts(const CliRun& r, const fs::path& stats, const molar::triangulation::PointSet& points,
                       double scale) {
  const molar::test_support::BoxOracle o = molar::test_support::box_oracle(points, scale);
  EXPECT_EQ(r.code, o.lost_points == 0 ? 0 : 1) << r.text();
  ASSERT_TRUE(fs::exists(stats)) << r.text();
  const auto j = nlohmann::json::parse(std::ifstream(stats));
  EXPECT_EQ(j["outcome"], o.lost_points == 0 ? "valid-delaunay" : "invalid");
  EXPECT_EQ(j["tetrahedra"].get<std::size_t>(), o.kept.size());
  EXPECT_EQ(j["box"]["true_tetrahedra"].get<std::size_t>(), o.truth.size());
  EXPECT_EQ(j["box"]["lost_tetrahedra"].get<std::size_t>(), o.lost.size());
  EXPECT_EQ(j["box"]["extra_tetrahedra"].get<std::size_t>(), 0u);
  EXPECT_EQ(j["box"]["lost_points"].get<std::size_t>(), o.lost_points);
  EXPECT_EQ(j["box"]["box_scale"].get<double>(), scale);
  for (const char* k :
       {"flat", "inverted", "overlapping", "overshared_faces", "winding_errors", "non_delaunay_faces"})
    EXPECT_EQ(j["check"][k].get<std::size_t>(), 0u) << k;
  EXPECT_EQ(j["check"]["missing_points"].get<std::size_t>(), o.lost_points);
}

TEST_F(DelaunayCli, BoxModeCountsOnFixedInputs) {
  // 300 uniform points: the box (scale 10) loses tetrahedra at the hull but no point: exit 0.
  const molar::triangulation::PointSet cube = molar::experiments::uniform_cube(300, 3);
  molar::io::write_points(dir_ / "cube.xyz", cube);
  const fs::path stats = dir_ / "cube.json";
  ASSERT_EQ(molar::test_support::box_oracle(cube, 10).lost_points, 0u);  // the input is chosen so
  ASSERT_GT(molar::test_support::box_oracle(cube, 10).lost.size(), 0u);
  for (const char* backend : {"adaptive", "exact"}) {
    const CliRun r =
        run("delaunay " + (dir_ / "cube.xyz").string() + " --hull box --box-scale 10 --predicates " +
            backend + " --quiet --stats " + stats.string());
    expect_box_counts(r, stats, cube, 10);
  }
  // A thin slab (z in [0, 1e-3]): slivers with huge spheres, so a near box (1.5) loses whole points,
  // and the run says invalid with exit 1, counting them.
  molar::triangulation::PointSet slab;
  for (std::size_t i = 0; i < cube.size() && i < 120; ++i)
    slab.push_back(cube[i][0], cube[i][1], 1e-3 * cube[i][2]);
  molar::io::write_points(dir_ / "slab.xyz", slab);
  ASSERT_GT(molar::test_support::box_oracle(slab, 1.5).lost_points, 0u);
  const fs::path slab_stats = dir_ / "slab.json";
  const CliRun r = run("delaunay " + (dir_ / "slab.xyz").string() +
                       " --hull box --box-scale 1.5 --quiet --stats " + slab_stats.string());
  expect_box_counts(r, slab_stats, slab, 1.5);
}

TEST_F(DelaunayCli, EveryWriterFormat) {
  for (const char* ext : {".tets", ".vtu", ".node", ".msh", ".mesh"}) {
    const fs::path out = dir_ / (std::string("m") + ext);
    const CliRun r = run("delaunay --random-points 100 --quiet -o " + out.string());
    EXPECT_EQ(r.code, 0) << ext << r.text();
    EXPECT_TRUE(fs::exists(out)) << ext;
  }
}

struct BadInput {
  const char* name;
  const char* text;
  const char* expect;  // part of the message
};

TEST_F(DelaunayCli, BadInputIsExitTwoWithFileAndLineAndNoOutput) {
  const BadInput cases[] = {
      {"three.xyz", "0 0 0\n1 0 0\n0 1 0\n", "fewer than 4"},
      {"coplanar.xyz", "0 0 0\n1 0 0\n0 1 0\n1 1 0\n2 3 0\n", "coplanar"},
      {"collinear.xyz", "0 0 0\n1 1 1\n2 2 2\n3 3 3\n", "collinear"},
      {"nan.xyz", "0 0 0\n1 0 0\nnan 1 0\n0 0 1\n", "nan.xyz:3"},
      {"inf.xyz", "0 0 0\n1 0 0\n0 1 0\n0 0 inf\n", "inf.xyz:4"},
      {"garbage.xyz", "0 0 0\n1 0 zero\n", "garbage.xyz:2"},
      {"empty.xyz", "", "empty.xyz"},
      {"truncated.node", "5 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n", "truncated.node"},
  };
  for (const auto& c : cases) {
    const fs::path in = write(c.name, c.text);
    const fs::path out = dir_ / "never.tets";
    const CliRun r = run("delaunay " + in.string() + " -o " + out.string());
    EXPECT_EQ(r.code, 2) << c.name << ": " << r.text();
    EXPECT_NE(r.text().find(c.expect), std::string::npos) << c.name << ": " << r.text();
    EXPECT_FALSE(fs::exists(out)) << c.name;
  }
}

TEST_F(DelaunayCli, UsageErrorsAndHelp) {
  EXPECT_EQ(run("delaunay --help").code, 0);
  EXPECT_EQ(run("--help").code, 0);
  EXPECT_EQ(run("delaunay").code, 2);
  EXPECT_EQ(run("delaunay --random-points 10 --predicates quad").code, 2);
  EXPECT_EQ(run("delaunay --random-points 10 --hull sphere").code, 2);
  EXPECT_EQ(run("delaunay --random-points 10 -o out.unknown").code, 2);
  EXPECT_EQ(run("delaunay /nonexistent/file.xyz").code, 2);
  EXPECT_EQ(run("no-such-command").code, 2);
}

// Outputs silently overwrote inputs (`delaunay in.node -o in.node`, `--stats` equal to the input,
// `-o same.tets --stats same.tets` losing the mesh), all with exit 0. Now exit 2 before any work,
// naming both files, and the input is untouched.
TEST_F(DelaunayCli, OutputsNeverOverwriteInputsOrEachOther) {
  const fs::path in = dir_ / "in.node", xyz = dir_ / "in.xyz", same = dir_ / "same.tets";
  ASSERT_EQ(run("delaunay " + default_input + " --quiet -o " + (dir_ / "seed.tets").string()).code, 0);
  fs::copy_file(default_input, xyz);
  {
    std::ofstream o(in);
    o << "5 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n5 1 1 1\n";
  }
  const std::string node_before = molar::test_support::slurp(in),
                    xyz_before = molar::test_support::slurp(xyz);
  struct Case {
    std::string args, message;
  } cases[] = {
      {in.string() + " -o " + in.string(), "molar: " + in.string() + ": output '" + in.string() +
                                               "' would overwrite input '" + in.string() + "'\n"},
      {xyz.string() + " --stats " + xyz.string(), "molar: " + xyz.string() + ": output '" + xyz.string() +
                                                      "' would overwrite input '" + xyz.string() + "'\n"},
      {xyz.string() + " -o " + same.string() + " --stats " + same.string(),
       "molar: " + same.string() + ": output '" + same.string() + "' is the same file as output '" +
           same.string() + "'\n"},
      {xyz.string() + " -o " + (dir_ / "nodir" / "m.tets").string(),
       "molar: " + (dir_ / "nodir" / "m.tets").string() + ": output directory '" + (dir_ / "nodir").string() +
           "' does not exist\n"},
  };
  for (const auto& c : cases) {
    const CliRun r = run("delaunay " + c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.text();
    EXPECT_EQ(r.err, c.message) << c.args;
  }
  EXPECT_EQ(molar::test_support::slurp(in), node_before);
  EXPECT_EQ(molar::test_support::slurp(xyz), xyz_before);
  EXPECT_FALSE(fs::exists(same));
}

// A valid mesh printed `check: interior_faces=24770`, as if it were a violation; the summary names
// checker counts only when they are violations. And `--box-scale nan` was blamed on the input.
TEST_F(DelaunayCli, SummaryNamesOnlyViolationsAndNanOptionsAreUsageErrors) {
  const CliRun ok = run("delaunay " + default_input);
  ASSERT_EQ(ok.code, 0) << ok.text();
  EXPECT_EQ(ok.out.find("check:"), std::string::npos) << ok.out;
  EXPECT_EQ(ok.out.find("interior_faces"), std::string::npos) << ok.out;
  const CliRun bad = run("delaunay " + default_input + " --predicates floating --strategy none");
  if (bad.code == 1 && bad.out.find("outcome invalid") != std::string::npos) {
    EXPECT_NE(bad.out.find("check:"), std::string::npos) << "an invalid mesh must name its violations\n"
                                                         << bad.out;
  }
  for (const char* v : {"nan", "inf", "-1", "0"}) {
    const CliRun r = run("delaunay " + default_input + " --hull box --box-scale " + v);
    EXPECT_EQ(r.code, 2) << v;
    EXPECT_NE(r.err.find("--box-scale"), std::string::npos) << r.err;
  }
}

}  // namespace
