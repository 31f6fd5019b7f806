#pragma once
/// \file tet_mesh.hpp
/// `TetMesh`: tetrahedra in flat 32-bit arrays, after Geogram's `cell_to_v_` / `cell_to_cell_`
/// and HXT's neighbour encoding.
///
/// - `vertex(t, i)`: vertex i of tetrahedron t (one `Tet` = 4 indices per slot, so the final mesh
///   can be compacted in place and handed out without a copy). Tetrahedra are positively
///   oriented (sign.hpp). The ghost vertex `infinite_vertex` stands for the point at infinity:
///   a ghost tetrahedron is a convex-hull face plus the ghost vertex, stored so that replacing the
///   ghost vertex *in place* by a point beyond the hull face gives a positive orientation.
/// - `neighbour(t, f)`: `4*u+g` where u is the tetrahedron across face f (the face opposite vertex
///   f) and g the index of that face in u; `no_index` on an open boundary.
/// - Freed slots are marked dead (`vertex(t,0) == vertex(t,1)`) and reused first; capacity is
///   reserved up front, so no insertion allocates once the mesh has grown.
/// - No per-tetrahedron mark: the core keeps what one insertion visited in a small table of its own
///   (watson.hpp, `VisitTable`), so a slot is its 4 vertices and 4 neighbour codes, 32 bytes.
#include <algorithm>
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "molar/triangulation/mesh_data.hpp"
#include "molar/triangulation/prefault.hpp"

namespace molar::triangulation {

inline constexpr Index infinite_vertex = 0xFFFFFFFEu;

/// Slot of the ghost vertex among a tetrahedron's four, or 4 for a finite one. Every conflict test
/// and walk step asks: with SSE2 one compare of the four words and a mask (the chain of four
/// compares and branches was 2% of a uniform build's instructions, cachegrind).
inline int ghost_slot_of(const Index* v) noexcept {
#if defined(__SSE2__)
  const __m128i words = _mm_loadu_si128(reinterpret_cast<const __m128i*>(v));
  const __m128i ghost = _mm_set1_epi32(static_cast<int>(infinite_vertex));
  const int mask = _mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(words, ghost)));
  return mask == 0 ? 4 : __builtin_ctz(static_cast<unsigned>(mask));
#else
  return v[0] == infinite_vertex   ? 0
         : v[1] == infinite_vertex ? 1
         : v[2] == infinite_vertex ? 2
         : v[3] == infinite_vertex ? 3
                                   : 4;
#endif
}

class TetMesh {
 public:
  void reserve(std::size_t tets) {
    v_.reserve(tets);
    n_.reserve(4 * tets);
  }
  void clear() {
    v_.clear();
    n_.clear();
    free_.clear();
  }

  std::size_t slots() const noexcept { return v_.size(); }
  std::size_t alive() const noexcept { return v_.size() - free_.size(); }

  Index vertex(Index t, int i) const noexcept { return v_[t][i]; }
  Index& vertex(Index t, int i) noexcept { return v_[t][i]; }
  const Index* vertices(Index t) const noexcept { return v_[t].data(); }
  Index* vertices(Index t) noexcept { return v_[t].data(); }
  Index neighbour(Index t, int f) const noexcept { return n_[4 * t + f]; }
  Index& neighbour(Index t, int f) noexcept { return n_[4 * t + f]; }
  Index& neighbour_code(Index code) noexcept { return n_[code]; }

  /// A tetrahedron's four vertices are distinct, so two equal words mark a slot that holds none: a
  /// released slot (no_index twice) or an appended one (zeros, as resize leaves them).
  bool is_dead(Index t) const noexcept { return v_[t][0] == v_[t][1]; }

  /// Slot of the ghost vertex in t, or 4 for a finite tetrahedron.
  int ghost_slot(Index t) const noexcept { return ghost_slot_of(vertices(t)); }
  bool is_ghost(Index t) const noexcept { return ghost_slot(t) != 4; }

  /// A fresh slot (reused if one is free). Its contents are undefined until written.
  Index allocate() {
    if (!free_.empty()) {
      const Index t = free_.back();
      free_.pop_back();
      return t;
    }
    // Grow by a block of dead slots, handed out in increasing order before any later one (the
    // free list is a stack): the same slot numbers as growing by one, without two out-of-line
    // vector resizes per new slot.
    const Index t = append_dead(grow_block);
    for (Index k = grow_block - 1; k >= 1; --k) free_.push_back(t + k);
    return t;
  }
  static constexpr Index grow_block = 64;
  void release(Index t) {
    v_[t][0] = v_[t][1] = no_index;
    free_.push_back(t);
  }
  /// Marks t dead without putting it on the free list: a parallel worker keeps its own (watson.hpp).
  /// Relaxed atomic stores, since other workers may read t's vertices meanwhile; one that sees one
  /// word written reads no_index as a vertex, which no worker owns, and rolls its insertion back.
  void mark_dead_shared(Index t) noexcept {
    __atomic_store_n(&v_[t][1], no_index, __ATOMIC_RELAXED);
    __atomic_store_n(&v_[t][0], no_index, __ATOMIC_RELAXED);
  }

  // Parallel insertion (watson.hpp): between rounds, one thread hands each worker slots of its own —
  // dead slots appended here and a share of the free list — and takes back what they freed or left.
  /// Appends `count` dead slots (not on the free list) and returns the first.
  Index append_dead(std::size_t count) {
    const Index first = static_cast<Index>(v_.size());
    if (!v_resident_.covers(v_, count)) prefault(std::max<std::size_t>(count, prefault_block), 1);
    // Zeroed by resize, which makes them dead (is_dead: two equal vertex words); their neighbour
    // codes are not read before the slot is written. Marking them with no_index was a second pass
    // over the same bytes, on the one thread that appends the rounds' blocks: 2.2 GB at 10M points.
    v_.resize(v_.size() + count);
    n_.resize(n_.size() + 4 * count);
    return first;
  }
  /// Makes the pages of the next `count` slots beyond slots() resident, on `threads` threads (nothing
  /// when they are beyond the reserved capacity). append_dead does it a block ahead on one thread; the
  /// parallel rounds call it on their threads for the workers' blocks. Why: a first write to a
  /// fresh page costs a fault per 4 KiB page, one populate call per block costs about 60% of that
  /// (224 MB, the arrays of a 1M-point mesh: 0.113 s of faults, 0.065 s populated on this machine),
  /// and two threads populate in about half the time. Before, the rounds' blocks were faulted in
  /// by the thread that appends them, 85% of the rounds' serial part (1M uniform, two threads).
  void prefault(std::size_t count, unsigned threads) noexcept {
    v_resident_.extend(v_, count, threads);
    n_resident_.extend(n_, 4 * count, threads);
  }
  /// Slots append_dead makes resident at a time: 256 KiB of vertex words, 1 MiB of neighbour codes.
  static constexpr std::size_t prefault_block = 16384;

  /// Puts a dead slot (back) on the free list.
  void add_free(Index t) { free_.push_back(t); }
  /// Takes up to `count` slots off the free list into `out`.
  void take_free(std::size_t count, std::vector<Index>& out) {
    const std::size_t k = std::min(count, free_.size());
    out.insert(out.end(), free_.end() - static_cast<std::ptrdiff_t>(k), free_.end());
    free_.resize(free_.size() - k);
  }

  /// Bytes held by the arrays (capacity, not size): the mesh's share of peak memory.
  std::size_t bytes() const noexcept {
    return v_.capacity() * sizeof(Tet) + (n_.capacity() + free_.capacity()) * sizeof(Index);
  }

  std::vector<Tet>& vertex_array() noexcept { return v_; }
  std::vector<Index>& neighbour_array() noexcept { return n_; }

 private:
  std::vector<Tet> v_;
  std::vector<Index> n_;
  std::vector<Index> free_;

  /// How far an array's allocation is resident: its first `end` elements (prefault).
  struct Resident {
    const void* base = nullptr;  ///< the allocation `end` is about; another one starts at its size()
    std::size_t end = 0;
    template <class T>
    bool covers(const std::vector<T>& a, std::size_t count) const noexcept {
      return a.data() == base && a.size() + count <= end;
    }
    template <class T>
    void extend(std::vector<T>& a, std::size_t count, unsigned threads) noexcept {
      if (a.data() != base) {
        base = a.data();
        end = a.size();
      }
      // Beyond the capacity the append reallocates (and the copy writes the new allocation's
      // pages), so populating the old one's tail would be wasted.
      if (a.size() + count > a.capacity()) return;
      const std::size_t from = std::max(end, a.size()), to = a.size() + count;
      if (to <= from) return;
      prefault_for_writing(a.data() + from, (to - from) * sizeof(T), threads);
      end = to;
    }
  };
  Resident v_resident_, n_resident_;
};

}  // namespace molar::triangulation
