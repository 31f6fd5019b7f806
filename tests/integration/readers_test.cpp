/// Every writer's output opened by a real, independent reader: meshio (Debian's python3-meshio) for
/// .vtu, .msh and .mesh, and Debian's TetGen for .node/.ele. Skipped with a message when the tool is
/// missing.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "molar/io/io.hpp"
#include "shell.hpp"
#include "temp_dir.hpp"

namespace mt = molar::io;
namespace fs = std::filesystem;

namespace {

using molar::test_support::CommandResult;
using molar::test_support::quote;
CommandResult run(const std::string& command) { return molar::test_support::run_shell(command); }

/// The Python that has meshio: Debian's /usr/bin/python3 first (a pyenv python3 earlier on PATH
/// does not see Debian's packages), then whatever python3 is on PATH. Empty when neither has it.
std::string python_with_meshio() {
  for (const char* py : {"/usr/bin/python3", "python3"})
    if (run(std::string(py) + " -c 'import meshio'").status == 0) return py;
  return "";
}

using TempDir = molar::test_support::TempDir;

/// The unit cube in 5 tetrahedra (corner i = (i&1, i>>1&1, i>>2&1)), scaled by values that are not
/// short decimals, with labels and Steiner flags.
mt::MeshData cube_mesh() {
  mt::MeshData m;
  for (int i = 0; i < 8; ++i)
    m.points.push_back(0.1 + (i & 1) / 3.0, -0.7 + ((i >> 1) & 1) * 1.1, 1e-3 + ((i >> 2) & 1) * 2.0 / 7.0);
  // Positively oriented (TetGen reports volumes, and would silently flip negative ones).
  m.tets = {{1, 2, 4, 7}, {0, 1, 2, 4}, {1, 3, 2, 7}, {1, 4, 5, 7}, {2, 6, 4, 7}};
  m.labels = {7, 7, 9, 3, 7};
  m.points.steiner = {0, 0, 1, 0, 0, 0, 0, 1};
  return m;
}

std::map<mt::Tet, int> labelled_set(const std::vector<mt::Tet>& tets, const std::vector<int>& labels) {
  std::map<mt::Tet, int> out;
  for (std::size_t c = 0; c < tets.size(); ++c) {
    mt::Tet t = tets[c];
    std::sort(t.begin(), t.end());
    out[t] = labels.empty() ? 0 : labels[c];
  }
  return out;
}

/// What meshio read: counts, three points (repr, exact), tetrahedra, per-tet cell data by key and
/// point data by key.
struct MeshioView {
  std::size_t points = 0, tets = 0;
  std::vector<std::array<double, 3>> sample;  // points 0, 3, 7
  std::vector<mt::Tet> tet_list;
  std::map<std::string, std::vector<int>> cell_data, point_data;
};

const char* meshio_script = R"(import sys, meshio
m = meshio.read(sys.argv[1])
tets = [c for c in m.cells if c.type == 'tetra']
print('N', len(m.points), sum(len(c.data) for c in tets))
for i in (0, 3, 7):
    print('X', *[repr(float(v)) for v in m.points[i]])
for c in tets:
    for t in c.data:
        print('T', *[int(v) for v in t])
for key, arrays in m.cell_data.items():
    for c, a in zip(m.cells, arrays):
        if c.type == 'tetra':
            print('L', key, *[int(v) for v in a])
for key, a in m.point_data.items():
    if a.ndim != 1:
        continue
    print('P', key, *[int(v) for v in a])
)";

MeshioView read_with_meshio(const std::string& python, const fs::path& script, const fs::path& file,
                            std::string& log) {
  CommandResult r = run(python + " " + quote(script) + " " + quote(file));
  log = r.out;
  MeshioView v;
  if (r.status != 0) return v;
  std::istringstream in(r.out);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string kind;
    ls >> kind;
    if (kind == "N") {
      ls >> v.points >> v.tets;
    } else if (kind == "X") {
      std::array<double, 3> p{};
      for (double& c : p) {
        std::string t;
        ls >> t;
        c = std::strtod(t.c_str(), nullptr);  // Python's repr is shortest round-trip: exact
      }
      v.sample.push_back(p);
    } else if (kind == "T") {
      mt::Tet t{};
      for (auto& i : t) ls >> i;
      v.tet_list.push_back(t);
    } else if (kind == "L" || kind == "P") {
      std::string key;
      ls >> key;
      auto& target = (kind == "L" ? v.cell_data : v.point_data)[key];
      int x;
      while (ls >> x) target.push_back(x);
    }
  }
  return v;
}

class MeshioReads : public ::testing::TestWithParam<std::string> {};

TEST_P(MeshioReads, CountsCoordinatesTetsLabels) {
  const std::string python = python_with_meshio();
  if (python.empty())
    GTEST_SKIP() << "python3 with meshio not found (Debian: apt-get install python3-meshio)";
  const std::string ext = GetParam();
  TempDir dir;
  fs::path script = dir / "read.py";
  std::ofstream(script) << meshio_script;
  mt::MeshData m = cube_mesh();
  fs::path file = dir / ("cube" + ext);
  mt::write_mesh(file, m);

  std::string log;
  MeshioView v = read_with_meshio(python, script, file, log);
  SCOPED_TRACE("meshio said:\n" + log);
  EXPECT_EQ(v.points, m.points.size());
  EXPECT_EQ(v.tets, m.tets.size());
  ASSERT_EQ(v.sample.size(), 3u);
  const int sample_index[3] = {0, 3, 7};
  for (int k = 0; k < 3; ++k)
    for (int a = 0; a < 3; ++a)
      EXPECT_EQ(v.sample[k][a], m.points[sample_index[k]][a]) << "point " << sample_index[k];
  // meshio's indices are 0-based whatever the file's base.
  EXPECT_EQ(mt::canonical_tets(v.tet_list), mt::canonical_tets(m.tets));

  const std::string label_key = ext == ".vtu" ? "label" : ext == ".msh" ? "gmsh:physical" : "medit:ref";
  ASSERT_TRUE(v.cell_data.count(label_key)) << "no cell data '" << label_key << "'";
  EXPECT_EQ(labelled_set(v.tet_list, v.cell_data[label_key]), labelled_set(m.tets, m.labels));
  if (ext == ".vtu") {
    std::vector<int> steiner(m.points.steiner.begin(), m.points.steiner.end());
    EXPECT_EQ(v.point_data["steiner"], steiner);
  }
}

INSTANTIATE_TEST_SUITE_P(Formats, MeshioReads, ::testing::Values(".vtu", ".msh", ".mesh"),
                         [](const auto& info) { return info.param.substr(1); });

TEST(MeshioReads, UnlabelledMshIsOneEntity) {
  const std::string python = python_with_meshio();
  if (python.empty())
    GTEST_SKIP() << "python3 with meshio not found (Debian: apt-get install python3-meshio)";
  TempDir dir;
  fs::path script = dir / "read.py";
  std::ofstream(script) << meshio_script;
  mt::MeshData m = cube_mesh();
  m.labels.clear();
  m.points.steiner.clear();
  mt::write_mesh(dir / "cube.msh", m);
  std::string log;
  MeshioView v = read_with_meshio(python, script, dir / "cube.msh", log);
  SCOPED_TRACE("meshio said:\n" + log);
  EXPECT_EQ(v.points, 8u);
  EXPECT_EQ(v.tets, 5u);
  EXPECT_EQ(mt::canonical_tets(v.tet_list), mt::canonical_tets(m.tets));
  // One volume entity: every tetrahedron in geometrical entity 1.
  EXPECT_EQ(v.cell_data["gmsh:geometrical"], std::vector<int>(5, 1));
}

TEST(TetgenReads, NodeEle) {
  const fs::path tetgen = "/usr/bin/tetgen";
  if (!fs::exists(tetgen)) GTEST_SKIP() << "tetgen not found (Debian: apt-get install tetgen)";
  TempDir dir;
  mt::MeshData m = cube_mesh();
  mt::write_mesh(dir / "cube.node", m);
  ASSERT_TRUE(fs::exists(dir / "cube.ele"));

  // -r: reconstruct the mesh from an existing .node/.ele; -V: statistics; -NEF: write nothing.
  CommandResult stats = run(tetgen.string() + " -rNEFV " + quote(dir / "cube"));
  SCOPED_TRACE("tetgen said:\n" + stats.out);
  ASSERT_EQ(stats.status, 0);
  EXPECT_NE(stats.out.find("Input points: 8\n"), std::string::npos);
  EXPECT_NE(stats.out.find("Input tetrahedra: 5\n"), std::string::npos);
  EXPECT_NE(stats.out.find("Mesh tetrahedra: 5\n"), std::string::npos);
  // The cube's boundary: 12 triangles, plus 4 interior faces of the central tetrahedron.
  EXPECT_NE(stats.out.find("Mesh faces: 16\n"), std::string::npos);

  // -A keeps region attributes; TetGen writes cube.1.node/.ele, which must carry our labels.
  CommandResult again = run(tetgen.string() + " -rAFQ " + quote(dir / "cube"));
  ASSERT_EQ(again.status, 0) << again.out;
  mt::MeshData back = mt::read_mesh(dir / "cube.1.ele");
  ASSERT_EQ(back.points.size(), m.points.size());
  for (std::size_t i = 0; i < m.points.xyz.size(); ++i)
    EXPECT_NEAR(back.points.xyz[i], m.points.xyz[i], 1e-15) << i;  // TetGen prints 16 digits
  EXPECT_EQ(labelled_set(back.tets, back.labels), labelled_set(m.tets, m.labels));
}

}  // namespace
