// Google Benchmark of the contour stages whose cost used to blow up: the closed B-spline fit (a
// dense m × m normal matrix: a 4000-vertex circle took 6.2 s, 20 000 vertices ended in bad_alloc)
// and the contour-crossing check of `slices check` (pairwise edges: two concentric 200k-vertex
// contours took 29.5 s). Both are now O(n log n) or better; these cells measure it from 10^3 to
// 10^6 vertices. Run: build/release/experiments/tooth_benchmark (--benchmark_filter=fit for one).
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "molar/tooth/bspline.hpp"
#include "molar/tooth/quality.hpp"
#include "molar/tooth/slices.hpp"
#include "molar/triangulation/random.hpp"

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

/// The quality report (tooth/quality.hpp) of a jittered grid of k³ cubes split into 6 tetrahedra each
/// (Kuhn subdivision), labelled by layer into the three tissues: n = 6k³ tetrahedra.
void quality_report(benchmark::State& state) {
  const auto k = static_cast<std::uint32_t>(std::cbrt(static_cast<double>(state.range(0)) / 6.0));
  molar::triangulation::SplitMix64 rng(3);
  tooth::MaterialMesh m;
  const std::uint32_t s = k + 1;
  for (std::uint32_t z = 0; z < s; ++z)
    for (std::uint32_t y = 0; y < s; ++y)
      for (std::uint32_t x = 0; x < s; ++x)
        m.mesh.points.push_back(x + 0.2 * rng.symmetric(), y + 0.2 * rng.symmetric(),
                                z + 0.2 * rng.symmetric());
  auto id = [s](std::uint32_t x, std::uint32_t y, std::uint32_t z) { return (z * s + y) * s + x; };
  // The six tetrahedra of a cube around its diagonal 0 → 7 (corner bits x, y, z), each positive.
  constexpr std::array<std::array<int, 4>, 6> kuhn{
      {{0, 1, 3, 7}, {0, 3, 2, 7}, {0, 2, 6, 7}, {0, 6, 4, 7}, {0, 4, 5, 7}, {0, 5, 1, 7}}};
  for (std::uint32_t z = 0; z < k; ++z)
    for (std::uint32_t y = 0; y < k; ++y)
      for (std::uint32_t x = 0; x < k; ++x)
        for (const auto& t : kuhn) {
          molar::triangulation::Tet tet;
          for (int i = 0; i < 4; ++i)
            tet[i] = id(x + (t[i] & 1), y + ((t[i] >> 1) & 1), z + ((t[i] >> 2) & 1));
          m.mesh.tets.push_back(tet);
          m.mesh.labels.push_back(1 + static_cast<int>(3 * z / k));
        }
  for (auto _ : state) benchmark::DoNotOptimize(tooth::quality(m));
  state.counters["tets"] = static_cast<double>(m.tet_count());
  state.SetComplexityN(static_cast<std::int64_t>(m.tet_count()));
}

}  // namespace

BENCHMARK(quality_report)
    ->RangeMultiplier(10)
    ->Range(10000, 1000000)
    ->Unit(benchmark::kMillisecond)
    ->Complexity();
BENCHMARK(fit_circle)->RangeMultiplier(10)->Range(1000, 1000000)->Unit(benchmark::kMillisecond)->Complexity();
BENCHMARK(check_concentric)
    ->RangeMultiplier(10)
    ->Range(1000, 1000000)
    ->Unit(benchmark::kMillisecond)
    ->Complexity();

BENCHMARK_MAIN();
