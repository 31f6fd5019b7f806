#include "molar/triangulation/spatial_sort.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "molar/triangulation/bounding_box.hpp"
#include "molar/triangulation/random.hpp"

namespace molar::triangulation {

std::uint64_t hilbert_index_3d(std::uint32_t x, std::uint32_t y, std::uint32_t z, int bits) noexcept {
  // Skilling (2004): transform the coordinates in place into the "transpose" of the Hilbert index,
  // then interleave their bits (x holds the most significant bit of each triple).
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

namespace {

/// Hilbert keys on one grid over the bounding box of `indices`, packed with the index into one
/// 64-bit word (key in the high bits) so that sorting words sorts along the curve. The grid has
/// as many bits per axis as the index leaves room for (≥ 2^13 cells per axis up to 2^25 points).
class HilbertKeys {
 public:
  HilbertKeys(const PointSet& points, std::span<const Index> indices) : points_(points) {
    BoundingBox box;
    for (Index i : indices) box.add(points[i]);
    for (int k = 0; k < 3; ++k) lo_[k] = box.lo[k];
    extent_ = box.largest_side();
    index_bits_ = 1;
    while (index_bits_ < 40 && (std::uint64_t(1) << index_bits_) < points.size()) ++index_bits_;
    bits_ = std::clamp((64 - index_bits_) / 3, 1, 21);
    // One scale for all axes keeps the curve's cells cubes, so locality is isotropic.
    const double cells = double((std::uint64_t(1) << bits_) - 1);
    scale_ = extent_ > 0 ? cells / extent_ : 0.0;
    max_ = cells;
  }

  std::uint64_t word(Index i) const noexcept {
    const double* p = points_[i];
    std::uint32_t c[3];
    for (int k = 0; k < 3; ++k)
      c[k] = static_cast<std::uint32_t>(std::clamp((p[k] - lo_[k]) * scale_, 0.0, max_));
    return (hilbert_index_3d(c[0], c[1], c[2], bits_) << index_bits_) | i;
  }
  Index index(std::uint64_t w) const noexcept {
    return static_cast<Index>(w & ((std::uint64_t(1) << index_bits_) - 1));
  }

 private:
  const PointSet& points_;
  double lo_[3]{}, extent_ = 0, scale_ = 0, max_ = 0;
  int index_bits_ = 1, bits_ = 21;
};

void sort_range(const HilbertKeys& keys, std::span<Index> indices, std::vector<std::uint64_t>& words) {
  words.resize(indices.size());
  for (std::size_t j = 0; j < indices.size(); ++j) words[j] = keys.word(indices[j]);
  std::sort(words.begin(), words.end());
  for (std::size_t j = 0; j < indices.size(); ++j) indices[j] = keys.index(words[j]);
}

}  // namespace

void hilbert_sort(const PointSet& points, std::span<Index> indices) {
  if (indices.size() < 2) return;
  const HilbertKeys keys(points, indices);
  std::vector<std::uint64_t> words;
  sort_range(keys, indices, words);
}

std::vector<Index> insertion_order(const PointSet& points, InsertionOrder order, std::uint64_t seed) {
  std::vector<Index> idx(points.size());
  std::iota(idx.begin(), idx.end(), Index{0});
  order_indices(points, idx, order, seed);
  return idx;
}

void order_indices(const PointSet& points, std::span<Index> idx, InsertionOrder order, std::uint64_t seed) {
  if (order == InsertionOrder::input) return;
  if (order == InsertionOrder::hilbert) {
    hilbert_sort(points, idx);
    return;
  }
  // splitmix64 + Fisher–Yates rather than std::shuffle, whose permutation differs between standard
  // libraries: the same seed gives the same order, hence the same mesh, with any toolchain.
  SplitMix64 rng(seed);
  shuffle(idx, rng);
  // Rounds from the end: the last round is the larger half of what remains, as in CGAL's
  // multiscale sort with ratio 1/2; the first round (below the threshold) is sorted too. All rounds
  // share one grid over the whole bounding box.
  const HilbertKeys keys(points, idx);
  std::vector<std::uint64_t> words;
  constexpr std::size_t threshold = 64;
  std::size_t end = idx.size();
  while (end > 0) {
    const std::size_t begin = end > threshold ? end / 2 : 0;
    sort_range(keys, idx.subspan(begin, end - begin), words);
    end = begin;
  }
}

}  // namespace molar::triangulation
