// Parallel ordering (spatial_sort.hpp): the BRIO and Hilbert orders on 2 and 4 threads are the same
// permutation as on one, on every point family, at sizes where every round above 2^16 points is keyed
// and sorted in blocks on several threads and merged.
#include "molar/triangulation/spatial_sort.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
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

/// The transpose's bits interleaved one by one (X[0]'s bit first in each triple): the index
/// hilbert_index_3d must return, whatever its own interleaving.
std::uint64_t interleaved_bit_by_bit(const std::array<std::uint32_t, 3>& X, int bits) {
  std::uint64_t key = 0;
  for (int b = bits - 1; b >= 0; --b)
    for (int i = 0; i < 3; ++i) key = (key << 1) | ((X[i] >> b) & 1u);
  return key;
}

// Catches: a wrong mask or shift in the index's interleave (its spread of each coordinate's bits
// three apart), at every bit width up to 21.
TEST(SpatialSort, HilbertIndexIsTheTransposeInterleavedBitByBit) {
  std::uint64_t s = 12345;
  for (int bits : {1, 2, 5, 13, 14, 20, 21})
    for (int k = 0; k < 20000; ++k) {
      std::uint32_t c[3];
      for (auto& v : c) {
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        v = static_cast<std::uint32_t>(s >> 33) & ((1u << bits) - 1);
      }
      ASSERT_EQ(triangulation::hilbert_index_3d(c[0], c[1], c[2], bits),
                interleaved_bit_by_bit(triangulation::hilbert_transpose_3d(c[0], c[1], c[2], bits), bits))
          << bits << " bits: " << c[0] << " " << c[1] << " " << c[2];
    }
  // The curve's first cells for 1 bit: a Hilbert curve visits the 8 corners, each once.
  std::vector<std::uint64_t> corners;
  for (int c = 0; c < 8; ++c)
    corners.push_back(triangulation::hilbert_index_3d(c & 1, (c >> 1) & 1, c >> 2, 1));
  std::sort(corners.begin(), corners.end());
  for (int c = 0; c < 8; ++c) EXPECT_EQ(corners[c], std::uint64_t(c));
}

// Catches: a transform that is no Hilbert curve (a wrong step of Skilling's transform, a Gray code
// left out), checked by what defines the curve rather than by a second copy of the transform: it
// numbers the 2^(3·bits) cells once each, starts at the origin, and the cell after each cell is
// one of its six face neighbours — on whole cubes up to 5 bits, and around random cells at 21.
TEST(SpatialSort, HilbertIndexWalksFromFaceNeighbourToFaceNeighbour) {
  using triangulation::hilbert_index_3d;
  for (int bits = 1; bits <= 5; ++bits) {
    const std::uint32_t side = 1u << bits;
    std::vector<std::array<std::uint32_t, 3>> cell_of(std::size_t(side) * side * side, {side, side, side});
    for (std::uint32_t x = 0; x < side; ++x)
      for (std::uint32_t y = 0; y < side; ++y)
        for (std::uint32_t z = 0; z < side; ++z) {
          const std::uint64_t h = hilbert_index_3d(x, y, z, bits);
          ASSERT_LT(h, cell_of.size()) << bits;
          ASSERT_EQ(cell_of[h][0], side) << bits << ": index " << h << " given twice";
          cell_of[h] = {x, y, z};
        }
    EXPECT_EQ(cell_of[0], (std::array<std::uint32_t, 3>{0, 0, 0})) << bits;
    for (std::size_t h = 0; h + 1 < cell_of.size(); ++h) {
      int distance = 0;
      for (int i = 0; i < 3; ++i) distance += std::abs(int(cell_of[h][i]) - int(cell_of[h + 1][i]));
      ASSERT_EQ(distance, 1) << bits << " bits, index " << h;
    }
  }
  std::uint64_t s = 777;
  const std::uint64_t last = (std::uint64_t(1) << 63) - 1;
  for (int k = 0; k < 20000; ++k) {
    std::uint32_t c[3];
    for (auto& v : c) {
      s = s * 6364136223846793005ull + 1442695040888963407ull;
      v = static_cast<std::uint32_t>(s >> 33) & ((1u << 21) - 1);
    }
    const std::uint64_t h = hilbert_index_3d(c[0], c[1], c[2], 21);
    int next = 0, previous = 0;
    for (int i = 0; i < 3; ++i)
      for (int d : {-1, 1}) {
        std::uint32_t n[3] = {c[0], c[1], c[2]};
        if ((d < 0 && n[i] == 0) || (d > 0 && n[i] == (1u << 21) - 1)) continue;
        n[i] += d;
        const std::uint64_t g = hilbert_index_3d(n[0], n[1], n[2], 21);
        next += g == h + 1;
        previous += h > 0 && g == h - 1;
      }
    ASSERT_EQ(next, h < last ? 1 : 0) << c[0] << " " << c[1] << " " << c[2];
    ASSERT_EQ(previous, h > 0 ? 1 : 0) << c[0] << " " << c[1] << " " << c[2];
  }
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

// Catches: a block of the parallel gather written at another block's place, or a point skipped at
// a block boundary.
TEST(SpatialSort, GatherInOrderCopiesEachPointToItsRank) {
  const auto points = experiments::family("uniform", 200000, 4);
  const std::vector<Index> order = triangulation::insertion_order(points, InsertionOrder::brio, 3, 1);
  for (const unsigned threads : {1u, 2u, 3u}) {
    std::vector<double> out(3 * order.size(), -1.0);
    triangulation::gather_in_order(points, order, out.data(), threads);
    std::size_t wrong = 0;
    for (std::size_t k = 0; k < order.size(); ++k)
      for (int c = 0; c < 3; ++c) wrong += out[3 * k + c] != points[order[k]][c];
    EXPECT_EQ(wrong, 0u) << threads << " threads";
  }
}

TEST(SpatialSort, BatchOrderOnThreadsIsTheSequentialOne) {
  const auto points = experiments::family("uniform", 400000, 9);
  std::vector<Index> a(points.size() / 2), b;
  std::iota(a.begin(), a.end(), static_cast<Index>(points.size() / 4));  // a batch of indices into the points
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
