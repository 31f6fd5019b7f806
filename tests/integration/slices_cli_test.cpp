// `molar slices` end to end: runs the real executable (MOLAR_BINARY) and checks exit codes (0 ok,
// 2 bad input or usage), messages and the files written.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cli.hpp"
#include "molar/io/io.hpp"
#include "molar/tooth/points.hpp"
#include "molar/tooth/slices.hpp"

namespace {

namespace fs = std::filesystem;
using namespace molar::tooth;

using molar::test_support::CliRun;
using molar::test_support::slurp;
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

/// A closed UV sphere as OFF text (radius r, centre (0, 0, cz)), for inputs made in the test.
std::string sphere_off(double r, double cz = 0.0, std::size_t nu = 16, std::size_t nv = 8) {
  std::vector<std::array<double, 3>> p;
  std::vector<std::array<std::size_t, 3>> t;
  p.push_back({0, 0, cz - r});
  for (std::size_t j = 1; j < nv; ++j) {
    const double phi = M_PI * (static_cast<double>(j) / static_cast<double>(nv) - 0.5);
    for (std::size_t i = 0; i < nu; ++i) {
      const double th = 2 * M_PI * static_cast<double>(i) / static_cast<double>(nu);
      p.push_back(
          {r * std::cos(phi) * std::cos(th), r * std::cos(phi) * std::sin(th), cz + r * std::sin(phi)});
    }
  }
  p.push_back({0, 0, cz + r});
  auto id = [&](std::size_t j, std::size_t i) { return 1 + (j - 1) * nu + (i % nu); };
  for (std::size_t i = 0; i < nu; ++i) t.push_back({0, id(1, i + 1), id(1, i)});
  for (std::size_t j = 1; j + 1 < nv; ++j)
    for (std::size_t i = 0; i < nu; ++i) {
      t.push_back({id(j, i), id(j, i + 1), id(j + 1, i + 1)});
      t.push_back({id(j, i), id(j + 1, i + 1), id(j + 1, i)});
    }
  for (std::size_t i = 0; i < nu; ++i) t.push_back({p.size() - 1, id(nv - 1, i), id(nv - 1, i + 1)});
  std::ostringstream os;
  os.precision(17);
  os << "OFF\n" << p.size() << ' ' << t.size() << " 0\n";
  for (const auto& v : p) os << v[0] << ' ' << v[1] << ' ' << v[2] << '\n';
  for (const auto& f : t) os << "3 " << f[0] << ' ' << f[1] << ' ' << f[2] << '\n';
  return os.str();
}

/// Two OFF bodies in one file (vertex indices of the second shifted).
std::string two_bodies_off(const std::string& a, const std::string& b) {
  auto parse = [](const std::string& text, std::vector<std::string>& verts, std::vector<std::string>& faces) {
    std::istringstream is(text);
    std::string line;
    std::getline(is, line);  // OFF
    std::size_t nv = 0, nf = 0, ne = 0;
    is >> nv >> nf >> ne;
    std::getline(is, line);
    for (std::size_t i = 0; i < nv; ++i) {
      std::getline(is, line);
      verts.push_back(line);
    }
    for (std::size_t i = 0; i < nf; ++i) {
      std::getline(is, line);
      faces.push_back(line);
    }
  };
  std::vector<std::string> va, fa, vb, fb;
  parse(a, va, fa);
  parse(b, vb, fb);
  std::ostringstream os;
  os << "OFF\n" << va.size() + vb.size() << ' ' << fa.size() + fb.size() << " 0\n";
  for (const auto& v : va) os << v << '\n';
  for (const auto& v : vb) os << v << '\n';
  for (const auto& f : fa) os << f << '\n';
  for (const auto& f : fb) {
    std::istringstream is(f);
    std::size_t k = 0, i0 = 0, i1 = 0, i2 = 0;
    is >> k >> i0 >> i1 >> i2;
    os << "3 " << i0 + va.size() << ' ' << i1 + va.size() << ' ' << i2 + va.size() << '\n';
  }
  return os.str();
}

#if defined(__SANITIZE_ADDRESS__)
// AddressSanitizer reserves far more address space than any RLIMIT_AS a test would set (the binary
// under test is built with the same flags as this test): only the time limit applies there.
constexpr const char* memory_limit = "";
#else
constexpr const char* memory_limit = "ulimit -v 4000000; ";
#endif

/// `molar <args>` under a 60 s time limit and a 4 GB address-space limit, so that a command that
/// loops or explodes fails the test (exit 124 or a bad_alloc) instead of hanging the suite.
CliRun run_bounded(const std::string& args, const fs::path& scratch) {
  const auto out = scratch / ".bounded_stdout", err = scratch / ".bounded_stderr";
  const std::string cmd = std::string(memory_limit) + "timeout 60 '" + MOLAR_BINARY + "' " + args + " >'" +
                          out.string() + "' 2>'" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  CliRun r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
  fs::remove(out);
  fs::remove(err);
  return r;
}

// `slices from-stl` used to spin for ever on a sphere of radius 5e300 (first + spacing·i stopped
// changing), end in a bad_alloc naming no file at --spacing 1e-20, ask for 10^8 cuts at 1e-7, and
// write 1 000 006 slices (42 MB, exit 0) for a stray shell 10^6 mm away. Each is now exit 2 before
// any cut, naming the file and the numbers; --max-slices raises the limit.
TEST_F(SlicesCli, FromStlRefusesTooManyCutsNamingFileAndNumbers) {
  write("huge.off", sphere_off(5e300));
  write("ball.off", sphere_off(1.0));
  write("stray.off", two_bodies_off(sphere_off(1.0), sphere_off(1.0, 1e6)));
  struct Case {
    std::string args;
    std::string message;
  } cases[] = {
      {path("huge.off"),
       "molar: " + path("huge.off") +
           ": extent -5e+300 to 5e+300 mm along the axis at spacing 1 mm needs 1e+301 cuts, more than the "
           "limit of 10000 (--max-slices raises it; a stray part far from the tooth also stretches the "
           "extent)\n"},
      {path("ball.off") + " --spacing 1e-20",
       "molar: " + path("ball.off") +
           ": extent -1 to 1 mm along the axis at spacing 1e-20 mm needs 2e+20 cuts, more than the limit "
           "of 10000 (--max-slices raises it; a stray part far from the tooth also stretches the extent)\n"},
      {path("ball.off") + " --spacing 1e-7",
       "molar: " + path("ball.off") +
           ": extent -1 to 1 mm along the axis at spacing 1e-07 mm needs 2e+07 cuts, more than the limit "
           "of 10000 (--max-slices raises it; a stray part far from the tooth also stretches the extent)\n"},
      {path("stray.off") + " --axis 0,0,1",
       "molar: " + path("stray.off") +
           ": extent -500001 to 500001 mm along the axis at spacing 1 mm needs 1e+06 cuts, more than the "
           "limit of "
           "10000 (--max-slices raises it; a stray part far from the tooth also stretches the extent)\n"},
  };
  for (const auto& c : cases) {
    const CliRun r = run_bounded("slices from-stl " + c.args + " -o " + path("out.json"), dir_);
    EXPECT_EQ(r.code, 2) << c.args << ": " << r.err;
    EXPECT_EQ(r.err, c.message) << c.args;
    EXPECT_FALSE(fs::exists(path("out.json"))) << c.args;
  }
  // Within the limit, a sphere of radius 5e300 cut every 1e300 mm: its contours' areas overflow,
  // which is said (they were dropped as if smaller than --min-area, then "no contour" was reported).
  const CliRun big =
      run_bounded("slices from-stl " + path("huge.off") + " --spacing 1e300 -o " + path("out.json"), dir_);
  EXPECT_EQ(big.code, 2);
  EXPECT_EQ(big.err,
            "molar: " + path("huge.off") +
                ": the cut at height -4.5e+300 has a contour whose area is not finite (coordinates too "
                "large for double arithmetic)\n");
  // The limit is an option: 400 cuts of the unit ball pass at --max-slices 400, not at 399.
  const std::string fine =
      "slices from-stl " + path("ball.off") + " --spacing 0.005 --min-area 0 -o " + path("fine.json");
  EXPECT_EQ(run_bounded(fine + " --max-slices 399", dir_).code, 2);
  const CliRun ok = run_bounded(fine + " --max-slices 400", dir_);
  ASSERT_EQ(ok.code, 0) << ok.err;
  EXPECT_EQ(read_slices(path("fine.json")).slices.size(), 400u);
}

// A cut that finds no contour above --min-area wrote an empty slice file with exit 0.
TEST_F(SlicesCli, FromStlWithNoContourExitsTwoUnlessAllowed) {
  write("ball.off", sphere_off(1.0));
  const std::string args = "slices from-stl " + path("ball.off") + " --spacing 0.5 --min-area 10 -o ";
  const CliRun r = run(args + path("empty.json"));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err,
            "molar: " + path("ball.off") +
                ": no contour of area at least 10 mm² in any of the 4 cuts (heights -0.75 to 0.75 mm); "
                "an empty slice file is written only when asked for (--allow-empty)\n");
  EXPECT_FALSE(fs::exists(path("empty.json")));
  const CliRun ok = run(args + path("empty.json") + " --allow-empty");
  ASSERT_EQ(ok.code, 0) << ok.err;
  EXPECT_EQ(read_slices(path("empty.json")).contour_count(), 0u);
}

// Quad-faced closed surfaces were refused ("not a triangle surface"): they are split and cut.
TEST_F(SlicesCli, FromStlSplitsQuadFaces) {
  write("cube.off",
        "OFF\n8 6 0\n0 0 0\n2 0 0\n2 2 0\n0 2 0\n0 0 2\n2 0 2\n2 2 2\n0 2 2\n"
        "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 1 2 6 5\n4 2 3 7 6\n4 3 0 4 7\n");
  const CliRun r = run("slices from-stl " + path("cube.off") + " --spacing 0.5 -o " + path("cube.json"));
  ASSERT_EQ(r.code, 0) << r.err;
  const SliceSet set = read_slices(path("cube.json"));
  ASSERT_EQ(set.slices.size(), 4u);
  for (const auto& s : set.slices) {
    ASSERT_EQ(s.contours.size(), 1u);
    EXPECT_NEAR(signed_area(s.contours[0].points), 4.0, 1e-12);
  }
}

// Outputs silently overwrote inputs: `slices points g.json -o g.json` replaced the slice file by
// points, `slices from-stl s.stl -o s.stl` destroyed the STL; both exited 0. Now exit 2 before any
// work, by file identity (another spelling or a hard link is the same file), and a missing output
// directory is refused before the work too.
TEST_F(SlicesCli, OutputsNeverOverwriteInputs) {
  write("ball.off", sphere_off(1.0));
  const std::string ball = slurp(path("ball.off"));
  ASSERT_EQ(run("slices from-stl " + path("ball.off") + " --spacing 0.5 -o " + path("g.json")).code, 0);
  const std::string slices = slurp(path("g.json"));
  fs::create_hard_link(path("g.json"), path("link.json"));
  const std::string spelled = (dir_ / "." / "g.json").string();
  struct Case {
    std::string args;
    std::string message;
  } cases[] = {
      // The shared check of io/paths.hpp (every command words it the same way).
      {"slices from-stl " + path("ball.off") + " -o " + path("ball.off"),
       "molar: " + path("ball.off") + ": output '" + path("ball.off") + "' would overwrite input '" +
           path("ball.off") + "'\n"},
      {"slices points " + path("g.json") + " -o " + path("g.json"),
       "molar: " + path("g.json") + ": output '" + path("g.json") + "' would overwrite input '" +
           path("g.json") + "'\n"},
      {"slices points " + path("g.json") + " -o " + spelled,
       "molar: " + spelled + ": output '" + spelled + "' would overwrite input '" + path("g.json") + "'\n"},
      {"slices points " + path("g.json") + " -o " + path("link.json"),
       "molar: " + path("link.json") + ": output '" + path("link.json") + "' would overwrite input '" +
           path("g.json") + "'\n"},
      {"slices points " + path("g.json") + " -o " + path("nodir/g.xyz"),
       "molar: " + path("nodir/g.xyz") + ": output directory '" + path("nodir") + "' does not exist\n"},
      {"slices phantom -o " + path("nodir/p.json"),
       "molar: " + path("nodir/p.json") + ": output directory '" + path("nodir") + "' does not exist\n"},
  };
  for (const auto& c : cases) {
    const CliRun r = run(c.args);
    EXPECT_EQ(r.code, 2) << c.args;
    EXPECT_EQ(r.err, c.message) << c.args;
  }
  EXPECT_EQ(slurp(path("ball.off")), ball) << "the surface was overwritten";
  EXPECT_EQ(slurp(path("g.json")), slices) << "the slice file was overwritten";
  EXPECT_FALSE(fs::exists(path("nodir")));
}

// NaN passed CLI11's range checks (every comparison with NaN is false) and was blamed on the input.
TEST_F(SlicesCli, NonFiniteOptionsAreUsageErrors) {
  write("ball.off", sphere_off(1.0));
  for (const std::string opt :
       {"--spacing nan", "--spacing inf", "--start nan", "--min-area nan", "--cej nan", "--axis 0,nan,1"}) {
    const CliRun r = run("slices from-stl " + path("ball.off") + " " + opt + " -o " + path("x.json"));
    EXPECT_EQ(r.code, 2) << opt;
    EXPECT_NE(r.err.find("is not a finite number"), std::string::npos) << opt << ": " << r.err;
  }
  for (const std::string opt : {"--spacing nan", "--grid nan", "--start inf"}) {
    const CliRun r = run("slices phantom " + opt + " -o " + path("x.json"));
    EXPECT_EQ(r.code, 2) << opt;
    EXPECT_NE(r.err.find("is not a finite number"), std::string::npos) << opt << ": " << r.err;
  }
  EXPECT_FALSE(fs::exists(path("x.json")));
}

const std::string slice_head = R"({"format": "molar-slices", "version": 1, )";

// `slices points --raw --world` wrote inf coordinates with exit 0 (a frame origin near the largest
// double plus a height); a slice file without contours gave 0 points with exit 0; a contour at
// 1e308 ended in "fit_closed_bspline: singular fit" naming nothing; `"format": 7` gave a raw json
// type_error. All exit 2 now, naming the file (and slice and contour).
TEST_F(SlicesCli, PointsRefusesOverflowEmptyAndHugeContours) {
  const std::string square = R"([[0,0],[1,0],[1,1],[0,1],[0,0]])";
  write("far.json",
        slice_head +
            R"("frame": {"origin": [1.7976931348623157e308, 0, 0], "u": [0, 1, 0], "v": [0, 0, 1], )"
            R"("axis": [1, 0, 0]}, "slices": [{"height": 1e300, "contours": [{"boundary": "enamel", )"
            R"("points": )" +
            square + "}]}]}");
  for (const char* raw : {"--raw ", ""}) {
    const CliRun r =
        run("slices points " + std::string(raw) + "--world " + path("far.json") + " -o " + path("far.xyz"));
    EXPECT_EQ(r.code, 2) << raw;
    EXPECT_EQ(r.err,
              "molar: " + path("far.json") +
                  ": slice 0 (height 1e+300), contour 0 (enamel): a point overflows in world coordinates "
                  "(frame origin + x·u + y·v + height·axis is not finite)\n")
        << raw;
    EXPECT_FALSE(fs::exists(path("far.xyz")));
  }
  EXPECT_EQ(run("slices points --raw " + path("far.json") + " -o " + path("far.xyz")).code, 0)
      << "the slice frame itself is finite";

  write("empty.json", slice_head + R"("slices": [{"height": 0, "contours": []}]})");
  const CliRun e = run("slices points " + path("empty.json") + " -o " + path("e.xyz"));
  EXPECT_EQ(e.code, 2);
  EXPECT_EQ(e.err,
            "molar: " + path("empty.json") +
                ": no points: the slice file holds no contour (an empty cloud is written only when asked "
                "for, --allow-empty)\n");
  EXPECT_FALSE(fs::exists(path("e.xyz")));
  EXPECT_EQ(run("slices points --allow-empty " + path("empty.json") + " -o " + path("e.xyz")).code, 0);
  EXPECT_EQ(read_labelled_xyz(path("e.xyz")).points.size(), 0u);

  write("huge.json", slice_head +
                         R"("slices": [{"height": 0, "contours": [{"boundary": "enamel", "points": )"
                         R"([[1e308,1e308],[1.0000001e308,1e308],[1e308,1.0000001e308],[1e308,1e308]]}]}]})");
  for (const char* sub : {"check ", "points "}) {
    const CliRun h =
        run("slices " + std::string(sub) + path("huge.json") + (sub[0] == 'p' ? " -o " + path("h.xyz") : ""));
    EXPECT_EQ(h.code, 2) << sub;
    EXPECT_EQ(
        h.err,
        "molar: " + path("huge.json") +
            ": slice 0 (height 0), contour 0 (enamel): area or perimeter is not finite (coordinates too "
            "large for double arithmetic)\n")
        << sub;
  }

  write("format.json", R"({"format": 7, "version": 1, "slices": []})");
  const CliRun f = run("slices check " + path("format.json"));
  EXPECT_EQ(f.code, 2);
  EXPECT_EQ(f.err, "molar: " + path("format.json") +
                       ": field \"format\" must be the string \"molar-slices\", not 7\n");
  write("version.json", R"({"format": "molar-slices", "version": 4294967297, "slices": []})");
  const CliRun v = run("slices check " + path("version.json"));
  EXPECT_EQ(v.code, 2);
  EXPECT_EQ(v.err, "molar: " + path("version.json") +
                       ": unsupported version 4294967297 (this molar reads version 1)\n");
}

// The sparse 10 × 2 rectangle (6 vertices) came back with area 69.6 and the command printed a
// deviation of 0.003 mm measured at the vertices only; sparse pulp inside sparse dentine came out
// crossing it. Now the area stays within the tolerance's bound, the deviation printed is measured
// along the whole curve, and a fit allowed to stray is refused naming slice and contour.
TEST_F(SlicesCli, PointsKeepSparseContoursAndValidateTheFit) {
  write(
      "sparse.json",
      slice_head +
          R"("slices": [{"height": 0, "contours": [)"
          R"({"boundary": "dentine", "points": [[0,0],[5,0],[10,0],[10,2],[5,2],[0,2],[0,0]]},)"
          R"({"boundary": "pulp", "points": [[1,0.5],[5,0.5],[9,0.5],[9,1.5],[5,1.5],[1,1.5],[1,0.5]]}]}]})");
  const CliRun r = run("slices points " + path("sparse.json") + " -o " + path("s.xyz"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("max deviation 0 mm along the whole curve"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("max area change 0 %"), std::string::npos) << r.out;
  const PointCloud cloud = read_labelled_xyz(path("s.xyz"));
  for (const auto& p : cloud.points)
    if (p.boundary == Boundary::pulp) {
      EXPECT_TRUE(p.xyz[0] > 0 && p.xyz[0] < 10 && p.xyz[1] > 0 && p.xyz[1] < 2);
    }
  const CliRun loose =
      run("slices points --tolerance 10 --corner-angle 180 " + path("sparse.json") + " -o " + path("l.xyz"));
  EXPECT_EQ(loose.code, 2);
  EXPECT_EQ(loose.err,
            "molar: " + path("sparse.json") +
                ": after B-spline resampling, slice 0 (height 0), contour 1 (pulp): crosses or touches "
                "contour 0 (dentine) (a smaller --tolerance or --knot-spacing follows the digitised "
                "contours closer; --no-validate-fit writes the cloud anyway)\n");
  EXPECT_FALSE(fs::exists(path("l.xyz")));
  EXPECT_EQ(run("slices points --tolerance 10 --corner-angle 180 --no-validate-fit " + path("sparse.json") +
                " -o " + path("l.xyz"))
                .code,
            0);
  EXPECT_EQ(run("slices points --tolerance nan " + path("sparse.json") + " -o " + path("n.xyz")).code, 2);
}

TEST_F(SlicesCli, Tooth19SlicesAtOneAndHalfMillimetre) {
  if (!fs::exists(shared / "tooth_19.stl")) {
    // Under CI (CI=true) the shared data is part of the checkout: missing is a failure, not a skip.
    if (std::getenv("CI") != nullptr) FAIL() << "CI is set but tooth_19.stl is not in " << shared;
    GTEST_SKIP() << "tooth_19.stl not in " << shared;
  }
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
