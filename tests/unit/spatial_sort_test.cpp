// Parallel ordering (spatial_sort.hpp): the BRIO and Hilbert orders on 2 and 4 threads are the same
// permutation as on one, on every point family, at sizes where every round above 2^16 points is keyed
// and sorted in blocks on several threads and merged.
#include "molar/triangulation/spatial_sort.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <string>
#include <vector>

#include "molar/experiments/families.hpp"

namespace {

using namespace molar;
using triangulation::Index;
using triangulation::InsertionOrder;

bool is_permutation_of_all(std::vector<Index> v) {
  std::sort(v.begin(), v.end());
  for (std::size_t i = 0; i < v.size(); ++i)
    if (v[i] != i) return false;
  return true;
}

/// Skilling's transpose, then the bits interleaved one by one (x's bit first in each triple): the
/// index hilbert_index_3d must return, whatever its own interleaving.
std::uint64_t reference_index(std::uint32_t x, std::uint32_t y, std::uint32_t z, int bits) {
  std::uint32_t X[3] = {x, y, z};
  const std::uint32_t M = 1u << (bits - 1);
  for (std::uint32_t Q = M; Q > 1; Q >>= 1) {
    const std::uint32_t P = Q - 1;
    for (int i = 0; i < 3; ++i) {
      if (X[i] & Q) {
        X[0] ^= P;
      } else {
        const std::uint32_t t = (X[0] ^ X[i]) & P;
        X[0] ^= t;
        X[i] ^= t;
      }
    }
  }
  for (int i = 1; i < 3; ++i) X[i] ^= X[i - 1];
  std::uint32_t t = 0;
  for (std::uint32_t Q = M; Q > 1; Q >>= 1)
    if (X[2] & Q) t ^= Q - 1;
  for (int i = 0; i < 3; ++i) X[i] ^= t;
  std::uint64_t key = 0;
  for (int b = bits - 1; b >= 0; --b)
    for (int i = 0; i < 3; ++i) key = (key << 1) | ((X[i] >> b) & 1u);
  return key;
}

TEST(SpatialSort, HilbertIndexIsSkillingsInterleavedBitByBit) {
  std::uint64_t s = 12345;
  for (int bits : {1, 2, 5, 13, 20, 21})
    for (int k = 0; k < 20000; ++k) {
      std::uint32_t c[3];
      for (auto& v : c) {
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        v = static_cast<std::uint32_t>(s >> 33) & ((1u << bits) - 1);
      }
      ASSERT_EQ(triangulation::hilbert_index_3d(c[0], c[1], c[2], bits),
                reference_index(c[0], c[1], c[2], bits))
          << bits << " bits: " << c[0] << " " << c[1] << " " << c[2];
    }
  // The curve's first cells for 1 bit: a Hilbert curve visits the 8 corners, each once.
  std::vector<std::uint64_t> corners;
  for (int c = 0; c < 8; ++c)
    corners.push_back(triangulation::hilbert_index_3d(c & 1, (c >> 1) & 1, c >> 2, 1));
  std::sort(corners.begin(), corners.end());
  for (int c = 0; c < 8; ++c) EXPECT_EQ(corners[c], std::uint64_t(c));
}

TEST(SpatialSort, ParallelOrdersAreTheSequentialPermutation) {
  for (const auto& f : experiments::family_table) {
    const std::string name = f.name;
    const auto points = experiments::family(name, name == "lattice-sphere" ? 1500625 : 300000, 7);
    for (const InsertionOrder order : {InsertionOrder::brio, InsertionOrder::hilbert}) {
      const std::vector<Index> one = triangulation::insertion_order(points, order, 3, 1);
      ASSERT_EQ(one.size(), points.size()) << name;
      EXPECT_TRUE(is_permutation_of_all(one)) << name;
      for (const unsigned threads : {2u, 4u, 3u}) {
        const std::vector<Index> many = triangulation::insertion_order(points, order, 3, threads);
        EXPECT_TRUE(many == one) << name << " on " << threads << " threads, order " << int(order);
      }
    }
  }
}

TEST(SpatialSort, BatchOrderOnThreadsIsTheSequentialOne) {
  const auto points = experiments::family("uniform", 400000, 9);
  std::vector<Index> a(points.size() / 2), b;
  std::iota(a.begin(), a.end(), Index{points.size() / 4});  // a batch of indices into the points
  b = a;
  triangulation::order_indices(points, a, InsertionOrder::brio, 5, 1);
  triangulation::order_indices(points, b, InsertionOrder::brio, 5, 3);
  EXPECT_TRUE(a == b);
  // And the Hilbert order really follows the curve: neighbours in the order are near in space (the
  // mean step is a few point spacings, against a third of the cube for a random order).
  std::vector<Index> h(points.size());
  std::iota(h.begin(), h.end(), Index{0});
  triangulation::hilbert_sort(points, h, 2);
  double step = 0;
  for (std::size_t i = 1; i < h.size(); ++i) {
    double d = 0;
    for (int k = 0; k < 3; ++k)
      d += (points[h[i]][k] - points[h[i - 1]][k]) * (points[h[i]][k] - points[h[i - 1]][k]);
    step += std::sqrt(d);
  }
  EXPECT_LT(step / double(h.size() - 1), 0.05);
}

}  // namespace
