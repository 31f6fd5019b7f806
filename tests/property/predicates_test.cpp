// Properties of the exact predicate backends (adaptive, with and without its static filter, exact,
// cgal): they agree on the sign of all four predicates for uniform, ulp-perturbed near-degenerate
// and exactly degenerate inputs, over magnitudes 2^-100..2^100 (1e-30..1e30) and under large exact
// translations, and the sign is alternating under permutations of the arguments; and over the
// whole double range. Each RapidCheck case draws a seed and checks a batch of calls, 100 cases per
// property.
//
// Seeds: MOLAR_PROP (delaunay_support.hpp) fixes each property's seed (FNV-1a of its id), so CI
// runs the same cases every time. To fuzz with fresh seeds, set RapidCheck's seed, e.g.
//   RC_PARAMS="seed=$RANDOM max_success=1000" build/release/tests/property_predicates
// (scripts/fuzz --minutes N does this in a loop); a failure prints the RC_PARAMS that replay it.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include "delaunay_support.hpp"
#include "molar/experiments/predicate_inputs.hpp"
#include "molar/predicates/backends.hpp"
#include "molar/predicates/coplanar.hpp"

namespace {

using namespace molar::predicates;
namespace xp = molar::experiments;

constexpr Predicate all_predicates[] = {Predicate::orient2d, Predicate::incircle, Predicate::orient3d,
                                        Predicate::insphere};
constexpr int batch = 16;  // calls per RapidCheck case and predicate

template <class B>
Sign call(Predicate p, const double* x) {
  switch (p) {
    case Predicate::orient2d:
      return B::orient2d(x, x + 2, x + 4);
    case Predicate::incircle:
      return B::incircle(x, x + 2, x + 4, x + 6);
    case Predicate::orient3d:
      return B::orient3d(x, x + 3, x + 6, x + 9);
    case Predicate::insphere:
      return B::insphere(x, x + 3, x + 6, x + 9, x + 12);
  }
  return Sign::zero;
}

/// adaptive's stage D alone (the exact expansion evaluation), in molar's signs.
Sign call_stage_d(Predicate p, const double* x) {
  namespace d = adaptive_detail;
  switch (p) {
    case Predicate::orient2d:
      return d::orient2d_exact(x, x + 2, x + 4);
    case Predicate::incircle:
      return d::incircle_exact(x, x + 2, x + 4, x + 6);
    case Predicate::orient3d:
      return -d::orient3d_exact(x, x + 3, x + 6, x + 9);
    case Predicate::insphere:
      return -d::insphere_exact(x, x + 3, x + 6, x + 9, x + 12);
  }
  return Sign::zero;
}

/// adaptive through its static filter (adaptive.hpp), made for the smallest box that holds the
/// call's points: the box the Watson core would have if these were all its points. The 2D
/// predicates have no filtered form.
Sign call_filtered(Predicate p, const double* x) {
  if (p != Predicate::orient3d && p != Predicate::insphere) return call<Adaptive>(p, x);
  const int n = xp::arity(p);
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) lo[k] = hi[k] = x[k];
  for (int q = 1; q < n; ++q)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], x[3 * q + k]);
      hi[k] = std::max(hi[k], x[3 * q + k]);
    }
  const StaticFilter f = Adaptive::static_filter(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
  return p == Predicate::orient3d ? Adaptive::orient3d(x, x + 3, x + 6, x + 9, f)
                                  : Adaptive::insphere(x, x + 3, x + 6, x + 9, x + 12, f);
}

/// adaptive without its double-word stage W: Shewchuk's stages A–D alone.
Sign call_without_w(Predicate p, const double* x) { return call<AdaptiveShewchuk>(p, x); }

/// Checks that adaptive (with and without stage W), cgal and adaptive's stage D agree with exact
/// on one call.
void check_agreement(Predicate p, const double* x) {
  const Sign e = call<Exact>(p, x);
  RC_ASSERT(call<Adaptive>(p, x) == e);
  RC_ASSERT(call_filtered(p, x) == e);
  RC_ASSERT(call_without_w(p, x) == e);
  RC_ASSERT(call<Cgal>(p, x) == e);
  RC_ASSERT(call_stage_d(p, x) == e);
}

/// A transform applied to every coordinate of a call (scaling, translation).
template <class Transform>
std::vector<double> transformed(Predicate p, xp::InputFamily f, molar::triangulation::SplitMix64& rng,
                                Transform&& t) {
  std::vector<double> x(xp::doubles_per_call(p));
  xp::make_call(p, f, rng, x.data());
  for (double& c : x) c = t(c);
  return x;
}

void check_family(xp::InputFamily f, std::uint64_t seed) {
  molar::triangulation::SplitMix64 rng(seed);
  for (auto p : all_predicates)
    for (int k = 0; k < batch; ++k) {
      const auto x = transformed(p, f, rng, [](double c) { return c; });
      check_agreement(p, x.data());
      if (f == xp::InputFamily::degenerate) RC_ASSERT(call<Exact>(p, x.data()) == Sign::zero);
    }
}

MOLAR_PROP(PredicateAgreement, UniformRandom, 100, 100, (std::uint64_t seed)) {
  check_family(xp::InputFamily::uniform, seed);
}

MOLAR_PROP(PredicateAgreement, UlpPerturbedNearDegenerate, 100, 100, (std::uint64_t seed)) {
  check_family(xp::InputFamily::near_degenerate, seed);
}

MOLAR_PROP(PredicateAgreement, ExactlyDegenerateIntegerPoints, 100, 100, (std::uint64_t seed)) {
  check_family(xp::InputFamily::degenerate, seed);
}

// Scaling by a power of two keeps every input exact (so degenerate stays degenerate); scaling by
// a power of ten rounds, which moves inputs off the degeneracy by an ulp or so.
MOLAR_PROP(PredicateAgreement, MagnitudesFrom1em30To1e30, 100, 100, (std::uint64_t seed)) {
  const int k = *rc::gen::inRange(-100, 101);
  const int m = *rc::gen::inRange(-30, 31);
  const double two_k = std::ldexp(1.0, k), ten_m = std::pow(10.0, m);
  molar::triangulation::SplitMix64 rng(seed);
  for (auto p : all_predicates)
    for (auto f : xp::input_families)
      for (int i = 0; i < batch / 4; ++i) {
        const auto x = transformed(p, f, rng, [&](double c) { return c * two_k; });
        check_agreement(p, x.data());
        if (f == xp::InputFamily::degenerate) RC_ASSERT(call<Exact>(p, x.data()) == Sign::zero);
        const auto y = transformed(p, f, rng, [&](double c) { return c * ten_m; });
        check_agreement(p, y.data());
      }
}

// Translations by ±2^40·t (t a small integer) are exact for the integer families (so they stay
// degenerate) and round the others to what they are: the backends must agree on what remains.
MOLAR_PROP(PredicateAgreement, LargeExactTranslations, 100, 100, (std::uint64_t seed)) {
  const double shift[3] = {std::ldexp(*rc::gen::inRange(-3, 4), 40), std::ldexp(*rc::gen::inRange(-3, 4), 40),
                           std::ldexp(*rc::gen::inRange(-3, 4), 40)};
  molar::triangulation::SplitMix64 rng(seed);
  for (auto p : all_predicates)
    for (auto f : xp::input_families)
      for (int i = 0; i < batch / 4; ++i) {
        std::vector<double> x(xp::doubles_per_call(p));
        xp::make_call(p, f, rng, x.data());
        const int dim = xp::dimension(p);
        for (std::size_t c = 0; c < x.size(); ++c) x[c] += shift[c % dim];
        check_agreement(p, x.data());
        if (f == xp::InputFamily::degenerate) RC_ASSERT(call<Exact>(p, x.data()) == Sign::zero);
      }
}

// ---- every magnitude ----------------------------------------------------------------------------
//
// Shewchuk's stages are exact only without overflow and underflow. The exact backends must give
// the sign of `exact` (GMP rationals, exact for every double) for every finite input: whole calls
// scaled by 2^k for k over the whole double range (subnormal sets included), and calls whose
// coordinates have wildly different magnitudes. Scaling rounds (that is the point near the
// subnormal end), so degenerate inputs need not stay degenerate: only agreement is asserted.

/// Checks agreement with `exact` of every exact backend (stage D alone is exact only inside its
/// safe range, so it is not among them here).
void check_exact_backends(Predicate p, const double* x) {
  const Sign e = call<Exact>(p, x);
  RC_ASSERT(call<Adaptive>(p, x) == e);
  RC_ASSERT(call_filtered(p, x) == e);
  RC_ASSERT(call<AdaptiveShewchuk>(p, x) == e);
  RC_ASSERT(call<Cgal>(p, x) == e);
}

/// A call of family f with every coordinate below 1 in magnitude: scaled by the power of two
/// above its largest coordinate (exact, so degenerate calls stay degenerate). Scaled by 2^k, k ≤
/// 1023, it stays finite.
std::vector<double> unit_call(Predicate p, xp::InputFamily f, molar::triangulation::SplitMix64& rng) {
  std::vector<double> x(xp::doubles_per_call(p));
  xp::make_call(p, f, rng, x.data());
  double m = 0;
  for (double c : x) m = std::max(m, std::abs(c));
  if (m > 0) {
    const int e = std::ilogb(m) + 1;
    for (double& c : x) c = std::ldexp(c, -e);
  }
  return x;
}
constexpr int top_scale = 1023;

MOLAR_PROP(PredicateAgreement, EveryMagnitudeFromSubnormalsTo1e308, 100, 100, (std::uint64_t seed)) {
  // Half the cases near the ends of the range, where today's code went wrong.
  const int k = *rc::gen::oneOf(rc::gen::inRange(-1074, top_scale + 1), rc::gen::inRange(-1100, -900),
                                rc::gen::inRange(150, top_scale + 1));
  molar::triangulation::SplitMix64 rng(seed);
  for (auto p : all_predicates)
    for (auto f : xp::input_families)
      for (int i = 0; i < batch / 4; ++i) {
        auto x = unit_call(p, f, rng);
        for (double& c : x) c = std::ldexp(c, k);
        check_exact_backends(p, x.data());
      }
}

MOLAR_PROP(PredicateAgreement, MixedMagnitudesInOneCall, 100, 100, (std::uint64_t seed)) {
  molar::triangulation::SplitMix64 rng(seed);
  std::uniform_int_distribution<int> scale(-1074, top_scale);
  for (auto p : all_predicates)
    for (auto f : xp::input_families)
      for (int i = 0; i < batch / 4; ++i) {
        // Per point (the differences of far-apart points) and per coordinate (far-apart factors).
        const int dim = xp::dimension(p);
        auto x = unit_call(p, f, rng);
        auto y = x;
        for (int q = 0; q < xp::arity(p); ++q) {
          const int kp = scale(rng);
          for (int c = 0; c < dim; ++c) x[q * dim + c] = std::ldexp(x[q * dim + c], kp);
        }
        for (double& c : y) c = std::ldexp(c, scale(rng));
        check_exact_backends(p, x.data());
        check_exact_backends(p, y.data());
      }
}

// Targeted: the magnitudes at which Delaunay runs with adaptive failed (zero signs at 1e-120 and
// below, wrong signs between 1e±70 and 1e±100, overflow to ∞ − ∞ from 1e62 in insphere and from
// 1e150 in every lifted predicate, coplanar verdicts at 1e200 and 1e300).
TEST(PredicateMagnitudes, PowersOfTenWhereAdaptiveFailedAgreeWithExact) {
  molar::triangulation::SplitMix64 rng(3);
  for (double scale : {1e-300, 1e-200, 1e-150, 1e-120, 1e-100, 1e-70, 1e62, 1e70, 1e100, 1e150, 1e200, 1e300})
    for (auto p : all_predicates)
      for (auto f : xp::input_families)
        for (int i = 0; i < 200; ++i) {
          auto x = unit_call(p, f, rng);
          for (double& c : x) c *= scale;
          const Sign e = call<Exact>(p, x.data());
          ASSERT_EQ(call<Adaptive>(p, x.data()), e)
              << to_string(p) << " " << xp::to_string(f) << " at " << scale;
          ASSERT_EQ(call_filtered(p, x.data()), e) << to_string(p) << " filtered at " << scale;
          ASSERT_EQ(call<AdaptiveShewchuk>(p, x.data()), e) << to_string(p) << " at " << scale;
          ASSERT_EQ(call<Cgal>(p, x.data()), e) << to_string(p) << " at " << scale;
        }
}

// Hand-made calls of each failure kind, with the expected sign written down.
TEST(PredicateMagnitudes, OverflowUnderflowAndSpreadByHand) {
  // A unit right triangle scaled to 2^-1074·k (subnormal): counter-clockwise, not collinear.
  const double t = 0x1p-1074;
  const double a[2] = {0, 0}, b[2] = {4 * t, 0}, c[2] = {0, 4 * t};
  EXPECT_EQ(Adaptive::orient2d(a, b, c), Sign::positive);
  // The unit tetrahedron at 1e300: differences near 1e300, products overflow.
  const double s = 1e300;
  const double p[4][3] = {{0, 0, 0}, {s, 0, 0}, {0, s, 0}, {0, 0, s}}, in[3] = {s / 4, s / 4, s / 4},
               on[3] = {s, s, s}, out[3] = {1.5 * s, 1.5 * s, 1.5 * s};
  EXPECT_EQ(Adaptive::orient3d(p[0], p[1], p[2], p[3]), Sign::positive);
  EXPECT_EQ(Adaptive::insphere(p[0], p[1], p[2], p[3], in), Sign::positive);
  EXPECT_EQ(Adaptive::insphere(p[0], p[1], p[2], p[3], on), Sign::zero);  // (s,s,s) is on that sphere
  EXPECT_EQ(Adaptive::insphere(p[0], p[1], p[2], p[3], out), Sign::negative);
  // Opposite extremes: the difference itself overflows.
  const double m = 1.7e308;
  const double q[4][3] = {{-m, 0, 0}, {m, 0, 0}, {0, m, 0}, {0, 0, m}};
  EXPECT_EQ(Adaptive::orient3d(q[0], q[1], q[2], q[3]), Exact::orient3d(q[0], q[1], q[2], q[3]));
  // Mixed: a huge lift times a minor that underflows (the minor decides the sign).
  const double u[3][2] = {{0x1p500, 0}, {0x1p-540, 0x1p-538}, {0x1p-538, 0x1p-539}}, o[2] = {0, 0};
  EXPECT_EQ(Adaptive::incircle(u[0], u[1], u[2], o), Exact::incircle(u[0], u[1], u[2], o));
  EXPECT_EQ(Adaptive::orient2d(u[1], u[2], o), Sign::negative);
}

/// Parity of a permutation (+1 even, −1 odd) by counting inversions.
int parity(const std::vector<int>& perm) {
  int inv = 0;
  for (std::size_t i = 0; i < perm.size(); ++i)
    for (std::size_t j = i + 1; j < perm.size(); ++j) inv += perm[i] > perm[j];
  return inv % 2 == 0 ? 1 : -1;
}

template <class B>
void check_permutation(Predicate p, const std::vector<double>& x, const std::vector<int>& perm) {
  const int dim = xp::dimension(p);
  std::vector<double> y(x.size());
  for (std::size_t i = 0; i < perm.size(); ++i)
    std::copy_n(x.begin() + perm[i] * dim, dim, y.begin() + static_cast<long>(i) * dim);
  const Sign s = call<B>(p, x.data()), t = call<B>(p, y.data());
  RC_ASSERT(t == (parity(perm) > 0 ? s : -s));
}

MOLAR_PROP(PredicateAlternation, OddPermutationFlipsEvenKeeps, 100, 100, (std::uint64_t seed)) {
  molar::triangulation::SplitMix64 rng(seed);
  for (auto p : all_predicates)
    for (auto f : xp::input_families) {
      std::vector<double> x(xp::doubles_per_call(p));
      xp::make_call(p, f, rng, x.data());
      std::vector<int> perm(xp::arity(p));
      std::iota(perm.begin(), perm.end(), 0);
      std::shuffle(perm.begin(), perm.end(), rng);
      check_permutation<Adaptive>(p, x, perm);
      check_permutation<Exact>(p, x, perm);
      check_permutation<Cgal>(p, x, perm);
      // One transposition (odd) and one 3-cycle (even), explicitly.
      std::vector<int> swap01(xp::arity(p)), cycle(xp::arity(p));
      std::iota(swap01.begin(), swap01.end(), 0);
      std::iota(cycle.begin(), cycle.end(), 0);
      std::swap(swap01[0], swap01[1]);
      std::rotate(cycle.begin(), cycle.begin() + 1, cycle.begin() + 3);
      check_permutation<Adaptive>(p, x, swap01);
      check_permutation<Adaptive>(p, x, cycle);
    }
}

// ---- stage B's small-integer shortcut at its limits (adaptive.cpp) ------------------------------
//
// Integer differences below 2^12 / 2^16 / 2^9 (incircle / orient3d / insphere) are evaluated in
// plain doubles, below 2^30 / 2^41 / 2^24 in 128-bit integers; either is exact only because the
// bounds on every intermediate hold. Exactly cocircular / coplanar / cospherical integer points
// (answer zero, which one rounding or overflow would make nonzero), and the same nudged by one, are
// drawn in each range and past the last one (the expansion path). A too generous double limit gets
// such points wrong (checked by hand: each limit + 4 fails this property). A too generous 128-bit
// limit cannot be seen here: an input reaches stage B only if |det| < 16u·permanent, far below
// 2^127 at these sizes, and wrapped integer arithmetic is exact modulo 2^128, so the limits are
// kept at the proven no-overflow bounds (signed overflow would also be undefined behaviour).
// Scaling by powers of two would not make such inputs: it keeps the bits.

/// Integer points (x, y) with x² + y² = n, by one square root per x.
std::vector<double> circle_points(long n) {
  std::vector<double> pts;
  for (long x = -static_cast<long>(std::sqrt(n)); x * x <= n; ++x) {
    const long y = std::lround(std::sqrt(static_cast<double>(n - x * x)));
    for (long s : {y, -y})
      if (x * x + s * s == n && (s != 0 || y == 0 || s == y)) pts.insert(pts.end(), {double(x), double(s)});
  }
  return pts;
}

/// Integer points with x² + y² + z² = n, by one square root per (x, y).
std::vector<double> sphere_points(long n) {
  std::vector<double> pts;
  const long r = static_cast<long>(std::sqrt(n));
  for (long x = -r; x <= r; ++x)
    for (long y = -r; y <= r; ++y) {
      if (x * x + y * y > n) continue;
      const long z = std::lround(std::sqrt(static_cast<double>(n - x * x - y * y)));
      if (x * x + y * y + z * z != n) continue;
      pts.insert(pts.end(), {double(x), double(y), double(z)});
      if (z != 0) pts.insert(pts.end(), {double(x), double(y), double(-z)});
    }
  return pts;
}

/// tier 0: differences below the double shortcut's limit; 1: below the 128-bit one; 2: past both,
/// made by multiplying tier 1's points by an odd integer (still exactly degenerate, more bits).
std::vector<double> near_limit(Predicate p, molar::triangulation::SplitMix64& rng, int tier) {
  std::vector<double> x(xp::doubles_per_call(p));
  auto pick = [&](long n) { return std::uniform_int_distribution<long>(0, n - 1)(rng); };
  const bool nudge = rng() & 1;
  auto from = [&](const std::vector<double>& pts, int dim, double scale) {
    const int n = xp::arity(p);
    for (int k = 0; k < n; ++k) {
      const long i = pick(static_cast<long>(pts.size()) / dim);
      for (int c = 0; c < dim; ++c) x[dim * k + c] = pts[dim * i + c] * scale;
    }
    if (nudge) x[0] += 1;
  };
  switch (p) {
    case Predicate::orient2d:
      for (double& c : x) c = static_cast<double>(pick(1L << (20 + 15 * tier)));
      break;
    case Predicate::incircle: {
      // radius 1858 (differences < 2^12), 15 590 (< 2^15), the latter × (2^18 + 1) (< 2^33)
      static const auto below = circle_points(5525L * 625), above = circle_points(5525L * 29 * 37 * 41);
      from(tier == 0 ? below : above, 2, tier == 2 ? 262145.0 : 1.0);
      break;
    }
    case Predicate::orient3d: {
      // a + i·u + j·v with differences < 2^16, up to 2^23, up to 2^45
      const long range = tier == 0 ? 1L << 13 : (tier == 1 ? 1L << 20 : 1L << 42);
      const double u[3] = {1, 3, 2}, v[3] = {3, -1, 3};
      for (int k = 0; k < 4; ++k) {
        const long i = pick(range), j = pick(range);
        for (int c = 0; c < 3; ++c)
          x[3 * k + c] = static_cast<double>(i) * u[c] + static_cast<double>(j) * v[c];
      }
      if (nudge) x[11] += 1;
      break;
    }
    case Predicate::insphere: {
      // radius 254 (differences < 2^9), 2048 (< 2^12), the latter × (2^15 + 1) (< 2^27)
      static const auto below = sphere_points(65025 - 6), above = sphere_points((1L << 22) - 3);
      from(tier == 0 ? below : above, 3, tier == 2 ? 32769.0 : 1.0);
      break;
    }
  }
  return x;
}

MOLAR_PROP(PredicateAgreement, SmallIntegerShortcutAtItsLimits, 100, 100, (std::uint64_t seed)) {
  molar::triangulation::SplitMix64 rng(seed);
  for (auto p : all_predicates)
    for (int k = 0; k < batch; ++k) {
      const auto x = near_limit(p, rng, k % 3);
      check_agreement(p, x.data());
    }
}

// ---- inputs that reach stages C and D ---------------------------------------------------------
//
// The integer families have exact differences, so stage B already decides them. Exactly
// degenerate inputs whose differences are *inexact* force the adaptive predicates through C into
// D: points on y = x (collinear), x = y (coplanar), and signed permutations of (α, β[, γ]) of very
// different magnitudes (all on one origin-centred circle / sphere).

double random_spread(molar::triangulation::SplitMix64& rng) {
  std::uniform_real_distribution<double> m(0.5, 1.0);
  std::uniform_int_distribution<int> e(-40, 40);
  return std::ldexp(m(rng), e(rng)) * ((rng() & 1) ? 1 : -1);
}

std::vector<double> inexact_degenerate(Predicate p, molar::triangulation::SplitMix64& rng) {
  std::vector<double> x(xp::doubles_per_call(p));
  switch (p) {
    case Predicate::orient2d:
      for (int i = 0; i < 3; ++i) x[2 * i] = x[2 * i + 1] = random_spread(rng);
      break;
    case Predicate::orient3d:
      for (int i = 0; i < 4; ++i) {
        x[3 * i] = x[3 * i + 1] = random_spread(rng);
        x[3 * i + 2] = random_spread(rng);
      }
      break;
    case Predicate::incircle: {
      const double v[2] = {random_spread(rng), random_spread(rng)};
      std::vector<std::array<double, 2>> pts;
      for (int s = 0; s < 4; ++s)
        for (int o = 0; o < 2; ++o) pts.push_back({(s & 1 ? -1 : 1) * v[o], (s & 2 ? -1 : 1) * v[1 - o]});
      std::shuffle(pts.begin(), pts.end(), rng);
      for (int i = 0; i < 4; ++i) std::copy_n(pts[i].begin(), 2, x.begin() + 2 * i);
      break;
    }
    case Predicate::insphere: {
      const double v[3] = {random_spread(rng), random_spread(rng), random_spread(rng)};
      std::vector<std::array<double, 3>> pts;
      int perm[3] = {0, 1, 2};
      do {
        for (int s = 0; s < 8; ++s)
          pts.push_back(
              {(s & 1 ? -1 : 1) * v[perm[0]], (s & 2 ? -1 : 1) * v[perm[1]], (s & 4 ? -1 : 1) * v[perm[2]]});
      } while (std::next_permutation(perm, perm + 3));
      std::shuffle(pts.begin(), pts.end(), rng);
      for (int i = 0; i < 5; ++i) std::copy_n(pts[i].begin(), 3, x.begin() + 3 * i);
      break;
    }
  }
  return x;
}

MOLAR_PROP(PredicateAgreement, DegenerateWithInexactDifferencesAndUlpNudges, 100, 100, (std::uint64_t seed)) {
  molar::triangulation::SplitMix64 rng(seed);
  for (auto p : all_predicates)
    for (int k = 0; k < batch / 2; ++k) {
      auto x = inexact_degenerate(p, rng);
      check_agreement(p, x.data());
      RC_ASSERT(call<Exact>(p, x.data()) == Sign::zero);
      // One coordinate one ulp off: nonzero (usually), decided in stage C or D.
      const auto c = std::uniform_int_distribution<std::size_t>(0, x.size() - 1)(rng);
      x[c] = xp::nudge(x[c], (rng() & 1) ? 1 : -1);
      check_agreement(p, x.data());
    }
}

// The test above must actually exercise every stage; otherwise it proves less than it says.
TEST(PredicateStages, InexactDegenerateInputsReachStageD) {
  Adaptive::stats().reset();
  molar::triangulation::SplitMix64 rng(7);
  for (auto p : all_predicates)
    for (int k = 0; k < 200; ++k) {
      const auto x = inexact_degenerate(p, rng);
      EXPECT_EQ(call<Adaptive>(p, x.data()), call<Exact>(p, x.data()));
    }
  for (auto p : all_predicates) {
    const auto& s = Adaptive::stats();
    const int i = static_cast<int>(p);
    EXPECT_GT(s.stage[i][3], 0u) << to_string(p) << ": stage D never reached";
  }
  // And the near-degenerate family reaches stages B and C; for incircle and insphere only with
  // stage W off, because W decides nearly all of those (and must, or it is not worth its place).
  auto near_degenerate_stages = [&]<class B>(bool w) {
    B::stats().reset();
    for (auto p : all_predicates) {
      const auto x = xp::make_calls(p, xp::InputFamily::near_degenerate, 2000, 11);
      for (int k = 0; k < 2000; ++k) {
        const double* c = x.data() + k * xp::doubles_per_call(p);
        EXPECT_EQ(call<B>(p, c), call<Exact>(p, c)) << to_string(p) << " W " << w;
      }
      const auto& s = B::stats();
      const int i = static_cast<int>(p);
      const bool lifted = p == Predicate::incircle || p == Predicate::insphere;
      if (w && lifted) {
        EXPECT_GT(s.stage[i][4], s.calls[i] / 2) << to_string(p) << ": stage W decides too few";
      } else {
        EXPECT_GT(s.stage[i][1], 0u) << to_string(p) << " W " << w;
        EXPECT_GT(s.stage[i][2], 0u) << to_string(p) << " W " << w;
        EXPECT_EQ(s.stage[i][4], 0u) << to_string(p) << " W " << w;
      }
    }
  };
  near_degenerate_stages.operator()<Adaptive>(true);
  near_degenerate_stages.operator()<AdaptiveShewchuk>(false);
}

// ---- coplanar in-circle -----------------------------------------------------------------------

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

int cgal_side(const double* a, const double* b, const double* c, const double* d) {
  auto P = [](const double* x) { return K::Point_3(x[0], x[1], x[2]); };
  return static_cast<int>(CGAL::coplanar_side_of_bounded_circle(P(a), P(b), P(c), P(d)));
}

// Coplanar integer points c + i·u + j·v in a tilted plane; with u ⟂ v and |u| = |v| the lattice
// circle x² + y² = 25 maps to a 3D circle, so cocircular cases are exercised as well.
MOLAR_PROP(CoplanarSideOfCircle, AgreesWithCgalOnTiltedPlanes, 100, 100, (std::uint64_t seed)) {
  molar::triangulation::SplitMix64 rng(seed);
  std::uniform_int_distribution<int> small(-6, 6), big(-1000, 1000);
  const bool orthonormal_basis = rng() & 1;
  int u[3], v[3], c[3];
  if (orthonormal_basis) {  // (1,2,2), (2,1,−2): orthogonal, both of length 3, in random axis order
    int perm[3] = {0, 1, 2};
    std::shuffle(perm, perm + 3, rng);
    const int u0[3] = {1, 2, 2}, v0[3] = {2, 1, -2};
    for (int k = 0; k < 3; ++k) u[perm[k]] = u0[k], v[perm[k]] = v0[k];
  } else {
    for (int k = 0; k < 3; ++k) u[k] = small(rng), v[k] = small(rng);
  }
  for (int& x : c) x = big(rng);
  const auto circle = xp::lattice_circle(25);
  for (int t = 0; t < batch; ++t) {
    double pts[4][3];
    for (auto& p : pts) {
      int i, j;
      if (orthonormal_basis && (rng() & 1)) {
        const auto k = std::uniform_int_distribution<std::size_t>(0, circle.size() / 2 - 1)(rng);
        i = static_cast<int>(circle[2 * k]), j = static_cast<int>(circle[2 * k + 1]);
      } else {
        i = small(rng), j = small(rng);
      }
      for (int k = 0; k < 3; ++k) p[k] = c[k] + i * u[k] + j * v[k];
    }
    const K::Point_3 a(pts[0][0], pts[0][1], pts[0][2]), b(pts[1][0], pts[1][1], pts[1][2]),
        cc(pts[2][0], pts[2][1], pts[2][2]);
    if (CGAL::collinear(a, b, cc)) continue;  // precondition of both predicates
    const int expected = cgal_side(pts[0], pts[1], pts[2], pts[3]);
    RC_ASSERT(to_int(coplanar_side_of_circle<Adaptive>(pts[0], pts[1], pts[2], pts[3])) == expected);
    RC_ASSERT(to_int(coplanar_side_of_circle<Exact>(pts[0], pts[1], pts[2], pts[3])) == expected);
    RC_ASSERT(to_int(coplanar_side_of_circle<Cgal>(pts[0], pts[1], pts[2], pts[3])) == expected);
  }
}

}  // namespace
