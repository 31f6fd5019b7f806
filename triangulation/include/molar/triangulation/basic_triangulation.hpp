#pragma once
/// \file basic_triangulation.hpp
/// `BasicTriangulation<B, S>`: the triangulation object (triangulation.hpp) for one predicate
/// backend B and one degeneracy strategy S — ordering, the paper's box, the core's private copy of
/// the coordinates, the Watson core, and the extraction of the finite mesh with the input's names.
/// The degeneracy registry instantiates it for every backend × strategy.
#include <algorithm>
#if defined(__GLIBC__)
#include <malloc.h>
#endif
#include <bit>
#include <cstring>
#include <numeric>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "molar/predicates/stats.hpp"
#include "molar/triangulation/bounding_box.hpp"
#include "molar/triangulation/clock.hpp"
#include "molar/triangulation/in_parallel.hpp"
#include "molar/triangulation/spatial_sort.hpp"
#include "molar/triangulation/strategy.hpp"
#include "molar/triangulation/tet_mesh.hpp"
#include "molar/triangulation/triangulation.hpp"
#include "molar/triangulation/watson.hpp"

namespace molar::triangulation {

/// The 8 corners of the paper's bounding box, `scale` times the points' half-extent around their
/// centre (at least 1 when the points have no extent), appended to `coords`.
inline void append_box(std::vector<double>& coords, const BoundingBox& box, double scale) {
  double half = 0.5 * box.largest_side();
  if (!(half > 0)) half = 1;
  const double h = scale * half;
  for (int c = 0; c < 8; ++c)
    for (int k = 0; k < 3; ++k) coords.push_back(((c >> k) & 1) ? box.centre(k) + h : box.centre(k) - h);
}

/// Moves record i to position to[i] for a permutation `to` of 0..n−1, in place: `swap(i, j)`
/// exchanges records i and j of every array concerned, `to` among them (it ends as the identity).
/// Following the permutation's cycles directly would chase one cache miss after another (a random
/// permutation of 10M points: seconds); instead a first pass moves every record into its target's
/// block of `block` positions (American flag sort: one write stream per block, the blocks' fronts stay
/// in cache), and a second pass cycles within each block, which fits in the L2 cache. The second
/// pass runs on `threads` threads, each on whole blocks (a swap then stays inside one thread's
/// blocks); the first one, whose swaps cross the blocks, on this one.
template <class Swap>
void permute_to_destinations(std::span<Index> to, Swap&& swap, unsigned threads = 1) {
  constexpr std::size_t block_bits = 14, block = std::size_t(1) << block_bits;
  const std::size_t n = to.size(), blocks = (n + block - 1) / block;
  const auto place_within = [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i)
      while (to[i] != i) swap(i, std::size_t(to[i]));
  };
  if (blocks <= 1) return place_within(0, n);
  std::vector<std::size_t> next(blocks);
  for (std::size_t b = 0; b < blocks; ++b) next[b] = b * block;  // block b receives [b·block, (b+1)·block)
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::size_t end = std::min(n, (b + 1) * block);
    while (next[b] < end) {
      const std::size_t i = next[b], d = to[i] >> block_bits;
      if (d == b) {
        ++next[b];
      } else {
        swap(i, next[d]++);
      }
    }
  }
  in_parallel(parts_for(blocks, threads, 4), blocks, [&](unsigned, std::size_t first, std::size_t last) {
    for (std::size_t b = first; b < last; ++b) place_within(b * block, std::min(n, (b + 1) * block));
  });
}

template <class B, class S>
requires DegeneracyStrategy<S, B>
class BasicTriangulation final : public Triangulation {
 public:
  BasicTriangulation(const DelaunayOptions& options, S strategy)
      : options_(options), strategy_(std::move(strategy)), core_(local_, strategy_, options_) {}

  bool build(const PointSet& input) override { return build_from(input, nullptr); }
  bool build(PointSet&& input) override {
    if (!borrows_coordinates()) {
      const bool ok = build_from(input, nullptr);
      returned_xyz_ = std::move(input.xyz);
      lent_ = true;
      return ok;
    }
    return build_from(input, &input.xyz);
  }

 private:
  /// Whether build(PointSet&&) can take the caller's coordinates as the core's: only when nothing
  /// moves or adds points (a strategy's prepare or recover hook) and no box corners come first, so
  /// that local id k is input point name_[k] for every k.
  bool borrows_coordinates() const noexcept {
    return !S::overrides.prepare && !S::overrides.recover && options_.hull != HullMode::box;
  }

  /// The build of both overloads; `owned` is the caller's coordinate buffer (input.xyz itself) when
  /// borrowing, freed as soon as the copy in insertion order is made (take() restores it).
  bool build_from(const PointSet& input, std::vector<double>* owned) {
    const StatsGuard guard(*this);
    const Stopwatch clock;
    const std::size_t n = input.size();
    stats_.points = n;
    if (n < 4) throw DegenerateInput("fewer than 4 points (" + std::to_string(n) + ")");
    if (n >= std::size_t(box_vertex) - 16) throw DegenerateInput("too many points for 32-bit indices");
    const bool box = options_.hull == HullMode::box;
    const std::size_t corners = box ? 8 : 0;
    // The ordering on the insertion's threads: the permutation is the same for every count.
    std::vector<Index> order = insertion_order(input, options_.order, options_.seed, core_.thread_count());
    // The core numbers vertices by insertion rank and reads coordinates copied in that order: points
    // near in space are then near in memory, which is what makes the walk and the cavity search
    // cache-friendly (CGAL gets the same from allocating vertices in spatial-sort order). Box mode:
    // the 8 corners come first.
    borrowed_ = owned != nullptr;
    if (owned) {
      // The copy in insertion order replaces the caller's buffer, which goes now, before the mesh
      // grows (so the build's peak has one copy); take() puts the points back in input order in
      // place. The order is the names.
      // Its pages populated on the insertion's threads first: resize then zeroes resident pages
      // (10M points: 240 MB, whose first writes took a tenth of a second on one thread).
      local_.reserve(3 * n);
      prefault_for_writing(local_.data(), 3 * n * sizeof(double), core_.thread_count());
      local_.resize(3 * n);
      gather_in_order(input, order, local_.data(), core_.thread_count());
      std::vector<double>().swap(*owned);
      name_ = std::move(order);
    } else {
      local_.clear();
      local_.reserve(3 * (n + corners));
      name_.clear();
      name_.reserve(n + corners);
      if (box) {
        append_box(local_, BoundingBox::of(input.xyz), options_.box_scale);
        for (Index c = 0; c < 8; ++c) name_.push_back(box_vertex + c);
      }
      for (Index i : order) {
        local_.insert(local_.end(), input[i], input[i] + 3);
        name_.push_back(i);
      }
      std::vector<Index>().swap(order);
    }
    inputs_ = n;
    const std::size_t ids = n + corners;
    // A strategy's `prepare` hook (perturb: move every point) sees the core's private copy only; the
    // input is never modified, so "restoring the original coordinates" is returning input indices.
    strategy_.prepare(local_, corners, ids);
    stats_.seconds_order += clock.seconds();

    const Stopwatch insert_clock;
    std::vector<Index> sequence(ids);
    std::iota(sequence.begin(), sequence.end(), Index{0});
    std::vector<Index> rest;
    bool ok = core_.start(sequence, ids, rest);
    std::vector<Index>().swap(sequence);
    std::vector<Index>().swap(rest);
    release_free_heap();
    if (ok) ok = core_.insert_all(ids);  // the same order as insert_batch(rest, ids)
    stats_.seconds_insert += insert_clock.seconds();
    stats_.cpu_seconds_build += clock.cpu_seconds();
    if (!ok && core_.degenerate_input()) throw DegenerateInput(core_.failure());
    note_steiner_points();
    return ok;
  }

 public:
  bool insert(const PointSet& more) override {
    if (taken_) throw std::logic_error("Triangulation::insert after take(): the mesh was handed out");
    const StatsGuard guard(*this);
    const Stopwatch clock;
    if (failed()) return false;
    const std::size_t m = more.size();
    if (inputs_ + m + steiner_count() >= std::size_t(box_vertex) - 16)
      throw DegenerateInput("too many points for 32-bit indices");
    std::vector<Index> order(m);
    std::iota(order.begin(), order.end(), Index{0});
    order_indices(more, order, options_.order, options_.seed + inputs_, core_.thread_count());
    const std::size_t first = local_.size() / 3;
    std::vector<Index> sequence(m);
    for (std::size_t k = 0; k < m; ++k) {
      local_.insert(local_.end(), more[order[k]], more[order[k]] + 3);
      name_.push_back(static_cast<Index>(inputs_ + order[k]));
      sequence[k] = static_cast<Index>(first + k);
    }
    inputs_ += m;
    stats_.points += m;
    if (lent_) returned_xyz_.insert(returned_xyz_.end(), more.xyz.begin(), more.xyz.end());
    strategy_.prepare(local_, first, first + m);
    stats_.seconds_order += clock.seconds();
    const Stopwatch insert_clock;
    const bool ok = core_.insert_batch(sequence);
    stats_.seconds_insert += insert_clock.seconds();
    stats_.cpu_seconds_build += clock.cpu_seconds();
    note_steiner_points();
    return ok;
  }

  std::size_t input_count() const override { return inputs_; }
  std::size_t steiner_count() const override { return steiner_.size(); }
  std::array<double, 3> steiner_point(std::size_t k) const override {
    const double* p = local_.data() + 3 * std::size_t(steiner_[k]);
    return {p[0], p[1], p[2]};
  }
  bool failed() const override { return !core_.failure().empty(); }
  const std::string& failure() const override { return core_.failure(); }

  Location locate(const double* p) override {
    const StatsGuard guard(*this);
    Location l;
    const Index t = core_.locate(p);
    if (t == no_index) return l;
    l.cell = t;
    const TetMesh& mesh = core_.mesh();
    if (mesh.is_ghost(t)) {
      l.kind = Location::Kind::outside_hull;
      return l;
    }
    const Tet v = mesh.vertices(t);
    int zeros = 0, nonzero = 0;
    for (int f = 0; f < 4; ++f) {
      const double* q[4] = {at(v[0]), at(v[1]), at(v[2]), at(v[3])};
      q[f] = p;
      if (B::orient3d(q[0], q[1], q[2], q[3]) == predicates::Sign::zero) {
        ++zeros;
      } else {
        nonzero = f;
      }
    }
    l.kind = zeros == 0   ? Location::Kind::inside
             : zeros == 1 ? Location::Kind::on_face
             : zeros == 2 ? Location::Kind::on_edge
                          : Location::Kind::on_vertex;
    if (l.kind == Location::Kind::on_vertex) l.vertex = names()[v[nonzero]];
    return l;
  }

  std::vector<CellId> cells() const override {
    std::vector<CellId> out;
    const TetMesh& mesh = core_.mesh();
    for (Index t = 0; t < mesh.slots(); ++t)
      if (!mesh.is_dead(t)) out.push_back(t);
    return out;
  }
  bool is_ghost(CellId c) const override { return core_.mesh().is_ghost(c); }
  std::array<Index, 4> cell_vertices(CellId c) const override {
    const std::vector<Index>& name = names();
    const Tet v = core_.mesh().vertices(c);
    std::array<Index, 4> out{};
    for (int i = 0; i < 4; ++i) out[i] = v[i] == infinite_vertex ? infinite_vertex : name[v[i]];
    return out;
  }
  std::pair<CellId, int> neighbour(CellId c, int f) const override {
    const Index code = core_.mesh().neighbour(c, f);
    return {code >> 2, static_cast<int>(code & 3u)};
  }

  std::vector<CellId> cells_around_vertex(Index name) const override {
    const Index v = local_of(name);
    std::vector<CellId> out;
    if (v == no_index) return out;
    const TetMesh& mesh = core_.mesh();
    // No vertex → cell table is kept (it would cost 4 bytes per point on the hot path): find one
    // incident cell by a scan, then grow the star over neighbours that share v.
    Index seed = no_index;
    for (Index t = 0; t < mesh.slots() && seed == no_index; ++t)
      if (!mesh.is_dead(t) && slot_of(mesh.vertices(t).data(), v) != 4) seed = t;
    if (seed == no_index) return out;
    std::vector<Index> stack{seed};
    std::vector<char> seen(mesh.slots(), 0);
    seen[seed] = 1;
    while (!stack.empty()) {
      const Index t = stack.back();
      stack.pop_back();
      out.push_back(t);
      const int sv = slot_of(mesh.vertices(t).data(), v);
      for (int f = 0; f < 4; ++f) {
        if (f == sv) continue;  // the face opposite v does not contain it
        const Index u = mesh.neighbour(t, f) >> 2;
        if (!seen[u]) {
          seen[u] = 1;
          stack.push_back(u);
        }
      }
    }
    std::sort(out.begin(), out.end());
    return out;
  }

  std::vector<CellId> cells_around_edge(Index a, Index b) const override {
    const Index la = local_of(a), lb = local_of(b);
    std::vector<CellId> out;
    if (la == no_index || lb == no_index || la == lb) return out;
    const TetMesh& mesh = core_.mesh();
    for (const CellId t : cells_around_vertex(a)) {
      if (slot_of(mesh.vertices(t).data(), lb) == 4) continue;
      // Turn around ab from t: cross the face that contains a and b and not the previous cell.
      Index cur = t, previous = no_index;
      do {
        out.push_back(cur);
        const Tet v = mesh.vertices(cur);
        Index next = no_index;
        for (int f = 0; f < 4 && next == no_index; ++f) {
          if (v[f] == la || v[f] == lb) continue;
          const Index u = mesh.neighbour(cur, f) >> 2;
          if (u != previous) next = u;
        }
        previous = cur;
        cur = next;
      } while (cur != t && cur != no_index && out.size() <= mesh.slots());
      return out;
    }
    return out;
  }

  std::vector<std::array<Index, 3>> hull_faces() const override {
    std::vector<std::array<Index, 3>> out;
    const TetMesh& mesh = core_.mesh();
    const std::vector<Index>& name = names();
    for (Index t = 0; t < mesh.slots(); ++t) {
      if (mesh.is_dead(t)) continue;
      const int g = mesh.ghost_slot(t);
      if (g == 4) continue;
      // Replacing the ghost by a point p beyond the face is positive (watson.hpp). Moving p from
      // slot g to slot 3 takes 3 − g transpositions, so the face in slot order is counter-clockwise
      // seen from outside (orient3d(f0, f1, f2, p) > 0) when g is odd, and reversed when it is even.
      const Tet v = mesh.vertices(t);
      std::array<Index, 3> f{};
      for (int i = 0, k = 0; i < 4; ++i)
        if (i != g) f[k++] = name[v[i]];
      if (g % 2 == 0) std::swap(f[0], f[1]);
      out.push_back(f);
    }
    return out;
  }

  DelaunayResult extract() const override {
    DelaunayResult r = summary();
    const Naming nm = naming();
    r.steiner_points = steiner_coordinates();
    const TetMesh& mesh = core_.mesh();
    std::vector<Index> map(mesh.slots(), no_index);
    Index kept = 0;
    for (std::size_t t = 0; t < mesh.slots(); ++t)
      if (keep(mesh, t)) map[t] = kept++;
    r.tets.resize(kept);
    if (options_.neighbours) r.neighbours.resize(4 * std::size_t(kept));
    for (std::size_t t = 0; t < mesh.slots(); ++t) {
      const Index k = map[t];
      if (k == no_index) continue;
      for (int i = 0; i < 4; ++i) r.tets[k][i] = nm.final[mesh.vertex(Index(t), i)];
      for (int f = 0; options_.neighbours && f < 4; ++f) {
        const Index code = mesh.neighbour(Index(t), f);
        const Index u = map[code >> 2];
        r.neighbours[4 * k + f] = u == no_index ? no_index : 4 * u + (code & 3u);
      }
    }
    finish_result(r, nm, kept);
    return r;
  }

  DelaunayResult take() override {
    const Stopwatch clock;
    DelaunayResult r = summary();
    r.steiner_points = steiner_coordinates();
    const std::size_t ids = local_.size() / 3;
    if (borrowed_) {
      take_borrowed(r);
    } else {
      // The coordinates go before the names are built (4 bytes per id beside the whole mesh), so
      // that take() never outgrows the build's own peak.
      std::vector<double>().swap(local_);
      r.input_xyz = std::move(returned_xyz_);
      const Naming nm = naming(ids);
      const Index kept = compact_into(r, nm.final.data());
      finish_result(r, nm, kept);
    }
    r.stats.seconds_extract = clock.seconds();
    taken_ = true;
    return r;
  }

 private:
  /// take() after borrowing: every local id is an input point (no box, no Steiner point), so the
  /// names are name_ itself but for duplicate groups, and the duplicate table and the coordinates
  /// go back to input order in place — nothing of 4 or 24 bytes per point is allocated beside the
  /// mesh, and take() stays under the build's peak.
  void take_borrowed(DelaunayResult& r) {
    std::vector<Index>& dup = core_.duplicate_table();
    Naming nm;
    if (core_.stats().duplicates) nm = naming(inputs_);  // a group is named by its smallest index
    const Index* names = nm.final.empty() ? name_.data() : nm.final.data();
    const Index kept = compact_into(r, names);
    for (Index k : core_.unresolved()) r.unresolved.push_back(name_[k]);
    std::sort(r.unresolved.begin(), r.unresolved.end());
    r.stats.unresolved = r.unresolved.size();
    r.stats.tetrahedra = kept;
    dup.resize(inputs_);
    for (Index& d : dup)
      if (d != no_index) d = names[d];
    // Local id k is input point name_[k]: the duplicate table and the coordinates go there.
    local_.resize(3 * inputs_);
    double* xyz = local_.data();
    permute_to_destinations(
        std::span<Index>(name_),
        [&](std::size_t i, std::size_t j) {
          std::swap(name_[i], name_[j]);
          std::swap(dup[i], dup[j]);
          std::swap_ranges(xyz + 3 * i, xyz + 3 * i + 3, xyz + 3 * j);
        },
        core_.thread_count());
    r.duplicate_of = std::move(dup);
    dup.clear();
    r.input_xyz = std::move(local_);
    local_.clear();
    name_.clear();
  }

  /// Compacts the finite tetrahedra in place (the old → new index map is a rank over a bit per
  /// slot, 12 bytes per 64 slots), renames their vertices by `names` and hands the arrays to r
  /// without a copy: peak memory stays that of the mesh. Returns the tetrahedra kept.
  /// On the core's threads: each takes a part of the slots (whole 64-slot words of the map) and
  /// compacts it to the part's own front, where it reads only its own slots and the (read-only)
  /// names and map; the parts then move down to their ranks in turn. The renaming's loads of
  /// names are cache misses at 10M points (40 MB of names): extraction took 2.4 s on one thread.
  Index compact_into(DelaunayResult& r, const Index* names) {
    TetMesh& mesh = core_.mesh();
    auto& tv = mesh.vertex_words();
    const std::size_t slots = mesh.slots(), words = (slots + 63) / 64;
    const unsigned parts = parts_for(words, core_.thread_count(), 1024);
    const auto part_begin = [&](unsigned k) { return std::min(slots, 64 * (words * k / parts)); };
    KeptRanks map(slots);
    in_parallel(parts, parts, [&](unsigned k, std::size_t, std::size_t) {
      for (std::size_t t = part_begin(k), end = part_begin(k + 1); t < end; ++t)
        if (keep(mesh, t)) map.set(t);
    });
    const Index kept = map.finish();
    // The adjacency goes into an array of its own, at each tetrahedron's rank: the slots' codes are
    // packed (tet_mesh.hpp), and the plain tetrahedra overwrite their vertex words.
    const bool adjacency = options_.neighbours;
    std::vector<Index> tn;
    if (adjacency) {
      reserve_resident(tn, 4 * std::size_t(kept), core_.thread_count());
      tn.resize(4 * std::size_t(kept));
    }
    std::vector<std::size_t> part_kept(parts, 0);
    in_parallel(parts, parts, [&](unsigned k, std::size_t, std::size_t) {
      std::size_t w = part_begin(k);  // the next slot written: never past t, and inside the part
      for (std::size_t t = w, end = part_begin(k + 1); t < end; ++t) {
        // The names and map words a few slots ahead, loaded while this slot is renamed: the slots
        // were reused in no spatial order, so at 10M points most of these loads were misses.
        if (constexpr std::size_t ahead = 8; t + ahead < end && map.kept(t + ahead)) {
          const Tet next = mesh.vertices(Index(t + ahead));
          for (int i = 0; i < 4; ++i) __builtin_prefetch(names + next[i]);
          if (adjacency)
            for (int f = 0; f < 4; ++f) map.prefetch(mesh.neighbour(Index(t + ahead), f) >> 2);
        }
        if (!map.kept(t)) continue;
        Tet v = mesh.vertices(Index(t));
        if (adjacency) {
          Index* n = tn.data() + 4 * std::size_t(map[t]);
          for (int f = 0; f < 4; ++f) {
            const Index code = mesh.neighbour(Index(t), f);
            const Index u = map[code >> 2];
            n[f] = u == no_index ? no_index : 4 * u + (code & 3u);
          }
        }
        for (auto& x : v) x = names[x];
        tv[w] = v;  // slot w ≤ t was read before
        ++w;
      }
      part_kept[k] = w - part_begin(k);
    });
    // Part k's tetrahedra go after those of the parts before it, which are already in place.
    for (std::size_t k = 1, to = part_kept[0]; k < parts; to += part_kept[k++]) {
      const std::size_t from = part_begin(static_cast<unsigned>(k));
      std::memmove(static_cast<void*>(tv.data() + to), tv.data() + from, part_kept[k] * sizeof(Tet));
    }
    tv.resize(kept);
    r.tets = std::move(tv);
    r.neighbours = std::move(tn);
    mesh.release_memory();
    return kept;
  }

  static constexpr Index steiner_marker = box_vertex + 8;

  /// Hands the heap's free pages back to the system before the mesh grows: glibc keeps what the
  /// ordering and the start freed (arrays of 4–24 bytes per point that fell under its adaptive mmap
  /// threshold) resident, where it would count in the build's peak.
  static void release_free_heap() noexcept {
#if defined(__GLIBC__)
    malloc_trim(0);
#endif
  }

  /// The old → new index map of `take`'s compaction: a bit per slot (kept or not) and, per 64
  /// slots, the number kept before them; map[t] = that count + the kept bits below t's.
  class KeptRanks {
   public:
    explicit KeptRanks(std::size_t slots) : bits_((slots + 63) / 64, 0), before_(bits_.size(), 0) {}
    void set(std::size_t t) noexcept { bits_[t >> 6] |= std::uint64_t(1) << (t & 63); }
    bool kept(std::size_t t) const noexcept { return (bits_[t >> 6] >> (t & 63)) & 1u; }
    void prefetch(std::size_t t) const noexcept {
      __builtin_prefetch(&bits_[t >> 6]);
      __builtin_prefetch(&before_[t >> 6]);
    }
    /// Computes the counts; returns the number kept.
    Index finish() noexcept {
      Index n = 0;
      for (std::size_t b = 0; b < bits_.size(); ++b) {
        before_[b] = n;
        n += ones(bits_[b]);
      }
      return n;
    }
    Index operator[](std::size_t t) const noexcept {
      const std::uint64_t w = bits_[t >> 6], bit = std::uint64_t(1) << (t & 63);
      if (!(w & bit)) return no_index;
      return before_[t >> 6] + ones(w & (bit - 1));
    }

   private:
    /// std::popcount where the target has the instruction; elsewhere (x86-64 without -mpopcnt) GCC
    /// calls libgcc's __popcountdi2 for it, 1.3% of a 10M-point run's samples, so the same
    /// bit-parallel sum is written here, inline.
    static Index ones(std::uint64_t x) noexcept {
#if defined(__POPCNT__) || !(defined(__x86_64__) || defined(__i386__))
      return static_cast<Index>(std::popcount(x));
#else
      x -= (x >> 1) & 0x5555555555555555ull;
      x = (x & 0x3333333333333333ull) + ((x >> 2) & 0x3333333333333333ull);
      x = (x + (x >> 4)) & 0x0f0f0f0f0f0f0f0full;
      return static_cast<Index>((x * 0x0101010101010101ull) >> 56);
#endif
    }
    std::vector<std::uint64_t> bits_;
    std::vector<Index> before_;
  };

  /// Resets the calling thread's predicate statistics of B for the duration of one operation and
  /// adds what the operation counted to this object's own, so a run's statistics are the run's alone
  /// whatever else the thread did before (the thread's cumulative counts are restored).
  class StatsGuard {
   public:
    explicit StatsGuard(BasicTriangulation& t) : t_(t) {}
    ~StatsGuard() { t_.predicate_stats_ += scope_.counts(); }  // before scope_ restores the thread's
    StatsGuard(const StatsGuard&) = delete;
    StatsGuard& operator=(const StatsGuard&) = delete;

   private:
    BasicTriangulation& t_;
    predicates::StatsScope<B> scope_;
  };

  struct Naming {
    std::vector<Index> final;  ///< per local id: final vertex name (box corners: box_vertex + c)
  };

  const double* at(Index v) const noexcept { return local_.data() + 3 * std::size_t(v); }
  std::vector<double> steiner_coordinates() const {
    std::vector<double> xyz;
    xyz.reserve(3 * steiner_.size());
    for (Index k : steiner_) xyz.insert(xyz.end(), at(k), at(k) + 3);
    return xyz;
  }

  static int slot_of(const Index* v, Index x) noexcept {
    return v[0] == x ? 0 : v[1] == x ? 1 : v[2] == x ? 2 : v[3] == x ? 3 : 4;
  }

  /// A finite cell that is not a box cell. Without a box no vertex is a box corner, and no name is
  /// read (a cache miss per vertex at 10M points).
  bool keep(const TetMesh& mesh, std::size_t t) const noexcept {
    if (mesh.is_dead(Index(t))) return false;
    const Tet v = mesh.vertices(Index(t));
    const bool box = options_.hull == HullMode::box;
    for (int i = 0; i < 4; ++i)
      if (v[i] == infinite_vertex || (box && name_[v[i]] >= box_vertex && name_[v[i]] < steiner_marker))
        return false;
    return true;
  }

  /// Local ids the strategy appended during the last operation are Steiner points.
  void note_steiner_points() {
    const std::size_t ids = local_.size() / 3;
    for (std::size_t k = name_.size(); k < ids; ++k) {
      name_.push_back(steiner_marker);
      steiner_.push_back(static_cast<Index>(k));
    }
    names_valid_ = false;
  }

  Naming naming() const { return naming(local_.size() / 3); }
  Naming naming(std::size_t ids) const {
    Naming nm;
    nm.final.assign(ids, no_index);
    for (std::size_t s = 0; s < steiner_.size(); ++s) nm.final[steiner_[s]] = static_cast<Index>(inputs_ + s);
    const std::vector<Index>& dup = core_.duplicate_of();
    for (std::size_t k = 0; k < ids; ++k) {
      const Index nk = name_[k];
      if (nk >= box_vertex && nk < steiner_marker) nm.final[k] = nk;
      if (nk >= inputs_ || k >= dup.size()) continue;  // a box corner or a Steiner point
      const Index d = dup[k];
      // Duplicates merge into the first occurrence: the group's smallest input index names the vertex.
      if (d != no_index && name_[d] < inputs_) nm.final[d] = std::min(nm.final[d], nk);
    }
    return nm;
  }

  /// Final names per local id, cached for the queries until the next insertion.
  const std::vector<Index>& names() const {
    if (!names_valid_) {
      names_cache_ = naming().final;
      names_valid_ = true;
    }
    return names_cache_;
  }

  Index local_of(Index name) const {
    const std::vector<Index>& n = names();
    const std::vector<Index>& dup = core_.duplicate_of();
    for (std::size_t k = 0; k < n.size(); ++k)
      if (n[k] == name && k < dup.size() && dup[k] == k) return static_cast<Index>(k);
    return no_index;
  }

  /// Counts, strategy and predicate statistics (everything but the mesh arrays).
  DelaunayResult summary() const {
    DelaunayResult r;
    r.stats = stats_;
    const DelaunayStats& cs = core_.stats();
    r.stats.vertices =
        cs.vertices - (options_.hull == HullMode::box ? std::min<std::size_t>(cs.vertices, 8) : 0);
    r.stats.duplicates = cs.duplicates;
    r.stats.walk_steps = cs.walk_steps;
    r.stats.hull_walks = cs.hull_walks;
    r.stats.hull_walk_misses = cs.hull_walk_misses;
    r.stats.conflict_tests = cs.conflict_tests;
    r.stats.cavity_tets = cs.cavity_tets;
    r.stats.max_cavity = cs.max_cavity;
    r.stats.huge_cavities = cs.huge_cavities;
    r.stats.inconsistent_cavities = cs.inconsistent_cavities;
    r.stats.refused = cs.refused;
    r.stats.deferred = cs.deferred;
    r.stats.threads = cs.threads;
    r.stats.parallel_rounds = cs.parallel_rounds;
    r.stats.ownership_aborts = cs.ownership_aborts;
    r.stats.slot_shortfalls = cs.slot_shortfalls;
    r.stats.steiner_points = steiner_.size();
    r.stats.mesh_bytes = core_.mesh().bytes() + core_.buffer_bytes();
    r.stats.mesh_slots = core_.mesh().slots();
    r.predicate_stats = predicates::to_json(predicate_stats_, B::name, B::stage_names);
    r.strategy_stats = strategy_.stats();
    if (failed()) {
      r.outcome = Outcome::failed;
      r.failure = core_.failure();
    } else {
      r.outcome = Outcome::valid_delaunay;  // provisional: the checker decides
    }
    return r;
  }

  /// Per-input results that need the final names: duplicates, unresolved points, Steiner points,
  /// box mode's lost points.
  void finish_result(DelaunayResult& r, const Naming& nm, Index kept) const {
    const std::vector<Index>& dup = core_.duplicate_of();
    r.duplicate_of.assign(inputs_, no_index);
    for (std::size_t k = 0; k < name_.size() && k < dup.size(); ++k)
      if (name_[k] < inputs_ && dup[k] != no_index) r.duplicate_of[name_[k]] = nm.final[dup[k]];
    // Unresolved Steiner points are the strategy's count.
    for (Index k : core_.unresolved())
      if (name_[k] < inputs_) r.unresolved.push_back(name_[k]);
    std::sort(r.unresolved.begin(), r.unresolved.end());
    r.stats.unresolved = r.unresolved.size();
    r.stats.tetrahedra = kept;
    if (options_.hull == HullMode::box) {
      std::vector<char> used(inputs_, 0);
      for (const Tet& t : r.tets)
        for (Index x : t)
          if (x < inputs_) used[x] = 1;
      for (std::size_t i = 0; i < inputs_; ++i)
        r.stats.box_lost_points += (r.duplicate_of[i] == i && !used[i]);
    }
  }

  DelaunayOptions options_;
  S strategy_;
  std::vector<double>
      local_;  ///< the core's coordinates: box corners, points in insertion order, Steiner points
  std::vector<Index> name_;     ///< per local id: input index, box_vertex + c, or steiner_marker
  std::vector<Index> steiner_;  ///< local ids of the Steiner points, in creation order
  bool borrowed_ = false;       ///< local_ is the caller's buffer (build(PointSet&&)), in insertion order
  std::vector<double> returned_xyz_;  ///< build(PointSet&&) without borrowing: the caller's buffer
  bool lent_ = false;                 ///< ... and the later batches are appended to it
  std::size_t inputs_ = 0;
  DelaunayStats stats_;
  predicates::PredicateStats predicate_stats_;
  mutable std::vector<Index> names_cache_;
  mutable bool names_valid_ = false;
  bool taken_ = false;
  Watson<B, S> core_;  // last: it holds references to local_, strategy_ and options_
};

}  // namespace molar::triangulation
