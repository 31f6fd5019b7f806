#pragma once
/// \file spatial_sort.hpp
/// Insertion orders. `brio` is the biased randomized insertion order of Amenta, Choi and Rote
/// ("Incremental constructions con BRIO", SoCG 2003): points are shuffled, split into rounds of
/// geometrically growing size (each round half of what remains), and each round is sorted along a
/// Hilbert curve, so walks are short while the randomisation keeps the expected cost optimal.
/// The 3D Hilbert index is Skilling's ("Programming the Hilbert curve", AIP Conf. Proc. 707, 2004),
/// on a grid over the bounding box, as fine as fits beside the point index in one 64-bit sort key;
/// hilbert_index_3d runs his transform as a state machine (one table entry per level, spatial_sort.cpp),
/// and hilbert_transpose_3d is the transform itself, which the tests hold the index to.
#include <array>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "molar/triangulation/mesh_data.hpp"

namespace molar::triangulation {

enum class InsertionOrder { brio, hilbert, input };

/// Skilling's (2004) transform of a point's coordinates (scaled to [0, 2^bits), bits ≤ 21) into the
/// "transpose" of its Hilbert index: bit b of the index's triple b is in X[0], X[1], X[2].
std::array<std::uint32_t, 3> hilbert_transpose_3d(std::uint32_t x, std::uint32_t y, std::uint32_t z,
                                                  int bits) noexcept;
/// 3·bits-bit Hilbert index of a point whose coordinates are already scaled to [0, 2^bits), bits ≤ 21:
/// the transpose's bits interleaved (X[0]'s the most significant of each triple), level by level
/// from a table rather than through the transpose.
std::uint64_t hilbert_index_3d(std::uint32_t x, std::uint32_t y, std::uint32_t z, int bits = 21) noexcept;

/// `threads` below: the keys, the sorts and the bounding box run on that many threads (blocks of at
/// least 2^15 points each; the shuffle stays on one). The keys are distinct, so the order is the same
/// permutation for every thread count.

/// Sorts `indices` (into `points`) along the Hilbert curve of their common bounding box.
void hilbert_sort(const PointSet& points, std::span<Index> indices, unsigned threads = 1);

/// The insertion order of all points for `order`; `seed` drives the shuffle of `brio`.
std::vector<Index> insertion_order(const PointSet& points, InsertionOrder order, std::uint64_t seed,
                                   unsigned threads = 1);

/// Reorders `indices` (into `points`) in place for `order`: the insertion order of a batch of points
/// added to an existing triangulation.
void order_indices(const PointSet& points, std::span<Index> indices, InsertionOrder order, std::uint64_t seed,
                   unsigned threads = 1);

/// Writes the coordinates of points[order[k]] to out[3k .. 3k+2] for every k, on `threads`
/// threads (blocks of at least 2^15 points), prefetching a few points ahead: the order is
/// scattered over the input, so each read is a likely cache miss. `out` holds 3·order.size().
void gather_in_order(const PointSet& points, std::span<const Index> order, double* out, unsigned threads = 1);

}  // namespace molar::triangulation
