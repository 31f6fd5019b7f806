// Replays every shrunk counterexample kept in tests/regression/*.xyz. Each file's header
// says where it came from (seed, replay command) and what must hold, one line per expectation:
//
//   # expect: BACKEND/STRATEGY OUTCOME
//
// OUTCOME is an outcome name (valid-delaunay, valid-not-delaunay, invalid, failed), `degenerate-input`
// (DegenerateInput thrown), `not-valid-delaunay` (anything but valid-delaunay), or `matches-cgal`
// (canonical .tets identical to CGAL's Delaunay_triangulation_3), or `no-crash` (terminates without
// a crash, whatever the outcome; every expectation is first run in a forked child, so a crash fails
// only that file's test). The outcome is the exact
// checker's verdict on the mesh, as `molar delaunay` reports it.
#include <filesystem>
#include <fstream>
#include <regex>

#include "../property/delaunay_support.hpp"

namespace {

using namespace molar;
using namespace molar::test_support;
namespace fs = std::filesystem;

struct Expectation {
  std::string backend, strategy, what;
  int line = 0;
};

std::vector<fs::path> regression_files() {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(fs::path(MOLAR_TEST_DATA_DIR) / "regression"))
    if (e.path().extension() == ".xyz") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<Expectation> expectations(const fs::path& file) {
  std::ifstream in(file);
  std::vector<Expectation> out;
  const std::regex re(R"(^#\s*expect:\s*([a-z]+)/([a-z]+)\s+([a-z-]+)\s*$)");
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    std::smatch m;
    if (std::regex_match(line, m, re)) out.push_back({m[1], m[2], m[3], n});
  }
  return out;
}

class Replay : public ::testing::TestWithParam<fs::path> {};

TEST_P(Replay, ExpectationsHold) {
  const fs::path file = GetParam();
  const auto expect = expectations(file);
  ASSERT_FALSE(expect.empty()) << file << ": no '# expect:' line";
  const PointSet points = io::read_points(file);
  ASSERT_GE(points.size(), 4u);
  for (const auto& e : expect) {
    SCOPED_TRACE(file.filename().string() + ":" + std::to_string(e.line) + ": " + e.backend + "/" +
                 e.strategy + " " + e.what);
    // First in a forked child, so that a crash or hang fails this file's test, not the binary.
    const Isolated iso = isolated([&] { run(points, e.backend, e.strategy); }, 120.0);
    EXPECT_EQ(iso.kind, Isolated::Kind::passed) << iso.message;
    if (iso.kind != Isolated::Kind::passed || e.what == "no-crash") continue;
    const RunResult x = run(points, e.backend, e.strategy);
    if (e.what == "degenerate-input") {
      EXPECT_TRUE(x.degenerate);
      continue;
    }
    if (e.what == "not-valid-delaunay") {
      EXPECT_TRUE(x.degenerate || x.outcome != triangulation::Outcome::valid_delaunay);
      continue;
    }
    ASSERT_FALSE(x.degenerate) << x.message;
    if (e.what == "matches-cgal") {
      EXPECT_EQ(io::canonical_tets(x.result.tets), cgal_delaunay(points));
      continue;
    }
    const auto want = triangulation::outcome_from_string(e.what);
    ASSERT_TRUE(want.has_value()) << "unknown expectation '" << e.what << "'";
    EXPECT_EQ(to_string(x.outcome), to_string(*want)) << x.message;
  }
}

INSTANTIATE_TEST_SUITE_P(Files, Replay, ::testing::ValuesIn(regression_files()), [](const auto& info) {
  std::string name = info.param.stem().string();
  for (char& ch : name)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return name;
});

GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(Replay);

TEST(Regression, CounterexamplesAreKept) { EXPECT_FALSE(regression_files().empty()); }

}  // namespace
