#include "molar/triangulation/spatial_sort.hpp"

#include <algorithm>
#include <boost/sort/spreadsort/integer_sort.hpp>
#include <cmath>
#include <limits>
#include <numeric>
#include <thread>

#include "molar/triangulation/bounding_box.hpp"
#include "molar/triangulation/in_parallel.hpp"
#include "molar/triangulation/prefault.hpp"
#include "molar/triangulation/random.hpp"

namespace molar::triangulation {

std::array<std::uint32_t, 3> hilbert_transpose_3d(std::uint32_t x, std::uint32_t y, std::uint32_t z,
                                                  int bits) noexcept {
  // Skilling (2004): transform the coordinates in place into the "transpose" of the Hilbert index.
  std::array<std::uint32_t, 3> X{x, y, z};
  const std::uint32_t M = 1u << (bits - 1);
  // Inverse undo of excess work. Branch-free: the bit tested is a coin toss for scattered points
  // (63 mispredictable branches per key at 21 bits). Bit set: invert X[0]'s low bits; clear:
  // exchange the low bits of X[0] and X[i] (nothing for i = 0).
  for (std::uint32_t Q = M; Q > 1; Q >>= 1) {
    const std::uint32_t P = Q - 1;
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t set = 0u - ((X[i] & Q) != 0);  // all ones when the bit is set
      const std::uint32_t t = (X[0] ^ X[i]) & P & ~set;
      X[0] ^= (P & set) | t;
      if (i != 0) X[i] ^= t;
    }
  }
  // Gray encode.
  for (int i = 1; i < 3; ++i) X[i] ^= X[i - 1];
  std::uint32_t t = 0;
  for (std::uint32_t Q = M; Q > 1; Q >>= 1)
    if (X[2] & Q) t ^= Q - 1;
  for (int i = 0; i < 3; ++i) X[i] ^= t;
  return X;
}

namespace {

/// Skilling's transform as a state machine, one table entry per level of the index. The steps at
/// level Q (the loop above) test bit Q of X[0], X[1], X[2], which no step at Q or below changes,
/// and act on the bits below Q only, by inverting X[0]'s or exchanging X[0]'s and X[i]'s. So after
/// the levels above b, X[j]'s bits below them are coordinate perm[j]'s, inverted where flip bit j
/// is set: a signed permutation of the axes, which fixes X's bits at b, and with them this level's
/// steps and the next permutation. The Gray code is bitwise, and its last step XORs into bit b the
/// parity of the Gray-coded X[2]'s bits above b. A state is (permutation, flips, parity): 6 · 8 · 2.
/// On 1M points the keys took 48 ns each in the loops (2% of a one-thread build), ~10 ns here.
struct HilbertStateTable {
  static constexpr int states = 96;
  /// entry[state][x_b y_b z_b] = next state << 3 | the index's 3 bits at this level.
  std::uint16_t entry[states][8]{};
};

constexpr HilbertStateTable make_hilbert_table() {
  constexpr int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  const auto id = [&](const int(&perm)[3], int flip, int parity) {
    int p = 0;
    while (perms[p][0] != perm[0] || perms[p][1] != perm[1] || perms[p][2] != perm[2]) ++p;
    return (p * 8 + flip) * 2 + parity;
  };
  HilbertStateTable t;
  for (int p = 0; p < 6; ++p)
    for (int flip = 0; flip < 8; ++flip)
      for (int parity = 0; parity < 2; ++parity)
        for (int o = 0; o < 8; ++o) {
          const int bit[3] = {o >> 2 & 1, o >> 1 & 1, o & 1};  // x, y, z at this level
          int perm[3] = {perms[p][0], perms[p][1], perms[p][2]};
          int f[3] = {flip >> 0 & 1, flip >> 1 & 1, flip >> 2 & 1};
          int c[3];
          for (int j = 0; j < 3; ++j) c[j] = bit[perm[j]] ^ f[j];
          for (int i = 0; i < 3; ++i) {  // this level's steps, on the bits below it
            if (c[i]) {
              f[0] ^= 1;
            } else if (i != 0) {
              const int pj = perm[0], fj = f[0];
              perm[0] = perm[i], f[0] = f[i];
              perm[i] = pj, f[i] = fj;
            }
          }
          const int g0 = c[0], g1 = c[0] ^ c[1], g2 = c[0] ^ c[1] ^ c[2];
          const int digit = (g0 ^ parity) << 2 | (g1 ^ parity) << 1 | (g2 ^ parity);
          const int next = id(perm, f[0] | f[1] << 1 | f[2] << 2, parity ^ g2);
          t.entry[(p * 8 + flip) * 2 + parity][o] = static_cast<std::uint16_t>(next << 3 | digit);
        }
  return t;
}

constexpr HilbertStateTable hilbert_table = make_hilbert_table();

}  // namespace

std::uint64_t hilbert_index_3d(std::uint32_t x, std::uint32_t y, std::uint32_t z, int bits) noexcept {
  // The identity permutation, no flips, parity 0: state 0.
  unsigned state = 0;
  std::uint64_t key = 0;
  for (int b = bits - 1; b >= 0; --b) {
    const unsigned o = (x >> b & 1u) << 2 | (y >> b & 1u) << 1 | (z >> b & 1u);
    const unsigned e = hilbert_table.entry[state][o];
    key = key << 3 | (e & 7u);
    state = e >> 3;
  }
  return key;
}

namespace {

/// The smallest block worth a thread: starting one costs about as much as keying 2^15 points.
constexpr std::size_t min_block = std::size_t(1) << 15;

/// Runs body(k, begin, end) for up to `parts` contiguous blocks of [0, n), one thread each (block 0
/// on this one). Every step below writes only its own block, so the result is that of one thread.
template <class Body>
void in_blocks(unsigned parts, std::size_t n, const Body& body) {
  in_parallel(parts_for(n, parts, min_block), n, body);
}

/// Hilbert keys on one grid over the bounding box of `indices`, packed with the index into one
/// 64-bit word (key in the high bits) so that sorting words sorts along the curve. The grid has
/// as many bits per axis as the index leaves room for (≥ 2^13 cells per axis up to 2^25 points).
class HilbertKeys {
 public:
  HilbertKeys(const PointSet& points, std::span<const Index> indices, unsigned threads = 1)
      : points_(points) {
    // Per-block boxes joined: a minimum and a maximum are the same in any order.
    std::vector<BoundingBox> boxes(std::max(1u, threads));
    in_blocks(threads, indices.size(), [&](unsigned k, std::size_t begin, std::size_t end) {
      for (std::size_t j = begin; j < end; ++j) boxes[k].add(points[indices[j]]);
    });
    BoundingBox box;
    for (const BoundingBox& b : boxes)
      if (!b.empty()) {
        box.add(b.lo);
        box.add(b.hi);
      }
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
  void prefetch(Index i) const noexcept { prefetch_point(points_[i]); }
  Index index(std::uint64_t w) const noexcept {
    return static_cast<Index>(w & ((std::uint64_t(1) << index_bits_) - 1));
  }

 private:
  const PointSet& points_;
  double lo_[3]{}, extent_ = 0, scale_ = 0, max_ = 0;
  int index_bits_ = 1, bits_ = 21;
};

/// Sorts words[0, n) on `threads` threads: blocks sorted concurrently, then merged pairwise (each
/// level's merges concurrently) through `buffer`. The keys are distinct (the index is in the low
/// bits), so the sorted sequence, hence the order, is the same for every thread count — and for
/// every sorting algorithm: Boost's spreadsort (a radix-based hybrid) rather than std::sort took the
/// 1M uniform ordering from 0.197 to 0.162 s on one thread (the build 2.61 → 2.51 s), same order.
void parallel_sort(std::uint64_t* words, std::size_t n, unsigned threads,
                   std::vector<std::uint64_t>& buffer) {
  const unsigned parts = parts_for(n, threads, min_block);
  if (parts <= 1) {
    boost::sort::spreadsort::integer_sort(words, words + n);
    return;
  }
  std::vector<std::size_t> cut(parts + 1);
  for (unsigned k = 0; k <= parts; ++k) cut[k] = n * k / parts;
  in_blocks(parts, n, [&](unsigned k, std::size_t, std::size_t) {
    boost::sort::spreadsort::integer_sort(words + cut[k], words + cut[k + 1]);
  });
  reserve_resident(buffer, n, threads);
  buffer.resize(n);
  std::uint64_t* from = words;
  std::uint64_t* to = buffer.data();
  for (std::size_t width = 1; width < parts; width *= 2) {
    const std::size_t pairs = (parts + 2 * width - 1) / (2 * width);
    std::vector<std::thread> merges;
    auto merge = [&](std::size_t p) {
      const std::size_t a = cut[std::min<std::size_t>(2 * p * width, parts)];
      const std::size_t m = cut[std::min<std::size_t>((2 * p + 1) * width, parts)];
      const std::size_t b = cut[std::min<std::size_t>((2 * p + 2) * width, parts)];
      std::merge(from + a, from + m, from + m, from + b, to + a);
    };
    for (std::size_t p = 1; p < pairs; ++p) merges.emplace_back(merge, p);
    merge(0);
    for (auto& t : merges) t.join();
    std::swap(from, to);
  }
  if (from != words) std::copy(from, from + n, words);
}

/// words[j] = the key word of indices[j]. The indices may be in any order (a caller's subset):
/// the point a few steps ahead is prefetched, in case each is a cache miss.
void key_words(const HilbertKeys& keys, std::span<const Index> indices, std::vector<std::uint64_t>& words,
               unsigned threads) {
  reserve_resident(words, indices.size(), threads);
  words.resize(indices.size());
  in_blocks(threads, indices.size(), [&](unsigned, std::size_t begin, std::size_t end) {
    constexpr std::size_t ahead = 16;
    for (std::size_t j = begin; j < end; ++j) {
      if (j + ahead < end) keys.prefetch(indices[j + ahead]);
      words[j] = keys.word(indices[j]);
    }
  });
}

/// indices[j] = the index packed in words[j].
void indices_of(const HilbertKeys& keys, const std::vector<std::uint64_t>& words, std::span<Index> indices,
                unsigned threads) {
  in_blocks(threads, indices.size(), [&](unsigned, std::size_t begin, std::size_t end) {
    for (std::size_t j = begin; j < end; ++j) indices[j] = keys.index(words[j]);
  });
}

}  // namespace

void hilbert_sort(const PointSet& points, std::span<Index> indices, unsigned threads) {
  if (indices.size() < 2) return;
  const HilbertKeys keys(points, indices, threads);
  std::vector<std::uint64_t> words, buffer;
  key_words(keys, indices, words, threads);
  parallel_sort(words.data(), words.size(), threads, buffer);
  indices_of(keys, words, indices, threads);
}

void gather_in_order(const PointSet& points, std::span<const Index> order, double* out, unsigned threads) {
  in_blocks(threads, order.size(), [&](unsigned, std::size_t begin, std::size_t end) {
    constexpr std::size_t ahead = 16;
    for (std::size_t k = begin; k < end; ++k) {
      if (k + ahead < end) prefetch_point(points[order[k + ahead]]);
      std::copy_n(points[order[k]], 3, out + 3 * k);
    }
  });
}

std::vector<Index> insertion_order(const PointSet& points, InsertionOrder order, std::uint64_t seed,
                                   unsigned threads) {
  std::vector<Index> idx;
  reserve_resident(idx, points.size(), threads);  // the arrays here: prefault.hpp
  idx.resize(points.size());
  std::iota(idx.begin(), idx.end(), Index{0});
  order_indices(points, idx, order, seed, threads);
  return idx;
}

void order_indices(const PointSet& points, std::span<Index> idx, InsertionOrder order, std::uint64_t seed,
                   unsigned threads) {
  if (order == InsertionOrder::input) return;
  if (order == InsertionOrder::hilbert) {
    hilbert_sort(points, idx, threads);
    return;
  }
  // splitmix64 + Fisher–Yates rather than std::shuffle, whose permutation differs between standard
  // libraries: the same seed gives the same order, hence the same mesh, with any toolchain.
  // Rounds from the end: the last round is the larger half of what remains, as in CGAL's
  // multiscale sort with ratio 1/2; the first round (below the threshold) is sorted too. All rounds
  // share one grid over the whole bounding box, so each point's key is computed once, in the
  // caller's order (the points are read in sequence, not gathered after the shuffle), and the
  // words themselves are shuffled and sorted round by round: the swaps depend only on the size,
  // so this is the order of shuffling the indices and keying each round.
  const HilbertKeys keys(points, idx, threads);
  std::vector<std::uint64_t> words, buffer;
  key_words(keys, idx, words, threads);
  SplitMix64 rng(seed);
  shuffle(std::span<std::uint64_t>(words), rng);
  constexpr std::size_t threshold = 64;
  std::size_t end = idx.size();
  while (end > 0) {
    const std::size_t begin = end > threshold ? end / 2 : 0;
    parallel_sort(words.data() + begin, end - begin, threads, buffer);
    end = begin;
  }
  indices_of(keys, words, idx, threads);
}

}  // namespace molar::triangulation
