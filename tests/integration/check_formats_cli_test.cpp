/// `molar check` end to end: it refuses to overwrite what it reads, and its exit code and JSON
/// counts follow the mesh (a constant exit code passed the suite before these tests).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "molar/io/io.hpp"

namespace fs = std::filesystem;
using molar::test_support::CliTest;

namespace {

/// The unit cube in 5 positively oriented tetrahedra (corner i = (i&1, i>>1&1, i>>2&1)).
molar::io::MeshData cube() {
  molar::io::MeshData m;
  for (int i = 0; i < 8; ++i) m.points.push_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  m.tets = {{1, 2, 4, 7}, {0, 1, 2, 4}, {3, 2, 1, 7}, {5, 1, 4, 7}, {6, 4, 2, 7}};
  return m;
}

class CheckCli : public CliTest {};

TEST_F(CheckCli, ReportMustNotReplaceTheMesh) {
  // `check c.vtu --json c.vtu` exited 0 and replaced the mesh by its JSON report.
  molar::io::write_mesh(dir_ / "c.vtu", cube());
  const std::string before = molar::test_support::slurp(dir_ / "c.vtu");
  const auto r = run("check " + path("c.vtu") + " --json " + path("c.vtu"));
  EXPECT_EQ(r.code, 2) << r.text();
  EXPECT_NE(r.err.find("would overwrite input"), std::string::npos) << r.err;
  EXPECT_EQ(molar::test_support::slurp(dir_ / "c.vtu"), before);
  // Same through ./ and through the TetGen companion.
  molar::io::write_mesh(dir_ / "c.node", cube());
  EXPECT_EQ(run("check " + path("c.node") + " --json " + (dir_ / "." / "c.ele").string()).code, 2);
  EXPECT_EQ(run("check " + path("c.vtu") + " --json " + path("missing/r.json")).code, 2);
  // A distinct report file is fine.
  EXPECT_EQ(run("check " + path("c.vtu") + " --json " + path("r.json")).code, 0);
}

/// MSH 2.2 text of a mesh (molar writes 4.1 only; 2.2 is read for files other tools write).
std::string msh22(const molar::io::MeshData& m) {
  std::ostringstream t;  // a stream, not a `+` chain: GCC 12 reports a false -Wrestrict there (bug 105329)
  t << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n" << m.points.size() << "\n";
  for (std::size_t i = 0; i < m.points.size(); ++i)
    t << i + 1 << " " << std::to_string(m.points[i][0]) << " " << std::to_string(m.points[i][1]) << " "
      << std::to_string(m.points[i][2]) << "\n";
  t << "$EndNodes\n$Elements\n" << m.tets.size() << "\n";
  for (std::size_t c = 0; c < m.tets.size(); ++c) {
    t << c + 1 << " 4 2 0 1";
    for (auto v : m.tets[c]) t << " " << v + 1;
    t << "\n";
  }
  t << "$EndElements\n";
  return t.str();
}

/// The broken cubes, each with the counts molar check must report, derived by hand:
/// - inverted: the central tetrahedron's first two vertices swapped. Only its orientation changes
///   (the checker judges overlap by where the apexes lie, which is unchanged): inverted 1.
/// - missing: a 9th point (the cube's centre) that no tetrahedron uses: missing_points 1.
/// - overlapping: a 6th tetrahedron (0,1,2,7) over the cube's bottom face. It shares face 012 with
///   (0,1,2,4), both apexes above z = 0: overlapping 1; face 127 is then in three tetrahedra:
///   overshared_faces 1; boundary faces 12 - 1 (012 is now shared) + 2 (017, 027) = 13; interior
///   faces (exactly two tetrahedra) 4 - 1 (127) + 1 (012) = 4; boundary edges 12 (only face 123
///   left), 17 and 27 (three boundary faces each) are open: open_boundary_edges 3.
struct Broken {
  std::string name;
  molar::io::MeshData mesh;
  std::map<std::string, std::size_t> counts;  ///< every count not listed must be 0
};

std::vector<Broken> broken_cubes() {
  std::vector<Broken> out;
  const std::map<std::string, std::size_t> sizes{
      {"vertices", 8}, {"tetrahedra", 5}, {"boundary_faces", 12}, {"interior_faces", 4}};
  {
    Broken b{"inverted", cube(), sizes};
    std::swap(b.mesh.tets[0][0], b.mesh.tets[0][1]);
    b.counts["inverted"] = 1;
    out.push_back(b);
  }
  {
    Broken b{"missing", cube(), sizes};
    b.mesh.points.push_back(0.5, 0.5, 0.5);
    b.counts["missing_points"] = 1;
    out.push_back(b);
  }
  {
    Broken b{"overlapping", cube(), sizes};
    b.mesh.tets.push_back({0, 1, 2, 7});
    b.counts["tetrahedra"] = 6;
    b.counts["overlapping"] = 1;
    b.counts["overshared_faces"] = 1;
    b.counts["boundary_faces"] = 13;
    b.counts["open_boundary_edges"] = 3;
    out.push_back(b);
  }
  return out;
}

/// Counts that follow from the boundary's shape, not asserted for the overlapping cube.
bool shape_consequence(const std::string& key) {
  return key == "nonconvex_boundary_edges" || key == "nonconvex_boundary_vertices" ||
         key == "winding_errors" || key == "extra_boundary_components";
}

class CheckBroken : public CliTest, public ::testing::WithParamInterface<std::string> {};

TEST_P(CheckBroken, ExitOneWithTheExactCounts) {
  // molar check's exit code could be constant without any test noticing: it was run once, on a
  // valid mesh. Every readable format, a valid mesh (exit 0) and three broken ones (exit 1).
  const std::string fmt = GetParam();
  auto write = [&](const std::string& stem, const molar::io::MeshData& m) {
    if (fmt == ".msh22") {
      std::ofstream(dir_ / (stem + ".msh")) << msh22(m);
      return "check " + path(stem + ".msh");
    }
    if (fmt == ".tets") {
      molar::io::write_points(dir_ / (stem + ".xyz"), m.points);
      molar::io::write_mesh(dir_ / (stem + ".tets"), m);
      return "check " + path(stem + ".xyz") + " " + path(stem + ".tets");
    }
    molar::io::write_mesh(dir_ / (stem + fmt), m);
    return "check " + path(stem + fmt);
  };
  const auto good = run(write("good", cube()) + " --json " + path("good.json"));
  EXPECT_EQ(good.code, 0) << good.text();
  EXPECT_EQ(nlohmann::json::parse(molar::test_support::slurp(dir_ / "good.json"))["outcome"],
            "valid-delaunay");
  for (const Broken& b : broken_cubes()) {
    // Canonical .tets carries no orientation (check orients each tetrahedron first).
    if (fmt == ".tets" && b.name == "inverted") continue;
    SCOPED_TRACE(b.name);
    const auto r = run(write(b.name, b.mesh) + " --json " + path(b.name + ".json"));
    EXPECT_EQ(r.code, 1) << r.text();
    const auto j = nlohmann::json::parse(molar::test_support::slurp(dir_ / (b.name + ".json")));
    EXPECT_EQ(j["outcome"], "invalid");
    for (const auto& [key, value] : j.items()) {
      if (!value.is_number_unsigned() || key == "points") continue;
      if (b.name == "overlapping" && shape_consequence(key)) continue;
      const auto it = b.counts.find(key);
      EXPECT_EQ(value.get<std::size_t>(), it == b.counts.end() ? 0 : it->second) << key;
    }
    EXPECT_EQ(j["points"], b.mesh.points.size());
  }
}

INSTANTIATE_TEST_SUITE_P(Formats, CheckBroken,
                         ::testing::Values(".vtu", ".node", ".msh", ".msh22", ".mesh", ".tets"),
                         [](const auto& info) { return info.param.substr(1); });

TEST_F(CheckCli, SteinerFlagsExcuseUnusedSteinerPoints) {
  // Steiner points flagged in the file need not be vertices: an unused flagged point is not
  // missing, an unused unflagged one is.
  molar::io::MeshData m = cube();
  m.points.push_back(0.5, 0.5, 0.5);
  m.points.steiner.assign(9, 0);
  m.points.steiner[8] = 1;
  for (const char* ext : {".vtu", ".node", ".msh"}) {
    SCOPED_TRACE(ext);
    molar::io::write_mesh(dir_ / (std::string("s") + ext), m);
    EXPECT_EQ(run("check -q " + path(std::string("s") + ext)).code, 0);
  }
  m.points.steiner[8] = 0;
  molar::io::write_mesh(dir_ / "u.vtu", m);
  EXPECT_EQ(run("check -q " + path("u.vtu")).code, 1);
  // Flags that do not mark the last points would excuse input points: refused.
  m.points.steiner.assign(9, 0);
  m.points.steiner[3] = 1;
  molar::io::write_mesh(dir_ / "mid.vtu", m);
  const auto mid = run("check -q " + path("mid.vtu"));
  EXPECT_EQ(mid.code, 2);
  EXPECT_NE(mid.err.find("point 3 is flagged Steiner but point 4 after it is not"), std::string::npos)
      << mid.err;
}

TEST_F(CheckCli, PrintsUnderflowWarnings) {
  // Decimals below the smallest subnormal are read as 0; the user hears how many.
  write("p.xyz", "0 0 0\n1 0 0\n0 1 0\n0 0 1\n1e-330 0 0\n");
  write("p.tets", "0 1 2 3\n");
  const auto r = run("check " + path("p.xyz") + " " + path("p.tets"));
  EXPECT_NE(r.err.find("warning: 1 number below the smallest subnormal double read as 0 (first: "),
            std::string::npos)
      << r.text();
}

}  // namespace
