#include "molar/experiments/predicate_bench.hpp"

#include <algorithm>

#include "molar/predicates/backends.hpp"
#include "molar/triangulation/clock.hpp"

namespace molar::experiments {
namespace {

namespace pr = molar::predicates;

/// Times B's predicate p over the batch `in` visited in `order`, one chunk at a time and continuing
/// where the last chunk stopped, until `target` calls or `max_seconds` have passed (at least one
/// chunk). Returns ns per call; `done` receives the number of calls timed. The signs go to a
/// volatile sink, so no call can be optimized away; the inputs are run-time data.
template <class B>
double time_cell(pr::Predicate p, const std::vector<double>& in, const std::vector<std::uint16_t>& order,
                 std::uint64_t target, double max_seconds, std::uint64_t& done) {
  std::size_t next = 0;
  long sum = 0;
  const triangulation::Stopwatch clock;
  done = 0;
  double elapsed = 0;
  do {
    sum += sweep_calls<B>(p, in.data(), order.data() + next, bench_chunk);
    next = (next + bench_chunk) % order.size();
    done += bench_chunk;
    elapsed = clock.seconds();
  } while (done < target && elapsed < max_seconds);
  static volatile long sink;
  sink = sink + sum;
  return elapsed * 1e9 / static_cast<double>(done);
}

}  // namespace

nlohmann::json run_predicate_table(const PredicateTableOptions& o,
                                   const std::function<void(const nlohmann::json&)>& on_cell,
                                   const std::function<void(const std::string&)>& progress) {
  nlohmann::json cells = nlohmann::json::array();
  for (int pi = 0; pi < pr::predicate_count; ++pi) {
    const auto p = static_cast<pr::Predicate>(pi);
    for (auto f : input_families) {
      const auto in = make_calls(p, f, bench_batch, o.seed + 17 * pi + static_cast<int>(f));
      const auto order = bench_call_order(o.seed * 31 + 7 * pi + static_cast<int>(f));
      double ns[pr::backend_count];
      std::uint64_t done[pr::backend_count] = {};
      std::fill(std::begin(ns), std::end(ns), 1e300);
      pr::for_each_backend([&]<class B>() { B::stats().reset(); });
      for (int round = 0; round < o.rounds; ++round) {
        int bi = 0;
        pr::for_each_backend([&]<class B>() {
          if (progress)
            progress(std::string(pr::to_string(p)) + " " + std::string(to_string(f)) + " " +
                     std::string(B::name) + " round " + std::to_string(round + 1));
          std::uint64_t calls = 0;
          const double t = time_cell<B>(p, in, order, (o.calls + o.rounds - 1) / o.rounds,
                                        o.max_seconds / o.rounds, calls);
          ns[bi] = std::min(ns[bi], t);
          done[bi] += calls;
          ++bi;
        });
      }
      nlohmann::json backends = nlohmann::json::object();
      int bi = 0;
      pr::for_each_backend([&]<class B>() {
        backends[std::string(B::name)] = {
            {"ns_per_call", ns[bi]},
            {"ratio_to_floating", ns[bi] / ns[0]},
            {"calls", done[bi]},
            {"stats", pr::to_json(B::stats(), B::name, B::stage_names)[std::string(pr::to_string(p))]}};
        ++bi;
      });
      nlohmann::json cell = {
          {"predicate", pr::to_string(p)}, {"family", to_string(f)}, {"backends", backends}};
      if (on_cell) on_cell(cell);
      cells.push_back(std::move(cell));
    }
  }
  return {{"command", "predicates bench"},
          {"calls_target", o.calls},
          {"max_seconds_per_cell", o.max_seconds},
          {"batch", bench_batch},
          {"order_length", bench_order_length},
          {"rounds", o.rounds},
          {"time", "fastest round, ns per call"},
          {"seed", o.seed},
          {"stats_enabled", static_cast<bool>(MOLAR_STATS)},
          {"cells", cells}};
}

}  // namespace molar::experiments
