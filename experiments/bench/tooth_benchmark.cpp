// Google Benchmark of the contour stages whose cost used to blow up: the closed B-spline fit (a
// dense m × m normal matrix: a 4000-vertex circle took 6.2 s, 20 000 vertices ended in bad_alloc)
// and the contour-crossing check of `slices check` (pairwise edges: two concentric 200k-vertex
// contours took 29.5 s). Both are now O(n log n) or better; these cells measure it from 10^3 to
// 10^6 vertices. Run: build/release/experiments/tooth_benchmark (--benchmark_filter=fit for one).
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "molar/tooth/bspline.hpp"
#include "molar/tooth/slices.hpp"

namespace {

namespace tooth = molar::tooth;

/// n vertices on a circle of radius r, counter-clockwise.
std::vector<tooth::Point2> circle(std::size_t n, double r) {
  std::vector<tooth::Point2> pts(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
    pts[i] = {r * std::cos(t), r * std::sin(t)};
  }
  return pts;
}

/// The worst case for the fit: vertices 0.25 mm apart, so there are as many control points as
/// vertices (m = n, the size the dense solve choked on).
void fit_circle(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto pts = circle(n, 0.25 * static_cast<double>(n) / (2 * std::numbers::pi));
  std::size_t controls = 0;
  for (auto _ : state) {
    const tooth::ContourFit fit = tooth::fit_contour(pts);
    controls = fit.pieces.front().spans;
    benchmark::DoNotOptimize(tooth::resample_contour(fit, 0.25));
  }
  state.counters["controls"] = static_cast<double>(controls);
  state.SetComplexityN(state.range(0));
}

/// Two concentric contours of n vertices each (dentine around pulp), validated as `slices check`
/// does: closure, simplicity (CGAL::is_simple_2), crossings (the sweep) and nesting.
void check_concentric(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  tooth::SliceSet set;
  set.slices.push_back(
      {0.0, {{tooth::Boundary::dentine, circle(n, 5.0)}, {tooth::Boundary::pulp, circle(n, 4.99)}}});
  for (auto _ : state) tooth::validate_slices(set, "bench");
  state.SetComplexityN(state.range(0));
}

}  // namespace

BENCHMARK(fit_circle)->RangeMultiplier(10)->Range(1000, 1000000)->Unit(benchmark::kMillisecond)->Complexity();
BENCHMARK(check_concentric)
    ->RangeMultiplier(10)
    ->Range(1000, 1000000)
    ->Unit(benchmark::kMillisecond)
    ->Complexity();

BENCHMARK_MAIN();
