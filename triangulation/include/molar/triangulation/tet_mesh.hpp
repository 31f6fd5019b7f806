#pragma once
/// \file tet_mesh.hpp
/// `TetMesh`: tetrahedra in flat arrays of packed slots, after Geogram's `cell_to_v_` /
/// `cell_to_cell_` and HXT's neighbour encoding.
///
/// - `vertex(t, i)`: vertex i of tetrahedron t. Tetrahedra are positively oriented (sign.hpp). The
///   ghost vertex `infinite_vertex` stands for the point at infinity: a ghost tetrahedron is a
///   convex-hull face plus the ghost vertex, stored so that replacing the ghost vertex *in place*
///   by a point beyond the hull face gives a positive orientation.
/// - `neighbour(t, f)`: `4*u+g` where u is the tetrahedron across face f (the face opposite vertex
///   f) and g the index of that face in u; `no_index` on an open boundary.
/// - Freed slots are marked dead (two equal vertex fields) and reused first; capacity is reserved
///   up front, so no insertion allocates once the mesh has grown.
/// - No per-tetrahedron mark: the core keeps what one insertion visited in a small table of its own
///   (watson.hpp, `VisitTable`), so a slot is its 4 vertices and 4 neighbour codes, packed into 24
///   bytes up to 2M vertices, 28 up to 16M and 32 beyond (SlotLayout): at about 6.8 slots per point
///   that is 163, 190 or 217 bytes per point. Reads and writes go through the accessors, which
///   unpack: a few shifts and masks per field, against a quarter fewer bytes to fault in and to
///   fetch along the walks and cavities.
/// - The hand-out (basic_triangulation.hpp) compacts the vertex words in place into plain
///   tetrahedra, 16 bytes each, and unpacks the adjacency into an array of its own only when asked.
#include <algorithm>
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>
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

/// Field widths of a slot (TetMesh): `vertex_bits` per vertex field and the bytes per slot of the
/// neighbour codes' high parts; a code's low 32 − vertex_bits bits share its face's vertex word.
struct SlotLayout {
  int vertex_bits = 32;
  int high_bytes = 16;
  /// Bits of a neighbour code (4·u + g, plus one so that no_index packs to zero).
  constexpr int code_bits() const noexcept { return 32 - vertex_bits + 2 * high_bytes; }
  /// Vertex ids a field holds: two values are kept for the ghost and no_index.
  constexpr std::uint64_t vertex_ids() const noexcept { return (std::uint64_t{1} << vertex_bits) - 2; }
  /// Slots whose codes fit (the largest code, 4·slots − 1, plus one, below all ones).
  constexpr std::uint64_t max_slots() const noexcept { return ((std::uint64_t{1} << code_bits()) - 2) / 4; }
  constexpr std::size_t slot_bytes() const noexcept { return 16 + std::size_t(high_bytes); }
  /// The narrowest of the three that holds `ids` vertex ids and `slots` slots.
  static SlotLayout for_mesh(std::uint64_t ids, std::uint64_t slots) noexcept;
};
/// The three layouts: 24 bytes (21-bit vertices, 27-bit codes: up to 2M vertices and 33M slots),
/// 28 bytes (24-bit vertices, 32-bit codes: 16M vertices) and 32 (plain 32-bit vertices and codes).
inline constexpr SlotLayout slot_layouts[3] = {{21, 8}, {24, 12}, {32, 16}};

/// A vertex word's store: `Shared`, a parallel worker's, whose vertex words other workers read
/// (owned()): a relaxed atomic store.
template <bool Shared>
inline void store(std::uint32_t& word, std::uint32_t value) noexcept {
  if constexpr (Shared)
    __atomic_store_n(&word, value, __ATOMIC_RELAXED);
  else
    word = value;
}

class TetMesh {
  template <int K>
  using Kind = std::integral_constant<int, K>;

 public:
  /// The mesh in layout K (slot_layouts[K]) with its arrays' addresses in hand: what the core's
  /// insertion uses, after one switch over the layouts per insertion (watson.hpp), so that neither
  /// the layout nor the arrays are reloaded at every access. Valid until the mesh grows or widens.
  template <int K>
  struct View {
    static constexpr int vertex_bits = slot_layouts[K].vertex_bits;
    static constexpr int high_bytes = slot_layouts[K].high_bytes;
    static constexpr int field_bytes = high_bytes / 4;
    static constexpr std::uint32_t vmask = static_cast<std::uint32_t>((std::uint64_t{1} << vertex_bits) - 1);
    Tet* v;
    char* h;

    static Index decode_vertex(std::uint32_t w) noexcept { return (w & vmask) - 2; }
    /// Word i's share of e = code + 1, and the high part's.
    static std::uint32_t low_share(std::uint32_t e) noexcept {
      if constexpr (vertex_bits == 32)
        return 0;
      else
        return e << vertex_bits;
    }
    static std::uint32_t high_share(std::uint32_t e) noexcept {
      if constexpr (vertex_bits == 32)
        return e;
      else
        return e >> (32 - vertex_bits);
    }
    char* high_of(Index t) const noexcept { return h + std::size_t(high_bytes) * t; }

    [[gnu::always_inline]] Index vertex(Index t, int i) const noexcept { return decode_vertex(v[t][i]); }
    [[gnu::always_inline]] Tet vertices(Index t) const noexcept {
      Tet out;
#if defined(__SSE2__)
      const __m128i w = _mm_loadu_si128(reinterpret_cast<const __m128i*>(v[t].data()));
      const __m128i f = _mm_and_si128(w, _mm_set1_epi32(static_cast<int>(vmask)));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(out.data()), _mm_sub_epi32(f, _mm_set1_epi32(2)));
#else
      for (int i = 0; i < 4; ++i) out[i] = decode_vertex(v[t][i]);
#endif
      return out;
    }
    Index vertex_shared(Index t, int i) const noexcept {
      return decode_vertex(__atomic_load_n(&v[t][i], __ATOMIC_RELAXED));
    }
    [[gnu::always_inline]] bool is_dead(Index t) const noexcept { return ((v[t][0] ^ v[t][1]) & vmask) == 0; }
    [[gnu::always_inline]] int ghost_slot(Index t) const noexcept {
#if defined(__SSE2__)
      // The ghost's field is zero.
      const __m128i w = _mm_loadu_si128(reinterpret_cast<const __m128i*>(v[t].data()));
      const __m128i f = _mm_and_si128(w, _mm_set1_epi32(static_cast<int>(vmask)));
      const int mask = _mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(f, _mm_setzero_si128())));
      return mask == 0 ? 4 : __builtin_ctz(static_cast<unsigned>(mask));
#else
      const Tet x = vertices(t);
      return ghost_slot_of(x.data());
#endif
    }
    bool is_ghost(Index t) const noexcept { return ghost_slot(t) != 4; }
    [[gnu::always_inline]] Index neighbour(Index t, int f) const noexcept {
      std::uint32_t x = 0;  // exactly the field's bytes (little-endian: its low bytes)
      std::memcpy(&x, high_of(t) + field_bytes * f, field_bytes);
      if constexpr (vertex_bits == 32)
        return x - 1;
      else
        return ((v[t][f] >> vertex_bits) | (x << (32 - vertex_bits))) - 1;
    }
    /// The four neighbour codes of t at once: the walk and the cavity search read all four.
    [[gnu::always_inline]] Tet neighbours(Index t) const noexcept {
      Tet out;
#if defined(__SSE2__)
      const char* p = high_of(t);
      __m128i high;
      if constexpr (high_bytes == 8) {
        high = _mm_unpacklo_epi16(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p)), _mm_setzero_si128());
      } else if constexpr (high_bytes == 12) {
        std::uint64_t a, b;  // bytes 0–7 and 4–11: fields at bytes 0, 3, 6 and 9
        std::memcpy(&a, p, 8);
        std::memcpy(&b, p + 4, 8);
        high = _mm_set_epi32(static_cast<int>(b >> 40), static_cast<int>(b >> 16 & 0xFFFFFF),
                             static_cast<int>(a >> 24 & 0xFFFFFF), static_cast<int>(a & 0xFFFFFF));
      } else {
        high = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
      }
      __m128i code = high;
      if constexpr (vertex_bits != 32) {
        const __m128i w = _mm_loadu_si128(reinterpret_cast<const __m128i*>(v[t].data()));
        code = _mm_or_si128(_mm_srli_epi32(w, vertex_bits), _mm_slli_epi32(high, 32 - vertex_bits));
      }
      _mm_storeu_si128(reinterpret_cast<__m128i*>(out.data()), _mm_sub_epi32(code, _mm_set1_epi32(1)));
#else
      for (int f = 0; f < 4; ++f) out[f] = neighbour(t, f);
#endif
      return out;
    }
    /// Starts loading t's vertex words and its codes' high part / both for writing (what
    /// set_neighbour_code(code, ·) writes).
    void prefetch_neighbours(Index t) const noexcept {
      __builtin_prefetch(v + t);
      __builtin_prefetch(high_of(t));
    }
    void prefetch_code_for_writing(Index code) const noexcept {
      __builtin_prefetch(v + (code >> 2), 1);
      __builtin_prefetch(high_of(code >> 2), 1);
    }

    template <bool Shared = false>
    [[gnu::always_inline]] void set_neighbour(Index t, int f, Index code) const noexcept {
      const std::uint32_t e = code + 1;
      if constexpr (vertex_bits != 32) store<Shared>(v[t][f], (v[t][f] & vmask) | low_share(e));
      const std::uint32_t x = high_share(e);
      std::memcpy(high_of(t) + field_bytes * f, &x, field_bytes);  // exactly the field's bytes: no read
    }
    /// Writes neighbour `code & 3` of tetrahedron `code >> 2`.
    template <bool Shared = false>
    [[gnu::always_inline]] void set_neighbour_code(Index code, Index value) const noexcept {
      set_neighbour<Shared>(code >> 2, static_cast<int>(code & 3u), value);
    }
    template <bool Shared = false>
    [[gnu::always_inline]] void set_tet(Index t, const Index* vs, const Index* n) const noexcept {
      // The high part is written whole, without reading it first: a new tetrahedron's slot is often
      // not in cache, and a read-modify-write of each field waited for it (a fifth of the
      // insertion's samples, 1M uniform points).
      std::uint32_t high[4];
      for (int i = 0; i < 4; ++i) {
        const std::uint32_t e = n[i] + 1;
        store<Shared>(v[t][i], ((vs[i] + 2) & vmask) | low_share(e));
        high[i] = high_share(e);
      }
      char* p = high_of(t);
      if constexpr (high_bytes == 8) {
        const std::uint64_t w = std::uint64_t{high[0]} | std::uint64_t{high[1]} << 16 |
                                std::uint64_t{high[2]} << 32 | std::uint64_t{high[3]} << 48;
        std::memcpy(p, &w, 8);
      } else if constexpr (high_bytes == 12) {
        const std::uint64_t a =
            std::uint64_t{high[0]} | std::uint64_t{high[1]} << 24 | std::uint64_t{high[2]} << 48;
        const std::uint32_t b = high[2] >> 16 | high[3] << 8;
        std::memcpy(p, &a, 8);
        std::memcpy(p + 8, &b, 4);
      } else {
        std::memcpy(p, high, 16);
      }
    }
  };
  template <int K>
  View<K> view() noexcept {
    return {v_.data(), reinterpret_cast<char*>(h_.data())};
  }
  template <int K>
  View<K> view() const noexcept {  // for reading only
    return {const_cast<Tet*>(v_.data()), reinterpret_cast<char*>(const_cast<std::uint32_t*>(h_.data()))};
  }
  /// Calls f with the layout's index as a constant: f(std::integral_constant<int, K>{}).
  template <class F>
  [[gnu::always_inline]] decltype(auto) dispatch(F&& f) const {
    switch (kind_) {
      case 0:
        return f(Kind<0>{});
      case 1:
        return f(Kind<1>{});
      default:
        return f(Kind<2>{});
    }
  }

  TetMesh() = default;
  TetMesh(const TetMesh&) = delete;
  TetMesh& operator=(const TetMesh&) = delete;

  /// Chooses the narrowest layout for `ids` vertex ids and about `slots` slots, on an empty mesh
  /// (widened later if either grows past it: ensure_vertex_ids, append_dead).
  void configure(std::size_t ids, std::size_t slots) {
    assert(v_.empty());
    set_layout(SlotLayout::for_mesh(ids, slots));
  }
  const SlotLayout& layout() const noexcept { return slot_layouts[kind_]; }
  /// Widens the layout when vertex ids up to `ids` do not fit it (Steiner points).
  void ensure_vertex_ids(std::size_t ids) {
    if (ids > layout().vertex_ids()) widen(ids, v_.size());
  }

  void reserve(std::size_t tets) {
    v_.reserve(tets);
    h_.reserve(high_words(tets));
  }
  void clear() {
    v_.clear();
    h_.clear();
    free_.clear();
  }
  /// Gives the memory back (clear keeps the capacity).
  void release_memory() {
    std::vector<Tet>().swap(v_);
    std::vector<std::uint32_t>().swap(h_);
    std::vector<Index>().swap(free_);
  }

  std::size_t slots() const noexcept { return v_.size(); }
  std::size_t alive() const noexcept { return v_.size() - free_.size(); }

  // ---- reading ----
  // Each accessor is one switch over the three layouts, the same case for a whole run (so always
  // predicted), into code whose shifts and masks are constants: with the widths read from members
  // instead, a 1M uniform build took 8% longer than with plain 32-bit fields.
  [[gnu::always_inline]] Index vertex(Index t, int i) const noexcept {
    return dispatch([&](auto l)
                        __attribute__((always_inline)) { return view<decltype(l)::value>().vertex(t, i); });
  }
  /// The four vertices of t (the ghost as infinite_vertex, a dead slot's as no_index or the ghost).
  [[gnu::always_inline]] Tet vertices(Index t) const noexcept {
    return dispatch([&](auto l)
                        __attribute__((always_inline)) { return view<decltype(l)::value>().vertices(t); });
  }
  /// Vertex i of t as a parallel worker reads another's slot (a relaxed atomic load of its word).
  Index vertex_shared(Index t, int i) const noexcept {
    const std::uint32_t w = __atomic_load_n(&v_[t][i], __ATOMIC_RELAXED);
    return dispatch([&](auto l) __attribute__((always_inline)) {
      return View<decltype(l)::value>::decode_vertex(w);
    });
  }
  [[gnu::always_inline]] Index neighbour(Index t, int f) const noexcept {
    return dispatch([&](auto l) __attribute__((always_inline)) {
      return view<decltype(l)::value>().neighbour(t, f);
    });
  }
  /// The four neighbour codes of t at once: the walk and the cavity search read all four.
  [[gnu::always_inline]] Tet neighbours(Index t) const noexcept {
    return dispatch([&](auto l)
                        __attribute__((always_inline)) { return view<decltype(l)::value>().neighbours(t); });
  }

  /// A tetrahedron's four vertices are distinct, so two equal vertex fields mark a slot that holds
  /// none: a released slot (no_index twice) or an appended one (zeros, as resize leaves them).
  [[gnu::always_inline]] bool is_dead(Index t) const noexcept {
    return dispatch([&](auto l)
                        __attribute__((always_inline)) { return view<decltype(l)::value>().is_dead(t); });
  }

  /// Slot of the ghost vertex in t, or 4 for a finite tetrahedron.
  [[gnu::always_inline]] int ghost_slot(Index t) const noexcept {
    return dispatch([&](auto l)
                        __attribute__((always_inline)) { return view<decltype(l)::value>().ghost_slot(t); });
  }
  bool is_ghost(Index t) const noexcept { return ghost_slot(t) != 4; }

  /// Starts loading t's vertex words and the high part of its neighbour codes.
  [[gnu::always_inline]] void prefetch_neighbours(Index t) const noexcept {
    dispatch([&](auto l)
                 __attribute__((always_inline)) { view<decltype(l)::value>().prefetch_neighbours(t); });
  }

  // ---- writing ----
  /// `Shared`: a parallel worker's write, whose vertex words other workers read (owned()): relaxed
  /// atomic stores of those words.
  template <bool Shared = false>
  void set_vertex(Index t, int i, Index x) noexcept {
    dispatch([&](auto l) __attribute__((always_inline)) {
      constexpr std::uint32_t m = View<decltype(l)::value>::vmask;
      store<Shared>(v_[t][i], (v_[t][i] & ~m) | ((x + 2) & m));
    });
  }
  template <bool Shared = false>
  [[gnu::always_inline]] void set_neighbour(Index t, int f, Index code) noexcept {
    dispatch([&](auto l) __attribute__((always_inline)) {
      view<decltype(l)::value>().template set_neighbour<Shared>(t, f, code);
    });
  }
  /// Writes the whole slot t: vertices v and neighbour codes n.
  template <bool Shared = false>
  [[gnu::always_inline]] void set_tet(Index t, const Index* v, const Index* n) noexcept {
    dispatch([&](auto l) __attribute__((always_inline)) {
      view<decltype(l)::value>().template set_tet<Shared>(t, v, n);
    });
  }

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
    v_[t][0] = v_[t][1] = dead_field;
    free_.push_back(t);
  }
  /// Marks t dead without putting it on the free list: a parallel worker keeps its own (watson.hpp).
  /// Relaxed atomic stores, since other workers may read t's vertices meanwhile; one that sees one
  /// word written reads no_index as a vertex, which no worker owns, and rolls its insertion back.
  void mark_dead_shared(Index t) noexcept {
    __atomic_store_n(&v_[t][1], dead_field, __ATOMIC_RELAXED);
    __atomic_store_n(&v_[t][0], dead_field, __ATOMIC_RELAXED);
  }

  // Parallel insertion (watson.hpp): between rounds, one thread hands each worker slots of its own —
  // dead slots appended here and a share of the free list — and takes back what they freed or left.
  /// Appends `count` dead slots (not on the free list) and returns the first.
  Index append_dead(std::size_t count) {
    if (v_.size() + count > layout().max_slots()) [[unlikely]]
      widen(0, 2 * (v_.size() + count));
    const Index first = static_cast<Index>(v_.size());
    if (!v_resident_.covers(v_, v_.size(), count)) prefault(std::max<std::size_t>(count, prefault_block), 1);
    // Zeroed by resize, which makes them dead (is_dead: two equal vertex fields); their neighbour
    // codes are not read before the slot is written. Marking them with no_index was a second pass
    // over the same bytes, on the one thread that appends the rounds' blocks: 2.2 GB at 10M points.
    v_.resize(v_.size() + count);
    h_.resize(high_words(v_.size()));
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
    v_resident_.extend(v_, v_.size(), count, threads);
    const std::size_t h = high_words(v_.size());
    h_resident_.extend(h_, h, high_words(v_.size() + count) - h, threads);
  }
  /// Slots append_dead makes resident at a time: 256 KiB of vertex words.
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
    return v_.capacity() * sizeof(Tet) + h_.capacity() * sizeof(std::uint32_t) +
           free_.capacity() * sizeof(Index);
  }

  /// The vertex words, 16 bytes per slot: what the hand-out compacts in place into plain
  /// tetrahedra (basic_triangulation.hpp) once it has read each slot's neighbours.
  std::vector<Tet>& vertex_words() noexcept { return v_; }
  /// The high parts of the neighbour codes, high_bytes per slot (for tests of their residency).
  const std::uint32_t* high_parts() const noexcept { return h_.data(); }

 private:
  // A slot is four 32-bit vertex words and `high_bytes` more. Word i holds vertex i in its low
  // vertex_bits bits (the id plus two: the ghost is 0, no_index 1, and zero fill reads as dead) and
  // the low bits of neighbour code i (plus one) above it; the high part holds the rest of each code,
  // in fields of high_bytes/4 bytes. At 24 bytes a slot is three quarters of the 32 bytes of four
  // plain vertex ids and four plain codes (Geogram's and HXT's cells), and the vertex words stay
  // aligned 32-bit words, which the parallel workers read atomically to decide ownership.
  static constexpr std::uint32_t dead_field = 1;  ///< no_index + 2 in every layout

  /// 32-bit words of the high parts of `slots` slots.
  std::size_t high_words(std::size_t slots) const noexcept {
    return (slots * std::size_t(layout().high_bytes) + 3) / 4;
  }
  void set_layout(const SlotLayout& l) noexcept;
  /// Re-encodes every slot in the narrowest layout for `ids` vertex ids and `slots` slots.
  void widen(std::size_t ids, std::size_t slots);

  std::vector<Tet> v_;
  std::vector<std::uint32_t> h_;
  std::vector<Index> free_;
  /// Which of slot_layouts (an int64: no store into the arrays can alias it, so it is not reloaded).
  std::int64_t kind_ = 2;

  /// How far an array's allocation is resident: its first `end` elements (prefault).
  struct Resident {
    const void* base = nullptr;  ///< the allocation `end` is about; another one starts at its size()
    std::size_t end = 0;
    template <class T>
    bool covers(const std::vector<T>& a, std::size_t size, std::size_t count) const noexcept {
      return a.data() == base && size + count <= end;
    }
    template <class T>
    void extend(std::vector<T>& a, std::size_t size, std::size_t count, unsigned threads) noexcept {
      if (a.data() != base) {
        base = a.data();
        end = size;
      }
      // Beyond the capacity the append reallocates (and the copy writes the new allocation's
      // pages), so populating the old one's tail would be wasted.
      if (size + count > a.capacity()) return;
      const std::size_t from = std::max(end, size), to = size + count;
      if (to <= from) return;
      prefault_for_writing(a.data() + from, (to - from) * sizeof(T), threads);
      end = to;
    }
  };
  Resident v_resident_, h_resident_;
};

}  // namespace molar::triangulation
