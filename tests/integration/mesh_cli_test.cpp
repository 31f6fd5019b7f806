// `molar mesh` end to end: the phantom's three-material mesh written in every FEM format and read
// back by the programs users open them in (meshio, VTK, gmsh), and solved by CalculiX.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "calculix.hpp"
#include "cli.hpp"
#include "shell.hpp"
#include "tissue_tooth.hpp"

namespace molar::test_support {
namespace {

class MeshCli : public CliTest {};

bool have_meshio() { return run_shell("/usr/bin/python3 -c 'import meshio' 2>/dev/null").status == 0; }

/// Runs a Python script (written beside `file`, so no shell quoting is involved) on `file`.
CommandResult python(const std::string& script, const std::string& file, const std::string& arg = {}) {
  const auto py = std::filesystem::path(file).replace_extension(".check.py");
  std::ofstream(py) << script;
  return run_shell("/usr/bin/python3 " + quote(py) + " " + quote(file) + " " + arg);
}

/// Tetrahedra per material code as meshio reads `file` (the cell data named `field`).
std::map<int, long> meshio_counts(const std::string& file, const std::string& field) {
  const std::string script =
      "import meshio, collections, sys\n"
      "m = meshio.read(sys.argv[1])\n"
      "c = collections.Counter()\n"
      "for block, data in zip(m.cells, m.cell_data[sys.argv[2]]):\n"
      "    if block.type == 'tetra':\n"
      "        c.update(int(x) for x in data)\n"
      "print(' '.join(f'{k}:{v}' for k, v in sorted(c.items())))\n";
  const auto r = python(script, file, field);
  EXPECT_EQ(r.status, 0) << r.out;
  std::map<int, long> counts;
  std::istringstream in(r.out);
  std::string item;
  while (in >> item)
    counts[std::stoi(item.substr(0, item.find(':')))] = std::stol(item.substr(item.find(':') + 1));
  return counts;
}

TEST_F(MeshCli, EveryFormatReloadsWithItsRealReaderWithTheSameMaterialCounts) {
  MOLAR_NEED_TOOL(have_meshio(), "python3-meshio not installed");
  const auto r = run("mesh -o " + path("t.vtu") + " -o " + path("t.msh") + " -o " + path("t.mesh") + " -o " +
                     path("t.inp") + " -o " + path("t.node") + " --stats " + path("t.json"));
  ASSERT_EQ(r.code, 0) << r.text();
  EXPECT_NE(r.out.find("exact check: valid"), std::string::npos) << r.out;
  const auto stats = nlohmann::json::parse(slurp(path("t.json")));
  const std::map<int, long> want{{1, stats["materials"]["enamel"]["tetrahedra"].get<long>()},
                                 {2, stats["materials"]["dentine"]["tetrahedra"].get<long>()},
                                 {3, stats["materials"]["pulp"]["tetrahedra"].get<long>()}};
  for (const auto& [code, n] : want) EXPECT_GT(n, 1000) << code;
  EXPECT_EQ(meshio_counts(path("t.vtu"), "material"), want);
  EXPECT_EQ(meshio_counts(path("t.msh"), "gmsh:physical"), want);
  EXPECT_EQ(meshio_counts(path("t.mesh"), "medit:ref"), want);
  EXPECT_EQ(meshio_counts(path("t.node"), "tetgen:ref"), want);  // the .ele's region attribute
  // The .inp's element sets, as meshio reads them.
  const std::string sets =
      "import meshio, sys\n"
      "m = meshio.read(sys.argv[1])\n"
      "print(' '.join(f'{k}:{sum(len(a) for a in v)}' for k, v in sorted(m.cell_sets.items())))\n";
  const auto s = python(sets, path("t.inp"));
  ASSERT_EQ(s.status, 0) << s.out;
  EXPECT_NE(s.out.find("ENAMEL:" + std::to_string(want.at(1))), std::string::npos) << s.out;
  EXPECT_NE(s.out.find("DENTINE:" + std::to_string(want.at(2))), std::string::npos) << s.out;
  EXPECT_NE(s.out.find("PULP:" + std::to_string(want.at(3))), std::string::npos) << s.out;
  if (run_shell("command -v gmsh").status == 0) {
    // In the test's own directory: gmsh -check writes duplicate_nodes.pos into its working directory.
    const auto g = run_shell("cd " + quote(std::filesystem::path(path("t.msh")).parent_path()) +
                             " && gmsh -check " + quote(path("t.msh")) + " 2>&1");
    EXPECT_EQ(g.status, 0) << g.out;
    EXPECT_EQ(g.out.find("Error"), std::string::npos) << g.out;
  }
}

TEST_F(MeshCli, CalculixSolvesThePhantomUnderAnOcclusalLoad) {
  MOLAR_NEED_CCX();
  const auto r = run("mesh --load 100 -o " + path("tooth.inp"));
  ASSERT_EQ(r.code, 0) << r.text();
  const CalculixRun run = run_calculix(path("tooth.inp"));
  ASSERT_TRUE(run.ok()) << run.error << "\n" << run.log.substr(0, 2000);  // no inverted element
  // The root end's reactions balance the 100 N on the crown's top cut within 1e-6 relative (the
  // issue's bound; CalculiX prints 7 digits: measured 1.000000E+02 at point spacings 0.2–0.35, with
  // and without sliver flips).
  const auto& f = run.total_force.at("FIXED");
  EXPECT_NEAR(f[2], 100.0, 1e-6 * 100.0);
  EXPECT_NEAR(f[0], 0.0, 1e-6 * 100.0);
  EXPECT_NEAR(f[1], 0.0, 1e-6 * 100.0);
  // Mean von Mises stress per tissue: the stiff enamel carries the load, the pulp almost none.
  std::map<std::string, double> mean;
  for (const std::string set : {"ENAMEL", "DENTINE", "PULP"}) {
    const auto& samples = run.stresses.at(set);
    ASSERT_FALSE(samples.empty()) << set;
    double sum = 0;
    for (const auto& x : samples) {
      ASSERT_TRUE(std::isfinite(x.von_mises())) << set;
      sum += x.von_mises();
    }
    mean[set] = sum / static_cast<double>(samples.size());
  }
  EXPECT_GT(mean["ENAMEL"], mean["DENTINE"]);
  EXPECT_GT(mean["DENTINE"], mean["PULP"]);
  // Nominal stress 100 N over the crown's ~80 mm² section is ~1 MPa.
  EXPECT_GT(mean["ENAMEL"], 0.1);
  EXPECT_LT(mean["ENAMEL"], 100.0);
}

TEST_F(MeshCli, HelpDocumentsEveryStageAndOutputsNeverOverwriteInputs) {
  const auto h = run("mesh --help");
  ASSERT_EQ(h.code, 0);
  for (const char* word : {"points", "delaunay", "conformity", "labels", "carving", "repair", "flips",
                           "quality", ".inp", "--load"})
    EXPECT_NE(h.out.find(word), std::string::npos) << word;
  const auto slices = path("s.json");
  ASSERT_EQ(run("slices phantom --slices 3 -o " + slices).code, 0);
  const auto before = slurp(slices);
  const auto r = run("mesh " + slices + " -o " + path("m.vtu") + " --stats " + slices);
  EXPECT_EQ(r.code, 2) << r.text();
  EXPECT_EQ(slurp(slices), before);
  EXPECT_EQ(run("mesh " + slices + " -o " + path("m.stl")).code, 2);
  EXPECT_FALSE(std::filesystem::exists(path("m.vtu")));
}

TEST_F(MeshCli, ASliceFileIsMeshedWithSliceLabels) {
  const auto slices = path("s.json");
  ASSERT_EQ(run("slices phantom --slices 4 --start 0 -o " + slices).code, 0);
  const auto r = run("mesh " + slices + " -o " + path("m.vtu") + " --stats " + path("m.json"));
  ASSERT_EQ(r.code, 0) << r.text();
  const auto stats = nlohmann::json::parse(slurp(path("m.json")));
  EXPECT_EQ(stats["slices"], 4);
  EXPECT_EQ(stats["labels"]["by_solid"], 0);  // a slice file has no solids
  // Sliver flips make the mesh valid but no longer Delaunay; without them it is the Delaunay one.
  EXPECT_GT(stats["flips"]["flips_32"].get<long>() + stats["flips"]["flips_44"].get<long>(), 0);
  EXPECT_EQ(stats["check"]["outcome"], "valid-not-delaunay");
  ASSERT_EQ(run("mesh " + slices + " --flips off --stats " + path("d.json")).code, 0);
  const auto delaunay = nlohmann::json::parse(slurp(path("d.json")));
  EXPECT_EQ(delaunay["check"]["outcome"], "valid-delaunay");
  EXPECT_EQ(delaunay["flips"]["flips_32"], 0);
}

TEST_F(MeshCli, LayersPutPointsBetweenTheCutsOfASliceFile) {
  // A slice file has no solids: the layers follow the slices' interpolated fields. Each layer point
  // lies strictly between two cuts, and the mesh stays valid with the same materials.
  const auto slices = path("s.json");
  ASSERT_EQ(run("slices phantom --slices 4 --start 0 -o " + slices).code, 0);
  const auto r = run("mesh " + slices + " --layers 2 -o " + path("m.node") + " --stats " + path("m.json"));
  ASSERT_EQ(r.code, 0) << r.text();
  const auto stats = nlohmann::json::parse(slurp(path("m.json")));
  EXPECT_EQ(stats["layers"], 2);
  EXPECT_EQ(stats["options"]["layers"], "2");
  const long layer_points = stats["points"]["layer"].get<long>();
  EXPECT_GT(layer_points, stats["points"]["contour"].get<long>() / 2);
  EXPECT_EQ(stats["check"]["outcome"], "valid-not-delaunay");
  for (const char* m : {"enamel", "dentine", "pulp"}) EXPECT_EQ(stats["materials"][m]["components"], 1) << m;
  // Heights of the nodes: the layers' are at a third and two thirds of each slab (4 cuts 1 mm apart
  // from 0: 1/3, 2/3, 4/3, ...), and there are at least as many as the layer points the mesh kept.
  std::ifstream node(path("m.node"));
  long n = 0, dim = 0, attributes = 0, markers = 0, on_layers = 0;
  node >> n >> dim >> attributes >> markers;
  for (long i = 0; i < n; ++i) {
    double id = 0, x = 0, y = 0, z = 0;
    node >> id >> x >> y >> z;
    for (long a = 0; a < attributes + markers; ++a) node >> id;
    const double third = z * 3;
    on_layers += std::abs(third - std::round(third)) < 1e-9 && std::abs(z - std::round(z)) > 0.1;
  }
  EXPECT_GT(on_layers, 0);
  EXPECT_GE(on_layers, layer_points);  // every layer point the report counts is a node on a layer
  const auto none = run("mesh " + slices + " --layers none --stats " + path("n.json"));
  ASSERT_EQ(none.code, 0) << none.text();
  EXPECT_EQ(nlohmann::json::parse(slurp(path("n.json")))["points"]["layer"], 0);
  EXPECT_EQ(run("mesh " + slices + " --layers some").code, 2);
}

TEST_F(MeshCli, TissueSurfacesAreSlicedConvertedAndMeshedInThreeMaterials) {
  // Surfaces segmented one tissue at a time (an enamel cap, dentine with the pulp's tunnel, a pulp
  // whose canal leaves the root), overlapping and leaving gaps of 0.1 mm: cut, reconciled, meshed.
  const auto tooth = tissue_tooth();
  const char* names[] = {"enamel.off", "dentine.off", "pulp.off"};
  std::string args;
  for (std::size_t i = 0; i < 3; ++i) {
    write_off(std::filesystem::path(path(names[i])), tooth[i]);
    args += path(names[i]) + " ";
  }
  const auto r = run("mesh " + args + "--material enamel --material dentine --material pulp --spacing 1.0 " +
                     "--stats " + path("m.json") + " -o " + path("m.vtu"));
  ASSERT_EQ(r.code, 0) << r.text();
  EXPECT_NE(r.out.find("convention: tissue"), std::string::npos) << r.out;
  const auto stats = nlohmann::json::parse(slurp(path("m.json")));
  for (const char* m : {"enamel", "dentine", "pulp"}) {
    EXPECT_GT(stats["materials"][m]["tetrahedra"].get<long>(), 100) << m;
    EXPECT_EQ(stats["materials"][m]["components"], 1) << m;
  }
  EXPECT_EQ(stats["check"]["outcome"], "valid-not-delaunay");  // valid; sliver flips leave Delaunay
  EXPECT_EQ(stats["repair"]["nonmanifold_left"], 0);
  // The true surfaces label the tetrahedra between the cuts (Side_of_triangle_mesh).
  EXPECT_GT(stats["labels"]["by_solid"].get<long>(), 1000);
  // --strict refuses the same surfaces, naming a slice and a contour, and writes nothing.
  const auto strict = run(
      "mesh " + args + "--material enamel --material dentine --material pulp --strict -o " + path("s.vtu"));
  EXPECT_EQ(strict.code, 2) << strict.text();
  EXPECT_NE(strict.err.find("contour"), std::string::npos) << strict.err;
  EXPECT_FALSE(std::filesystem::exists(path("s.vtu")));
}

}  // namespace
}  // namespace molar::test_support
