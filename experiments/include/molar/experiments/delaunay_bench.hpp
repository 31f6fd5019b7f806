#pragma once
/// \file delaunay_bench.hpp
/// molar against CGAL on the same points in the same run (the speed and memory comparison the README
/// reports). Every measurement runs in a fresh child process that generates the points itself, so peak memory
/// is that run's alone; molar and CGAL alternate, and the median of the repetitions is reported.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace molar::experiments {

struct BenchCase {
  std::string family;  ///< a families.hpp family name
  std::size_t points;
};

struct BenchSide {
  std::vector<double> seconds;      ///< build time (wall) of each repetition
  std::vector<double> cpu_seconds;  ///< CPU time of each repetition (ordering + insertion)
  std::size_t peak_bytes = 0;       ///< largest peak RSS of the child
  std::size_t base_bytes = 0;       ///< RSS after generating the points, before building
  std::size_t tetrahedra = 0;
  int threads = 1;  ///< threads the build used (molar: 1 when its setup is sequential)
  double median() const;
  double cpu_median() const;
  /// Finite tetrahedra built per second of the median build time.
  double cells_per_second() const;
};

struct BenchRow {
  BenchCase c;
  std::size_t points = 0;  ///< actual count generated
  BenchSide molar, cgal;
};

/// Runs one case `repeat` times per side, alternating molar and CGAL. `molar_backend` and
/// `molar_strategy` select molar's combination (default adaptive/symbolic, brio order). `threads`: molar's
/// `--threads` and CGAL's (Parallel_tag with a lock grid when > 1 and built with TBB).
BenchRow bench_case(const BenchCase& c, int repeat, const std::string& molar_backend = "adaptive",
                    const std::string& molar_strategy = "symbolic", std::uint64_t seed = 1, int threads = 1);

nlohmann::json to_json(const BenchRow& r);
/// The table of the closing notes: family, points, molar s, CGAL s, ratio, cpu ratio, bytes/point for
/// both, memory ratio, million cells per second for both, and the threads of each side (molar/CGAL).
std::string format_table(const std::vector<BenchRow>& rows);

}  // namespace molar::experiments
