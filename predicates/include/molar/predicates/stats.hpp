#pragma once
/// \file stats.hpp
/// Per-backend predicate statistics: how many calls, which stage answered each call, how many
/// answered zero. Counting follows Geogram's PCK (`log_invoke`, `log_exact`): plain counters that
/// compile to nothing when `MOLAR_STATS` is 0, so turning them off costs nothing.
///
/// Ownership. Each backend's sink `B::stats()` is *thread-local*: a run on one thread owns the
/// counts of that thread, with no synchronisation on the hot path, and parallel workers merge
/// theirs (`PredicateStats::operator+=`). A run brackets itself with `StatsScope<B>`, which starts
/// the thread's counts from zero, exposes the run's counts, and on exit adds them back to what the
/// thread had counted before, so nested and consecutive runs each see only their own calls.
///
/// Stage meaning per backend (`B::stage_names`): adaptive A/B/C/D as in Shewchuk (1997) §4.2, W,
/// the two integer shortcuts of stage B, the two exact paths for inputs outside the range where the
/// staged evaluation is exact, and "static", stage A with a bound computed once per run
/// (adaptive.hpp); `cgal` answers in one stage (only the total is observable from outside CGAL,
/// see cgal.hpp); floating and exact answer everything in stage 0.
#include <array>
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <string_view>

#include "molar/predicates/sign.hpp"

#ifndef MOLAR_STATS
#define MOLAR_STATS 1
#endif

namespace molar::predicates {

inline constexpr int max_stages = 10;

/// Counts per predicate kind (indexed by `Predicate`, `lifted_incircle_kind` included).
struct PredicateStats {
  std::array<std::uint64_t, counted_predicate_count> calls{};
  std::array<std::array<std::uint64_t, max_stages>, counted_predicate_count> stage{};
  std::array<std::uint64_t, counted_predicate_count> zeros{};

  void reset() noexcept { *this = PredicateStats{}; }
  PredicateStats& operator+=(const PredicateStats& o) noexcept;
  std::uint64_t total_calls() const noexcept;
};

/// Stage names of a backend, e.g. {"A","B","C","D"}; `count` of them used.
struct StageNames {
  std::array<std::string_view, max_stages> names{};
  int count = 1;
};

/// JSON form: {"backend": ..., "enabled": bool, "orient3d": {"calls": n, "zeros": z, "stages":
/// {"A": n, ...}}, ...}, one entry per counted kind (the four predicates and "lifted_incircle").
nlohmann::json to_json(const PredicateStats& s, std::string_view backend, const StageNames& stages);

/// The statistics of one run of backend `B` on this thread (see the file comment). On entry the
/// thread's counts are set aside and restarted from zero; `counts()` are the calls made since;
/// on exit they are added to the counts set aside. Not copyable: one scope, one run.
template <class B>
class StatsScope {
 public:
  StatsScope() noexcept : outer_(B::stats()) { B::stats().reset(); }
  ~StatsScope() { B::stats() += outer_; }
  StatsScope(const StatsScope&) = delete;
  StatsScope& operator=(const StatsScope&) = delete;

  /// The counts of this scope so far (of this thread).
  const PredicateStats& counts() const noexcept { return B::stats(); }

 private:
  PredicateStats outer_;
};

/// Records one answer. `stage` is the index of the stage that decided the sign.
inline void record(PredicateStats& s, Predicate p, int stage, Sign result) noexcept {
#if MOLAR_STATS
  const auto i = static_cast<int>(p);
  ++s.calls[i];
  ++s.stage[i][stage];
  s.zeros[i] += (result == Sign::zero);
#else
  (void)s;
  (void)p;
  (void)stage;
  (void)result;
#endif
}

}  // namespace molar::predicates
