// `molar slices` end to end: runs the real executable (MOLAR_BINARY) and checks exit codes (0 ok,
// 2 bad input or usage), messages and the files written.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cli.hpp"
#include "molar/tooth/points.hpp"
#include "molar/tooth/slices.hpp"
#include "molar/io/io.hpp"

namespace {

namespace fs = std::filesystem;
using namespace molar::tooth;

using molar::test_support::CliRun;
using SlicesCli = molar::test_support::CliTest;

const fs::path shared = fs::path(MOLAR_SHARED_DATA_DIR) / "open-full-jaw";

TEST_F(SlicesCli, EveryCommandHasHelp) {
  for (const char* sub : {"slices", "slices phantom", "slices from-stl", "slices points", "slices check"}) {
    const CliRun r = run(std::string(sub) + " --help");
    EXPECT_EQ(r.code, 0) << sub;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << sub;
  }
}

TEST_F(SlicesCli, PhantomDefaultIsTwelveCutsOfOneMillimetre) {
  const CliRun r = run("slices phantom -o " + path("ph.json"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << "no progress on stderr when it is not a terminal: " << r.err;
  const SliceSet set = read_slices(path("ph.json"));
  ASSERT_EQ(set.slices.size(), 12u);
  EXPECT_DOUBLE_EQ(set.slices.front().height, -4.5);
  EXPECT_DOUBLE_EQ(set.slices.back().height, 6.5);
  EXPECT_EQ(run("slices check " + path("ph.json")).code, 0);

  const CliRun small = run("slices phantom --slices 3 --spacing 0.5 --start 1 -o " + path("p3.json"));
  ASSERT_EQ(small.code, 0) << small.err;
  const SliceSet three = read_slices(path("p3.json"));
  ASSERT_EQ(three.slices.size(), 3u);
  EXPECT_DOUBLE_EQ(three.slices[2].height, 2.0);
}

TEST_F(SlicesCli, PointsFromThePhantomAreAFewThousand) {
  ASSERT_EQ(run("slices phantom -o " + path("ph.json")).code, 0);
  const CliRun r = run("slices points " + path("ph.json") + " -o " + path("ph.xyz"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("max deviation"), std::string::npos) << r.out;
  const PointCloud cloud = read_labelled_xyz(path("ph.xyz"));
  EXPECT_GE(cloud.points.size(), 2000u);
  EXPECT_LE(cloud.points.size(), 6000u);
  const auto n = cloud.counts();
  EXPECT_GT(n[1] * n[2] * n[3], 0u) << "all three boundaries present";
  // The Delaunay stage's reader takes the first three columns.
  EXPECT_EQ(molar::io::read_points(path("ph.xyz")).size(), cloud.points.size());
  // --raw keeps the digitised vertices; a finer --point-spacing gives more points.
  ASSERT_EQ(run("slices points --raw " + path("ph.json") + " -o " + path("raw.xyz")).code, 0);
  EXPECT_EQ(read_labelled_xyz(path("raw.xyz")).points.size(), read_slices(path("ph.json")).point_count());
  ASSERT_EQ(run("slices points --point-spacing 0.1 " + path("ph.json") + " -o " + path("fine.xyz")).code, 0);
  EXPECT_GT(read_labelled_xyz(path("fine.xyz")).points.size(), 2 * cloud.points.size());
}

TEST_F(SlicesCli, BadSliceFilesExitTwoNamingSliceAndContour) {
  const std::string head = R"({"format": "molar-slices", "version": 1, "slices": [)";
  const std::string square = R"([[0,0],[4,0],[4,4],[0,4],[0,0]])";
  struct Case {
    const char* name;
    std::string body;
    const char* needle;
  } cases[] = {
      {"open", R"({"height": 0, "contours": [{"boundary": "enamel", "points": [[0,0],[4,0],[4,4]]}]})",
       "contour 0 (enamel): not closed"},
      {"bowtie",
       R"({"height": 0, "contours": [{"boundary": "pulp", "points": [[0,0],[1,1],[1,0],[0,1],[0,0]]}]})",
       "contour 0 (pulp): self-intersecting"},
      {"outside",
       R"({"height": 0, "contours": [{"boundary": "dentine", "points": )" + square +
           R"(}, {"boundary": "pulp", "points": [[5,5],[6,5],[6,6],[5,5]]}]})",
       "contour 1 (pulp): pulp contour lies outside the dentine"},
      {"order", R"({"height": 1, "contours": []}, {"height": 0.5, "contours": []})", "slice 1 (height 0.5)"},
  };
  for (const auto& c : cases) {
    write(std::string(c.name) + ".json", head + c.body + "]}");
    const CliRun r = run("slices check " + path(std::string(c.name) + ".json"));
    EXPECT_EQ(r.code, 2) << c.name;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(std::string(c.name) + ".json"), std::string::npos) << "names the file: " << r.err;
    const CliRun p = run("slices points " + path(std::string(c.name) + ".json") + " -o " + path("never.xyz"));
    EXPECT_EQ(p.code, 2) << c.name;
    EXPECT_FALSE(fs::exists(path("never.xyz"))) << "nothing written on bad input";
  }
  write("truncated.json", head + R"({"height": 0, "contours": [)");
  const CliRun t = run("slices check " + path("truncated.json"));
  EXPECT_EQ(t.code, 2);
  EXPECT_NE(t.err.find("truncated.json:1:"), std::string::npos) << t.err;
}

TEST_F(SlicesCli, OpenSurfaceExitsTwoAndWritesNothing) {
  // A tetrahedron with one face missing.
  write("open.off", "OFF\n4 3 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n");
  const CliRun r = run("slices from-stl " + path("open.off") + " -o " + path("out.json"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("not closed"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("out.json")));
  // A closed tetrahedron slices into triangles.
  write("tet.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  const CliRun ok =
      run("slices from-stl " + path("tet.off") + " --spacing 0.25 --min-area 0 -o " + path("tet.json"));
  ASSERT_EQ(ok.code, 0) << ok.err;
  const SliceSet set = read_slices(path("tet.json"));
  EXPECT_EQ(set.slices.size(), 4u);
  for (const auto& s : set.slices) {
    ASSERT_EQ(s.contours.size(), 1u);
    EXPECT_EQ(s.contours[0].points.size(), 3u);
  }
}

TEST_F(SlicesCli, UsageErrorsExitTwo) {
  write("tet.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  EXPECT_EQ(run("slices phantom").code, 2) << "-o is required";
  EXPECT_EQ(run("slices phantom --spacing -1 -o " + path("x.json")).code, 2);
  EXPECT_EQ(
      run("slices from-stl " + path("tet.off") + " --material enamel --material pulp -o " + path("x.json"))
          .code,
      2);
  EXPECT_EQ(run("slices from-stl " + path("tet.off") + " --material bone -o " + path("x.json")).code, 2);
  EXPECT_EQ(run("slices from-stl " + path("tet.off") + " --axis 0,0,0 -o " + path("x.json")).code, 2);
  EXPECT_EQ(
      run("slices from-stl " + path("tet.off") + " --axes " + path("tet.off") + " -o " + path("x.json")).code,
      2)
      << "--axes needs --tooth";
  EXPECT_EQ(run("slices from-stl " + path("missing.stl") + " -o " + path("x.json")).code, 2);
  EXPECT_FALSE(fs::exists(path("x.json")));
}

TEST_F(SlicesCli, Tooth19SlicesAtOneAndHalfMillimetre) {
  if (!fs::exists(shared / "tooth_19.stl")) GTEST_SKIP() << "tooth_19.stl not in " << shared;
  for (const char* spacing : {"1.0", "0.5"}) {
    const std::string out = path(std::string("t19_") + spacing + ".json");
    const CliRun r = run("slices from-stl " + (shared / "tooth_19.stl").string() + " --axes " +
                         (shared / "teeth_axes_mandible.json").string() + " --tooth 19 --spacing " + spacing +
                         " -o " + out);
    ASSERT_EQ(r.code, 0) << r.err;
    const SliceSet set = read_slices(out);  // validates closure, simplicity, nesting
    EXPECT_GE(set.slices.size(), std::string(spacing) == "1.0" ? 18u : 37u);
    for (const auto& s : set.slices) EXPECT_FALSE(s.contours.empty()) << s.height;
    const CliRun p = run("slices points " + out + " -o " + path("t19.xyz"));
    ASSERT_EQ(p.code, 0) << p.err;
    EXPECT_GT(read_labelled_xyz(path("t19.xyz")).points.size(), 1000u);
  }
}

}  // namespace
