// adaptive's static filter (adaptive.hpp, "the static filter"): stage A's bound evaluated once at
// the run's largest differences, and the Watson core's box of every point a run's predicates see.
// Each test names the wrong behaviour it would catch.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>
#include <numeric>
#include <vector>

#include "molar/degeneracy/cure_support.hpp"
#include "molar/degeneracy/symbolic.hpp"
#include "molar/experiments/families.hpp"
#include "molar/predicates/backends.hpp"
#include "molar/predicates/exact.hpp"
#include "molar/triangulation/random.hpp"
#include "molar/triangulation/watson.hpp"

namespace {

using namespace molar;
using predicates::Adaptive;
using predicates::Sign;
namespace ad = predicates::adaptive_detail;

/// The stage-A bound of one orient3d or insphere call (what |det| is tested against).
double orient3d_call_bound(const double* a, const double* b, const double* c, const double* d) {
  double det, permanent, bound;
  ad::orient3d_terms<true>(a, b, c, d, det, permanent, bound);
  return bound;
}
double insphere_call_bound(const double* a, const double* b, const double* c, const double* d,
                           const double* e) {
  double det, permanent, bound;
  ad::insphere_terms<true>(a, b, c, d, e, det, permanent, bound);
  return bound;
}

/// Extents of the axes over n points.
std::array<double, 3> extents(const double* x, int n) {
  std::array<double, 3> lo, hi;
  lo.fill(std::numeric_limits<double>::infinity());
  hi.fill(-std::numeric_limits<double>::infinity());
  for (int q = 0; q < n; ++q)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], x[3 * q + k]);
      hi[k] = std::max(hi[k], x[3 * q + k]);
    }
  return {hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]};
}

// Catches: a static bound that is not stage A's bound term for term (a term dropped, a constant
// changed, another order of evaluation). With e at one corner of a box and a, b, c, d at the
// opposite one, every difference of the call is the box's extent on its axis, so the call's bound
// is the static bound's expression at the same values: they must be equal, not merely close.
TEST(StaticFilter, CornerCallsMeetTheStaticBoundExactly) {
  triangulation::SplitMix64 rng(11);
  for (int scale : {-1074, -1000, -600, -200, -30, 0, 30, 200, 500}) {
    for (int i = 0; i < 50; ++i) {
      double lo[3], hi[3];
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::ldexp(rng.uniform() - 0.5, scale);
        hi[k] = lo[k] + std::ldexp(rng.uniform(), scale);
      }
      const double x = hi[0] - lo[0], y = hi[1] - lo[1], z = hi[2] - lo[2];
      const auto f = Adaptive::static_filter(x, y, z);
      EXPECT_EQ(insphere_call_bound(hi, hi, hi, hi, lo), f.insphere) << scale;
      EXPECT_EQ(orient3d_call_bound(hi, hi, hi, lo), f.orient3d) << scale;
      EXPECT_EQ(f.insphere, ad::insphere_static_bound(x, y, z));
    }
  }
}

// Catches: a static bound below some call's bound for points inside the box (a missing
// monotonicity step, the extents taken per point instead of per axis, the box not holding a point
// on its boundary). Points are drawn in the box, a third of the coordinates on its faces, at every
// magnitude.
TEST(StaticFilter, EveryCallInTheBoxHasABoundBelowTheStaticOne) {
  triangulation::SplitMix64 rng(5);
  int finite = 0;
  for (int scale = -1074; scale <= 1000; scale += 37) {
    for (int i = 0; i < 200; ++i) {
      double x[15];
      for (double& c : x) {
        const double u = rng.uniform();
        c = std::ldexp(u < 1.0 / 6 ? 0.0 : u < 1.0 / 3 ? 1.0 : rng.uniform(), scale);
      }
      const auto ext = extents(x, 5);
      const auto f = Adaptive::static_filter(ext[0], ext[1], ext[2]);
      // An infinite or NaN static bound passes nothing (NonFiniteExtentsPassNothing); a finite one
      // must bound the call's, which is then finite too (EXPECT_LE fails on NaN).
      if (std::isfinite(f.insphere)) {
        EXPECT_LE(insphere_call_bound(x, x + 3, x + 6, x + 9, x + 12), f.insphere) << scale;
        ++finite;
      }
      if (std::isfinite(f.orient3d)) {
        EXPECT_LE(orient3d_call_bound(x, x + 3, x + 6, x + 9), f.orient3d) << scale;
        ++finite;
      }
    }
  }
  EXPECT_GT(finite, 10000);
}

#ifdef MOLAR_INSPHERE_PAIRS
// Catches: a two-lane determinant, permanent or bound that is not stage A's bit for bit (an
// operation in another order, a sign handled differently, a swapped lane): the filter's soundness
// is about the determinant, and the fallback's stage A certifies by the bound and hands the
// permanent to the later stages.
// Random coordinates at every magnitude with zeros, ones and equal coordinates mixed in, signed
// zeros, near-cospherical calls, and infinities; NaN results must agree on being NaN (a negated
// NaN operand may flip the result's sign bit: no sign is read from a NaN).
TEST(StaticFilter, TheTwoLaneDeterminantAndBoundAreStageAsBitForBit) {
  triangulation::SplitMix64 rng(11);
  const auto same = [](double x, double y) {
    return (std::isnan(x) && std::isnan(y)) ||
           std::bit_cast<std::uint64_t>(x) == std::bit_cast<std::uint64_t>(y);
  };
  const double specials[] = {0.0,
                             -0.0,
                             1.0,
                             -1.0,
                             std::numeric_limits<double>::infinity(),
                             -std::numeric_limits<double>::infinity(),
                             std::numeric_limits<double>::denorm_min(),
                             std::numeric_limits<double>::max()};
  int compared = 0, nonzero = 0;
  for (int scale = -1074; scale <= 1020; scale += 23) {
    for (int i = 0; i < 300; ++i) {
      double x[15];
      for (double& c : x) {
        const double u = rng.uniform();
        c = u < 0.02   ? specials[rng.below(std::size(specials))]
            : u < 0.12 ? std::ldexp(1.0, scale)
                       : std::ldexp(rng.uniform() - 0.5, scale);
      }
      if (i % 3 == 0) {  // near-cospherical: five points of a sphere, rounded
        for (int k = 0; k < 5; ++k) {
          const double t = rng.uniform() * 6.283185307179586, h = 2 * rng.uniform() - 1;
          const double r = std::sqrt(1 - h * h);
          x[3 * k] = std::ldexp(r * std::cos(t), scale);
          x[3 * k + 1] = std::ldexp(r * std::sin(t), scale);
          x[3 * k + 2] = std::ldexp(h, scale);
        }
      }
      double det, permanent, bound;
      ad::insphere_terms<true>(x, x + 3, x + 6, x + 9, x + 12, det, permanent, bound);
      const double pairs = ad::insphere_det_pairs(x, x + 3, x + 6, x + 9, x + 12);
      ASSERT_TRUE(same(det, pairs)) << scale << " " << i << ": " << det << " vs " << pairs;
      double pairs_bound;
      const double pairs_permanent =
          ad::insphere_permanent_pairs(x, x + 3, x + 6, x + 9, x + 12, pairs_bound);
      ASSERT_TRUE(same(permanent, pairs_permanent))
          << scale << " " << i << ": " << permanent << " vs " << pairs_permanent;
      ASSERT_TRUE(same(bound, pairs_bound)) << scale << " " << i << ": " << bound << " vs " << pairs_bound;
      ++compared;
      nonzero += std::isfinite(det) && det != 0.0;
    }
  }
  EXPECT_GT(compared, 25000);
  EXPECT_GT(nonzero, 4000);  // finite and nonzero: the scales from about 2^-200 to 2^200
}
#endif

// Catches: a filtered call that decides a sign stage A would not (the filter's claim), or a sign
// other than the exact one. Near-cospherical and near-coplanar calls (a unit sphere's points, each
// moved by a few ulps; four points of a plane and one moved), where many calls fall through; each
// passes the filter only where the plain call answers in stage A, and every answer is exact.
TEST(StaticFilter, FilteredCallsPassStageAAndAreExact) {
  triangulation::SplitMix64 rng(9);
  std::uint64_t passed = 0, fell_through = 0;
  const auto stage = [](predicates::Predicate p, int s) {
    return Adaptive::stats().stage[static_cast<int>(p)][s];
  };
  for (int i = 0; i < 20000; ++i) {
    double x[15];
    for (int q = 0; q < 5; ++q) {
      const double t = 6.283185307179586 * rng.uniform(), u = 2 * rng.uniform() - 1;
      const double r = std::sqrt(1 - u * u);
      x[3 * q] = r * std::cos(t);
      x[3 * q + 1] = r * std::sin(t);
      x[3 * q + 2] = u;
      if (i % 2) x[3 * q + 2] = 0.25;  // coplanar: orient3d near zero
      for (int k = 0; k < 3; ++k)
        x[3 * q + k] = std::nextafter(x[3 * q + k], rng.uniform() < 0.5 ? -2.0 : 2.0);
    }
    const auto ext = extents(x, 5);
    const auto f = Adaptive::static_filter(ext[0], ext[1], ext[2]);
    predicates::StatsScope<Adaptive> scope;
    using P = predicates::Predicate;
    const Sign s = Adaptive::insphere(x, x + 3, x + 6, x + 9, x + 12, f);
    const bool static_insphere = stage(P::insphere, ad::stage_static) == 1;
    const Sign o = Adaptive::orient3d(x, x + 3, x + 6, x + 9, f);
    const bool static_orient = stage(P::orient3d, ad::stage_static) == 1;
    ASSERT_EQ(s, predicates::Exact::insphere(x, x + 3, x + 6, x + 9, x + 12)) << i;
    ASSERT_EQ(o, predicates::Exact::orient3d(x, x + 3, x + 6, x + 9)) << i;
    const auto a_insphere = stage(P::insphere, ad::stage_a);
    Adaptive::insphere(x, x + 3, x + 6, x + 9, x + 12);
    if (static_insphere) {
      ASSERT_EQ(stage(P::insphere, ad::stage_a), a_insphere + 1) << i;
    }
    const auto a_orient = stage(P::orient3d, ad::stage_a);
    Adaptive::orient3d(x, x + 3, x + 6, x + 9);
    if (static_orient) {
      ASSERT_EQ(stage(P::orient3d, ad::stage_a), a_orient + 1) << i;
    }
    passed += static_insphere + static_orient;
    fell_through += !static_insphere + !static_orient;
  }
  // Both paths taken, or the test says nothing about one of them.
  EXPECT_GT(passed, 1000u);
  EXPECT_GT(fell_through, 1000u);
}

// Catches: a filter that passes what it cannot certify. An infinite, NaN or overflowing extent
// must leave every call to the staged evaluation.
TEST(StaticFilter, NonFiniteExtentsPassNothing) {
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  for (const auto& e : {std::array{inf, 1.0, 1.0}, std::array{1.0, nan, 1.0}, std::array{1e300, 1e300, 1e300},
                        std::array{inf, 0.0, 1.0}}) {
    const auto f = Adaptive::static_filter(e[0], e[1], e[2]);
    EXPECT_FALSE(std::isfinite(f.insphere)) << e[0] << " " << e[1];  // ∞ or NaN: |det| − bound ≥ 0 fails
    EXPECT_FALSE(std::isfinite(f.orient3d)) << e[0] << " " << e[1];
  }
}

// Catches: the exact case of the filter (integer coordinates) granted past the extents where
// stage A's double tree stays exact (2^9 for insphere, 2^16 for orient3d, adaptive.hpp), or
// granted without the integer flag.
TEST(StaticFilter, IntegerBoxesBelowTheExactBitsHaveABoundOfZero) {
  const auto f = Adaptive::static_filter(511, 511, 511, true);
  EXPECT_EQ(f.insphere, 0.0);
  EXPECT_EQ(f.orient3d, 0.0);
  const auto g = Adaptive::static_filter(1, 512, 1, true);
  EXPECT_EQ(g.insphere, ad::insphere_static_bound(1, 512, 1));
  EXPECT_GT(g.insphere, 0.0);
  EXPECT_EQ(g.orient3d, 0.0);
  const auto h = Adaptive::static_filter(65535, 3, 65535, true);
  EXPECT_EQ(h.orient3d, 0.0);
  EXPECT_EQ(Adaptive::static_filter(3, 3, 65536, true).orient3d, ad::orient3d_static_bound(3, 3, 65536));
  const auto fractional = Adaptive::static_filter(511, 511, 511, false);
  EXPECT_EQ(fractional.insphere, ad::insphere_static_bound(511, 511, 511));
  EXPECT_EQ(fractional.orient3d, ad::orient3d_static_bound(511, 511, 511));
  for (const double nan_or_inf :
       {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()}) {
    const auto n = Adaptive::static_filter(nan_or_inf, 1, 1, true);
    EXPECT_FALSE(std::isfinite(n.insphere));
    EXPECT_FALSE(std::isfinite(n.orient3d));
  }
}

// Catches: an exact-case answer other than the exact sign, zeros above all. Integer points in a
// box of extents 511 (far from the origin: only the differences must be small), a third of the
// calls exactly cospherical (five points of the lattice sphere x² + y² + z² = 2925, shifted)
// or coplanar; every call is answered by the filter and agrees with Exact.
TEST(StaticFilter, IntegerCallsInASmallBoxAreExactZerosIncluded) {
  triangulation::SplitMix64 rng(17);
  const auto sphere = experiments::lattice_sphere(3 * 3 * 5 * 5 * 13);  // radius ≈ 54: extents < 110
  ASSERT_GT(sphere.size(), 50u);
  const double origin[3] = {1e9, -4e6, 255};
  const auto f = Adaptive::static_filter(511, 511, 511, true);
  int zeros = 0;
  for (int i = 0; i < 30000; ++i) {
    double x[15];
    for (int q = 0; q < 5; ++q) {
      if (i % 3 == 0) {
        const double* p = sphere[rng.below(sphere.size())];
        for (int k = 0; k < 3; ++k) x[3 * q + k] = origin[k] + p[k];
      } else {
        for (int k = 0; k < 3; ++k) x[3 * q + k] = origin[k] + static_cast<double>(rng.below(512));
        if (i % 3 == 1) x[3 * q + 2] = origin[2];  // coplanar: orient3d zero
      }
    }
    predicates::StatsScope<Adaptive> scope;
    const Sign s = Adaptive::insphere(x, x + 3, x + 6, x + 9, x + 12, f);
    const Sign o = Adaptive::orient3d(x, x + 3, x + 6, x + 9, f);
    ASSERT_EQ(s, predicates::Exact::insphere(x, x + 3, x + 6, x + 9, x + 12)) << i;
    ASSERT_EQ(o, predicates::Exact::orient3d(x, x + 3, x + 6, x + 9)) << i;
    if (MOLAR_STATS) {
      ASSERT_EQ(scope.counts().stage[static_cast<int>(predicates::Predicate::insphere)][ad::stage_static],
                1u);
      ASSERT_EQ(scope.counts().stage[static_cast<int>(predicates::Predicate::orient3d)][ad::stage_static],
                1u);
    }
    zeros += (s == Sign::zero) + (o == Sign::zero);
  }
  EXPECT_GT(zeros, 5000);  // ties and flat calls, not merely generic ones
}

/// A strategy whose recover moves the refused point far outside the input's box, then appends a
/// Steiner point outside it on the other side: the core's box must follow both.
/// Ties as `none` (cure::PlainTies).
struct FarMovingStrategy : degeneracy::cure::PlainTies {
  static constexpr const char* name = "far-moving";
  static constexpr const char* description = "test: recover moves the point, then appends one";
  static constexpr triangulation::StrategyHooks overrides{.recover = true};
  triangulation::Index target = 0;
  int refused = 0;
  bool accept(const triangulation::CavityView& v) {
    if (v.point != target || refused >= 2) return true;
    ++refused;
    return false;
  }
  triangulation::RecoverAction recover(const triangulation::RefusalView& v, std::vector<double>& coords) {
    if (v.refusals == 1) {
      coords[3 * std::size_t(v.point)] = 1e3;
      return triangulation::RecoverAction::retry;
    }
    coords.insert(coords.end(), {-1e3, 0.5, -2e3});
    return triangulation::RecoverAction::steiner;
  }
  nlohmann::json stats() const { return nlohmann::json::object(); }
};

// Catches: the core's static-filter box not widened by a point recover moved or appended (its
// bound would then be too small for calls on those points), or not covering the input.
TEST(StaticFilter, TheCoresBoxHoldsMovedAndAppendedPoints) {
  const auto input = experiments::uniform_cube(400, 3);
  std::vector<double> coords = input.xyz;
  FarMovingStrategy strategy;
  strategy.target = 200;
  triangulation::DelaunayOptions options;
  triangulation::Watson<Adaptive, FarMovingStrategy> core(coords, strategy, options);
  std::vector<triangulation::Index> order(input.size()), rest;
  std::iota(order.begin(), order.end(), triangulation::Index{0});
  ASSERT_TRUE(core.start(order, order.size(), rest));
  ASSERT_TRUE(core.insert_batch(rest));
  ASSERT_EQ(strategy.refused, 2);
  ASSERT_EQ(coords.size(), 3 * (input.size() + 1));  // the Steiner point
  EXPECT_EQ(coords[3 * 200], 1e3);
  const auto [lo, hi] = core.static_filter_box();
  for (std::size_t v = 0; v < coords.size() / 3; ++v)
    for (int k = 0; k < 3; ++k) {
      EXPECT_LE(lo[k], coords[3 * v + k]) << v;
      EXPECT_GE(hi[k], coords[3 * v + k]) << v;
    }
  const auto f = Adaptive::static_filter(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
  EXPECT_EQ(core.static_filter().insphere, f.insphere);
  EXPECT_EQ(core.static_filter().orient3d, f.orient3d);
}

// Catches: the core not tracking whether its points are integers (on a grid every call, the
// exact zeros included, is answered by the filter), or keeping the exact case when one point is
// not an integer.
TEST(StaticFilter, TheCoreIsExactOnSmallIntegerGridsOnly) {
  for (const bool fractional : {false, true}) {
    auto input = experiments::grid(12);
    if (fractional) input.xyz.insert(input.xyz.end(), {5.5, 5.25, 5.125});
    std::vector<double> coords = input.xyz;
    degeneracy::SymbolicStrategy strategy;
    triangulation::DelaunayOptions options;
    predicates::StatsScope<Adaptive> scope;
    triangulation::Watson<Adaptive, degeneracy::SymbolicStrategy> core(coords, strategy, options);
    std::vector<triangulation::Index> order(input.size()), rest;
    std::iota(order.begin(), order.end(), triangulation::Index{0});
    ASSERT_TRUE(core.start(order, order.size(), rest));
    ASSERT_TRUE(core.insert_batch(rest));
    EXPECT_EQ(core.static_filter().insphere == 0.0, !fractional);
    if (!MOLAR_STATS) continue;
    const int k = static_cast<int>(predicates::Predicate::insphere);
    const auto& s = scope.counts();
    EXPECT_GT(strategy.sphere_ties, 1000u);
    if (fractional)
      EXPECT_LT(s.stage[k][ad::stage_static], s.calls[k]);
    else
      EXPECT_EQ(s.stage[k][ad::stage_static], s.calls[k]);
  }
}

// Catches: a local bound (the static bound at a call's own largest differences) below the call's
// stage-A bound: a point left out of the maxima, the differences taken from another point than e,
// a maximum taken over the wrong axis. In each call one point, drawn at random, carries the largest
// difference on every axis, and the others are up to 2^-20 of it; every magnitude is drawn.
TEST(StaticFilter, TheLocalBoundIsAtLeastTheCallsBound) {
  triangulation::SplitMix64 rng(23);
  int finite = 0;
  for (int scale = -1000; scale <= 1000; scale += 29) {
    for (int i = 0; i < 200; ++i) {
      double x[15];
      const int big = static_cast<int>(rng.below(5));
      for (int q = 0; q < 5; ++q)
        for (int k = 0; k < 3; ++k)
          x[3 * q + k] = std::ldexp(rng.uniform() - 0.5, q == big ? scale : scale - 20);
      const auto m = ad::insphere_largest_differences(x, x + 3, x + 6, x + 9, x + 12);
      const double local = ad::insphere_static_bound(m[0], m[1], m[2]);
      if (!std::isfinite(local)) continue;
      ++finite;
      ASSERT_LE(insphere_call_bound(x, x + 3, x + 6, x + 9, x + 12), local) << scale << " " << big;
    }
    // e at one corner, a..d at the other: the maxima are the call's differences, and the local
    // bound is the call's, exactly.
    double lo[3], hi[3];
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::ldexp(rng.uniform() - 0.5, scale);
      hi[k] = lo[k] + std::ldexp(rng.uniform(), scale);
    }
    const auto m = ad::insphere_largest_differences(hi, hi, hi, hi, lo);
    EXPECT_EQ(ad::insphere_static_bound(m[0], m[1], m[2]), insphere_call_bound(hi, hi, hi, hi, lo)) << scale;
  }
  EXPECT_GT(finite, 5000);
}

/// Calls for the local filter's tests: near-cospherical points (a unit sphere's, moved by an ulp),
/// generic ones, and, with `integers`, integer points far from the origin whose differences are
/// below 2^9, a third of those exactly cospherical (the lattice sphere x² + y² + z² = 2925).
std::vector<std::array<double, 15>> local_filter_calls(bool integers, std::uint64_t seed, int count) {
  triangulation::SplitMix64 rng(seed);
  const auto sphere = experiments::lattice_sphere(3 * 3 * 5 * 5 * 13);
  const double origin[3] = {1e9, -4e6, 255};
  std::vector<std::array<double, 15>> calls(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    double* x = calls[static_cast<std::size_t>(i)].data();
    for (int q = 0; q < 5; ++q) {
      if (integers) {
        const double* p = sphere[rng.below(sphere.size())];
        for (int k = 0; k < 3; ++k)
          x[3 * q + k] = origin[k] + (i % 3 == 0 ? p[k] : static_cast<double>(rng.below(512)));
      } else if (i % 2 == 0) {
        const double t = 6.283185307179586 * rng.uniform(), u = 2 * rng.uniform() - 1;
        const double r = std::sqrt(1 - u * u);
        const double y[3] = {r * std::cos(t), r * std::sin(t), u};
        for (int k = 0; k < 3; ++k) x[3 * q + k] = std::nextafter(y[k], rng.uniform() < 0.5 ? -2.0 : 2.0);
      } else {
        for (int k = 0; k < 3; ++k) x[3 * q + k] = 100 + 1e-3 * rng.uniform();
      }
    }
  }
  return calls;
}

// Catches: a local filter that certifies what stage A would not (a bound too low), an exact case
// granted without integer coordinates or past 2^9, or answered with another sign than the exact
// one, zeros above all. The run's static bound is infinite here, so that every call takes the
// fallback; each answer must be Exact's, and each call the local filter certified (stage A, while it
// is tried) must be one the plain call answers in stage A.
TEST(StaticFilter, TheLocalFilterAnswersExactlyAndOnlyWhereStageAWould) {
  using P = predicates::Predicate;
  const int k = static_cast<int>(P::insphere);
  auto& use = Adaptive::local_filter_use();
  for (const bool integers : {false, true}) {
    SCOPED_TRACE(integers);
    predicates::StaticFilter f;  // infinite bounds
    f.integers = integers;
    std::uint64_t certified = 0, exact_zeros = 0;
    for (const auto& call : local_filter_calls(integers, 31, 30000)) {
      const double* x = call.data();
      use.score = 64;  // tried on every call
      predicates::StatsScope<Adaptive> scope;
      const Sign s = Adaptive::insphere(x, x + 3, x + 6, x + 9, x + 12, f);
      ASSERT_EQ(s, predicates::Exact::insphere(x, x + 3, x + 6, x + 9, x + 12));
      if (!MOLAR_STATS) continue;
      const bool a = scope.counts().stage[k][ad::stage_a] == 1;
      const bool b_double = scope.counts().stage[k][ad::stage_b_double] == 1;
      Adaptive::insphere(x, x + 3, x + 6, x + 9, x + 12);
      if (a) {
        ASSERT_EQ(scope.counts().stage[k][ad::stage_a], 2u);  // the plain call: stage A too
      }
      certified += a;
      exact_zeros += b_double && s == Sign::zero;
    }
    if (!MOLAR_STATS) continue;
    EXPECT_GT(certified, 5000u);
    if (integers) {
      EXPECT_GT(exact_zeros, 1000u);
    }
  }
  use = {};
  // The exact case's limit: below 2^9 on every axis (a NaN maximum is not below it).
  EXPECT_TRUE(ad::insphere_exact_for_integers({511, 511, 511}));
  EXPECT_FALSE(ad::insphere_exact_for_integers({512, 1, 1}));
  EXPECT_FALSE(ad::insphere_exact_for_integers({1, 1, 512}));
  EXPECT_FALSE(ad::insphere_exact_for_integers({1, std::numeric_limits<double>::quiet_NaN(), 1}));
}

// Catches: a count that depends on whether the local filter is tried (LocalFilterUse's score, which
// the calls before decide): the same calls, after a run of calls it fails on and after a run it
// certifies, give the same sign and the same stage, call by call.
TEST(StaticFilter, TryingTheLocalFilterChangesNoCount) {
  if (!MOLAR_STATS) GTEST_SKIP() << "statistics are compiled out";
  using P = predicates::Predicate;
  const int k = static_cast<int>(P::insphere);
  for (const bool integers : {false, true}) {
    SCOPED_TRACE(integers);
    predicates::StaticFilter f;
    f.integers = integers;
    const auto calls = local_filter_calls(integers, 37, 3000);
    // Near-cospherical calls (even ones) fail the local test, and the score falls; generic ones
    // (odd) pass it, and it rises.
    const auto warm = local_filter_calls(false, 41, 400);
    const auto answers = [&](bool tried) {
      auto& use = Adaptive::local_filter_use();
      use = {};
      for (int i = 0; i < 200; ++i) {
        const double* c = warm[static_cast<std::size_t>(2 * i + (tried ? 1 : 0))].data();
        Adaptive::insphere(c, c + 3, c + 6, c + 9, c + 12, f);
      }
      EXPECT_EQ(use.score >= 0, tried);
      std::vector<std::pair<Sign, int>> out;
      for (const auto& call : calls) {
        const double* x = call.data();
        use.score = tried ? 64 : -64;  // held there: each call below is tried, or none is
        use.skipped = 0;
        predicates::StatsScope<Adaptive> scope;
        const Sign s = Adaptive::insphere(x, x + 3, x + 6, x + 9, x + 12, f);
        int stage = -1;
        for (int j = 0; j < predicates::max_stages; ++j)
          if (scope.counts().stage[k][j] == 1) stage = j;
        out.emplace_back(s, stage);
      }
      return out;
    };
    const auto tried = answers(true), untried = answers(false);
    EXPECT_EQ(tried, untried);
    Adaptive::local_filter_use() = {};
  }
}

// Catches: a zero determinant of an integer run answered as zero without the exact case (all
// differences below 2^9). The calls: five corners of a cube of side 2k, 2^48 ≤ k < 2^49, one corner
// moved by 1 (not cospherical), whose determinant rounds to exactly 0.0 (found by a seeded search;
// 2 in 57 tries find one). With the filter of an integer run, tried locally or not, the answer
// is Exact's, and the zero shortcut is only taken for small differences (rings' 5M exact zeros).
TEST(StaticFilter, AnIntegerRunsZeroDeterminantIsExactOnlyForSmallDifferences) {
  triangulation::SplitMix64 rng(2026);
  predicates::StaticFilter f = Adaptive::static_filter(0x1p52, 0x1p52, 0x1p52, true);
  ASSERT_GT(f.insphere, 0.0);
  int found = 0;
  for (int trial = 0; trial < 20000 && found < 4; ++trial) {
    const double k = 0x1p48 + double(rng.next() >> 16);  // an integer in [2^48, 2^49)
    std::array<std::array<double, 3>, 8> corner;
    for (int c = 0; c < 8; ++c) corner[c] = {(c & 1) ? k : -k, (c & 2) ? k : -k, (c & 4) ? k : -k};
    std::array<int, 8> pick{0, 1, 2, 3, 4, 5, 6, 7};
    for (int i = 7; i > 0; --i) std::swap(pick[i], pick[rng.next() % (i + 1)]);
    double pts[5][3];
    for (int i = 0; i < 5; ++i) std::copy(corner[pick[i]].begin(), corner[pick[i]].end(), pts[i]);
    pts[rng.next() % 5][rng.next() % 3] += (rng.next() & 1) ? 1.0 : -1.0;
    double det, unused, unused_bound;
    ad::insphere_terms<false>(pts[0], pts[1], pts[2], pts[3], pts[4], det, unused, unused_bound);
    if (det != 0.0) continue;
    const Sign exact = predicates::Exact::insphere(pts[0], pts[1], pts[2], pts[3], pts[4]);
    if (exact == Sign::zero) continue;
    ++found;
    for (const int score : {64, -64}) {
      Adaptive::local_filter_use() = {score, 0};
      EXPECT_EQ(Adaptive::insphere(pts[0], pts[1], pts[2], pts[3], pts[4], f), exact) << "k = " << k;
    }
  }
  Adaptive::local_filter_use() = {};
  EXPECT_EQ(found, 4);
}

// Catches: the core not using the filter at all (the overloads never chosen): on uniform points
// nearly every insphere call is answered by it.
TEST(StaticFilter, TheCoreAnswersMostCallsThroughIt) {
  const auto input = experiments::uniform_cube(20000, 4);
  std::vector<double> coords = input.xyz;
  FarMovingStrategy strategy;
  strategy.target = triangulation::no_index;  // refuses nothing
  triangulation::DelaunayOptions options;
  predicates::StatsScope<Adaptive> scope;
  triangulation::Watson<Adaptive, FarMovingStrategy> core(coords, strategy, options);
  std::vector<triangulation::Index> order(input.size()), rest;
  std::iota(order.begin(), order.end(), triangulation::Index{0});
  ASSERT_TRUE(core.start(order, order.size(), rest));
  ASSERT_TRUE(core.insert_batch(rest));
  const int k = static_cast<int>(predicates::Predicate::insphere);
  const auto& s = scope.counts();
  EXPECT_GT(s.stage[k][ad::stage_static], 0.95 * double(s.calls[k]));
}

}  // namespace
