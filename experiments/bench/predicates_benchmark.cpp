// Google Benchmark of the predicate backends: every backend × predicate × input family, on the same
// inputs and timed loop as `molar predicates bench` (experiments/predicate_bench.hpp). One iteration
// is one chunk of 4096 calls; the `ns_per_call` counter is the figure to compare, and
// `--benchmark_filter=orient3d/uniform` (for example) picks cells.
#include <benchmark/benchmark.h>

#include <string>

#include "molar/experiments/predicate_bench.hpp"
#include "molar/predicates/backends.hpp"

namespace {

namespace pr = molar::predicates;
namespace xp = molar::experiments;

template <class B>
void bench_cell(benchmark::State& state, pr::Predicate p, xp::InputFamily f) {
  const auto in = xp::make_calls(p, f, xp::bench_batch, 1 + 17 * static_cast<int>(p) + static_cast<int>(f));
  const auto order = xp::bench_call_order(31 + 7 * static_cast<int>(p) + static_cast<int>(f));
  std::size_t next = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(xp::sweep_calls<B>(p, in.data(), order.data() + next, xp::bench_chunk));
    next = (next + xp::bench_chunk) % order.size();
  }
  const auto calls = static_cast<double>(state.iterations()) * xp::bench_chunk;
  state.counters["ns_per_call"] =
      benchmark::Counter(calls, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

}  // namespace

int main(int argc, char** argv) {
  for (int pi = 0; pi < pr::predicate_count; ++pi) {
    const auto p = static_cast<pr::Predicate>(pi);
    for (auto f : xp::input_families)
      pr::for_each_backend([&]<class B>() {
        const std::string name =
            std::string(pr::to_string(p)) + "/" + std::string(xp::to_string(f)) + "/" + std::string(B::name);
        benchmark::RegisterBenchmark(name.c_str(), [p, f](benchmark::State& s) { bench_cell<B>(s, p, f); });
      });
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
