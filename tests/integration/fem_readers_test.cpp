/// Every FEM export (tooth/fem_export.hpp) read back by the real readers of its format, which must
/// find the same number of tetrahedra of each material: meshio (Debian's /usr/bin/python3) for all
/// of them, VTK's vtkXMLUnstructuredGridReader for `.vtu`, and `gmsh -check` for `.msh`. A missing
/// tool skips its test with the reason (MOLAR_REQUIRE_TOOLS=1 turns the skip into a failure).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "layered_column.hpp"
#include "molar/tooth/fem_export.hpp"
#include "shell.hpp"
#include "temp_dir.hpp"

namespace tooth = molar::tooth;
namespace ts = molar::test_support;
namespace fs = std::filesystem;
using tooth::Material;

namespace {

bool have_python(const std::string& module) {
  return ts::run_shell("/usr/bin/python3 -c 'import " + module + "'").status == 0;
}

/// Three materials in three layers of different thickness, so that swapped codes show: 2 x 2 cells
/// a layer, 24 tetrahedra per cell layer: dentine 48, enamel 24, pulp 72.
tooth::MaterialMesh three_layers() {
  return ts::layered_column(
             1.0, 1.0, 2, 2,
             {{Material::pulp, 3, 1.5}, {Material::dentine, 2, 1.0}, {Material::enamel, 1, 0.5}})
      .mesh;
}

/// What the reader found: "key value" lines parsed into a map (counts per material or set, the
/// total tetrahedra "cells", the point count "points", the cell type "type").
std::map<std::string, std::string> parse_report(const std::string& out) {
  std::map<std::string, std::string> r;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream w(line);
    std::string k, v;
    if (w >> k >> v && k.rfind("=", 0) == 0) r[k.substr(1)] = v;
  }
  return r;
}

/// meshio's view: argv[2] names the per-cell integer field ("material", "gmsh:physical",
/// "medit:ref", "tetgen:ref") or "sets" for `.inp` cell sets; every line of interest starts "=".
const char* meshio_script = R"(import sys, collections, meshio
m = meshio.read(sys.argv[1])
cells = [b for b in m.cells if b.type.startswith("tetra")]
print("=cells", sum(len(b.data) for b in cells))
print("=type", "+".join(b.type for b in m.cells))
print("=points", len(m.points))
if sys.argv[2] == "sets":
    for name, blocks in m.cell_sets.items():
        print("=" + name, sum(len(b) for b in blocks))
else:
    counts = collections.Counter()
    for block in m.cell_data[sys.argv[2]]:
        counts.update(int(v) for v in block)
    for code, n in sorted(counts.items()):
        print("=" + str(code), n)
for name, data in m.field_data.items():
    print("=name:" + name, int(data[0]))
for name in m.point_data:
    print("=point:" + name, int(m.point_data[name].sum()))
)";

std::map<std::string, std::string> meshio_report(const ts::TempDir& dir, const fs::path& file,
                                                 const std::string& field) {
  std::ofstream(dir / "read.py") << meshio_script;
  const ts::CommandResult r =
      ts::run_shell("/usr/bin/python3 " + ts::quote(dir / "read.py") + " " + ts::quote(file) + " " + field);
  EXPECT_EQ(r.status, 0) << r.out;
  return parse_report(r.out);
}

const std::map<std::string, std::string> by_code{{"1", "24"}, {"2", "48"}, {"3", "72"}};

class FemMeshio : public ::testing::Test {
 protected:
  void SetUp() override {
    MOLAR_NEED_TOOL(have_python("meshio"), "python3-meshio not installed for /usr/bin/python3");
  }
  ts::TempDir dir_;
  tooth::MaterialMesh mesh_ = three_layers();

  std::map<std::string, std::string> write_and_read(const std::string& name, const std::string& field,
                                                    const tooth::FemOptions& o = {}) {
    tooth::write_material_mesh(dir_ / name, mesh_, o);
    auto r = meshio_report(dir_, dir_ / name, field);
    EXPECT_EQ(r["cells"], "144") << name;
    return r;
  }
  void expect_codes(const std::map<std::string, std::string>& r, const std::string& what) {
    for (const auto& [code, n] : by_code)
      EXPECT_EQ(r.count(code) ? r.at(code) : "none", n) << what << " code " << code;
  }
};

TEST_F(FemMeshio, Vtu) {
  auto r = write_and_read("t.vtu", "material");
  expect_codes(r, "vtu");
  EXPECT_EQ(r["points"], "63");
  EXPECT_EQ(r["point:steiner"], "1");
  EXPECT_EQ(r["point:interface"],
            std::to_string(std::count(mesh_.interface.begin(), mesh_.interface.end(), 1)));
}

TEST_F(FemMeshio, MshPhysicalGroupsAndNames) {
  auto r = write_and_read("t.msh", "gmsh:physical");
  expect_codes(r, "msh");
  EXPECT_EQ(r["name:enamel"], "1");
  EXPECT_EQ(r["name:dentine"], "2");
  EXPECT_EQ(r["name:pulp"], "3");
}

TEST_F(FemMeshio, InpCellSetsLinearAndQuadratic) {
  for (auto order : {tooth::ElementOrder::linear, tooth::ElementOrder::quadratic}) {
    tooth::FemOptions o;
    o.order = order;
    auto r = write_and_read("t.inp", "sets", o);
    EXPECT_EQ(r["ENAMEL"], "24");
    EXPECT_EQ(r["DENTINE"], "48");
    EXPECT_EQ(r["PULP"], "72");
    EXPECT_EQ(r["EALL"], "144");
    EXPECT_EQ(r["type"], order == tooth::ElementOrder::linear ? "tetra" : "tetra10");
    // 63 corners; C3D10 adds one node per edge of the 2 x 2 x 6 Kuhn grid: 138 axis edges, 100
    // face diagonals, 24 cell diagonals.
    EXPECT_EQ(r["points"], order == tooth::ElementOrder::linear ? "63" : "325");
  }
}

TEST_F(FemMeshio, MeditRef) { expect_codes(write_and_read("t.mesh", "medit:ref"), "medit"); }

TEST_F(FemMeshio, TetgenRef) {
  expect_codes(write_and_read("t.node", "tetgen:ref"), "tetgen");
  EXPECT_TRUE(fs::exists(dir_ / "t.ele"));
}

TEST(FemVtk, XmlUnstructuredGridReaderSeesMaterialAndFlags) {
  MOLAR_NEED_TOOL(have_python("vtk"), "python3-vtk9 not installed for /usr/bin/python3");
  ts::TempDir dir;
  const tooth::MaterialMesh m = three_layers();
  tooth::write_material_mesh(dir / "t.vtu", m, {});
  std::ofstream(dir / "read_vtk.py") << R"(import sys, collections, vtk
r = vtk.vtkXMLUnstructuredGridReader()
r.SetFileName(sys.argv[1])
r.Update()
g = r.GetOutput()
print("=cells", g.GetNumberOfCells())
print("=tetra", sum(1 for c in range(g.GetNumberOfCells()) if g.GetCellType(c) == vtk.VTK_TETRA))
a = g.GetCellData().GetArray("material")
print("=material_type", a.GetDataTypeAsString())
counts = collections.Counter(int(a.GetValue(c)) for c in range(a.GetNumberOfTuples()))
for code, n in sorted(counts.items()):
    print("=" + str(code), n)
for name in ("steiner", "interface"):
    p = g.GetPointData().GetArray(name)
    print("=" + name + "_type", p.GetDataTypeAsString().replace(" ", "_"))
    print("=" + name, sum(int(p.GetValue(i)) for i in range(p.GetNumberOfTuples())))
)";
  const ts::CommandResult r =
      ts::run_shell("/usr/bin/python3 " + ts::quote(dir / "read_vtk.py") + " " + ts::quote(dir / "t.vtu"));
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(r.out.find("ERROR"), std::string::npos) << r.out;
  auto rep = parse_report(r.out);
  EXPECT_EQ(rep["cells"], "144");
  EXPECT_EQ(rep["tetra"], "144");
  EXPECT_EQ(rep["material_type"], "int");
  for (const auto& [code, n] : by_code) EXPECT_EQ(rep[code], n) << "code " << code;
  EXPECT_EQ(rep["steiner_type"], "unsigned_char");
  EXPECT_EQ(rep["interface_type"], "unsigned_char");
  EXPECT_EQ(rep["steiner"], "1");
  EXPECT_EQ(rep["interface"], std::to_string(std::count(m.interface.begin(), m.interface.end(), 1)));
}

TEST(FemGmsh, CheckPasses) {
  MOLAR_NEED_TOOL(fs::exists("/usr/bin/gmsh"), "gmsh not installed (Debian: apt-get install gmsh)");
  ts::TempDir dir;
  tooth::write_material_mesh(dir / "t.msh", three_layers(), {});
  const ts::CommandResult r = ts::run_shell("cd " + ts::quote(dir.path()) + " && /usr/bin/gmsh " +
                                            ts::quote(dir / "t.msh") + " -check -nt 1");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(r.out.find("Error"), std::string::npos) << r.out;
  // Gmsh saw the three named volumes and all tetrahedra.
  EXPECT_NE(r.out.find("144 elements"), std::string::npos) << r.out;
}

}  // namespace
