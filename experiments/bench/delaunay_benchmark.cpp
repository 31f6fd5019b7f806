// Google Benchmark of insertion per point: molar's adaptive/symbolic build (ordering + insertion +
// extraction, through the registry as the command line runs it) and CGAL's Delaunay_triangulation_3
// (Epick, range constructor) on the same fixed point sets: families uniform, sphere, grid and contours
// of experiments/families.hpp, seed 1, 100000 points. The `ns_per_point` counter is the figure to
// compare between the two (`--benchmark_filter=uniform` picks one family); `molar bench delaunay`
// gives the same comparison at 1M points with each side in its own process and its peak memory.
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "molar/degeneracy/registry.hpp"
#include "molar/experiments/families.hpp"

namespace {

namespace tr = molar::triangulation;
constexpr std::size_t bench_points = 100000;

void per_point(benchmark::State& state, std::size_t n) {
  state.counters["ns_per_point"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * double(n),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void molar_build(benchmark::State& state, const std::string& family) {
  const tr::PointSet pts = molar::experiments::family(family, bench_points, 1);
  tr::DelaunayOptions o;  // adaptive/symbolic, brio, ghost hull: the defaults of molar delaunay
  std::size_t tets = 0;
  for (auto _ : state) {
    const tr::DelaunayResult r = molar::degeneracy::triangulate(pts, o);
    tets = r.tets.size();
    benchmark::DoNotOptimize(tets);
  }
  per_point(state, pts.size());
  state.counters["tets_per_point"] = double(tets) / double(pts.size());
}

void cgal_build(benchmark::State& state, const std::string& family) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  const tr::PointSet pts = molar::experiments::family(family, bench_points, 1);
  std::vector<K::Point_3> p;
  p.reserve(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) p.emplace_back(pts[i][0], pts[i][1], pts[i][2]);
  std::size_t tets = 0;
  for (auto _ : state) {
    const CGAL::Delaunay_triangulation_3<K> dt(p.begin(), p.end());
    tets = dt.number_of_finite_cells();
    benchmark::DoNotOptimize(tets);
  }
  per_point(state, pts.size());
  state.counters["tets_per_point"] = double(tets) / double(pts.size());
}

}  // namespace

int main(int argc, char** argv) {
  for (const std::string f : {"uniform", "sphere", "grid", "contours"}) {
    benchmark::RegisterBenchmark(("delaunay/" + f + "/molar").c_str(), [f](benchmark::State& s) {
      molar_build(s, f);
    })->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("delaunay/" + f + "/cgal").c_str(), [f](benchmark::State& s) {
      cgal_build(s, f);
    })->Unit(benchmark::kMillisecond);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
