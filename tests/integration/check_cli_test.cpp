/// `molar check` end to end: it refuses to overwrite what it reads, and its exit code and JSON
/// counts follow the mesh (a constant exit code passed the suite before these tests).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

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

}  // namespace
