// `molar check` end to end: its exit status (0 valid, Delaunay or not; 1 invalid; 2 bad input) and
// the exact counts it prints and writes with --json, on meshes whose verdict is known by hand.
//
// The meshes are the two triangulations of one convex bipyramid: triangle a = (1, 0, 0),
// b = (−1, 1, 0), c = (−1, −1, 0) around the z axis and apexes d = (0, 0, 0.5), e = (0, 0, −0.5)
// (indices 0–4). The sphere of abcd has centre (0, 0, −0.75) and radius 1.25 (from |a − centre| =
// |d − centre|), and e is 0.25 from the centre: strictly inside. So the three tetrahedra around the
// edge de are the Delaunay triangulation (3 interior faces, 6 hull faces), and the pair {abcd, abce}
// is a valid triangulation with exactly one non-Delaunay face (abc). Broken on purpose: a sixth
// input point no tetrahedron uses (missing), one tetrahedron with two vertices swapped in a format
// that keeps orientation (inverted), a flat tetrahedron.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli.hpp"

namespace fs = std::filesystem;

namespace {

using molar::test_support::CliRun;
using CheckCli = molar::test_support::CliTest;

const std::string bipyramid_xyz = "1 0 0\n-1 1 0\n-1 -1 0\n0 0 0.5\n0 0 -0.5\n";
const std::string delaunay_tets = "0 1 3 4\n0 2 3 4\n1 2 3 4\n";
const std::string two_tets = "0 1 2 3\n0 1 2 4\n";

/// The count keys of the checker's report (checker.hpp to_json), without the four sizes.
const char* const count_keys[] = {"missing_points",
                                  "duplicates",
                                  "bad_tets",
                                  "flat",
                                  "inverted",
                                  "overshared_faces",
                                  "overlapping",
                                  "asymmetric_neighbours",
                                  "open_boundary_edges",
                                  "nonconvex_boundary_edges",
                                  "nonconvex_boundary_vertices",
                                  "winding_errors",
                                  "extra_boundary_components",
                                  "non_delaunay_faces"};

/// The "  key: value" lines of the summary (every non-zero count; the sizes line has no colon).
std::map<std::string, long> printed_counts(const std::string& out) {
  std::map<std::string, long> m;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) {
    const auto colon = line.find(": ");
    if (line.rfind("  ", 0) != 0 || colon == std::string::npos) continue;
    m[line.substr(2, colon - 2)] = std::stol(line.substr(colon + 2));
  }
  return m;
}

struct Expected {
  int code;
  const char* outcome;
  std::map<std::string, long> counts;  ///< the non-zero counts; every other one must be 0
  long vertices, tetrahedra, interior_faces, boundary_faces;
};

class CheckCliCase : public CheckCli {
 protected:
  /// Runs `molar check ARGS --json`, and checks the exit code, the printed outcome and counts, and
  /// every count of the JSON report against `x`.
  void expect_check(const std::string& args, const Expected& x) {
    const fs::path json = dir_ / "report.json";
    fs::remove(json);
    const CliRun r = run("check " + args + " --json " + json.string());
    EXPECT_EQ(r.code, x.code) << args << "\n" << r.text();
    EXPECT_NE(r.out.find(std::string("outcome: ") + x.outcome + "\n"), std::string::npos) << r.out;
    EXPECT_EQ(printed_counts(r.out), x.counts) << args << "\n" << r.out;
    ASSERT_TRUE(fs::exists(json)) << args;
    const auto j = nlohmann::json::parse(std::ifstream(json));
    EXPECT_EQ(j.at("outcome"), x.outcome);
    for (const char* k : count_keys) {
      const auto it = x.counts.find(k);
      EXPECT_EQ(j.at(k).get<long>(), it == x.counts.end() ? 0 : it->second) << args << ": " << k;
    }
    EXPECT_EQ(j.at("vertices").get<long>(), x.vertices) << args;
    EXPECT_EQ(j.at("tetrahedra").get<long>(), x.tetrahedra) << args;
    EXPECT_EQ(j.at("interior_faces").get<long>(), x.interior_faces) << args;
    EXPECT_EQ(j.at("boundary_faces").get<long>(), x.boundary_faces) << args;
  }
};

TEST_F(CheckCliCase, DelaunayMeshExitsZero) {
  const auto pts = write("b.xyz", bipyramid_xyz), tets = write("d.tets", delaunay_tets);
  expect_check(pts.string() + " " + tets.string(), {0, "valid-delaunay", {}, 5, 3, 3, 6});
}

TEST_F(CheckCliCase, NonDelaunayFaceIsValidNotDelaunayAndExitsZero) {
  // A valid mesh that is not Delaunay: the documented contract is exit 0 (check_command.cpp: "0
  // when the mesh is valid (Delaunay or not)"), the outcome and the count say the rest.
  const auto pts = write("b.xyz", bipyramid_xyz), tets = write("two.tets", two_tets);
  expect_check(pts.string() + " " + tets.string(),
               {0, "valid-not-delaunay", {{"non_delaunay_faces", 1}}, 5, 2, 1, 6});
}

TEST_F(CheckCliCase, MissingPointExitsOne) {
  // A sixth point strictly inside the bipyramid, used by no tetrahedron and equal to no vertex.
  const auto pts = write("six.xyz", bipyramid_xyz + "0.1 0.05 0.1\n"), tets = write("d.tets", delaunay_tets);
  const Expected x{1, "invalid", {{"missing_points", 1}}, 5, 3, 3, 6};
  expect_check(pts.string() + " " + tets.string(), x);
  // Not requiring the convex hull (box mode) does not excuse a lost point.
  expect_check("--no-hull " + pts.string() + " " + tets.string(), x);
}

TEST_F(CheckCliCase, DuplicatePointIsNotMissing) {
  // The sixth point is an exact copy of d: merged, counted as a duplicate, still valid.
  const auto pts = write("dup.xyz", bipyramid_xyz + "0 0 0.5\n"), tets = write("d.tets", delaunay_tets);
  expect_check(pts.string() + " " + tets.string(), {0, "valid-delaunay", {{"duplicates", 1}}, 5, 3, 3, 6});
}

/// TetGen files of the Delaunay bipyramid with explicit orientation (0-based): by hand,
/// orient3d(b, a, d, e) = det[a − b, d − b, e − b] = 1, orient3d(a, c, d, e) = 1 and
/// orient3d(c, b, d, e) = 2, all positive. `first` replaces the first tetrahedron's vertex list.
void write_tetgen(const fs::path& node, const fs::path& ele, const std::string& first = "1 0 3 4") {
  std::ofstream(node) << "5 3 0 0\n0 1 0 0\n1 -1 1 0\n2 -1 -1 0\n3 0 0 0.5\n4 0 0 -0.5\n";
  std::ofstream(ele) << "3 4 0\n0 " << first << "\n1 0 2 3 4\n2 2 1 3 4\n";
}

/// The star prism of tests/unit/checker_test.cpp (FlatVertexWhoseFacesTurnTwiceIsNotConvex) as a
/// point file and a canonical .tets, renumbered so that the first line is a tetrahedron in the long
/// spike, where the winding sample then lies: the faces at the flat centres 4 (top) and 1 (bottom)
/// turn twice around them, which only the checker's in-plane turning count sees.
const std::string star_xyz =
    "-1176 -1618 0\n0 0 -1\n0 1000 -1\n-1176 -1618 -1\n0 0 0\n0 1000 0\n951 309 0\n-951 309 0\n588 -809 "
    "0\n951 309 -1\n-951 309 -1\n588 -809 -1\n";
const std::string star_tets =
    "0 1 2 3\n0 1 2 5\n0 1 3 6\n0 1 4 5\n0 1 4 6\n1 2 5 11\n1 3 6 9\n1 4 5 8\n1 4 6 7\n1 4 7 8\n1 5 8 11\n1 "
    "6 "
    "7 9\n1 7 8 10\n1 7 9 10\n1 8 10 11\n";

TEST_F(CheckCliCase, FlatVertexTurningTwiceExitsOneOnEveryThreadCount) {
  const auto pts = write("star.xyz", star_xyz), tets = write("star.tets", star_tets);
  const Expected x{1, "invalid", {{"nonconvex_boundary_vertices", 2}}, 12, 15, 20, 20};
  for (const char* threads : {"1", "2", "3"})
    expect_check(std::string("--threads ") + threads + " " + pts.string() + " " + tets.string(), x);
}

TEST_F(CheckCliCase, PositivelyOrientedTetgenMeshExitsZero) {
  write_tetgen(dir_ / "m.node", dir_ / "m.ele");
  expect_check((dir_ / "m.node").string(), {0, "valid-delaunay", {}, 5, 3, 3, 6});
}

TEST_F(CheckCliCase, InvertedTetrahedronExitsOne) {
  // (a, b, d, e): the first tetrahedron with its first two vertices swapped, orientation −1. The
  // faces and their sides are unchanged, so nothing else is counted.
  write_tetgen(dir_ / "m.node", dir_ / "m.ele", "0 1 3 4");
  expect_check((dir_ / "m.node").string(), {1, "invalid", {{"inverted", 1}}, 5, 3, 3, 6});
  // The same vertex lists as a canonical .tets carry no orientation: each is oriented first.
  const auto pts = write("b.xyz", bipyramid_xyz), tets = write("inv.tets", "0 1 3 4\n0 2 3 4\n2 1 3 4\n");
  expect_check(pts.string() + " " + tets.string(), {0, "valid-delaunay", {}, 5, 3, 3, 6});
}

TEST_F(CheckCliCase, FlatTetrahedronExitsOne) {
  // The Delaunay bipyramid plus a flat tetrahedron (a, b, c, f) with f = (0, 0, 0) in the plane of
  // abc: exit 1, and exactly one flat tetrahedron (what else its faces break is not asserted).
  const auto pts = write("f.xyz", bipyramid_xyz + "0 0 0\n");
  const auto tets = write("f.tets", delaunay_tets + "0 1 2 5\n");
  const fs::path json = dir_ / "f.json";
  const CliRun r = run("check " + pts.string() + " " + tets.string() + " --json " + json.string());
  EXPECT_EQ(r.code, 1) << r.text();
  EXPECT_NE(r.out.find("outcome: invalid\n"), std::string::npos) << r.out;
  EXPECT_EQ(printed_counts(r.out).at("flat"), 1) << r.out;
  const auto j = nlohmann::json::parse(std::ifstream(json));
  EXPECT_EQ(j.at("flat").get<long>(), 1);
  EXPECT_EQ(j.at("inverted").get<long>(), 0);
}

TEST_F(CheckCliCase, QuietPrintsNothingButKeepsTheExitCode) {
  const auto pts = write("six.xyz", bipyramid_xyz + "0.1 0.05 0.1\n"), tets = write("d.tets", delaunay_tets);
  CliRun r = run("check --quiet " + pts.string() + " " + tets.string());
  EXPECT_EQ(r.code, 1) << r.text();
  EXPECT_EQ(r.out, "");
  const auto good = write("b.xyz", bipyramid_xyz);
  r = run("check -q " + good.string() + " " + tets.string());
  EXPECT_EQ(r.code, 0) << r.text();
  EXPECT_EQ(r.out, "");
}

TEST_F(CheckCliCase, BadInputExitsTwoNamingFileAndLine) {
  const auto pts = write("b.xyz", bipyramid_xyz);
  // Index 5 on line 2 of a mesh over 5 points.
  const auto tets = write("bad.tets", "0 1 3 4\n0 2 3 5\n");
  const fs::path json = dir_ / "never.json";
  CliRun r = run("check " + pts.string() + " " + tets.string() + " --json " + json.string());
  EXPECT_EQ(r.code, 2) << r.text();
  EXPECT_NE(r.err.find("bad.tets:2: vertex index 5 out of range (5 points)"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(json));
  // A .tets alone holds no points: a usage error.
  r = run("check " + tets.string());
  EXPECT_EQ(r.code, 2) << r.text();
  EXPECT_NE(r.err.find("bad.tets"), std::string::npos) << r.err;
  EXPECT_EQ(run("check").code, 2);
  EXPECT_EQ(run("check " + pts.string() + " /nonexistent/m.tets").code, 2);
}

}  // namespace
