// Expansion arithmetic (predicates/expansion.hpp) against exact GMP rationals: every routine's
// result must equal the exact value, be nonoverlapping and ordered by magnitude, and the
// error-free transformations must be exact *as built* (no FMA contraction, no x87).
#include "molar/predicates/expansion.hpp"

#include <gmpxx.h>
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace {

namespace ex = molar::predicates::expansion;

mpq_class q(double x) { return mpq_class(x); }  // exact: every double is a dyadic rational

mpq_class sum(const std::vector<double>& e) {
  mpq_class s = 0;
  for (double c : e) s += q(c);
  return s;
}

/// Value of the lowest set bit of a nonzero finite double.
mpq_class lowest_bit(double x) {
  const auto bits = std::bit_cast<std::uint64_t>(std::abs(x));
  const int biased = static_cast<int>(bits >> 52);
  std::uint64_t mant = bits & ((std::uint64_t{1} << 52) - 1);
  int exponent = biased - 1075;
  if (biased != 0)
    mant |= std::uint64_t{1} << 52;
  else
    exponent = -1074;
  const int tz = std::countr_zero(mant);
  mpq_class v = 1;
  const int e = exponent + tz;
  if (e >= 0)
    mpz_mul_2exp(v.get_num_mpz_t(), v.get_num_mpz_t(), e);
  else
    mpz_mul_2exp(v.get_den_mpz_t(), v.get_den_mpz_t(), -e);
  v.canonicalize();
  return v;
}

/// Shewchuk's §2.2 conditions for a zero-eliminated expansion: no zero components (unless it is
/// the single component 0), increasing magnitude, and each component smaller than the lowest bit
/// of the next (nonoverlapping).
::testing::AssertionResult well_formed(const std::vector<double>& e) {
  if (e.empty()) return ::testing::AssertionFailure() << "empty expansion";
  if (e.size() == 1) return ::testing::AssertionSuccess();
  for (std::size_t i = 0; i < e.size(); ++i)
    if (e[i] == 0.0) return ::testing::AssertionFailure() << "zero component " << i;
  for (std::size_t i = 0; i + 1 < e.size(); ++i)
    if (!(abs(q(e[i])) < lowest_bit(e[i + 1])))
      return ::testing::AssertionFailure()
             << "components " << i << ", " << i + 1 << " overlap: " << e[i] << ", " << e[i + 1];
  return ::testing::AssertionSuccess();
}

/// Random doubles spread over many binades, both signs, sometimes with few significant bits (so
/// that sums and products are sometimes exact, exercising zero tails).
double random_double(std::mt19937_64& rng, int min_exp = -60, int max_exp = 60) {
  std::uniform_real_distribution<double> m(0.5, 1.0);
  std::uniform_int_distribution<int> e(min_exp, max_exp);
  std::uniform_int_distribution<int> kind(0, 3);
  double x = std::ldexp(m(rng), e(rng));
  if (kind(rng) == 0) x = std::ldexp(std::round(std::ldexp(x, 10 - std::ilogb(x))), std::ilogb(x) - 10);
  return (rng() & 1) ? x : -x;
}

/// An expansion built by growing from random doubles (so well formed by construction of
/// grow_expansion_zeroelim, which is itself tested).
std::vector<double> random_expansion(std::mt19937_64& rng, int terms) {
  std::vector<double> e = {0.0}, h;
  for (int k = 0; k < terms; ++k) {
    h.resize(e.size() + 1);
    h.resize(ex::grow_expansion_zeroelim(static_cast<int>(e.size()), e.data(), random_double(rng), h.data()));
    e.swap(h);
  }
  return e;
}

/// Adversarial pairs: ties for round-to-even, total cancellation, wildly different magnitudes,
/// the largest and smallest spacing around powers of two.
std::vector<std::pair<double, double>> adversarial_pairs() {
  const double t = 0x1p-53;
  return {{1.0, t},
          {1.0, -t},
          {1.0, 3 * t},
          {1.0 + 2 * t, t},
          {0x1p53, 1.0},
          {0x1p53, -1.0},
          {0x1p53 + 2, 1.0},
          {1.0, -1.0},
          {0x1p60, 0x1p-60},
          {-0x1p60, 0x1p-60},
          {1.0 - t, t},
          {0.1, 0.2},
          {1e300, 1e-300},
          {3.0, -3.0},
          {0x1p-1000, 0x1p-1000},
          {1.0 + 0x1p-52, 1.0 - 0x1p-53},
          {134217729.0, 134217729.0},
          {0x1.fffffffffffffp0, 0x1.fffffffffffffp0}};
}

TEST(ErrorFreeTransformations, TwoSumAndTwoDiffAreExact) {
  std::mt19937_64 rng(1);
  auto pairs = adversarial_pairs();
  for (int k = 0; k < 20000; ++k) pairs.emplace_back(random_double(rng), random_double(rng));
  for (auto [a, b] : pairs) {
    double x, y;
    ex::two_sum(a, b, x, y);
    EXPECT_EQ(x, a + b);
    EXPECT_EQ(q(x) + q(y), q(a) + q(b)) << a << " + " << b;
    EXPECT_TRUE(y == 0.0 || abs(q(y)) < lowest_bit(x));
    ex::two_diff(a, b, x, y);
    EXPECT_EQ(x, a - b);
    EXPECT_EQ(q(x) + q(y), q(a) - q(b)) << a << " - " << b;
    EXPECT_EQ(ex::two_diff_tail(a, b, x), y);
    if (std::abs(a) >= std::abs(b)) {
      ex::fast_two_sum(a, b, x, y);
      EXPECT_EQ(q(x) + q(y), q(a) + q(b)) << a << " + " << b;
    }
  }
}

TEST(ErrorFreeTransformations, SplitHalvesMultiplyExactly) {
  std::mt19937_64 rng(2);
  for (int k = 0; k < 20000; ++k) {
    const double a = random_double(rng);
    double hi, lo;
    ex::split(a, hi, lo);
    EXPECT_EQ(q(hi) + q(lo), q(a));
    // At most 26 significant bits each: the square of each half is a double.
    EXPECT_EQ(q(hi * hi), q(hi) * q(hi)) << a;
    EXPECT_EQ(q(lo * lo), q(lo) * q(lo)) << a;
    EXPECT_EQ(q(hi * lo), q(hi) * q(lo)) << a;
  }
}

TEST(ErrorFreeTransformations, TwoProductIsExactBothWays) {
  std::mt19937_64 rng(3);
  auto pairs = adversarial_pairs();
  for (int k = 0; k < 20000; ++k) pairs.emplace_back(random_double(rng), random_double(rng));
  for (auto [a, b] : pairs) {
    if (std::abs(a) < 0x1p-400 || std::abs(b) < 0x1p-400 || std::abs(a) > 0x1p400 || std::abs(b) > 0x1p400)
      continue;  // precondition: no underflow/overflow in the split products
    double x, y, xf, yf;
    ex::two_product(a, b, x, y);
    ex::two_product_fma(a, b, xf, yf);
    EXPECT_EQ(x, a * b);
    EXPECT_EQ(q(x) + q(y), q(a) * q(b)) << a << " * " << b;
    EXPECT_EQ(xf, x);
    EXPECT_EQ(yf, y);
  }
}

// The build promise (-ffp-contract=off, SSE2): a product and a difference that would be fused
// into one FMA under contraction are rounded separately here. Inputs are volatile so nothing is
// folded at compile time; the expected values come from GMP.
TEST(ErrorFreeTransformations, ExactAsBuiltNoContraction) {
  volatile double va = 1.0 + 0x1p-30, vb = 1.0 + 0x1p-30;
  const double a = va, b = vb;
  const mpq_class exact = q(a) * q(b);  // 1 + 2^-29 + 2^-60: not a double
  ASSERT_NE(q(a * b), exact);
  double x, y;
  ex::two_product(a, b, x, y);
  EXPECT_NE(y, 0.0);
  EXPECT_EQ(q(x) + q(y), exact);
  EXPECT_EQ(q(y), exact - q(a * b));
  // Contraction would turn `a * b - p` into fma(a, b, −p) = 2^-60 instead of 0.
  const double p = a * b;
  volatile double residual = a * b - p;
  EXPECT_EQ(residual, 0.0);
  // x87 extended precision would keep 1 + 2^-53 exactly and round the sum differently.
  volatile double one = 1.0, tiny = 0x1p-53;
  const double s = one + tiny;
  EXPECT_EQ(s, 1.0);
  EXPECT_EQ(s - one, 0.0);
}

TEST(SmallExpansions, TwoOneAndTwoTwoSumsAndDiffs) {
  std::mt19937_64 rng(4);
  for (int k = 0; k < 10000; ++k) {
    double a1, a0, b1, b0;
    ex::two_sum(random_double(rng), random_double(rng), a1, a0);
    ex::two_sum(random_double(rng), random_double(rng), b1, b0);
    double x2, x1, x0;
    ex::two_one_sum(a1, a0, b0, x2, x1, x0);
    EXPECT_EQ(q(x2) + q(x1) + q(x0), q(a1) + q(a0) + q(b0));
    ex::two_one_diff(a1, a0, b0, x2, x1, x0);
    EXPECT_EQ(q(x2) + q(x1) + q(x0), q(a1) + q(a0) - q(b0));
    double h[4];
    ex::two_two_sum(a1, a0, b1, b0, h);
    EXPECT_EQ(sum({h[0], h[1], h[2], h[3]}), q(a1) + q(a0) + q(b1) + q(b0));
    ex::two_two_diff(a1, a0, b1, b0, h);
    EXPECT_EQ(sum({h[0], h[1], h[2], h[3]}), q(a1) + q(a0) - q(b1) - q(b0));
    // Nonoverlapping (zeros allowed in these unrolled, non-eliminating forms).
    std::vector<double> nz;
    for (double c : h)
      if (c != 0.0) nz.push_back(c);
    if (nz.empty()) nz.push_back(0.0);
    EXPECT_TRUE(well_formed(nz));
  }
}

TEST(Expansions, GrowSumScaleAgainstGmp) {
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int> terms(1, 12);
  for (int k = 0; k < 3000; ++k) {
    const auto e = random_expansion(rng, terms(rng));
    const auto f = random_expansion(rng, terms(rng));
    ASSERT_TRUE(well_formed(e));
    const double b = random_double(rng);

    std::vector<double> h(e.size() + 1);
    h.resize(ex::grow_expansion_zeroelim(static_cast<int>(e.size()), e.data(), b, h.data()));
    EXPECT_EQ(sum(h), sum(e) + q(b));
    EXPECT_TRUE(well_formed(h));

    h.assign(e.size() + f.size(), 0.0);
    h.resize(ex::expansion_sum_zeroelim(static_cast<int>(e.size()), e.data(), static_cast<int>(f.size()),
                                        f.data(), h.data()));
    EXPECT_EQ(sum(h), sum(e) + sum(f));
    EXPECT_TRUE(well_formed(h));

    std::vector<double> neg(f.size());
    h.assign(e.size() + f.size(), 0.0);
    h.resize(ex::expansion_diff_zeroelim(static_cast<int>(e.size()), e.data(), static_cast<int>(f.size()),
                                         f.data(), neg.data(), h.data()));
    EXPECT_EQ(sum(h), sum(e) - sum(f));
    EXPECT_TRUE(well_formed(h));

    h.assign(2 * e.size(), 0.0);
    h.resize(ex::scale_expansion_zeroelim(static_cast<int>(e.size()), e.data(), b, h.data()));
    EXPECT_EQ(sum(h), sum(e) * q(b));
    EXPECT_TRUE(well_formed(h));

    // Estimate: within a couple of ulps of the exact value; sign exact.
    const mpq_class v = sum(h);
    const double est = ex::estimate(static_cast<int>(h.size()), h.data());
    EXPECT_LE(abs(q(est) - v), abs(v) * q(0x1p-51));
    EXPECT_EQ(ex::sign(static_cast<int>(h.size()), h.data()), sgn(v));
  }
}

TEST(Expansions, CompressKeepsValueAndShrinks) {
  std::mt19937_64 rng(8);
  for (int k = 0; k < 3000; ++k) {
    // Products of expansions are long and compressible; also compress in place.
    const auto e = random_expansion(rng, 6);
    const double b = random_double(rng);
    std::vector<double> s(2 * e.size());
    s.resize(ex::scale_expansion_zeroelim(static_cast<int>(e.size()), e.data(), b, s.data()));
    std::vector<double> h(s.size());
    h.resize(ex::compress(static_cast<int>(s.size()), s.data(), h.data()));
    EXPECT_EQ(sum(h), sum(s));
    EXPECT_TRUE(well_formed(h));
    EXPECT_LE(h.size(), s.size());
    std::vector<double> in_place = s;
    in_place.resize(ex::compress(static_cast<int>(s.size()), in_place.data(), in_place.data()));
    EXPECT_EQ(in_place, h);
  }
  // With zeros and a value needing one double: compresses to one component.
  double z[4] = {0.0, 0x1p-60, 0.0, 1.0}, out[4];
  const int n = ex::compress(4, z, out);
  EXPECT_EQ(sum(std::vector<double>(out, out + n)), q(1.0) + q(0x1p-60));
  EXPECT_EQ(n, 2);
  const double zero[1] = {0.0};
  EXPECT_EQ(ex::compress(1, zero, out), 1);
  EXPECT_EQ(out[0], 0.0);
}

TEST(Expansions, CancellationEliminatesToZero) {
  std::mt19937_64 rng(6);
  for (int k = 0; k < 500; ++k) {
    const auto e = random_expansion(rng, 8);
    std::vector<double> neg(e.size()), h(2 * e.size());
    const int n = ex::expansion_diff_zeroelim(static_cast<int>(e.size()), e.data(),
                                              static_cast<int>(e.size()), e.data(), neg.data(), h.data());
    ASSERT_EQ(n, 1);
    EXPECT_EQ(h[0], 0.0);
    EXPECT_EQ(ex::sign(n, h.data()), 0);
    // e·0 and 0 + 0.
    std::vector<double> s(2 * e.size());
    EXPECT_EQ(ex::scale_expansion_zeroelim(static_cast<int>(e.size()), e.data(), 0.0, s.data()), 1);
    EXPECT_EQ(s[0], 0.0);
  }
}

TEST(Expansions, AdversarialMagnitudeSpreads) {
  // Components 2^±500 apart, near-ties and alternating signs: the exact value must survive.
  const std::vector<double> values = {0x1p500,   1.0, -0x1p-500, 0x1p-53,
                                      -0x1p-106, 3.0, -0x1p500,  0x1.fffffffffffffp-1};
  std::vector<double> e = {0.0};
  mpq_class exact = 0;
  for (double v : values) {
    std::vector<double> h(e.size() + 1);
    h.resize(ex::grow_expansion_zeroelim(static_cast<int>(e.size()), e.data(), v, h.data()));
    e.swap(h);
    exact += q(v);
    EXPECT_EQ(sum(e), exact);
    EXPECT_TRUE(well_formed(e));
  }
  std::vector<double> sq(2 * e.size());
  sq.resize(
      ex::scale_expansion_zeroelim(static_cast<int>(e.size()), e.data(), 0x1.fffffffffffffp-1, sq.data()));
  EXPECT_EQ(sum(sq), exact * q(0x1.fffffffffffffp-1));
  EXPECT_TRUE(well_formed(sq));
}

// ---- double-words (stage W's arithmetic) --------------------------------------------------------

/// A random double-word: hi + lo from Two-Sum of two doubles, so |lo| ≤ ulp(hi)/2.
ex::DoubleWord random_dw(std::mt19937_64& rng) {
  const double a = random_double(rng, -30, 30);
  const double b =
      std::ldexp(random_double(rng, 0, 0), std::ilogb(a) - std::uniform_int_distribution<int>(1, 80)(rng));
  ex::DoubleWord x;
  ex::two_sum(a, b, x.hi, x.lo);
  return x;
}
mpq_class value(ex::DoubleWord x) { return q(x.hi) + q(x.lo); }
bool normalized(ex::DoubleWord x) { return x.hi + x.lo == x.hi; }

/// |computed − exact| ≤ bound·|exact|, in exact rationals.
::testing::AssertionResult within(ex::DoubleWord got, const mpq_class& exact, const mpq_class& bound) {
  const mpq_class err = abs(value(got) - exact);
  if (err <= bound * abs(exact)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "relative error " << mpq_class(err / abs(exact)).get_d() / 0x1p-106
                                       << " u² exceeds the bound " << bound.get_d() / 0x1p-106 << " u²";
}

TEST(DoubleWord, SumAndProductStayWithinTheBoundsStageWAssumes) {
  const mpq_class u = q(0x1p-53);
  const mpq_class add_bound = 3 * u * u + 13 * u * u * u, mul_bound = 8 * u * u * (1 + 3 * u);
  std::mt19937_64 rng(2017);
  for (int i = 0; i < 20000; ++i) {
    const ex::DoubleWord x = random_dw(rng), y = random_dw(rng);
    const ex::DoubleWord s = x + y, d = x - y, p = x * y;
    ASSERT_TRUE(within(s, value(x) + value(y), add_bound)) << i;
    ASSERT_TRUE(within(d, value(x) - value(y), add_bound)) << i;
    ASSERT_TRUE(within(p, value(x) * value(y), mul_bound)) << i;
    EXPECT_TRUE(normalized(s) && normalized(d) && normalized(p)) << i;
    // Cancellation: y close to x (the case a sloppy double-word addition gets wrong).
    ex::DoubleWord z{x.hi, -x.lo * 0.75};
    if (rng() & 1) z.hi = std::nextafter(x.hi, 0.0);
    if (z.hi + z.lo != z.hi) continue;  // keep z a double-word
    const ex::DoubleWord c = x - z;
    if (value(x) != value(z)) {
      ASSERT_TRUE(within(c, value(x) - value(z), add_bound)) << i;
    }
  }
}

TEST(DoubleWord, ExactWhereTheOperandsAreShort) {
  // Sums and products of small integers are exact in double-words too.
  std::mt19937_64 rng(5);
  for (int i = 0; i < 1000; ++i) {
    const double a = static_cast<double>(rng() % 100000), b = static_cast<double>(rng() % 100000);
    const ex::DoubleWord x{a, 0.0}, y{b, 0.0};
    EXPECT_EQ(value(x * y), q(a) * q(b));
    EXPECT_EQ(value(x - y), q(a) - q(b));
  }
}

}  // namespace
