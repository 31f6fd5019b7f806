#pragma once
/// \file jump_table.hpp
/// Where a one-thread walk starts after a long jump of the insertion order.
///
/// Consecutive points of a Hilbert order are near, except where the curve leaves the points and
/// comes back elsewhere. On stacked contours (points on closed curves in parallel planes, the
/// tooth's input) the curve crosses the empty inside of the shape, the next point lands some way
/// along the same ring, and the walk from the last star crosses every thin wedge between the two:
/// at 1M points, 7% of the last BRIO round's walks took over 50 steps (141 on average) after
/// jumps of 0.39 against a mean of 0.054, and those walks were half of the 19M walk steps.
///
/// The table remembers, per cell of a grid, a tetrahedron of the star of the last point inserted
/// there. A walk whose point is more than three mean distances from the last point starts from
/// the tetrahedron of its cell instead, if that one is still alive: a deleted tetrahedron's slot is
/// mostly taken again by a tetrahedron of the same cavity (new tetrahedra reuse the cavity's slots
/// first), so a live slot found there is still near. The start only changes how far the walk goes,
/// not the mesh (the cavity is every tetrahedron in conflict, wherever the walk found the first).
///
/// The cells are cubes of a power-of-two side between 1 and 2 times the mean distance between
/// consecutive points (a running mean over the last few hundred), so the grid follows the density
/// of the BRIO rounds. The level is part of each cell's key; a lookup tries the cell of the
/// current level, then that of the level before, whose entries the points of the earlier rounds
/// left (with the current level alone, a round would start with an empty table: 17.1M instead of
/// 13.2M walk steps on 1M contours). Each entry is a 32-bit key fingerprint and a tetrahedron
/// (8 bytes), in a direct-mapped table of a quarter as many entries as points (at most 2^21): a
/// collision or a false match only costs a longer walk, from a live tetrahedron.
///
/// Measured (1M points, one thread, walk steps): contours 19.06M → 15.12M, rings 7.53M → 7.01M,
/// sphere 5.60M → 5.38M, uniform and grid unchanged (4.56M, 3.09M). Tuned on contours and uniform:
/// a lookup after jumps of over 2 mean distances took contours to 13.7M but sent uniform's walks
/// from the hot last star to colder places (steps 4.60M, the build about 2% slower); cells of 1–2
/// mean distances against 1.5–3 and 2–4: 13.2M against 15.6M and 14.5M; the current level's
/// cells alone: 17.1M. The distance is the L1 one (no square root per insertion).
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "molar/triangulation/mesh_data.hpp"

namespace molar::triangulation {

class JumpTable {
 public:
  /// Forgets every entry and the last point (a new build).
  void clear() noexcept { *this = JumpTable{}; }

  /// The start of the walk to p: `hint`, unless p is more than three mean distances (and more than
  /// a cell) from the last point recorded and p's cell holds a tetrahedron for which `live` is true.
  template <class Live>
  [[gnu::always_inline]] Index start(const double* p, Index hint, const Live& live) noexcept {
    if (!has_last_) return hint;
    const double d = std::abs(p[0] - last_[0]) + std::abs(p[1] - last_[1]) + std::abs(p[2] - last_[2]);
    if (std::isfinite(d)) mean_ += (d - mean_) * (1.0 / 256);
    if (!(d > 3 * mean_) || !(d * d > cell_square_) || entries_.empty()) return hint;
    ++lookups_;
    // The current level's cell, then the last level's (the entries recorded before the level changed).
    const std::uint64_t now = key(p);
    for (const std::uint64_t k : {now, level_ != previous_.level ? key(p, previous_) : now}) {
      const Entry& e = entries_[slot(k)];
      if (e.fingerprint == fingerprint(k) && e.tet != no_index && live(e.tet)) {
        ++jumps_;
        return e.tet;
      }
    }
    return hint;
  }

  /// After p is inserted: t is a tetrahedron of its star. `points`: how many points the build has
  /// (sizes the table on the first call).
  [[gnu::always_inline]] void record(const double* p, Index t, std::size_t points) {
    std::copy_n(p, 3, last_);
    has_last_ = true;
    if (++since_level_ == level_every) [[unlikely]] {
      since_level_ = 0;
      relevel();
    }
    if (entries_.empty()) [[unlikely]]
      allocate(points);
    const std::uint64_t k = key(p);
    entries_[slot(k)] = Entry{fingerprint(k), t};
  }

  /// Walks that consulted the table, and those that started from it (for tests and profiles).
  std::size_t lookups() const noexcept { return lookups_; }
  std::size_t jumps() const noexcept { return jumps_; }
  std::size_t bytes() const noexcept { return entries_.capacity() * sizeof(Entry); }

 private:
  struct Entry {
    std::uint32_t fingerprint = 0;
    Index tet = no_index;
  };
  static constexpr std::size_t level_every = 1024;

  struct Level {
    int level = 0;
    double inverse_cell = 1;
  };
  [[gnu::noinline]] void allocate(std::size_t points) {
    entries_.assign(std::clamp<std::size_t>(std::bit_ceil(points / 4 + 1), 1024, std::size_t{1} << 21),
                    Entry{});
  }
  [[gnu::always_inline]] std::uint64_t key(const double* p) const noexcept {
    return key(p, Level{level_, inverse_cell_});
  }
  /// The cell's coordinates and the level, each times an odd constant, summed, then mixed by a
  /// xorshift-multiply (the slot takes the low bits, the fingerprint the high ones).
  [[gnu::always_inline]] static std::uint64_t key(const double* p, Level l) noexcept {
    // Truncation toward zero makes the cells at 0 twice as wide: harmless for a hint. The clamp
    // keeps the conversion defined for huge, infinite and NaN coordinates (a NaN fails `>`).
    constexpr double limit = 0x1p62;
    constexpr std::uint64_t odd[4] = {0x9E3779B97F4A7C15ull, 0xBF58476D1CE4E5B9ull, 0x94D049BB133111EBull,
                                      0xD6E8FEB86659FD93ull};
    std::uint64_t h = static_cast<std::uint64_t>(l.level) * odd[3];
    for (int k = 0; k < 3; ++k) {
      double x = p[k] * l.inverse_cell;
      if (!(x > -limit)) x = -limit;
      if (!(x < limit)) x = limit;
      h += static_cast<std::uint64_t>(static_cast<std::int64_t>(x)) * odd[k];
    }
    h ^= h >> 29;
    h *= odd[1];
    return h ^ (h >> 32);
  }
  std::size_t slot(std::uint64_t k) const noexcept {
    return static_cast<std::size_t>(k) & (entries_.size() - 1);
  }
  static std::uint32_t fingerprint(std::uint64_t k) noexcept { return static_cast<std::uint32_t>(k >> 32); }

  /// Cells of side 2^e between 1 and 2 mean distances, the mean in the Euclidean norm taken as the
  /// L1 one over 1.5 (the two norms' ratio averaged over directions is about 1.5).
  [[gnu::noinline]] void relevel() noexcept {
    const double target = mean_ * mean_ * (1.0 / 2.25);
    if (!(target > 0) || !std::isfinite(target)) return;
    int exponent;
    std::frexp(target, &exponent);  // target < 2^exponent
    set_level(std::clamp((exponent + (exponent > 0 ? 1 : 0)) / 2, -500, 500));
  }
  void set_level(int e) noexcept {
    if (e != level_) previous_ = Level{level_, inverse_cell_};
    level_ = e;
    inverse_cell_ = std::ldexp(1.0, -e);
    cell_square_ = std::ldexp(1.0, 2 * e);
  }

  std::vector<Entry> entries_;
  double last_[3] = {0, 0, 0};
  bool has_last_ = false;
  double mean_ = 0;  ///< running mean of the L1 distance between consecutive points (no square root)
  std::size_t since_level_ = 0;
  int level_ = 0;
  Level previous_;
  double inverse_cell_ = 1;
  /// The cell's side squared; infinite until the first level is set, so that no lookup is made
  /// while the running mean starts from 0 (every early step would look like a long jump).
  double cell_square_ = std::numeric_limits<double>::infinity();
  std::size_t lookups_ = 0, jumps_ = 0;
};

}  // namespace molar::triangulation
