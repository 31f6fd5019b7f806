#include "molar/triangulation/spatial_sort.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

namespace molar::triangulation {

std::uint64_t hilbert_index_3d(std::uint32_t x, std::uint32_t y, std::uint32_t z) noexcept {
  // Skilling (2004): transform the coordinates in place into the "transpose" of the Hilbert index,
  // then interleave their bits (x holds the most significant bit of each triple).
  constexpr int bits = 21;
  std::uint32_t X[3] = {x, y, z};
  const std::uint32_t M = 1u << (bits - 1);
  // Inverse undo of excess work.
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
  // Gray encode.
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

void hilbert_sort(const PointSet& points, std::span<Index> indices) {
  if (indices.size() < 2) return;
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) {
    lo[k] = std::numeric_limits<double>::infinity();
    hi[k] = -lo[k];
  }
  for (Index i : indices)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], points[i][k]);
      hi[k] = std::max(hi[k], points[i][k]);
    }
  // One scale for all axes keeps the curve's cells cubes, so locality is isotropic.
  double extent = 0;
  for (int k = 0; k < 3; ++k) extent = std::max(extent, hi[k] - lo[k]);
  const double scale = extent > 0 ? (double((1u << 21) - 1)) / extent : 0.0;
  std::vector<std::pair<std::uint64_t, Index>> keyed(indices.size());
  for (std::size_t j = 0; j < indices.size(); ++j) {
    const double* p = points[indices[j]];
    std::uint32_t c[3];
    for (int k = 0; k < 3; ++k) {
      const double s = (p[k] - lo[k]) * scale;
      c[k] = static_cast<std::uint32_t>(std::clamp(s, 0.0, double((1u << 21) - 1)));
    }
    keyed[j] = {hilbert_index_3d(c[0], c[1], c[2]), indices[j]};
  }
  std::sort(keyed.begin(), keyed.end());
  for (std::size_t j = 0; j < indices.size(); ++j) indices[j] = keyed[j].second;
}

std::vector<Index> insertion_order(const PointSet& points, InsertionOrder order, std::uint64_t seed) {
  std::vector<Index> idx(points.size());
  std::iota(idx.begin(), idx.end(), Index{0});
  if (order == InsertionOrder::input) return idx;
  if (order == InsertionOrder::hilbert) {
    hilbert_sort(points, idx);
    return idx;
  }
  std::mt19937_64 rng(seed);
  std::shuffle(idx.begin(), idx.end(), rng);
  // Rounds from the end: the last round is the larger half of what remains, as in CGAL's
  // multiscale sort with ratio 1/2; the first round (below the threshold) is sorted too.
  constexpr std::size_t threshold = 64;
  std::size_t end = idx.size();
  while (end > 0) {
    const std::size_t begin = end > threshold ? end / 2 : 0;
    hilbert_sort(points, std::span<Index>(idx.data() + begin, end - begin));
    end = begin;
  }
  return idx;
}

}  // namespace molar::triangulation
