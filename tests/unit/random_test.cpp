// molar's one generator (triangulation/random.hpp): bounded integers and the shuffle BRIO uses.
#include "molar/triangulation/random.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

namespace {

using molar::triangulation::SplitMix64;

// Catches: an off-by-one or a wrong half of the 128-bit product in `below` (values ≥ bound), and a
// mapping that never reaches the top of the range.
TEST(Random, BelowStaysInRangeAndCoversIt) {
  SplitMix64 rng(3);
  for (std::uint64_t bound : {1ull, 2ull, 3ull, 7ull, 1000ull, (1ull << 63) + 1, ~0ull}) {
    std::uint64_t largest = 0;
    for (int i = 0; i < 2000; ++i) {
      const std::uint64_t x = rng.below(bound);
      ASSERT_LT(x, bound);
      largest = std::max(largest, x);
    }
    if (bound <= 7) {
      EXPECT_EQ(largest, bound - 1);
    }
    if (bound > 1000) {
      EXPECT_GT(largest, bound / 2);
    }
  }
}

// Catches: a biased mapping (e.g. taking the low bits, or modulo of a short draw): the counts of a
// 6-sided die stay within 5 standard deviations of uniform.
TEST(Random, BelowIsUniform) {
  SplitMix64 rng(11);
  std::vector<int> count(6, 0);
  const int n = 60000;
  for (int i = 0; i < n; ++i) ++count[rng.below(6)];
  for (int c : count) EXPECT_NEAR(c, n / 6, 5 * 91);  // sd = sqrt(n p (1 - p)) ≈ 91
}

// Catches: a shuffle that loses or repeats elements, or that depends on anything but the seed.
TEST(Random, ShuffleIsAReproduciblePermutation) {
  std::vector<int> a(1000), b(1000);
  std::iota(a.begin(), a.end(), 0);
  std::iota(b.begin(), b.end(), 0);
  SplitMix64 ra(5), rb(5);
  molar::triangulation::shuffle(std::span(a), ra);
  molar::triangulation::shuffle(std::span(b), rb);
  EXPECT_EQ(a, b);
  std::vector<int> sorted = a;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(sorted[i], i);
  int fixed = 0;
  for (int i = 0; i < 1000; ++i) fixed += a[i] == i;
  EXPECT_LT(fixed, 10);  // a uniform permutation fixes about one element
}

// Catches: the shuffle's draws made ahead (for the prefetch) taken in another order, or one too
// many or too few near the window's size, which changes the permutation, hence every BRIO order and
// every order-dependent mesh, from one version to the next.
TEST(Random, ShuffleIsFisherYatesWithTheGeneratorsDraws) {
  for (const std::size_t n : {0, 1, 2, 3, 15, 16, 17, 18, 33, 1000}) {
    std::vector<std::uint64_t> a(n), b(n);
    std::iota(a.begin(), a.end(), 0);
    std::iota(b.begin(), b.end(), 0);
    SplitMix64 ra(11), rb(11);
    molar::triangulation::shuffle(std::span(a), ra);
    for (std::size_t i = n; i > 1; --i) std::swap(b[i - 1], b[rb.below(i)]);
    EXPECT_EQ(a, b) << n << " items";
    EXPECT_EQ(ra(), rb()) << n << " items: the generator is left where the plain shuffle leaves it";
  }
}

}  // namespace
