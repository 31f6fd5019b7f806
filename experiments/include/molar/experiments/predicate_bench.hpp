#pragma once
/// \file predicate_bench.hpp
/// The timed loop of the predicate benchmarks, shared by `molar predicates bench` and the Google
/// Benchmark target (experiments/bench/): a cache-resident batch of calls (predicate_inputs.hpp)
/// visited in a long random order, each answer consumed by a branch.
///
/// Why a random order: swept in sequence, the same 4096 signs repeat every sweep and the branch
/// predictor learns them (floating orient3d measured 2.7 ns per call that way and 8.7 ns on 65 536
/// distinct calls), so a sequential sweep times the predictor's memory, not the predicate. The
/// Watson core never repeats a sign sequence and always branches on the answer.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "molar/experiments/predicate_inputs.hpp"
#include "molar/predicates/sign.hpp"
#include "molar/triangulation/random.hpp"

namespace molar::experiments {

/// Calls in one batch of inputs: small enough to stay in cache (≤ 480 KB for insphere), so the
/// timing is of the predicate, not of memory. Call indices are 16-bit.
inline constexpr std::size_t bench_batch = 4096;
/// Length of the random visiting order; the sign sequence repeats only after this many calls.
inline constexpr std::size_t bench_order_length = std::size_t{1} << 16;
/// Calls per timed chunk (`sweep_calls`).
inline constexpr std::size_t bench_chunk = 4096;
static_assert(bench_batch <= 65536 && bench_order_length % bench_chunk == 0);

/// bench_order_length indices in [0, bench_batch), uniformly random.
inline std::vector<std::uint16_t> bench_call_order(std::uint64_t seed) {
  triangulation::SplitMix64 rng(seed);
  std::vector<std::uint16_t> order(bench_order_length);
  for (auto& i : order) i = static_cast<std::uint16_t>(rng.below(bench_batch));
  return order;
}

/// Calls B's predicate p on the calls `in` + order[0..count) · doubles_per_call(p) and returns the
/// sum of the signs (`sum += sign` compiles to branches on the sign, as the Watson core's use does).
template <class B>
long sweep_calls(predicates::Predicate p, const double* in, const std::uint16_t* order, std::size_t count) {
  namespace pr = predicates;
  const std::size_t k = static_cast<std::size_t>(doubles_per_call(p));
  long sum = 0;
  switch (p) {
    case pr::Predicate::orient2d:
      for (std::size_t c = 0; c < count; ++c) {
        const double* a = in + order[c] * k;
        sum += pr::to_int(B::orient2d(a, a + 2, a + 4));
      }
      break;
    case pr::Predicate::incircle:
      for (std::size_t c = 0; c < count; ++c) {
        const double* a = in + order[c] * k;
        sum += pr::to_int(B::incircle(a, a + 2, a + 4, a + 6));
      }
      break;
    case pr::Predicate::orient3d:
      for (std::size_t c = 0; c < count; ++c) {
        const double* a = in + order[c] * k;
        sum += pr::to_int(B::orient3d(a, a + 3, a + 6, a + 9));
      }
      break;
    case pr::Predicate::insphere:
      for (std::size_t c = 0; c < count; ++c) {
        const double* a = in + order[c] * k;
        sum += pr::to_int(B::insphere(a, a + 3, a + 6, a + 9, a + 12));
      }
      break;
  }
  return sum;
}

/// `molar predicates bench`: every backend × predicate × input family, timed in `rounds` interleaved
/// rounds (every backend once per round, the fastest round counts — the usual defence against a
/// shared machine), with each backend's stage statistics.
struct PredicateTableOptions {
  std::uint64_t calls = 1u << 20;  ///< calls per cell
  double max_seconds = 1.0;        ///< a cell stops early after this long (the slow exact backend)
  std::uint64_t seed = 1;
  int rounds = 10;
};

/// Runs the table. `on_cell` receives each finished cell as JSON ({"predicate", "family",
/// "backends": {name: {"ns_per_call", "ratio_to_floating", "calls", "stats"}}}) and `progress` a
/// short status line while a cell is timed (may be empty). Returns the whole table as JSON.
nlohmann::json run_predicate_table(const PredicateTableOptions& o,
                                   const std::function<void(const nlohmann::json&)>& on_cell,
                                   const std::function<void(const std::string&)>& progress);

}  // namespace molar::experiments
