// The degeneracy cures of the paper side by side: one generic test body for every backend × strategy
// pair over the degenerate families, plus one test per cure showing that it acts.
//
// Which input triggers what (measured, and asserted below):
// - Exactly degenerate integer sets (grids, lattice spheres, integer rings, duplicates, even translated
//   by 2^30) do not break `floating`: their coordinate differences and the determinants' products are
//   exact in double, so every sign is right and zeros are true zeros.
// - With an exact backend no cure ever acts through `accept`: every boundary face of an exact
//   Bowyer–Watson cavity is strictly visible from the new point (reject.hpp), so the orientation of
//   every new tetrahedron is positive.
// - Near-degenerate inexact sets (decimal grids, random directions normalised onto a sphere, cos/sin
//   rings) make `floating` give wrong signs: cavities that are inconsistent or contain flat/inverted
//   tetrahedra — which is what `reject` rejects and `steiner` repairs.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <tuple>

#include "molar/degeneracy/registry.hpp"
#include "molar/experiments/families.hpp"
#include "molar/io/io.hpp"
#include "molar/triangulation/checker.hpp"

namespace {

namespace fs = std::filesystem;
using namespace molar;
using triangulation::DelaunayOptions;
using triangulation::DelaunayResult;
using triangulation::Outcome;
using triangulation::PointSet;

/// A grid with spacing 0.1: the coordinates are not representable, so the unit cells are only
/// approximately cospherical (an "ulp grid").
PointSet decimal_grid(int k) {
  PointSet p;
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j)
      for (int l = 0; l < k; ++l) p.push_back(0.1 * i, 0.1 * j, 0.1 * l);
  return p;
}

struct Family {
  const char* name;
  bool exactly_degenerate;  ///< integer coordinates: exact in double
  PointSet (*make)();
};

const Family families[] = {
    {"grid", true, [] { return experiments::grid(4); }},
    {"grid_translated", true,
     [] { return experiments::translated(experiments::grid(3), 0x1p30, -0x1p31, 0x1p29); }},
    {"lattice_sphere", true, [] { return experiments::lattice_sphere(81); }},
    {"rings", true, [] { return experiments::integer_rings(3, 325, false); }},
    {"duplicates", true, [] { return experiments::with_duplicates(experiments::grid(3), 3); }},
    {"decimal_grid", false, [] { return decimal_grid(5); }},
    {"random_sphere", false, [] { return experiments::random_sphere(200, 3); }},
    {"contours", false, [] { return experiments::stacked_contours(5, 32); }},
    {"contours_far", false,
     [] { return experiments::translated(experiments::stacked_contours(4, 24), 0x1p20, 0x1p20, 0x1p20); }},
};
constexpr int family_count = int(sizeof(families) / sizeof(families[0]));

/// The points the mesh refers to: input points, then the Steiner points.
PointSet all_points(const PointSet& input, const DelaunayResult& r) {
  PointSet p = input;
  p.xyz.insert(p.xyz.end(), r.steiner_points.begin(), r.steiner_points.end());
  return p;
}

/// The exact checker's verdict on a result (judged on the original coordinates), or failed.
triangulation::CheckReport verdict(const PointSet& input, const DelaunayResult& r) {
  if (r.outcome == Outcome::failed) return {};
  triangulation::CheckOptions co;
  co.input_points = input.size();
  return triangulation::check_mesh(all_points(input, r), r.tets, co, r.neighbours);
}

long counter(const nlohmann::json& j, const char* key) { return j.contains(key) ? j[key].get<long>() : 0; }

struct CliRun {
  int code;
  std::string out;
};
CliRun run_cli(const std::string& args) {
  const std::string cmd = std::string(MOLAR_BINARY) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (std::size_t n = fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

/// A scratch directory for the command-line runs, removed at exit.
fs::path temp_dir() {
  struct Dir {
    fs::path path = fs::temp_directory_path() / ("molar_strategies_" + std::to_string(::getpid()));
    Dir() { fs::create_directories(path); }
    ~Dir() {
      std::error_code ec;
      fs::remove_all(path, ec);
    }
  };
  static const Dir dir;
  return dir.path;
}

DelaunayOptions options_for(const std::string& backend, const std::string& strategy) {
  DelaunayOptions o;
  o.predicates = backend;
  o.strategy = strategy;
  return o;
}

// ---- the generic body: every backend × strategy over every family --------------------------------

class Cures : public ::testing::TestWithParam<std::tuple<std::string, std::string, int>> {};

TEST_P(Cures, OutcomeIsHonestAndNothingIsLost) {
  const auto& [backend, strategy, fi] = GetParam();
  const Family& fam = families[fi];
  const PointSet points = fam.make();
  const DelaunayOptions o = options_for(backend, strategy);
  const auto t0 = std::chrono::steady_clock::now();
  const DelaunayResult r = degeneracy::triangulate(points, o);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto report = verdict(points, r);
  const Outcome truth = r.outcome == Outcome::failed ? Outcome::failed : report.outcome;

  // Nothing lost: every input point is a vertex, a duplicate, or reported unresolved (unless the
  // run failed as a whole, which is reported with a reason).
  if (r.outcome == Outcome::failed) {
    EXPECT_FALSE(r.failure.empty());
  } else {
    std::set<triangulation::Index> used, unresolved(r.unresolved.begin(), r.unresolved.end());
    for (const auto& t : r.tets)
      for (auto v : t) used.insert(v);
    for (std::size_t i = 0; i < points.size(); ++i) {
      const bool vertex = used.count(static_cast<triangulation::Index>(i)) > 0;
      const bool duplicate = r.duplicate_of[i] != triangulation::no_index && r.duplicate_of[i] != i;
      EXPECT_TRUE(vertex || duplicate || unresolved.count(static_cast<triangulation::Index>(i)))
          << fam.name << ": input point " << i << " lost";
    }
    // Steiner vertices are exactly the ids after the input points.
    for (auto v : used) EXPECT_LT(v, points.size() + r.steiner_points.size() / 3);
    EXPECT_EQ(r.stats.steiner_points, r.steiner_points.size() / 3);
    EXPECT_EQ(r.strategy_stats.value("steiner_points", 0L), long(r.stats.steiner_points));
  }
  // Exact backends with symbolic: always the unique Delaunay triangulation.
  if (strategy == "symbolic" && degeneracy::is_exact_backend(backend)) {
    EXPECT_EQ(truth, Outcome::valid_delaunay);
  }
  // Exact backends never reject (every new tetrahedron is positive; see reject.hpp).
  if (degeneracy::is_exact_backend(backend)) {
    EXPECT_EQ(counter(r.strategy_stats, "rejections"), 0);
    EXPECT_EQ(r.stats.unresolved, 0u);
    EXPECT_EQ(r.stats.inconsistent_cavities, 0u);
  }

  // The outcome the command line reports equals the checker's verdict computed here, and the
  // command line built the same mesh.
  const fs::path xyz = temp_dir() / (std::string(fam.name) + ".xyz");
  if (!fs::exists(xyz)) io::write_points(xyz, points);
  const std::string stem = (temp_dir() / (backend + "_" + strategy + "_" + fam.name)).string();
  const CliRun cli = run_cli("delaunay " + xyz.string() + " --predicates " + backend + " --strategy " +
                             strategy + " --quiet -o " + stem + ".tets --stats " + stem + ".json");
  ASSERT_TRUE(fs::exists(stem + ".json")) << cli.out;
  const auto j = nlohmann::json::parse(std::ifstream(stem + ".json"));
  EXPECT_EQ(j["outcome"].get<std::string>(), std::string(triangulation::to_string(truth))) << fam.name;
  EXPECT_EQ(cli.code, truth == Outcome::valid_delaunay ? 0 : 1) << cli.out;
  if (r.outcome != Outcome::failed) {
    std::ifstream in(stem + ".tets");
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_EQ(text.str(), io::canonical_tets_text(io::canonical_tets(r.tets)));
    EXPECT_EQ(j["check"]["flat"].get<std::size_t>(), report.counts.flat);
    EXPECT_EQ(j["check"]["non_delaunay_faces"].get<std::size_t>(), report.counts.non_delaunay_faces);
  }

  // One row of the report's table (grep TABLE in the test output).
  const auto& c = report.counts;
  std::ostringstream row;
  row << "TABLE | " << std::left << std::setw(9) << backend << "| " << std::setw(9) << strategy << "| "
      << std::setw(16) << fam.name << "| " << std::setw(19) << triangulation::to_string(truth) << "| "
      << std::setw(5) << c.flat << "| " << std::setw(5) << c.inverted << "| " << std::setw(5)
      << c.non_delaunay_faces << "| " << std::setw(5)
      << (c.missing_points + c.overlapping + c.winding_errors + c.overshared_faces) << "| " << std::setw(5)
      << counter(r.strategy_stats, "rejections") << "| " << std::setw(5)
      << counter(r.strategy_stats, "retries") << "| " << std::setw(5)
      << counter(r.strategy_stats, "perturbations") << "| " << std::setw(5) << r.stats.steiner_points << "| "
      << std::setw(5) << r.stats.unresolved << "| " << std::setw(5) << r.stats.inconsistent_cavities << "| "
      << std::fixed << std::setprecision(4) << seconds
      << (r.outcome == Outcome::failed ? " | " + r.failure : std::string()) << "\n";
  std::cout << row.str();
}

INSTANTIATE_TEST_SUITE_P(AllPairs, Cures,
                         ::testing::Combine(::testing::ValuesIn(degeneracy::backend_names()),
                                            ::testing::ValuesIn(degeneracy::strategy_names()),
                                            ::testing::Range(0, family_count)),
                         [](const auto& info) {
                           return std::get<0>(info.param) + "_" + std::get<1>(info.param) + "_" +
                                  families[std::get<2>(info.param)].name;
                         });

// ---- each cure acts ----------------------------------------------------------------------------

TEST(Reject, RejectsAndRecoversOnANearDegenerateSphere) {
  // floating on random directions normalised onto a sphere: `none` commits inverted tetrahedra;
  // `reject` refuses those insertions, defers the points and inserts them all in the end.
  const PointSet points = experiments::random_sphere(200, 3);
  const DelaunayResult plain = degeneracy::triangulate(points, options_for("floating", "none"));
  const DelaunayResult r = degeneracy::triangulate(points, options_for("floating", "reject"));
  ASSERT_NE(r.outcome, Outcome::failed) << r.failure;
  const auto& s = r.strategy_stats;
  EXPECT_GT(counter(s, "rejections"), 0);
  EXPECT_GT(counter(s, "retries"), 0);
  EXPECT_GT(counter(s, "refused_points"), counter(s, "unresolved"));  // some refused points recovered
  EXPECT_EQ(counter(s, "rejections") + counter(s, "inconsistent"), long(r.stats.refused));
  EXPECT_EQ(counter(s, "unresolved"), long(r.stats.unresolved));
  const auto before = verdict(points, plain), after_report = verdict(points, r);
  const auto& after = after_report.counts;
  // Without the cure the run breaks detectably: bad tetrahedra committed, or (depending on the walk)
  // a walk that no longer terminates in a tangled mesh.
  EXPECT_TRUE(plain.outcome == Outcome::failed || before.counts.inverted + before.counts.flat > 0);
  EXPECT_EQ(after.inverted + after.flat, 0u);  // measured: the rejection removes every bad tetrahedron
  EXPECT_EQ(after.missing_points, r.stats.unresolved);
}

TEST(Reject, ZeroRetriesPerturbsAtOnceAndTheOptionsAreRecorded) {
  const PointSet points = experiments::random_sphere(200, 3);
  DelaunayOptions o = options_for("floating", "reject");
  o.strategy_options.retries = 0;
  o.strategy_options.perturbation = 1e-3;
  const DelaunayResult r = degeneracy::triangulate(points, o);
  const auto& s = r.strategy_stats;
  EXPECT_EQ(counter(s, "retries"), 0);
  EXPECT_EQ(counter(s, "perturbations"), counter(s, "refused_points"));
  EXPECT_GT(counter(s, "perturbations"), 0);
  EXPECT_EQ(s["options"]["retries"], 0);
  EXPECT_EQ(s["options"]["perturbation"], 1e-3);
}

TEST(Perturb, PerturbsAndIsJudgedOnTheOriginalCoordinates) {
  // With an exact backend the perturbed points are triangulated exactly, so every tetrahedron is
  // positive *in the perturbed coordinates*. The grid's cells are cospherical and their faces
  // coplanar: the perturbation joins four coplanar grid points into slivers, which only the
  // original coordinates show as flat — the checker sees the original points.
  const PointSet points = experiments::grid(4);
  const DelaunayResult r = degeneracy::triangulate(points, options_for("exact", "perturb"));
  ASSERT_NE(r.outcome, Outcome::failed);
  EXPECT_EQ(counter(r.strategy_stats, "perturbations"), long(points.size()));
  const auto report = verdict(points, r);
  EXPECT_GT(report.counts.flat, 0u);
  EXPECT_EQ(report.counts.inverted, 0u);
  EXPECT_EQ(report.outcome, Outcome::invalid);
  // Another seed: another perturbation, another triangulation of the same points.
  DelaunayOptions o = options_for("exact", "perturb");
  o.strategy_options.seed = 2;
  EXPECT_NE(io::canonical_tets(degeneracy::triangulate(points, o).tets), io::canonical_tets(r.tets));
  // On points in general position a small perturbation changes nothing.
  const PointSet uniform = experiments::uniform_cube(300, 4);
  EXPECT_EQ(io::canonical_tets(degeneracy::triangulate(uniform, options_for("exact", "perturb")).tets),
            io::canonical_tets(degeneracy::triangulate(uniform, options_for("exact", "symbolic")).tets));
}

TEST(Perturb, AMoveBelowHalfAnUlpRoundsAwayAndIsCounted) {
  // Translated by 2^30, a move of 1e-12 × extent is far below the coordinates' ulp (2^-22).
  const PointSet points = experiments::translated(experiments::grid(3), 0x1p30, 0x1p30, 0x1p30);
  DelaunayOptions o = options_for("exact", "perturb");
  o.strategy_options.perturbation = 1e-12;
  const DelaunayResult r = degeneracy::triangulate(points, o);
  EXPECT_EQ(counter(r.strategy_stats, "perturbations_lost"), long(3 * points.size()));
  EXPECT_EQ(verdict(points, r).outcome, Outcome::valid_delaunay);  // nothing moved: plain Watson, exact
}

TEST(Steiner, InsertsAPointThatFollowsTheInputPoints) {
  const PointSet points = experiments::random_sphere(200, 3);
  const DelaunayResult r = degeneracy::triangulate(points, options_for("floating", "steiner"));
  ASSERT_NE(r.outcome, Outcome::failed) << r.failure;
  const long steiner = counter(r.strategy_stats, "steiner_points");
  EXPECT_GE(steiner, 1);
  EXPECT_EQ(r.stats.steiner_points, std::size_t(steiner));
  ASSERT_EQ(r.steiner_points.size(), 3 * std::size_t(steiner));
  bool used = false;
  for (const auto& t : r.tets)
    for (auto v : t) used |= v >= points.size();
  EXPECT_TRUE(used) << "no tetrahedron uses the Steiner point";
  // The Steiner point is put off the centroid of the offending face by steiner_offset (1e-3) times
  // the face's longest edge, so some triangle of input points has its centroid that close. (The
  // face is in no final tetrahedron any more, hence the search over all triangles; which face it
  // is depends on the insertion order.) Catches a point put elsewhere than the paper's rule says.
  const double* s = r.steiner_points.data();
  double best = 1e300;
  const std::size_t n = points.size();
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b)
      for (std::size_t c = b + 1; c < n; ++c) {
        double d2 = 0, longest = 0;
        for (int k = 0; k < 3; ++k) {
          const double m = (points[a][k] + points[b][k] + points[c][k]) / 3 - s[k];
          d2 += m * m;
        }
        for (auto [u, v] : {std::pair{a, b}, {b, c}, {a, c}}) {
          double e2 = 0;
          for (int k = 0; k < 3; ++k) e2 += (points[u][k] - points[v][k]) * (points[u][k] - points[v][k]);
          longest = std::max(longest, e2);
        }
        best = std::min(best, std::sqrt(d2) / std::sqrt(longest));
      }
  EXPECT_LE(best, 1.001e-3);
  EXPECT_LE(std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]), 1.0 + 2.01e-3);  // inside the ball
  const auto report = verdict(points, r);
  EXPECT_EQ(report.counts.missing_points, 0u);
  EXPECT_EQ(report.counts.flat + report.counts.inverted, 0u);

  // Through the command line: the .vtu flags it, the stats count it.
  const fs::path xyz = temp_dir() / "steiner_sphere.xyz";
  io::write_points(xyz, points);
  const fs::path vtu = temp_dir() / "steiner.vtu", stats = temp_dir() / "steiner.json";
  const CliRun cli =
      run_cli("delaunay " + xyz.string() + " --predicates floating --strategy steiner --quiet -o " +
              vtu.string() + " --stats " + stats.string());
  const auto j = nlohmann::json::parse(std::ifstream(stats));
  EXPECT_EQ(j["steiner_points"].get<long>(), steiner) << cli.out;
  EXPECT_EQ(j["options"]["steiner_offset"], 1e-3);
  const auto mesh = io::read_mesh(vtu);
  EXPECT_EQ(mesh.points.size(), points.size() + std::size_t(steiner));
  std::ifstream in(vtu);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("\"steiner\""), std::string::npos);
}

TEST(Steiner, ZeroRetriesMeansNoSteinerPoint) {
  DelaunayOptions o = options_for("floating", "steiner");
  o.strategy_options.retries = 0;
  const DelaunayResult r = degeneracy::triangulate(experiments::random_sphere(200, 3), o);
  EXPECT_EQ(r.stats.steiner_points, 0u);
  EXPECT_GT(counter(r.strategy_stats, "rejections"), 0);
}

TEST(CureModes, BoxModeAndScanModeStayHonest) {
  // The refusal path with the paper's box and with the scan locate. `floating` may fail or break
  // the mesh (then only honesty is asserted); `adaptive` must not fail, and with the cures that keep
  // the input coordinates (reject, steiner) its mesh is clean in every mode. (perturb triangulates
  // moved points and is judged on the original ones, where its tetrahedra may be flat.)
  const PointSet points = experiments::stacked_contours(5, 32);
  for (const char* backend : {"floating", "adaptive"})
    for (const char* strategy : {"reject", "steiner", "perturb"})
      for (auto hull : {triangulation::HullMode::box, triangulation::HullMode::infinite})
        for (auto locate : {triangulation::LocateMode::walk, triangulation::LocateMode::scan}) {
          const std::string what = std::string(backend) + "/" + strategy +
                                   (hull == triangulation::HullMode::box ? " box" : " infinite") +
                                   (locate == triangulation::LocateMode::scan ? " scan" : " walk");
          DelaunayOptions o = options_for(backend, strategy);
          o.hull = hull;
          o.locate = locate;
          const DelaunayResult r = degeneracy::triangulate(points, o);
          const bool exact = std::string(backend) != "floating";
          if (exact) {
            EXPECT_NE(r.outcome, Outcome::failed) << what << ": " << r.failure;
          }
          if (r.outcome == Outcome::failed) {
            EXPECT_FALSE(r.failure.empty());
            continue;
          }
          triangulation::CheckOptions co;
          co.input_points = points.size();
          co.require_convex_hull = hull == triangulation::HullMode::infinite;
          const auto report = triangulation::check_mesh(all_points(points, r), r.tets, co, r.neighbours);
          for (const auto& t : r.tets)
            for (auto v : t) EXPECT_LT(v, points.size() + r.steiner_points.size() / 3);
          if (hull == triangulation::HullMode::infinite) {
            EXPECT_LE(report.counts.missing_points, r.stats.unresolved);
          } else {
            // The box run reports every point it lost (box_lost_points: inserted, then left in no
            // tetrahedron when the box went) or could not insert (unresolved): the checker's missing.
            EXPECT_EQ(report.counts.missing_points, r.stats.box_lost_points + r.stats.unresolved) << what;
          }
          if (exact && std::string(strategy) != "perturb") {
            EXPECT_EQ(report.counts.flat, 0u) << what;
            EXPECT_EQ(report.counts.inverted, 0u) << what;
            EXPECT_EQ(report.counts.overlapping, 0u) << what;
            EXPECT_EQ(report.counts.overshared_faces, 0u) << what;
            EXPECT_EQ(report.counts.winding_errors, 0u) << what;
            EXPECT_EQ(report.counts.non_delaunay_faces, 0u) << what;
            EXPECT_EQ(r.stats.unresolved, 0u) << what;
            EXPECT_EQ(r.stats.steiner_points, 0u) << what;  // no cure acts with an exact backend
            if (hull == triangulation::HullMode::infinite) {
              EXPECT_EQ(report.counts.missing_points, 0u) << what;
              EXPECT_EQ(report.outcome, Outcome::valid_delaunay) << what;
            } else {
              EXPECT_EQ(report.outcome,
                        r.stats.box_lost_points == 0 ? Outcome::valid_delaunay : Outcome::invalid)
                  << what;
            }
          }
        }
}

TEST(Floating, NoneFailsDetectablyOnNearDegenerateInputsButNotOnIntegerOnes) {
  // The note, measured: exact integer sets do not break double arithmetic; inexact
  // near-degenerate sets do, and the failure is detected (never reported as valid-delaunay).
  for (int fi = 0; fi < family_count; ++fi) {
    const PointSet points = families[fi].make();
    const DelaunayResult r = degeneracy::triangulate(points, options_for("floating", "none"));
    const Outcome o = r.outcome == Outcome::failed ? Outcome::failed : verdict(points, r).outcome;
    if (families[fi].exactly_degenerate) {
      EXPECT_TRUE(triangulation::is_valid(o)) << families[fi].name;
    } else {
      EXPECT_TRUE(o == Outcome::invalid || o == Outcome::failed) << families[fi].name << ": " << to_string(o);
    }
  }
}

TEST(StrategyOptions, OutOfRangeValuesAreRejected) {
  triangulation::StrategyOptions ok;
  EXPECT_NO_THROW(degeneracy::validate(ok));
  auto bad = [](auto edit) {
    triangulation::StrategyOptions o;
    edit(o);
    EXPECT_THROW(degeneracy::validate(o), std::invalid_argument);
  };
  bad([](auto& o) { o.retries = -1; });
  bad([](auto& o) { o.retries = 51; });
  bad([](auto& o) { o.perturbation = 0; });
  bad([](auto& o) { o.perturbation = 1; });
  bad([](auto& o) { o.perturbation = -1e-3; });
  bad([](auto& o) { o.steiner_offset = 0; });
  bad([](auto& o) { o.steiner_offset = 1.5; });
  bad([](auto& o) { o.perturbation = std::nan(""); });
}

}  // namespace
