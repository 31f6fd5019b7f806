// The PredicateBackend concept (backend.hpp) and per-run, per-thread statistics (stats.hpp).
//
// - A test-only backend that wraps Exact and counts its calls satisfies the concept, and the same
//   backend with one member misspelt, or with a wrong parameter type, does not: a misspelt member
//   is a compile error where the concept is checked, not a member never called.
// - Statistics are per thread: a run on one thread does not see another thread's calls, and
//   StatsScope gives a run its own counts and merges them back into the thread's.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <string_view>
#include <thread>

#include "molar/predicates/adaptive.hpp"
#include "molar/predicates/backend.hpp"
#include "molar/predicates/backends.hpp"
#include "molar/predicates/coplanar.hpp"

namespace {

using namespace molar::predicates;

/// Exact, counting every call in its own thread-local sink.
struct CountingExact {
  static constexpr std::string_view name = "counting-exact";
  static constexpr std::string_view description = "test double: exact, counting every call";
  static constexpr bool is_exact = true;
  static constexpr StageNames stage_names{{"gmp"}, 1};
  static PredicateStats& stats() noexcept {
    static thread_local PredicateStats s;
    return s;
  }
  static Sign orient2d(const double* a, const double* b, const double* c) {
    return counted(Predicate::orient2d, Exact::orient2d(a, b, c));
  }
  static Sign incircle(const double* a, const double* b, const double* c, const double* d) {
    return counted(Predicate::incircle, Exact::incircle(a, b, c, d));
  }
  static Sign orient3d(const double* a, const double* b, const double* c, const double* d) {
    return counted(Predicate::orient3d, Exact::orient3d(a, b, c, d));
  }
  static Sign insphere(const double* a, const double* b, const double* c, const double* d, const double* e) {
    return counted(Predicate::insphere, Exact::insphere(a, b, c, d, e));
  }
  static Sign lifted_incircle(const double* a, const double* b, const double* c, const double* d, int i,
                              int j) {
    return counted(lifted_incircle_kind, Exact::lifted_incircle(a, b, c, d, i, j));
  }

 private:
  static Sign counted(Predicate p, Sign s) {
    record(stats(), p, 0, s);
    return s;
  }
};

/// One member misspelt (`insphere` as `in_sphere`): a generic caller that tested for `insphere`
/// with `requires` would silently never call it.
struct Broken {
  static constexpr std::string_view name = "broken";
  static constexpr std::string_view description = "test double: insphere misspelt";
  static constexpr bool is_exact = true;
  static constexpr StageNames stage_names{{"gmp"}, 1};
  static PredicateStats& stats() noexcept { return CountingExact::stats(); }
  static Sign orient2d(const double* a, const double* b, const double* c) { return Exact::orient2d(a, b, c); }
  static Sign incircle(const double* a, const double* b, const double* c, const double* d) {
    return Exact::incircle(a, b, c, d);
  }
  static Sign orient3d(const double* a, const double* b, const double* c, const double* d) {
    return Exact::orient3d(a, b, c, d);
  }
  static Sign in_sphere(const double* a, const double* b, const double* c, const double* d, const double* e) {
    return Exact::insphere(a, b, c, d, e);
  }
  static Sign lifted_incircle(const double* a, const double* b, const double* c, const double* d, int i,
                              int j) {
    return Exact::lifted_incircle(a, b, c, d, i, j);
  }
};
/// A wrong parameter type (float coordinates) and a wrong result type (int).
struct WrongSignature : CountingExact {
  static Sign orient2d(const float* a, const float* b, const float* c);
};
struct WrongResult : CountingExact {
  static int orient3d(const double* a, const double* b, const double* c, const double* d);
};
/// `is_exact` not a constant.
struct NotConstant : CountingExact {
  static inline bool is_exact = true;
};

static_assert(PredicateBackend<CountingExact>);
static_assert(!PredicateBackend<Broken>);
static_assert(!PredicateBackend<WrongSignature>);
static_assert(!PredicateBackend<WrongResult>);
static_assert(!PredicateBackend<NotConstant>);

const double a2[2] = {0, 0}, b2[2] = {1, 0}, c2[2] = {0, 1}, d2[2] = {0.25, 0.25};
const double a3[3] = {0, 0, 0}, b3[3] = {1, 0, 0}, c3[3] = {0, 1, 0}, d3[3] = {0, 0, 1},
             e3[3] = {0.25, 0.25, 0.25}, f3[3] = {0.2, 0.3, 0};

template <class B>
void five_calls() {
  B::orient2d(a2, b2, c2);
  B::incircle(a2, b2, c2, d2);
  B::orient3d(a3, b3, c3, d3);
  B::insphere(a3, b3, c3, d3, e3);
  coplanar_side_of_circle<B>(a3, b3, c3, f3);  // orient2d of the projection + lifted_incircle
}

TEST(PredicateBackendConcept, TestOnlyBackendCountsEveryKind) {
  StatsScope<CountingExact> scope;
  five_calls<CountingExact>();
  const auto& s = scope.counts();
  EXPECT_EQ(s.calls[0], 2u);  // one orient2d, one from the coplanar orientation
  for (int p = 1; p < counted_predicate_count; ++p) EXPECT_EQ(s.calls[p], 1u) << p;
  EXPECT_EQ(CountingExact::incircle(a2, b2, c2, d2), Sign::positive);
}

// Every backend counts lifted_incircle in its own row (it counted nothing before).
TEST(PredicateStatistics, EveryBackendCountsLiftedIncircle) {
  for_each_backend([]<class B>() {
    StatsScope<B> scope;
    five_calls<B>();
    EXPECT_EQ(scope.counts().calls[static_cast<int>(lifted_incircle_kind)], MOLAR_STATS ? 1u : 0u) << B::name;
    EXPECT_EQ(scope.counts().total_calls(), MOLAR_STATS ? 6u : 0u) << B::name;
  });
}

// A run's scope sees its own calls only, and gives them back to the thread's counts on exit.
TEST(PredicateStatistics, ScopesNestAndMerge) {
  if (!MOLAR_STATS) GTEST_SKIP() << "statistics compiled out";
  Adaptive::stats().reset();
  Adaptive::orient3d(a3, b3, c3, d3);
  {
    StatsScope<Adaptive> run;
    EXPECT_EQ(run.counts().total_calls(), 0u);
    Adaptive::orient3d(a3, b3, c3, d3);
    Adaptive::orient3d(a3, b3, c3, d3);
    {
      StatsScope<Adaptive> inner;
      Adaptive::insphere(a3, b3, c3, d3, e3);
      EXPECT_EQ(inner.counts().total_calls(), 1u);
    }
    EXPECT_EQ(run.counts().total_calls(), 3u);
  }
  EXPECT_EQ(Adaptive::stats().calls[static_cast<int>(Predicate::orient3d)], 3u);
  EXPECT_EQ(Adaptive::stats().total_calls(), 4u);
}

// Two threads count apart: neither sees the other's calls (with a process-global sink, the main
// thread would see the worker's 1000 calls, and concurrent updates would be a data race).
TEST(PredicateStatistics, ThreadsCountApart) {
  if (!MOLAR_STATS) GTEST_SKIP() << "statistics compiled out";
  StatsScope<Adaptive> run;
  Adaptive::orient2d(a2, b2, c2);
  PredicateStats worker_counts;
  std::thread worker([&] {
    StatsScope<Adaptive> worker_run;
    for (int i = 0; i < 1000; ++i) Adaptive::orient2d(a2, b2, c2);
    worker_counts = worker_run.counts();
  });
  worker.join();
  EXPECT_EQ(run.counts().total_calls(), 1u);
  EXPECT_EQ(worker_counts.total_calls(), 1000u);
  PredicateStats merged = run.counts();
  merged += worker_counts;
  EXPECT_EQ(merged.calls[static_cast<int>(Predicate::orient2d)], 1001u);
}

// The shortcuts of stage B are counted under their own names, apart from the expansion stage B.
TEST(PredicateStatistics, ShortcutsHaveTheirOwnStages) {
  if (!MOLAR_STATS) GTEST_SKIP() << "statistics compiled out";
  EXPECT_EQ(Adaptive::stage_names.names[5], "B-double");
  EXPECT_EQ(Adaptive::stage_names.names[6], "B-int128");
  StatsScope<Adaptive> run;
  // Exactly coplanar small integers: the double shortcut; the same times 2^20 + 1: 128-bit.
  const double p[4][3] = {{0, 0, 0}, {3, 1, 2}, {1, 2, 3}, {4, 3, 5}};
  double q[4][3];
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 3; ++k) q[i][k] = p[i][k] * 1048577.0;
  EXPECT_EQ(Adaptive::orient3d(p[0], p[1], p[2], p[3]), Sign::zero);
  EXPECT_EQ(Adaptive::orient3d(q[0], q[1], q[2], q[3]), Sign::zero);
  const auto& s = run.counts().stage[static_cast<int>(Predicate::orient3d)];
  EXPECT_EQ(s[5], 1u);
  EXPECT_EQ(s[6], 1u);
  EXPECT_EQ(s[1], 0u);
}

// Catches: stage W's FMA build (adaptive.cpp) computing anything but the plain build's value bit
// for bit — a contracted cross product, another order of evaluation, a wrong error term. Points a
// few ulps from a common sphere or circle (where stage W decides), with and without exact
// differences, at the magnitudes stage W is run at; hi and lo both compared.
TEST(StageW, TheFmaBuildIsThePlainOneBitForBit) {
  if (!adaptive_detail::stage_w_uses_fma()) GTEST_SKIP() << "this CPU has no FMA: one build only";
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto bits = [](double x) { return std::bit_cast<std::uint64_t>(x); };
  int compared = 0, nonzero = 0;
  // The calls that reach stage W: coordinates 0 or in [2^-156, 2^195) (adaptive.cpp's safe range
  // for insphere; outside it Dekker's products are not exact, and the call is rescaled first).
  for (int scale = -150; scale <= 190; scale += 8) {
    for (int i = 0; i < 400; ++i) {
      double x[15];
      const double centre[3] = {2 + unit(rng), 2 + unit(rng), 2 + unit(rng)};  // coordinates in [1, 4)
      const double radius = i % 4 == 0 ? 1e-6 : 1.0;  // close points: exact differences
      for (int q = 0; q < 5; ++q) {
        const double t = 6.283185307179586 * unit(rng), u = 2 * unit(rng) - 1, r = std::sqrt(1 - u * u);
        const double p[3] = {r * std::cos(t), r * std::sin(t), i % 2 ? u : 0.0};
        for (int k = 0; k < 3; ++k) {
          x[3 * q + k] = std::ldexp(centre[k] + radius * p[k], scale);
          if (unit(rng) < 0.5) x[3 * q + k] = std::nextafter(x[3 * q + k], 0.0);
        }
      }
      const auto plain = adaptive_detail::insphere_stage_w_value(x, x + 3, x + 6, x + 9, x + 12, false);
      const auto fused = adaptive_detail::insphere_stage_w_value(x, x + 3, x + 6, x + 9, x + 12, true);
      ASSERT_EQ(bits(plain.hi), bits(fused.hi)) << scale << " " << i;
      ASSERT_EQ(bits(plain.lo), bits(fused.lo)) << scale << " " << i;
      const auto plain2 = adaptive_detail::incircle_stage_w_value(x, x + 3, x + 6, x + 9, false);
      const auto fused2 = adaptive_detail::incircle_stage_w_value(x, x + 3, x + 6, x + 9, true);
      ASSERT_EQ(bits(plain2.hi), bits(fused2.hi)) << scale << " " << i;
      ASSERT_EQ(bits(plain2.lo), bits(fused2.lo)) << scale << " " << i;
      ++compared;
      nonzero += plain.lo != 0.0;
    }
  }
  EXPECT_GT(compared, 15000);
  EXPECT_GT(nonzero, 7500);  // the low words carry information: not a trivially equal zero
}

// Catches: the coplanar in-circle's small-integer shortcut taken where the double formula is not
// exact, or giving another sign than GMP. Four cocircular points of a tilted plane (c + i·u + j·v
// with u ⟂ v, |u| = |v|, (i, j) on the circle i² + j² = 25), and one off the circle, at scales s:
// differences below 2^12 take "B-double", larger ones GMP, and both agree with Exact.
TEST(PredicateStatistics, CoplanarInCircleOfSmallIntegersIsExactInDoubles) {
  if (!MOLAR_STATS) GTEST_SKIP() << "statistics compiled out";
  const int circle[4][2] = {{5, 0}, {3, 4}, {-4, 3}, {0, -5}};
  const double u[3] = {1, 2, 2}, v[3] = {2, 1, -2}, c[3] = {7, -3, 11};
  for (const double scale : {1.0, 16.0, 64.0, 1024.0, 65536.0}) {
    for (const int off : {0, 1}) {
      double p[4][3];
      for (int q = 0; q < 4; ++q) {
        const double i = circle[q][0] + (q == 3 ? off : 0), j = circle[q][1];
        for (int k = 0; k < 3; ++k) p[q][k] = c[k] + scale * (i * u[k] + j * v[k]);
      }
      StatsScope<Adaptive> run;
      const Sign a = Adaptive::lifted_incircle(p[0], p[1], p[2], p[3], 0, 1);
      EXPECT_EQ(a, Exact::lifted_incircle(p[0], p[1], p[2], p[3], 0, 1)) << scale << " " << off;
      if (off == 0) {
        EXPECT_EQ(a, Sign::zero) << scale;
      }
      const auto& s = run.counts().stage[static_cast<int>(lifted_incircle_kind)];
      if (off == 0) {  // an exact zero always falls through stage A; differences reach 36·scale
        const bool small = 36 * scale < 4096;
        EXPECT_EQ(s[5], small ? 1u : 0u) << scale;
        EXPECT_EQ(s[8], small ? 0u : 1u) << scale;
      }
    }
  }
}

}  // namespace
