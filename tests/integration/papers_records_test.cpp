// scripts/papers on records molar writes here: `molar delaunay --stats` over backends × strategies ×
// families × seeds (floating/none on degenerate families, so that failures appear), failure-map
// records, a `molar bench delaunay` row (CGAL beside molar) and the tooth's records and meshes. Every
// table and figure exists, the tables hold the expected rows, and one number per table is
// recomputed here from the records (a Wilson interval, a median, a stage share, a ratio, a count);
// a record built from a dirty tree is marked so in its caption; bad input names its file and line.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "markdown_table.hpp"
#include "png.hpp"
#include "shell.hpp"
#include "temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using molar::test_support::cell;
using molar::test_support::column;
using molar::test_support::format;
using molar::test_support::png_size;
using molar::test_support::quote;
using molar::test_support::row_of;
using molar::test_support::run_shell;
using molar::test_support::slurp;
using molar::test_support::wilson_text;
using nlohmann::json;

const std::string papers = std::string(MOLAR_TEST_DATA_DIR) + "/../scripts/papers";

/// A count as the tables print it: thousands separated by a space.
std::string grouped(long n) {
  const std::string digits = std::to_string(n);
  std::string s;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0 && digits[i - 1] != '-') s += ' ';
    s += digits[i];
  }
  return s;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const auto n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

/// Runs the molar command, expects exit 0 or 1 (a check that failed is a result, not an error).
void molar(const std::string& args) {
  const auto r = run_shell(quote(MOLAR_BINARY) + " " + args);
  ASSERT_TRUE(r.status == 0 || WEXITSTATUS(r.status) == 1) << args << "\n" << r.out;
}

struct Grid {
  std::vector<json> records;
  fs::path jsonl;
};

/// molar delaunay --stats over the grid, concatenated into one JSON Lines file.
Grid run_grid(const molar::test_support::TempDir& dir) {
  Grid g;
  g.jsonl = dir / "runs.jsonl";
  std::ofstream all(g.jsonl);
  int k = 0;
  for (const std::string family : {"uniform", "sphere", "contours"})
    for (const std::string backend : {"floating", "adaptive"})
      for (const std::string strategy : {"none", "symbolic"})
        for (int seed = 1; seed <= 3; ++seed) {
          const fs::path stats = dir / ("run" + std::to_string(k++) + ".json");
          molar("delaunay --random-points 400 --family " + family + " --seed " + std::to_string(seed) +
                " --predicates " + backend + " --strategy " + strategy +
                " --isolate --timeout 30 --quiet --stats " + quote(stats));
          const auto d = json::parse(slurp(stats));
          all << d.dump() << '\n';
          g.records.push_back(d);
        }
  return g;
}

std::vector<json> select(const std::vector<json>& rs, const std::string& family, const std::string& backend,
                         const std::string& strategy) {
  std::vector<json> out;
  for (const auto& r : rs)
    // molar delaunay names the uniform family "random" in its recipe.
    if (r["input"].get<std::string>().rfind((family == "uniform" ? "random" : family) + ":", 0) == 0 &&
        r["options"]["predicates"] == backend && r["options"]["strategy"] == strategy)
      out.push_back(r);
  return out;
}

TEST(PapersRecords, EveryTableAndFigureComesFromTheRecords) {
  MOLAR_NEED_TOOL(run_shell("/usr/bin/python3 -c 'import matplotlib, numpy'").status == 0,
                  "/usr/bin/python3 lacks matplotlib or numpy (python3-matplotlib, python3-numpy)");
  const molar::test_support::TempDir dir;
  const Grid grid = run_grid(dir);
  // Failures must appear, or the table's failure columns are never exercised.
  const auto sphere_floating = select(grid.records, "sphere", "floating", "none");
  ASSERT_EQ(sphere_floating.size(), 3u);
  int failed_somewhere = 0;
  for (const auto& r : grid.records) failed_somewhere += r["outcome"] != "valid-delaunay";
  ASSERT_GT(failed_somewhere, 0) << "floating on spheres and contours no longer fails: choose other families";

  for (const std::string b : {"floating", "adaptive"})
    molar("predicates failure-map --backend " + b + " --size 64 -o " + quote(dir / ("map_" + b + ".pgm")) +
          " --record " + quote(dir / ("map_" + b + ".jsonl")));
  molar("bench delaunay --points 2000 --repeat 1 --families uniform --json " + quote(dir / "bench.json"));

  // One record as a dirty build would write it: the same run, its provenance marked dirty.
  auto dirty = json::parse(slurp(dir / "run0.json"));
  dirty["input"] = "lattice-sphere:400:seed=1";
  dirty["provenance"]["dirty"] = true;
  std::ofstream(dir / "dirty.jsonl") << dirty.dump() << '\n';

  const fs::path out = dir / "papers";
  const auto r = run_shell(papers + " " + quote(grid.jsonl) + " " + quote(dir / "map_floating.jsonl") + " " +
                           quote(dir / "map_adaptive.jsonl") + " " + quote(dir / "bench.json") + " " +
                           quote(dir / "dirty.jsonl") + " -o " + quote(out));
  ASSERT_EQ(r.status, 0) << r.out;

  for (const std::string t : {"cure_uniform", "cure_sphere", "cure_contours", "cure_lattice_sphere",
                              "stages_floating", "stages_adaptive", "scaling", "failure_maps"})
    for (const std::string ext : {".md", ".tex"})
      EXPECT_TRUE(fs::exists(out / "tables" / (t + ext))) << t << ext;
  for (const std::string f : {"cure_valid_share", "scaling", "failure_map_orient2d"}) {
    const auto [w, h] = png_size(out / "figures" / (f + ".png"));
    EXPECT_GT(w, 400u) << f;
    EXPECT_GT(h, 200u) << f;
    EXPECT_GT(fs::file_size(out / "figures" / (f + ".png")), 10000u) << f << ": too small to hold a plot";
    EXPECT_TRUE(fs::exists(out / "figures" / (f + ".pdf"))) << f;
  }
  EXPECT_TRUE(fs::exists(out / "papers.md"));
  EXPECT_TRUE(fs::exists(out / "papers.tex"));
  if (run_shell("command -v pdflatex").status == 0) {
    EXPECT_TRUE(fs::exists(out / "papers.pdf")) << r.out;
  } else {
    EXPECT_NE(r.out.find("pdflatex not found"), std::string::npos) << r.out;
  }
  EXPECT_NE(r.out.find("no records of TetGen, Qhull"), std::string::npos) << r.out;

  // The cure comparison: a row per backend × strategy; outcome shares, medians recomputed here.
  const std::string provenance_commit =
      grid.records[0]["provenance"]["commit"].get<std::string>().substr(0, 12);
  for (const std::string family : {"uniform", "sphere", "contours"}) {
    const std::string md = slurp(out / "tables" / ("cure_" + family + ".md"));
    EXPECT_NE(md.find("Commit " + provenance_commit), std::string::npos) << md;
    EXPECT_NE(md.find(grid.records[0]["provenance"]["cpu"].get<std::string>()), std::string::npos) << md;
    bool any_dirty = false;
    for (const auto& rec : grid.records) any_dirty |= rec["provenance"]["dirty"].get<bool>();
    EXPECT_EQ(md.find("DIRTY") != std::string::npos, any_dirty) << md;
    for (const std::string b : {"floating", "adaptive"})
      for (const std::string s : {"none", "symbolic"}) {
        const auto rs = select(grid.records, family, b, s);
        const std::string row = row_of(md, {b, s, std::to_string(rs.size())});
        ASSERT_FALSE(row.empty()) << family << " " << b << "/" << s << " missing from\n" << md;
        for (const std::string outcome : {"valid-delaunay", "valid-not-delaunay", "invalid", "failed"}) {
          const auto k = column(md, outcome);
          int hits = 0;
          for (const auto& rec : rs) hits += rec["outcome"] == outcome;
          if (k == 999) {
            EXPECT_EQ(hits, 0) << outcome << " has runs but no column in\n" << md;
            continue;
          }
          EXPECT_EQ(cell(row, k), wilson_text(hits, static_cast<int>(rs.size()))) << outcome << "\n" << row;
        }
        std::vector<double> build, non_delaunay;
        for (const auto& rec : rs) {
          build.push_back(rec["seconds"]["build"].get<double>());
          if (!rec["check"].is_null())
            non_delaunay.push_back(rec["check"]["non_delaunay_faces"].get<double>());
        }
        EXPECT_EQ(cell(row, column(md, "build (s)")), format("%#.3g", median(build))) << row;
        if (!non_delaunay.empty()) {
          const double m = median(non_delaunay);
          EXPECT_EQ(cell(row, column(md, "non-Delaunay")),
                    m == std::floor(m) ? grouped(static_cast<long>(m)) : format("%.1f", m))
              << row;
        }
      }
    const std::string tex = slurp(out / "tables" / ("cure_" + family + ".tex"));
    EXPECT_NE(tex.find("\\toprule"), std::string::npos) << tex;
    EXPECT_NE(tex.find("\\caption{"), std::string::npos) << tex;
  }
  const std::string dirty_md = slurp(out / "tables" / "cure_lattice_sphere.md");
  EXPECT_NE(dirty_md.find("dirty tree: uncommitted changes"), std::string::npos) << dirty_md;
  EXPECT_NE(dirty_md.find("DIRTY"), std::string::npos) << dirty_md;
  EXPECT_NE(slurp(out / "tables" / "cure_lattice_sphere.tex").find("DIRTY"), std::string::npos);

  // Predicate stages: adaptive's share of insphere calls on spheres answered by its first stage.
  {
    double calls = 0, first = 0;
    for (const std::string s : {"none", "symbolic"})
      for (const auto& rec : select(grid.records, "sphere", "adaptive", s)) {
        calls += rec["predicates"]["insphere"]["calls"].get<double>();
        first += rec["predicates"]["insphere"]["stages"]["A"].get<double>();
      }
    const std::string md = slurp(out / "tables" / "stages_adaptive.md");
    const std::string row = row_of(md, {"sphere", "insphere", grouped(static_cast<long>(calls))});
    ASSERT_FALSE(row.empty()) << md;
    const double share = 100 * first / calls;
    EXPECT_EQ(cell(row, column(md, "A")),
              first == 0 ? "0" : (share >= 0.01 ? format("%.3g %%", share) : format("%.1e %%", share)))
        << row;
  }

  // Scaling: molar / CGAL from the bench row's medians.
  {
    const auto bench = json::parse(slurp(dir / "bench.json"));
    ASSERT_EQ(bench.size(), 1u);
    const double ratio =
        bench[0]["molar"]["median_seconds"].get<double>() / bench[0]["cgal"]["median_seconds"].get<double>();
    const std::string md = slurp(out / "tables" / "scaling.md");
    const std::string row = row_of(md, {"uniform", grouped(bench[0]["points"].get<long>())});
    ASSERT_FALSE(row.empty()) << md;
    EXPECT_EQ(cell(row, column(md, "molar / CGAL")), format("%.2f", ratio)) << row;
    EXPECT_EQ(cell(row, column(md, "CGAL (s)")),
              format("%#.3g", bench[0]["cgal"]["median_seconds"].get<double>()))
        << row;
  }

  // Failure maps: the wrong signs counted from the record's sign rows.
  {
    const std::string md = slurp(out / "tables" / "failure_maps.md");
    for (const std::string b : {"floating", "adaptive"}) {
      const auto m = json::parse(slurp(dir / ("map_" + b + ".jsonl")));
      long wrong = 0;
      for (std::size_t j = 0; j < m["signs"].size(); ++j) {
        const auto s = m["signs"][j].get<std::string>(), e = m["exact_signs"][j].get<std::string>();
        for (std::size_t i = 0; i < s.size(); ++i) wrong += s[i] != e[i];
      }
      if (b == "floating") {
        EXPECT_GT(wrong, 0);
      }
      EXPECT_EQ(wrong, m["disagreements"].get<long>());
      EXPECT_FALSE(row_of(md, {"orient2d", b, "64 × 64", grouped(wrong)}).empty())
          << b << " " << wrong << "\n"
          << md;
    }
  }

  // Bad input: the file and the line are named, exit code 2.
  std::ofstream(dir / "bad.jsonl") << json::parse(slurp(dir / "run0.json")).dump() << "\n{not json\n";
  const auto bad = run_shell(papers + " " + quote(dir / "bad.jsonl") + " -o " + quote(dir / "bad"));
  EXPECT_EQ(WEXITSTATUS(bad.status), 2) << bad.out;
  EXPECT_NE(bad.out.find("bad.jsonl:2:"), std::string::npos) << bad.out;
}

TEST(PapersRecords, TheToothFromItsRecordsAndMeshes) {
  MOLAR_NEED_TOOL(run_shell("/usr/bin/python3 -c 'import matplotlib, numpy, meshio'").status == 0,
                  "/usr/bin/python3 lacks matplotlib, numpy or meshio (python3-matplotlib, -numpy, -meshio)");
  const molar::test_support::TempDir dir;
  for (const std::string kind : {"enamel,dentine,pulp", "enamel"}) {
    const std::string name = kind == "enamel" ? "enamel" : "three";
    molar("mesh --materials " + kind + " --point-spacing 2 -o " + quote(dir / (name + ".vtu")) + " --stats " +
          quote(dir / (name + ".json")));
  }
  molar("slices phantom -o " + quote(dir / "slices.json"));
  const fs::path out = dir / "papers";
  const auto r = run_shell(papers + " " + quote(dir / "three.json") + " " + quote(dir / "enamel.json") + " " +
                           quote(dir / "three.vtu") + " " + quote(dir / "enamel.vtu") + " " +
                           quote(dir / "slices.json") + " -o " + quote(out) + " --no-pdf");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("no failure-map records"), std::string::npos) << r.out;
  const std::string md = slurp(out / "tables" / "tooth_table2.md");
  for (const std::string name : {"three", "enamel"}) {
    const auto d = json::parse(slurp(dir / (name + ".json")));
    long total = 0;
    for (const auto& [m, v] : d.at("materials").items()) total += v.at("tetrahedra").get<long>();
    const std::string label = name == "three" ? "phantom, three materials" : "phantom, enamel only";
    const std::string row = row_of(md, {label, "2.00"});
    ASSERT_FALSE(row.empty()) << md;
    EXPECT_EQ(cell(row, 5), grouped(total)) << row;
    EXPECT_NE(md.find("Commit " + d["provenance"]["commit"].get<std::string>().substr(0, 12)),
              std::string::npos);
  }
  for (const std::string t : {"tooth_quality", "tooth_points"})
    EXPECT_TRUE(fs::exists(out / "tables" / (t + ".tex"))) << t;
  for (const std::string f : {"mesh_cut", "enamel_only", "material_enamel", "material_dentine",
                              "material_pulp", "vertical_cut", "dihedral_angles"}) {
    const auto [w, h] = png_size(out / "figures" / "tooth" / (f + ".png"));
    EXPECT_GT(w, 300u) << f;
    EXPECT_GT(h, 300u) << f;
  }
  EXPECT_NE(slurp(out / "papers.md").find("figures/tooth/mesh_cut.png"), std::string::npos);
}

}  // namespace
