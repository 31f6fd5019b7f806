// The grid's peers on the same points as molar: CGAL's Delaunay_triangulation_3 (linked, as in
// `molar bench delaunay`), and TetGen and Qhull's qdelaunay as external commands. Each runs in its
// own isolated child under the cell's limits; molar's exact checker judges the peer's tetrahedra.
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "molar/experiments/grid.hpp"
#include "molar/experiments/isolation.hpp"
#include "molar/triangulation/checker.hpp"
#include "molar/triangulation/clock.hpp"

namespace molar::experiments {

namespace {

using triangulation::Outcome;
using triangulation::PointSet;
using triangulation::Tet;

/// A fresh scratch directory for one external run.
std::filesystem::path scratch_dir() {
  std::string tmpl = (std::filesystem::temp_directory_path() / "molar_peer_XXXXXX").string();
  if (!::mkdtemp(tmpl.data())) throw std::runtime_error("cannot create a scratch directory");
  return tmpl;
}

/// Tetrahedra as index quadruples from whitespace-separated text: `skip` leading numbers per line
/// (TetGen's tetrahedron number), then four vertex indices; the first line (a header) is skipped.
std::vector<Tet> parse_tets(const std::filesystem::path& file, int skip, std::size_t n, std::string& error) {
  std::ifstream in(file);
  std::vector<Tet> tets;
  std::string line;
  if (!std::getline(in, line)) {
    error = "no output file " + file.filename().string();
    return tets;
  }
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    long long x;
    for (int k = 0; k < skip; ++k) ls >> x;
    Tet t{};
    bool ok = true;
    for (int k = 0; k < 4; ++k) {
      long long v = -1;
      if (!(ls >> v) || v < 0 || static_cast<std::size_t>(v) >= n) ok = false;
      t[std::size_t(k)] = static_cast<triangulation::Index>(std::max(v, 0ll));
    }
    if (!ok) {
      error = "unreadable tetrahedron line in " + file.filename().string() + ": " + line;
      return {};
    }
    tets.push_back(t);
  }
  return tets;
}

/// The checker on a peer's tetrahedra, into the record.
void judge(RunRecord& rec, const PointSet& points, const std::vector<Tet>& tets, bool check) {
  rec.counts.tetrahedra = tets.size();
  if (!check) {
    rec.outcome = Outcome::unchecked;
    return;
  }
  const triangulation::Stopwatch clock;
  const auto report = triangulation::check_mesh(points, tets);
  rec.seconds.check = clock.seconds();
  rec.outcome = report.outcome;
  rec.check = report.counts;
  rec.counts.vertices = report.counts.vertices;
  rec.counts.duplicates = report.counts.duplicates;
}

RunRecord cgal_run(const Cell& cell, const PointSet& points, nlohmann::json& options) {
  options["command"] = "CGAL::Delaunay_triangulation_3<Epick> (range insertion, linked)";
  RunRecord rec;
  // The child builds, times, extracts the tetrahedra with input indices, checks, and sends a record.
  const IsolatedRun run = run_isolated(
      [&](std::string& payload) {
        using K = CGAL::Exact_predicates_inexact_constructions_kernel;
        using Vb = CGAL::Triangulation_vertex_base_with_info_3<triangulation::Index, K>;
        using Tds = CGAL::Triangulation_data_structure_3<Vb>;
        using DT = CGAL::Delaunay_triangulation_3<K, Tds>;
        try {
          std::vector<std::pair<K::Point_3, triangulation::Index>> p;
          p.reserve(points.size());
          for (std::size_t i = 0; i < points.size(); ++i)
            p.emplace_back(K::Point_3(points[i][0], points[i][1], points[i][2]),
                           static_cast<triangulation::Index>(i));
          const triangulation::Stopwatch clock;
          DT dt(p.begin(), p.end());
          RunRecord r;
          r.seconds.build = clock.seconds();
          r.seconds.build_cpu = clock.cpu_seconds();
          r.peak_rss_bytes = peak_rss_bytes();  // after the build, before the check
          std::vector<Tet> tets;
          tets.reserve(dt.number_of_finite_cells());
          for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c)
            tets.push_back(
                {c->vertex(0)->info(), c->vertex(1)->info(), c->vertex(2)->info(), c->vertex(3)->info()});
          r.counts.points = points.size();
          judge(r, points, tets, cell.options.check);
          payload = nlohmann::json(r).dump();
          return 0;
        } catch (const std::bad_alloc&) {
          payload = "out of memory";
          return 3;
        }
      },
      {cell.options.timeout_seconds, cell.options.memory_limit_mb});
  if (run.end == IsolatedRun::End::returned && run.exit_code == 0) {
    rec = nlohmann::json::parse(run.payload).get<RunRecord>();
  } else {
    record_abnormal_end(rec, run, "CGAL");
    rec.peak_rss_bytes = run.peak_rss_bytes;
  }
  rec.seconds.child = run.seconds;
  return rec;
}

/// An external command on the points written to `input`: the child redirects its output to files in
/// the scratch directory and execs the program; `seconds.build` is the command's wall time.
RunRecord external_run(const Cell& cell, const PointSet& points, nlohmann::json& options) {
  const bool tetgen = cell.tool == "tetgen";
  const std::filesystem::path dir = scratch_dir();
  const std::filesystem::path input = dir / (tetgen ? "points.node" : "points.txt");
  const std::filesystem::path output = tetgen ? dir / "points.1.ele" : dir / "tets.txt";
  {
    std::ofstream os(input);
    char buf[128];
    if (tetgen) {
      os << points.size() << " 3 0 0\n";
      for (std::size_t i = 0; i < points.size(); ++i) {
        std::snprintf(buf, sizeof buf, "%zu %.17g %.17g %.17g\n", i, points[i][0], points[i][1],
                      points[i][2]);
        os << buf;
      }
    } else {
      os << "3\n" << points.size() << "\n";
      for (std::size_t i = 0; i < points.size(); ++i) {
        std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g\n", points[i][0], points[i][1], points[i][2]);
        os << buf;
      }
    }
  }
  // TetGen: Delaunay tetrahedralisation of the points (no -p), quiet, no .node/.face/.edge output.
  // qdelaunay: triangulated output (Qt) of the Delaunay regions as vertex indices (i), and Qz (a point
  // at infinity, as SciPy passes in 3D), without which Qhull refuses cospherical input outright. Both run in
  // the scratch directory on relative names, so the recorded command is the same for every run.
  std::vector<std::string> argv = tetgen
                                      ? std::vector<std::string>{"tetgen", "-QNF", input.filename().string()}
                                      : std::vector<std::string>{"qdelaunay", "Qt",
                                                                 "Qz",        "i",
                                                                 "TI",        input.filename().string(),
                                                                 "TO",        output.filename().string()};
  std::string command;
  for (const auto& a : argv) command += (command.empty() ? "" : " ") + a;
  options["command"] = command;
  const std::string log = (dir / "log.txt").string();
  const IsolatedRun run = run_isolated(
      [&](std::string&) {
        if (::chdir(dir.c_str()) != 0) return 126;
        const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fd >= 0) {
          ::dup2(fd, 1);
          ::dup2(fd, 2);
          ::close(fd);
        }
        std::vector<char*> args;
        for (auto& a : argv) args.push_back(a.data());
        args.push_back(nullptr);
        ::execvp(args[0], args.data());
        return 127;  // not found
      },
      {cell.options.timeout_seconds, cell.options.memory_limit_mb});
  RunRecord rec;
  rec.counts.points = points.size();
  rec.seconds.build = run.seconds;
  rec.seconds.child = run.seconds;
  rec.peak_rss_bytes = run.peak_rss_bytes;
  if (run.end == IsolatedRun::End::returned && run.exit_code == 0) {
    std::string error;
    const std::vector<Tet> tets = parse_tets(output, tetgen ? 1 : 0, points.size(), error);
    if (!error.empty()) {
      rec.outcome = Outcome::failed;
      rec.failure = error;
    } else {
      judge(rec, points, tets, cell.options.check);
    }
  } else {
    record_abnormal_end(rec, run, argv[0]);
    if (run.end == IsolatedRun::End::returned && run.exit_code != 127) {
      std::ifstream in(log);
      std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      // The first line says why (the rest of Qhull's report carries a random run id).
      const auto start = text.find_first_not_of(" \n");
      if (start != std::string::npos)
        rec.failure += ": " + text.substr(start, text.find('\n', start) - start);
    }
  }
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  return rec;
}

}  // namespace

nlohmann::json run_peer_cell(const Cell& cell, const GridConfig&, PointSet points,
                             const std::string& recipe) {
  nlohmann::json options = {{"check", cell.options.check},
                            {"isolate", true},
                            {"timeout", cell.options.timeout_seconds},
                            {"memory_limit_mb", cell.options.memory_limit_mb}};
  RunRecord rec = cell.tool == "cgal" ? cgal_run(cell, points, options) : external_run(cell, points, options);
  rec.input = recipe;
  rec.counts.points = points.size();
  rec.provenance = current_provenance();
  nlohmann::json j = rec;
  j["options"] = options;
  j["predicates"] = nlohmann::json::object();
  j["strategy"] = nlohmann::json::object();
  return j;
}

}  // namespace molar::experiments
