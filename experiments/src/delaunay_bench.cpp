#include "molar/experiments/delaunay_bench.hpp"

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#ifdef CGAL_LINKED_WITH_TBB
#include <CGAL/Delaunay_triangulation_cell_base_3.h>
#include <CGAL/Triangulation_data_structure_3.h>
#include <CGAL/Triangulation_vertex_base_3.h>
#include <tbb/global_control.h>
#endif
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "molar/experiments/families.hpp"
#include "molar/experiments/isolation.hpp"
#include "molar/experiments/run.hpp"
#include "molar/triangulation/clock.hpp"

namespace molar::experiments {
namespace {

std::size_t current_rss_bytes() {
  std::ifstream f("/proc/self/statm");
  std::size_t pages = 0, resident = 0;
  f >> pages >> resident;
  return resident * static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
}

/// One measurement in its own child process (isolation.hpp): the child generates the points,
/// builds, and sends what it measured as JSON; its peak RSS comes from wait4.
struct ChildResult {
  double seconds = 0;
  double cpu_seconds = 0;
  std::size_t base_bytes = 0;
  std::size_t tetrahedra = 0;
  std::size_t points = 0;
  int threads = 1;  ///< threads the build used
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ChildResult, seconds, cpu_seconds, base_bytes, tetrahedra, points, threads)

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

/// CGAL's range constructor: sequential, or with threads > 1 (and TBB) the Parallel_tag data structure
/// with its lock grid over the points' bounding box (CGAL's parallel_insertion example), on a TBB
/// arena of `threads`. Returns the finite cells and the threads used.
std::pair<std::size_t, int> cgal_build(const std::vector<K::Point_3>& p, int threads) {
#ifdef CGAL_LINKED_WITH_TBB
  if (threads > 1) {
    using Tds =
        CGAL::Triangulation_data_structure_3<CGAL::Triangulation_vertex_base_3<K>,
                                             CGAL::Delaunay_triangulation_cell_base_3<K>, CGAL::Parallel_tag>;
    using ParallelDt = CGAL::Delaunay_triangulation_3<K, Tds>;
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
    const CGAL::Bbox_3 box = CGAL::bbox_3(p.begin(), p.end());
    ParallelDt::Lock_data_structure locks(box, 50);
    ParallelDt dt(p.begin(), p.end(), &locks);
    return {dt.number_of_finite_cells(), threads};
  }
#endif
  (void)threads;
  CGAL::Delaunay_triangulation_3<K> dt(p.begin(), p.end());
  return {dt.number_of_finite_cells(), 1};
}

ChildResult run_child(const BenchCase& c, bool cgal, const std::string& backend, const std::string& strategy,
                      std::uint64_t seed, int threads, std::size_t& peak_bytes) {
  const IsolatedRun run = run_isolated(
      [&](std::string& payload) {
        ChildResult r{};
        triangulation::PointSet pts = family(c.family, c.points, seed);
        r.points = pts.size();
        if (cgal) {
          std::vector<K::Point_3> p;
          p.reserve(pts.size());
          for (std::size_t i = 0; i < pts.size(); ++i) p.emplace_back(pts[i][0], pts[i][1], pts[i][2]);
          triangulation::PointSet().xyz.swap(pts.xyz);
          r.base_bytes = current_rss_bytes();
          const triangulation::Stopwatch clock;
          const auto [cells, used] = cgal_build(p, threads);
          r.cpu_seconds = clock.cpu_seconds();
          r.seconds = clock.seconds();
          r.tetrahedra = cells;
          r.threads = used;
        } else {
          RunOptions o;  // the pipeline, unchecked: the bench times the build
          o.delaunay.predicates = backend;
          o.delaunay.strategy = strategy;
          o.delaunay.seed = seed;
          o.delaunay.threads = static_cast<unsigned>(threads);
          o.check = false;
          r.base_bytes = current_rss_bytes();
          const RunRecord rec = run_delaunay(std::move(pts), c.family, o);
          if (rec.outcome == triangulation::Outcome::failed) throw std::runtime_error(rec.failure);
          // CPU time of ordering + insertion, as CGAL's is of its constructor (which sorts and
          // inserts): the robust figure on a busy machine.
          r.cpu_seconds = rec.seconds.build_cpu;
          r.seconds = rec.seconds.build;
          r.tetrahedra = rec.counts.tetrahedra;
          r.threads = static_cast<int>(rec.counts.threads);
        }
        payload = nlohmann::json(r).dump();
        return 0;
      },
      {});
  if (run.end != IsolatedRun::End::returned || run.exit_code != 0)
    throw std::runtime_error("benchmark child failed for " + c.family + ": " + run.payload.substr(0, 300));
  peak_bytes = run.peak_rss_bytes;
  return nlohmann::json::parse(run.payload).get<ChildResult>();
}

}  // namespace

double median_of(std::vector<double> s) {
  if (s.empty()) return 0;
  std::sort(s.begin(), s.end());
  return s[s.size() / 2];
}
double BenchSide::median() const { return median_of(seconds); }
double BenchSide::cpu_median() const { return median_of(cpu_seconds); }
double BenchSide::cells_per_second() const {
  const double s = median();
  return s > 0 ? double(tetrahedra) / s : 0.0;
}

BenchRow bench_case(const BenchCase& c, int repeat, const std::string& backend, const std::string& strategy,
                    std::uint64_t seed, int threads) {
  BenchRow row;
  row.c = c;
  for (int k = 0; k < repeat; ++k)
    for (int side = 0; side < 2; ++side) {
      // Alternate which side goes first so drift on a shared machine hits both alike.
      const bool cgal = (side == 0) == (k % 2 == 1);
      std::size_t peak = 0;
      const ChildResult r = run_child(c, cgal, backend, strategy, seed, threads, peak);
      BenchSide& s = cgal ? row.cgal : row.molar;
      s.seconds.push_back(r.seconds);
      s.cpu_seconds.push_back(r.cpu_seconds);
      s.peak_bytes = std::max(s.peak_bytes, peak);
      s.base_bytes = r.base_bytes;
      s.tetrahedra = r.tetrahedra;
      s.threads = r.threads;
      row.points = r.points;
    }
  return row;
}

nlohmann::json to_json(const BenchRow& r) {
  auto side = [&](const BenchSide& s) {
    return nlohmann::json{{"seconds", s.seconds},
                          {"median_seconds", s.median()},
                          {"cpu_seconds", s.cpu_seconds},
                          {"median_cpu_seconds", s.cpu_median()},
                          {"peak_rss_bytes", s.peak_bytes},
                          {"base_rss_bytes", s.base_bytes},
                          {"bytes_per_point", r.points ? double(s.peak_bytes) / double(r.points) : 0.0},
                          {"tetrahedra", s.tetrahedra},
                          {"cells_per_second", s.cells_per_second()},
                          {"threads", s.threads}};
  };
  return {{"family", r.c.family},
          {"points", r.points},
          {"molar", side(r.molar)},
          {"cgal", side(r.cgal)},
          {"time_ratio", r.cgal.median() > 0 ? r.molar.median() / r.cgal.median() : 0.0},
          {"cpu_ratio", r.cgal.cpu_median() > 0 ? r.molar.cpu_median() / r.cgal.cpu_median() : 0.0},
          {"memory_ratio", r.cgal.peak_bytes ? double(r.molar.peak_bytes) / double(r.cgal.peak_bytes) : 0.0},
          {"provenance", current_provenance_json()}};  // papers/ names it in its captions
}

std::string format_table(const std::vector<BenchRow>& rows) {
  std::ostringstream os;
  char line[256];
  std::snprintf(line, sizeof line, "%-10s %9s %9s %9s %7s %9s %10s %10s %7s %10s %10s %7s\n", "family",
                "points", "molar s", "CGAL s", "ratio", "cpu ratio", "molar B/pt", "CGAL B/pt", "mem",
                "molar Mc/s", "CGAL Mc/s", "threads");
  os << line;
  for (const auto& r : rows) {
    const double n = double(std::max<std::size_t>(r.points, 1));
    const std::string threads = std::to_string(r.molar.threads) + "/" + std::to_string(r.cgal.threads);
    std::snprintf(
        line, sizeof line, "%-10s %9zu %9.3f %9.3f %7.3f %9.3f %10.0f %10.0f %7.3f %10.3f %10.3f %7s\n",
        r.c.family.c_str(), r.points, r.molar.median(), r.cgal.median(), r.molar.median() / r.cgal.median(),
        r.molar.cpu_median() / r.cgal.cpu_median(), double(r.molar.peak_bytes) / n,
        double(r.cgal.peak_bytes) / n, double(r.molar.peak_bytes) / double(r.cgal.peak_bytes),
        1e-6 * r.molar.cells_per_second(), 1e-6 * r.cgal.cells_per_second(), threads.c_str());
    os << line;
  }
  return os.str();
}

}  // namespace molar::experiments
