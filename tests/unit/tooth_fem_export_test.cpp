/// The FEM writers (tooth/fem_export.hpp) on a small two-material cube, read back by molar's own
/// readers and by inspecting the text; the materials file and its refusals. The real readers and
/// the solver: tests/integration/fem_readers_test.cpp and fem_patch_test.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "layered_column.hpp"
#include "molar/io/io.hpp"
#include "molar/tooth/fem_export.hpp"
#include "temp_dir.hpp"

namespace io = molar::io;
namespace tooth = molar::tooth;
namespace ts = molar::test_support;
namespace fs = std::filesystem;
using tooth::Material;

namespace {

/// [0,1]^2 x [0,2] in 2 x 2 x 3 cells (72 tetrahedra, 36 points): dentine below z = 1 (two cell
/// layers, 48 tetrahedra), enamel above (24). One point, (0.5, 0.5, 0.5), lies inside the dentine
/// and is the only one not flagged interface; one point is flagged Steiner.
tooth::MaterialMesh cube() {
  return ts::layered_column(1.0, 1.0, 2, 2, {{Material::dentine, 2, 1.0}, {Material::enamel, 1, 1.0}}).mesh;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string inp_text(const tooth::MaterialMesh& m, const tooth::FemOptions& o) {
  std::ostringstream s;
  tooth::write_inp(s, m, o);
  return s.str();
}

/// The data lines of the `.inp` block that starts with `keyword_line` (up to the next keyword).
std::vector<std::string> inp_block(const std::string& text, const std::string& keyword_line) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  bool inside = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] == '*') {
      inside = line == keyword_line;
      continue;
    }
    if (inside) lines.push_back(line);
  }
  return lines;
}

/// The comma-separated integers of some data lines.
std::vector<long> ids_of(const std::vector<std::string>& lines) {
  std::vector<long> ids;
  for (std::string l : lines) {
    std::replace(l.begin(), l.end(), ',', ' ');
    std::istringstream w(l);
    for (long v; w >> v;) ids.push_back(v);
  }
  return ids;
}

/// The first `n` values of the ASCII `.vtu` DataArray named `name`.
std::vector<int> vtu_array(const std::string& text, const std::string& name, std::size_t n) {
  const auto at = text.find("Name=\"" + name + "\"");
  if (at == std::string::npos) return {};
  std::istringstream values(text.substr(text.find('\n', at) + 1));
  std::vector<int> v(n, -1);
  for (int& x : v) values >> x;
  return v;
}

std::vector<long> tets_with(const tooth::MaterialMesh& m, Material t) {
  std::vector<long> ids;
  for (std::size_t c = 0; c < m.tet_count(); ++c)
    if (m.material(c) == t) ids.push_back(static_cast<long>(c) + 1);
  return ids;
}

TEST(FemCube, FixtureHasBothMaterialsAndFlags) {
  const tooth::MaterialMesh m = cube();
  ASSERT_EQ(m.tet_count(), 72u);
  EXPECT_EQ(tets_with(m, Material::enamel).size(), 24u);
  EXPECT_EQ(tets_with(m, Material::dentine).size(), 48u);
  EXPECT_EQ(std::count(m.mesh.points.steiner.begin(), m.mesh.points.steiner.end(), 1), 1);
  EXPECT_EQ(std::count(m.interface.begin(), m.interface.end(), 0), 1);
  EXPECT_EQ(m.interface[13], 0);
  for (const auto& t : m.mesh.tets) EXPECT_GT(ts::signed_volume6(m.mesh.points, t), 0);
}

TEST(FemExport, Extensions) {
  for (const char* e : {"a.vtu", "a.msh", "a.inp", "a.INP", "a.mesh", "a.node", "a.ele"})
    EXPECT_TRUE(tooth::is_fem_extension(e)) << e;
  for (const char* e : {"a.tets", "a.xyz", "a", "a.stl"}) EXPECT_FALSE(tooth::is_fem_extension(e)) << e;
  ts::TempDir dir;
  EXPECT_THROW(tooth::write_material_mesh(dir / "a.tets", cube(), {}), io::InputError);
  EXPECT_FALSE(fs::exists(dir / "a.tets"));
}

TEST(FemExport, RefusesMeshesThatDoNotMatch) {
  ts::TempDir dir;
  tooth::MaterialMesh m = cube();
  m.mesh.labels[5] = 0;  // outside: never in a finished mesh
  EXPECT_THROW(tooth::write_material_mesh(dir / "a.inp", m, {}), std::invalid_argument);
  m = cube();
  m.mesh.labels.pop_back();
  EXPECT_THROW(tooth::write_material_mesh(dir / "a.vtu", m, {}), std::invalid_argument);
  m = cube();
  m.interface.pop_back();
  EXPECT_THROW(tooth::write_material_mesh(dir / "a.msh", m, {}), std::invalid_argument);
  tooth::FemOptions o;
  o.load_case = tooth::FemLoadCase{};
  o.load_case->fixed_nodes = {36};
  EXPECT_THROW(tooth::write_material_mesh(dir / "a.inp", cube(), o), std::invalid_argument);
  o.load_case->fixed_nodes = {0};
  o.load_case->total_force = {0, 0, 1};  // a force with nowhere to go
  EXPECT_THROW(tooth::write_material_mesh(dir / "a.inp", cube(), o), std::invalid_argument);
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

TEST(FemExport, VtuHasMaterialSteinerAndInterface) {
  ts::TempDir dir;
  const tooth::MaterialMesh m = cube();
  tooth::write_material_mesh(dir / "c.vtu", m, {});
  const std::string text = slurp(dir / "c.vtu");
  EXPECT_NE(text.find("<DataArray type=\"Int32\" Name=\"material\""), std::string::npos);
  EXPECT_NE(text.find("<DataArray type=\"UInt8\" Name=\"steiner\""), std::string::npos);
  EXPECT_NE(text.find("<DataArray type=\"UInt8\" Name=\"interface\""), std::string::npos);
  EXPECT_EQ(text.find("Name=\"label\""), std::string::npos);
  // The arrays hold the codes in tetrahedron order and the flags in point order.
  EXPECT_EQ(vtu_array(text, "material", m.tet_count()), m.mesh.labels);
  EXPECT_EQ(vtu_array(text, "interface", 36), std::vector<int>(m.interface.begin(), m.interface.end()));
  EXPECT_EQ(vtu_array(text, "steiner", 36),
            std::vector<int>(m.mesh.points.steiner.begin(), m.mesh.points.steiner.end()));
  const io::MeshData back = io::read_mesh(dir / "c.vtu");
  EXPECT_EQ(back.tets, m.mesh.tets);
  EXPECT_EQ(back.points.xyz, m.mesh.points.xyz);
  EXPECT_EQ(back.points.steiner, m.mesh.points.steiner);
}

TEST(FemExport, VtuWithoutFlagsWritesZeros) {
  ts::TempDir dir;
  tooth::MaterialMesh m = cube();
  m.mesh.points.steiner.clear();
  m.interface.clear();
  tooth::write_material_mesh(dir / "c.vtu", m, {});
  const std::string text = slurp(dir / "c.vtu");
  EXPECT_NE(text.find("Name=\"steiner\""), std::string::npos);
  EXPECT_NE(text.find("Name=\"interface\""), std::string::npos);
  EXPECT_EQ(io::read_mesh(dir / "c.vtu").points.steiner, std::vector<std::uint8_t>(36, 0));
}

TEST(FemExport, MshHasNamedPhysicalGroups) {
  ts::TempDir dir;
  const tooth::MaterialMesh m = cube();
  tooth::write_material_mesh(dir / "c.msh", m, {});
  const std::string text = slurp(dir / "c.msh");
  EXPECT_NE(text.find("$PhysicalNames\n2\n3 1 \"enamel\"\n3 2 \"dentine\"\n$EndPhysicalNames\n"),
            std::string::npos)
      << text.substr(0, 200);
  // $NodeData "interface": "tag value" per node after the 3 integer tags (step, 1 component, 36 nodes).
  const auto at = text.find("\"interface\"\n1\n0\n3\n0\n1\n36\n");
  ASSERT_NE(at, std::string::npos);
  std::istringstream lines(text.substr(text.find("36\n", at) + 3));
  for (std::size_t i = 0; i < 36; ++i) {
    long tag = 0;
    int v = -1;
    lines >> tag >> v;
    EXPECT_EQ(tag, static_cast<long>(i) + 1);
    EXPECT_EQ(v, m.interface[i]) << "node " << i + 1;
  }
  const io::MeshData back = io::read_mesh(dir / "c.msh");
  // The reader returns the tetrahedra grouped by entity: compare per-material counts and sets.
  std::multiset<std::pair<int, std::array<unsigned, 4>>> want, got;
  for (std::size_t c = 0; c < m.tet_count(); ++c) want.insert({m.mesh.labels[c], m.mesh.tets[c]});
  for (std::size_t c = 0; c < back.tets.size(); ++c) got.insert({back.labels[c], back.tets[c]});
  EXPECT_EQ(got, want);
  EXPECT_EQ(back.points.steiner, m.mesh.points.steiner);
}

TEST(FemExport, MeditAndTetgenKeepTheMaterial) {
  ts::TempDir dir;
  const tooth::MaterialMesh m = cube();
  for (const char* name : {"c.mesh", "c.node"}) {
    tooth::write_material_mesh(dir / name, m, {});
    const io::MeshData back = io::read_mesh(dir / name);
    EXPECT_EQ(back.tets, m.mesh.tets) << name;
    EXPECT_EQ(back.labels, m.mesh.labels) << name;
  }
  EXPECT_TRUE(fs::exists(dir / "c.ele"));
  EXPECT_EQ(slurp(dir / "c.node").substr(0, 10), "36 3 0 0\n0");  // no point attributes (meshio)
}

TEST(FemExport, InpLinear) {
  const tooth::MaterialMesh m = cube();
  tooth::FemOptions o;
  o.materials.enamel = {84100, 0.2};
  const std::string text = inp_text(m, o);
  // One element block, holding every tetrahedron in order with 1-based node ids.
  std::size_t blocks = 0;
  for (auto at = text.find("*ELEMENT"); at != std::string::npos; at = text.find("*ELEMENT", at + 1)) ++blocks;
  EXPECT_EQ(blocks, 1u);
  const std::vector<long> elements = ids_of(inp_block(text, "*ELEMENT, TYPE=C3D4, ELSET=EALL"));
  ASSERT_EQ(elements.size(), 5 * m.tet_count());
  for (std::size_t c = 0; c < m.tet_count(); ++c) {
    EXPECT_EQ(elements[5 * c], static_cast<long>(c) + 1);
    for (int k = 0; k < 4; ++k) EXPECT_EQ(elements[5 * c + 1 + k], static_cast<long>(m.mesh.tets[c][k]) + 1);
  }
  EXPECT_EQ(inp_block(text, "*NODE, NSET=NALL").size(), 36u);
  EXPECT_EQ(inp_block(text, "*NODE, NSET=NALL")[35], "36, 1, 1, 2");
  // Sets: the right elements, at most 16 a line; no pulp set, since there is no pulp.
  for (Material t : {Material::enamel, Material::dentine}) {
    const std::string name = t == Material::enamel ? "ENAMEL" : "DENTINE";
    const auto lines = inp_block(text, "*ELSET, ELSET=" + name);
    EXPECT_EQ(ids_of(lines), tets_with(m, t)) << name;
    for (const auto& l : lines) EXPECT_LE(std::count(l.begin(), l.end(), ',') + 1, 16) << l;
    EXPECT_EQ(lines.size(), (tets_with(m, t).size() + 15) / 16);  // full lines of 16
    EXPECT_NE(text.find("*SOLID SECTION, ELSET=" + name + ", MATERIAL=" + name + "\n"), std::string::npos);
  }
  EXPECT_EQ(text.find("PULP"), std::string::npos);
  EXPECT_EQ(inp_block(text, "*ELASTIC"), (std::vector<std::string>{"84100, 0.2", "18600, 0.31"}));
  EXPECT_EQ(text.find("*STEP"), std::string::npos);  // no load case, no step
}

TEST(FemExport, InpQuadraticSharesStraightMidEdgeNodes) {
  const tooth::MaterialMesh m = cube();
  tooth::FemOptions o;
  o.order = tooth::ElementOrder::quadratic;
  const std::string text = inp_text(m, o);
  // Coordinates by node id.
  std::map<long, std::array<double, 3>> xyz;
  for (std::string l : inp_block(text, "*NODE, NSET=NALL")) {
    std::replace(l.begin(), l.end(), ',', ' ');
    std::istringstream w(l);
    long id;
    std::array<double, 3> p;
    w >> id >> p[0] >> p[1] >> p[2];
    xyz[id] = p;
  }
  // A 2 x 2 x 3 Kuhn grid of 36 points has 139 edges (75 along the axes, 52 face diagonals, 12
  // cell diagonals): 36 + 139 nodes.
  EXPECT_EQ(xyz.size(), 36u + 139u);
  const std::vector<long> e = ids_of(inp_block(text, "*ELEMENT, TYPE=C3D10, ELSET=EALL"));
  ASSERT_EQ(e.size(), 11 * m.tet_count());
  const int ends[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};
  std::map<std::pair<long, long>, long> mid_of_edge;
  for (std::size_t c = 0; c < m.tet_count(); ++c) {
    const long* v = &e[11 * c + 1];
    for (int k = 0; k < 6; ++k) {
      const long a = v[ends[k][0]], b = v[ends[k][1]], mid = v[4 + k];
      for (int d = 0; d < 3; ++d) EXPECT_EQ(xyz[mid][d], 0.5 * (xyz[a][d] + xyz[b][d]));
      // One node per edge, whichever element names it.
      auto [it, fresh] = mid_of_edge.emplace(std::minmax(a, b), mid);
      if (!fresh) {
        EXPECT_EQ(it->second, mid);
      }
    }
  }
  EXPECT_EQ(mid_of_edge.size(), 139u);
}

TEST(FemExport, InpLoadCase) {
  const auto col =
      ts::layered_column(1.0, 1.0, 2, 2, {{Material::dentine, 1, 1.0}, {Material::enamel, 1, 1.0}});
  tooth::FemOptions o;
  o.load_case = tooth::FemLoadCase{};
  o.load_case->fixed_nodes = col.bottom;
  o.load_case->loaded_nodes = col.top;
  o.load_case->total_force = {0, 0, -90};
  o.load_case->displaced_nodes = {13};
  o.load_case->displacement[0] = 0.5;
  const std::string text = inp_text(col.mesh, o);
  std::vector<long> bottom, top;
  for (auto v : col.bottom) bottom.push_back(static_cast<long>(v) + 1);
  for (auto v : col.top) top.push_back(static_cast<long>(v) + 1);
  EXPECT_EQ(ids_of(inp_block(text, "*NSET, NSET=FIXED")), bottom);
  EXPECT_EQ(ids_of(inp_block(text, "*NSET, NSET=LOADED")), top);
  EXPECT_EQ(ids_of(inp_block(text, "*NSET, NSET=DISPLACED")), std::vector<long>{14});
  EXPECT_EQ(inp_block(text, "*BOUNDARY"), (std::vector<std::string>{"FIXED, 1, 3", "DISPLACED, 1, 1, 0.5"}));
  EXPECT_EQ(inp_block(text, "*CLOAD"), std::vector<std::string>{"LOADED, 3, -10"});  // 9 nodes
  EXPECT_EQ(inp_block(text, "*NODE PRINT, NSET=FIXED, TOTALS=YES"), std::vector<std::string>{"RF"});
  EXPECT_EQ(inp_block(text, "*EL PRINT, ELSET=ENAMEL"), std::vector<std::string>{"S"});
  EXPECT_EQ(inp_block(text, "*EL PRINT, ELSET=DENTINE"), std::vector<std::string>{"S"});
  EXPECT_NE(text.find("*STEP\n*STATIC\n"), std::string::npos);
  EXPECT_NE(text.find("*NODE FILE\nU\n*END STEP\n"), std::string::npos);

  // Quadratic: the mid-edge nodes of the bottom face join FIXED, those of the top face LOADED
  // (9 corners + 16 edges of each 2 x 2 face), and the force is spread over all 25.
  o.order = tooth::ElementOrder::quadratic;
  const std::string q = inp_text(col.mesh, o);
  EXPECT_EQ(ids_of(inp_block(q, "*NSET, NSET=FIXED")).size(), 25u);
  EXPECT_EQ(ids_of(inp_block(q, "*NSET, NSET=LOADED")).size(), 25u);
  EXPECT_EQ(inp_block(q, "*CLOAD"), std::vector<std::string>{"LOADED, 3, -3.6"});
}

TEST(FemExport, InpIsWrittenAtomicallyByExtension) {
  ts::TempDir dir;
  const tooth::MaterialMesh m = cube();
  tooth::write_material_mesh(dir / "c.inp", m, {});
  EXPECT_EQ(slurp(dir / "c.inp"), inp_text(m, {}));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1);
}

// ---- materials ---------------------------------------------------------------------------------

TEST(MaterialTable, Defaults) {
  const tooth::MaterialTable t;
  EXPECT_EQ(t[Material::enamel].young_mpa, 84100.0);
  EXPECT_EQ(t[Material::enamel].poisson, 0.33);
  EXPECT_EQ(t[Material::dentine].young_mpa, 18600.0);
  EXPECT_EQ(t[Material::dentine].poisson, 0.31);
  EXPECT_EQ(t[Material::pulp].young_mpa, 2.0);
  EXPECT_EQ(t[Material::pulp].poisson, 0.45);
  EXPECT_THROW(t[Material::outside], std::invalid_argument);
}

TEST(MaterialTable, FileOverridesWhatItNames) {
  ts::TempDir dir;
  std::ofstream(dir / "m.json") << R"({"enamel": {"E": 80000, "nu": 0.20}, "pulp": {"nu": 0.3}})";
  const tooth::MaterialTable t = tooth::read_material_table(dir / "m.json");
  EXPECT_EQ(t.enamel.young_mpa, 80000.0);
  EXPECT_EQ(t.enamel.poisson, 0.2);
  EXPECT_EQ(t.dentine.young_mpa, 18600.0);
  EXPECT_EQ(t.pulp.young_mpa, 2.0);
  EXPECT_EQ(t.pulp.poisson, 0.3);
  EXPECT_EQ(tooth::parse_material_table("{}", "x").enamel.young_mpa, 84100.0);
}

TEST(MaterialTable, RefusalsNameTheFile) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"({"enamel": {"E": 1e999}})", "number overflow"},  // nlohmann refuses it while parsing
      {R"({"enamel": {"E": 0}})", "> 0"},
      {R"({"dentine": {"E": -5}})", "> 0"},
      {R"({"pulp": {"nu": 0.5}})", "(-1, 0.5)"},
      {R"({"pulp": {"nu": -1}})", "(-1, 0.5)"},
      {R"({"enamel": {"E": "84100"}})", "finite number"},
      {R"({"enamel": {"E": 84100, "G": 1}})", "unknown key \"G\""},
      {R"({"cementum": {"E": 1}})", "unknown tissue \"cementum\""},
      {R"({"enamel": 84100})", "must be an object"},
      {R"([1, 2])", "JSON object"},
      {R"({"enamel": {"E": 1)", "malformed JSON"},
  };
  for (const auto& [text, reason] : cases) {
    try {
      tooth::parse_material_table(text, "mats.json");
      ADD_FAILURE() << "accepted " << text;
    } catch (const io::InputError& e) {
      EXPECT_EQ(e.file(), "mats.json") << text;
      EXPECT_NE(std::string(e.what()).find("mats.json"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << e.what();
    }
  }
  ts::TempDir dir;
  EXPECT_THROW(tooth::read_material_table(dir / "absent.json"), io::InputError);
}

}  // namespace
