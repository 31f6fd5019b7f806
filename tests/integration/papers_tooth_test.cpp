// papers/tooth_table.py and papers/tooth_figures.py run on meshes molar makes here: Table 2 holds
// the counts of molar's own records beside the paper's two numbers, and every figure is a real PNG.
// Catches a script that crashes, drops a row or a figure, misreads a record or prints a stale number.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "png.hpp"
#include "shell.hpp"
#include "temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using molar::test_support::png_size;
using molar::test_support::quote;
using molar::test_support::run_shell;
using molar::test_support::slurp;

const std::string papers = std::string(MOLAR_TEST_DATA_DIR) + "/../papers/";

/// A count as tooth_table.py prints it: thousands separated by a space (a thin space, \, in LaTeX).
std::string grouped(long n, const std::string& separator = " ") {
  std::string s = std::to_string(n);
  for (int i = static_cast<int>(s.size()) - 3; i > 0; i -= 3)
    s.insert(static_cast<std::size_t>(i), separator);
  return s;
}

/// The table's line for one record: its row starts with the mesh label and names the record's file.
std::string row_of(const std::string& table, const std::string& label, const std::string& record) {
  std::istringstream in(table);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("| " + label + " |", 0) == 0 && line.find("| " + record + " |") != std::string::npos)
      return line;
  return {};
}

/// The total of a record recomputed from its per-material counts.
long total_tets(const fs::path& stats) {
  const auto d = nlohmann::json::parse(slurp(stats));
  long n = 0;
  for (const auto& [name, m] : d.at("materials").items()) n += m.at("tetrahedra").get<long>();
  return n;
}

TEST(PapersTooth, Table2AndFiguresComeFromMolarsRecords) {
  MOLAR_NEED_TOOL(run_shell("/usr/bin/python3 -c 'import matplotlib, numpy, meshio'").status == 0,
                  "/usr/bin/python3 lacks matplotlib, numpy or meshio (python3-matplotlib, -numpy, -meshio)");
  const molar::test_support::TempDir dir;
  // A coarse spacing keeps the two meshes to a few seconds each.
  for (const std::string kind : {"enamel,dentine,pulp", "enamel"}) {
    const std::string name = kind == "enamel" ? "enamel" : "three";
    const auto r = run_shell(quote(MOLAR_BINARY) + " mesh --materials " + kind + " --point-spacing 2 -o " +
                             quote(dir / (name + ".vtu")) + " --stats " + quote(dir / (name + ".json")));
    ASSERT_EQ(r.status, 0) << r.out;
  }
  auto r = run_shell(quote(MOLAR_BINARY) + " slices phantom -o " + quote(dir / "slices.json"));
  ASSERT_EQ(r.status, 0) << r.out;

  r = run_shell("/usr/bin/python3 " + quote(papers + "tooth_table.py") + " " + quote(dir / "three.json") +
                " " + quote(dir / "enamel.json") + " -o " + quote(dir / "table"));
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string md = slurp(dir / "table" / "table2.md");
  const std::string tex = slurp(dir / "table" / "table2.tex");
  struct Expected {
    std::string label, record;
    long paper;
  };
  for (const auto& e : {Expected{"phantom, three materials", "three.json", 7094},
                        Expected{"phantom, enamel only", "enamel.json", 3251}}) {
    const std::string row = row_of(md, e.label, e.record);
    ASSERT_FALSE(row.empty()) << "no row for " << e.record << " in\n" << md;
    EXPECT_NE(row.find("| 2.00 |"), std::string::npos) << row;
    const long total = total_tets(dir / e.record);
    char ratio[32];
    std::snprintf(ratio, sizeof ratio, "%.2f", static_cast<double>(total) / static_cast<double>(e.paper));
    EXPECT_NE(row.find("| " + grouped(total) + " | " + grouped(e.paper) + " | " + ratio + " |"),
              std::string::npos)
        << "total " << total << ", paper " << e.paper << ", ratio " << ratio << " not in\n"
        << row;
    EXPECT_NE(
        tex.find(" & " + grouped(total, "\\,") + " & " + grouped(e.paper, "\\,") + " & " + ratio + " & "),
        std::string::npos)
        << "total " << total << " missing from table2.tex";
  }
  EXPECT_NE(md.find("Paper: 3251 tetrahedra for the enamel-only mesh and 7094 for enamel, dentine and pulp"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("Closest to the paper's counts"), std::string::npos) << md;
  EXPECT_NE(tex.find("\\toprule"), std::string::npos) << tex;

  // Beside Mesh_3: one molar column per point set-up (on the cuts; with layers between them). The
  // Mesh_3 document is the three-material record's own quality under another name, so that only the
  // layout is under test here (mesh3_phantom_test runs the real Mesh_3 program).
  r = run_shell(quote(MOLAR_BINARY) + " mesh --point-spacing 2 --layers 1 --stats " +
                quote(dir / "layers.json"));
  ASSERT_EQ(r.status, 0) << r.out;
  r = run_shell(
      "/usr/bin/python3 -c \"import json,sys; d=json.load(open(sys.argv[1])); "
      "json.dump({'mesher': 'CGAL Mesh_3 (test)', 'seconds': 1.5, 'criteria': {}, 'quality': d['quality'], "
      "'volumes': {m: d['materials'][m]['volume'] for m in d['materials']}}, open(sys.argv[2], 'w'))\" " +
      quote(dir / "three.json") + " " + quote(dir / "mesh3.json"));
  ASSERT_EQ(r.status, 0) << r.out;
  r = run_shell("/usr/bin/python3 " + quote(papers + "tooth_table.py") + " " + quote(dir / "three.json") +
                " " + quote(dir / "layers.json") + " --mesh3 " + quote(dir / "mesh3.json") + " -o " +
                quote(dir / "m3"));
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string m3 = slurp(dir / "m3" / "table2.md");
  EXPECT_NE(m3.find("| measure | molar | molar --layers 1 | CGAL Mesh_3 |"), std::string::npos) << m3;
  const long three_total = total_tets(dir / "three.json"), layers_total = total_tets(dir / "layers.json");
  EXPECT_GT(layers_total, three_total);
  EXPECT_NE(m3.find("| tets, total | " + grouped(three_total) + " | " + grouped(layers_total) + " | " +
                    grouped(three_total) + " |"),
            std::string::npos)
      << m3;
  EXPECT_NE(row_of(m3, "phantom, three materials, --layers 1", "layers.json"), "") << m3;

  // A file that is not a record is refused, not tabulated.
  r = run_shell("/usr/bin/python3 " + quote(papers + "tooth_table.py") + " " + quote(dir / "slices.json") +
                " -o " + quote(dir / "bad"));
  EXPECT_NE(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("not a molar mesh --stats file"), std::string::npos) << r.out;

  r = run_shell("/usr/bin/python3 " + quote(papers + "tooth_figures.py") + " " + quote(dir / "three.vtu") +
                " --enamel-only " + quote(dir / "enamel.vtu") + " --slices " + quote(dir / "slices.json") +
                " -o " + quote(dir / "figures") + " --no-pdf");
  ASSERT_EQ(r.status, 0) << r.out;
  const std::vector<std::string> names = {"mesh_cut",         "enamel_only",   "material_enamel",
                                          "material_dentine", "material_pulp", "vertical_cut",
                                          "dihedral_angles"};
  for (const auto& n : names) {
    const fs::path png = dir / "figures" / (n + ".png");
    ASSERT_TRUE(fs::exists(png)) << png << "\n" << r.out;
    const auto [w, h] = png_size(png);
    EXPECT_GT(w, 500u) << n;
    EXPECT_GT(h, 400u) << n;
    EXPECT_LT(w, 5000u) << n;
    EXPECT_GT(fs::file_size(png), 30000u) << n << ": too small to hold the drawing";
  }
}

}  // namespace
