// Google Benchmark of the insertion order (spatial_sort.hpp): the BRIO order of 1M uniform points
// (experiments/families.hpp, seed 1) on 1, 2 and 4 threads, wall time (the parallel steps' threads
// are this process's). The permutation is the same for every count (tests/unit/spatial_sort_test).
#include <benchmark/benchmark.h>

#include "molar/experiments/families.hpp"
#include "molar/triangulation/spatial_sort.hpp"

namespace {

namespace tr = molar::triangulation;

void brio_order(benchmark::State& state) {
  static const tr::PointSet pts = molar::experiments::family("uniform", 1000000, 1);
  const auto threads = static_cast<unsigned>(state.range(0));
  for (auto _ : state) {
    const std::vector<tr::Index> order = tr::insertion_order(pts, tr::InsertionOrder::brio, 1, threads);
    benchmark::DoNotOptimize(order.data());
  }
  state.counters["ns_per_point"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * double(pts.size()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

}  // namespace

BENCHMARK(brio_order)->Arg(1)->Arg(2)->Arg(4)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
