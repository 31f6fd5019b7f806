#pragma once
/// \file watson.hpp
/// (Over 600 lines: locate, cavity search, linking, commit and the refusal path share the core's
/// private buffers and visit table, which one class keeps out of every other file's reach.)
/// The Watson (Bowyer–Watson) insertion core, templated on a PredicateBackend `B` and a
/// DegeneracyStrategy `S` (DESIGN.md, "The two plug points"). One core serves every combination:
/// geometry is reached only through `B`'s static predicates, and every zero sign in a conflict test
/// goes to `S`.
///
/// Insertion of point p (Watson 1981, "Computing the n-dimensional Delaunay tessellation with
/// application to Voronoi polytopes"): find the tetrahedra whose circumsphere contains p (the
/// cavity), delete them, and connect p to the cavity's boundary faces.
/// - locate: a visibility walk (Devillers, Pion, Teillaud, "Walking in a triangulation", 2002) from
///   the last created tetrahedron, faces tried in random order, with a step bound; or `scan`, the
///   paper's Table 1: test every tetrahedron.
/// - cavity: breadth-first search over neighbours from the located tetrahedron; what it visited is
///   in a small open-addressing table of the core's (`VisitTable`: "tested, not in conflict" or the
///   position in the cavity list), cleared for the next insertion, so the mesh has no mark word.
/// - re-triangulation: each boundary face (c, f) becomes c with vertex f replaced *in place* by p
///   (positively oriented because p sees the face from c's side); the new tetrahedra are linked
///   to each other through the cavity-boundary edges they share, found in a table indexed by
///   the local numbers of a directed edge's ends (or, for huge cavities, by turning around each edge
///   inside the old cavity). Everything is computed into reused buffers first and committed only if
///   the boundary is a closed surface whose every edge pairs two faces, and accepted by the
///   strategy: an inexact backend makes the core refuse such a point rather than fill a cavity
///   that would break the manifold (it can still commit inverted tetrahedra: the checker's
///   finding, strategies_test).
/// - refusal path (DESIGN.md's `recover` hook; taken only when `accept` or the consistency check
///   refuses): a strategy with `recover` answers defer (the point joins a deferred queue processed in
///   rounds after the main loop), retry (it has moved the point), steiner (it has appended points to
///   the coordinates; they are inserted first, then the point is deferred) or give up; without
///   `recover` (none, symbolic: the default hook of strategy.hpp) the point is reported as unresolved. At
///   most `max_refusals` refusals per point, so every run terminates whatever the strategy does. The success
///   path is unchanged: for `none`/`symbolic` `accept` is an inline `return true`.
/// - the problem is bounded by a ghost vertex (`infinite_vertex`): a ghost tetrahedron is a hull
///   face plus the ghost; it conflicts with p when p is strictly beyond the face, or in the face's
///   plane and inside its circumcircle (CGAL's Delaunay_triangulation_3::side_of_sphere). Box mode
///   (the paper's) is run by the triangulation object as 8 box corners inserted first.
/// - incremental: `start` builds the mesh from a first batch, `insert_batch` adds more points later
///   (the tooth pipeline inserts Steiner points into a finished mesh); both go through `insert`.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <memory>
#include <numeric>
#include <span>
#include <string>
#include <thread>
#include <unordered_map>
#include <utility>
#include <vector>

#include "molar/predicates/backend.hpp"
#include "molar/predicates/coplanar.hpp"
#include "molar/predicates/sign.hpp"
#include "molar/predicates/stats.hpp"
#include "molar/triangulation/delaunay_types.hpp"
#include "molar/triangulation/jump_table.hpp"
#include "molar/triangulation/strategy.hpp"
#include "molar/triangulation/tet_mesh.hpp"

namespace molar::triangulation {

/// Refusals of one point after which the core gives up whatever the strategy says: termination does
/// not depend on the strategy being well written.
inline constexpr std::size_t max_refusals = 64;

/// A strategy whose triangulation does not depend on the insertion order (symbolic): it declares
/// `merge`, which adds a worker's counters, and each parallel worker ties with its own copy.
template <class S>
concept OrderIndependentStrategy = std::default_initializable<S> && requires(S& a, const S& b) {
  a.merge(b);
};

template <class B, class S>
requires DegeneracyStrategy<S, B>
class Watson {
 public:
  using Sign = predicates::Sign;

  /// `coords` holds 3 doubles per vertex id (input points, then any extra points). The core reads it
  /// through `coords.data()` at every access, so a strategy's `recover` may move a point or append
  /// Steiner points (growing the vector) on the refusal path.
  Watson(std::vector<double>& coords, S& strategy, const DelaunayOptions& options)
      : coords_(coords),
        strategy_(strategy),
        options_(options),
        mesh_(own_mesh_),
        duplicate_of_(own_duplicate_of_),
        local_of_(own_local_of_) {}
  Watson(const Watson&) = delete;
  Watson& operator=(const Watson&) = delete;

  /// Whether insert_batch inserts in parallel with these options: an exact backend, an
  /// order-independent strategy, the ghost hull, the walk, and more than one thread.
  bool parallel() const noexcept {
    if constexpr (B::is_exact && OrderIndependentStrategy<S>)
      return options_.hull == HullMode::infinite && options_.locate == LocateMode::walk && thread_count() > 1;
    return false;
  }
  unsigned thread_count() const noexcept {
    const unsigned t = options_.threads ? options_.threads : std::thread::hardware_concurrency();
    return std::clamp(t, 1u, max_threads);
  }

  /// Builds the first tetrahedron (and its four ghosts) from `order`; the other points of `order`
  /// are returned in `rest`, in order, for `insert_batch`.
  bool start(std::span<const Index> order, std::size_t id_count, std::vector<Index>& rest) {
    reserve_resident(duplicate_of_, id_count, thread_count());  // prefault.hpp
    reserve_resident(local_of_, id_count, thread_count());
    duplicate_of_.assign(id_count, no_index);
    local_of_.assign(id_count, 0);
    appended_.assign(S::overrides.recover ? id_count : 0, 0);  // only a recover hook appends points
    unresolved_.clear();
    deferred_.clear();
    refusals_.clear();
    mesh_.clear();
    jumps_.clear();
    lo_.fill(std::numeric_limits<double>::infinity());
    hi_.fill(-std::numeric_limits<double>::infinity());
    integers_ = true;
    covered_ids_ = 0;
    cover_new_points();
    // Slots at the high-water mark: about 6.7 finite tetrahedra per point for points in general
    // position (fewer when many are on the hull), plus two ghosts per hull vertex — up to 2 per
    // point when every point is on the hull (stacked contours: 5.9 + 2). Reserving only address
    // space costs no resident memory, while outgrowing the reservation copies the whole mesh with
    // both copies resident (contours at 7 per point: 437 bytes per point, half of it the copy).
    const std::size_t slots = 8 * order.size() + 64 + (parallel() ? 2048 * std::size_t(thread_count()) : 0);
    mesh_.configure(id_count, slots);  // the narrowest slot layout (tet_mesh.hpp)
    mesh_.reserve(slots);
    Index first[4];
    if (!initial_tetrahedron(order, first, rest)) return false;
    std::copy(first, first + 4, first_);
    // The centroid, summed in quarters: no sum overflows, and it stays inside the points' box.
    for (int a = 0; a < 3; ++a)
      apex_[a] = (0.25 * pt(first[0])[a] + 0.25 * pt(first[1])[a]) +
                 (0.25 * pt(first[2])[a] + 0.25 * pt(first[3])[a]);
    build_initial(first);
    started_ = true;
    return true;
  }

  /// Inserts vertex ids `order` (all < coords.size() / 3) into the started mesh, then the points the
  /// refusal path deferred. `progress_total` is what the progress callback reports as the total.
  bool insert_batch(std::span<const Index> order, std::size_t progress_total = 0) {
    if (!started_) {
      failure_ = "insert_batch before start";
      return false;
    }
    const std::size_t ids = coords_.size() / 3;
    if (duplicate_of_.size() < ids) {
      duplicate_of_.resize(ids, no_index);
      local_of_.resize(ids, 0);
      if constexpr (S::overrides.recover) appended_.resize(ids, 0);
    }
    mesh_.ensure_vertex_ids(ids);
    cover_new_points();
    const std::size_t total = progress_total ? progress_total : order.size();
    std::size_t done = total - order.size();
    std::vector<Index> rest;  // parallel: what the rounds left for this thread
    if (parallel() && order.size() >= min_parallel_batch) {
      if (!insert_parallel(order, rest, done, total)) return false;
      order = rest;
    }
    for (std::size_t i = 0; i < order.size(); ++i) {
      if (!insert_sequential(order[i], after(order, i))) return false;
      ++done;
      if (options_.progress && done % options_.progress_every == 0) options_.progress(done, total);
    }
    return finish_batch(total);
  }

  /// After `start` on the ids 0 .. ids−1 in order: inserts the ids it left, in order — what
  /// `insert_batch(rest, ids)` does — without the list of 4 bytes per point held to the end of the
  /// build (the parallel path cuts the list into rounds: there it is built).
  bool insert_all(std::size_t ids) {
    const auto first = [&](Index v) {
      return v == first_[0] || v == first_[1] || v == first_[2] || v == first_[3];
    };
    if (!started_ || parallel() || ids < 4 || coords_.size() / 3 != ids) {
      std::vector<Index> rest;
      reserve_resident(rest, ids, thread_count());
      for (Index v = 0; v < ids; ++v)
        if (!first(v)) rest.push_back(v);
      return insert_batch(rest, ids);
    }
    if (duplicate_of_.size() < ids) {
      duplicate_of_.resize(ids, no_index);
      local_of_.resize(ids, 0);
      if constexpr (S::overrides.recover) appended_.resize(ids, 0);
    }
    cover_new_points();
    std::size_t done = 4;
    for (Index pi = 0; pi < ids; ++pi) {
      if (first(pi)) continue;
      if (!insert_sequential(pi, pi + 1 < ids ? pi + 1 : no_index)) return false;
      ++done;
      if (options_.progress && done % options_.progress_every == 0) options_.progress(done, ids);
    }
    return finish_batch(ids);
  }

 private:
  /// One thread's insertion of pi (next: the vertex after it): from the jump table's tetrahedron in
  /// pi's cell after a long jump of the order (jump_table.hpp), else from the hint.
  bool insert_sequential(Index pi, Index next) {
    if (options_.locate != LocateMode::walk) return insert(pi, hint_, next);
    hint_ = jumps_.start(pt(pi), hint_, [&](Index t) { return t < mesh_.slots() && !mesh_.is_dead(t); });
    if (!insert(pi, hint_, next)) return false;
    jumps_.record(pt(pi), hint_, coords_.size() / 3);
    return true;
  }

  bool finish_batch(std::size_t total) {
    // Deferred points, in rounds: a refusal in round r defers to round r+1. Every refusal of a point
    // counts towards max_refusals, so the rounds end.
    while (!deferred_.empty()) {
      std::vector<Index> round;
      round.swap(deferred_);
      for (Index pi : round)
        if (!insert(pi, hint_)) return false;
    }
    if (options_.progress) options_.progress(total, total);
    return true;
  }

 public:
  /// The visibility walk from the last created tetrahedron: the tetrahedron containing p, or a
  /// ghost whose hull face p sees; no_index when the step bound is exceeded (inexact backends).
  Index locate(const double* p) { return walk(mesh_, p, hint_); }

  /// Whether vertex id v was appended by the strategy (a Steiner point).
  bool appended(Index v) const noexcept { return v < appended_.size() && appended_[v]; }

  /// The static filter of the run (adaptive.hpp) and the box it holds for: every point a predicate
  /// of the run can see, moved and appended points included, is inside [first, second].
  const predicates::StaticFilter& static_filter() const noexcept { return filter_; }
  std::pair<std::array<double, 3>, std::array<double, 3>> static_filter_box() const noexcept {
    return {lo_, hi_};
  }

  const TetMesh& mesh() const noexcept { return mesh_; }
  TetMesh& mesh() noexcept { return mesh_; }
  const std::vector<Index>& duplicate_of() const noexcept { return duplicate_of_; }
  /// The table itself, for an owner that takes it over once the mesh is done (take()).
  std::vector<Index>& duplicate_table() noexcept { return duplicate_of_; }
  const std::vector<Index>& unresolved() const noexcept { return unresolved_; }
  const std::string& failure() const noexcept { return failure_; }
  DelaunayStats& stats() noexcept { return stats_; }
  const DelaunayStats& stats() const noexcept { return stats_; }
  std::size_t buffer_bytes() const noexcept {
    return (cavity_.capacity() + boundary_.capacity() + new_v_.capacity() + new_outer_.capacity() +
            links_.capacity() + slot_.capacity() + face_new_.capacity() + edge_table_.capacity()) *
               sizeof(Index) +
           sizeof(local_used_) + local_of_.capacity() + face_locals_.capacity() * sizeof(std::uint32_t) +
           jumps_.bytes();
  }

 private:
  const double* pt(Index v) const noexcept { return coords_.data() + 3 * std::size_t(v); }

  std::uint32_t next_random() noexcept {  // xorshift32: face order of the walk
    rng_ ^= rng_ << 13;
    rng_ ^= rng_ >> 17;
    rng_ ^= rng_ << 5;
    return rng_;
  }

  bool same_point(const double* a, const double* b) const noexcept {
    return a[0] == b[0] && a[1] == b[1] && a[2] == b[2];
  }

  // ---- start ---------------------------------------------------------------------------------

  bool initial_tetrahedron(std::span<const Index> order, Index first[4], std::vector<Index>& rest) {
    const std::size_t n = order.size();
    std::size_t ib = n, ic = n, id = n;
    if (n >= 1) {
      const double* a = pt(order[0]);
      for (std::size_t i = 1; i < n && ib == n; ++i)
        if (!same_point(a, pt(order[i]))) ib = i;
      if (ib < n) {
        const double* b = pt(order[ib]);
        for (std::size_t i = ib + 1; i < n && ic == n; ++i) {
          const double* c = pt(order[i]);
          bool collinear = true;
          for (int k = 0; k < 3 && collinear; ++k)
            collinear = predicates::projected_orient2d<B>(a, b, c, k) == Sign::zero;
          if (!collinear) ic = i;
        }
        if (ic < n) {
          const double* c = pt(order[ic]);
          for (std::size_t i = ic + 1; i < n && id == n; ++i)
            if (B::orient3d(a, b, c, pt(order[i])) != Sign::zero) id = i;
        }
      }
    }
    if (id == n) {
      failure_ = ib == n   ? "all points coincide"
                 : ic == n ? "all points are collinear"
                           : "all points are coplanar";
      degenerate_input_ = true;
      return false;
    }
    first[0] = order[0];
    first[1] = order[ib];
    first[2] = order[ic];
    first[3] = order[id];
    rest.reserve(n - 4);
    for (std::size_t i = 1; i < n; ++i)
      if (i != ib && i != ic && i != id) rest.push_back(order[i]);
    return true;
  }

  void build_initial(Index first[4]) {
    if (B::orient3d(pt(first[0]), pt(first[1]), pt(first[2]), pt(first[3])) == Sign::negative)
      std::swap(first[1], first[2]);
    Index t[5];
    for (auto& x : t) x = mesh_.allocate();
    const Index open[4] = {no_index, no_index, no_index, no_index};
    mesh_.set_tet(t[0], first, open);
    // Ghost across face f: the face's vertices with the ghost in slot f, two slots swapped so that
    // replacing the ghost by a point beyond the face is positive.
    for (int f = 0; f < 4; ++f) {
      Index g[4] = {first[0], first[1], first[2], first[3]};
      g[f] = infinite_vertex;
      std::swap(g[(f + 1) & 3], g[(f + 2) & 3]);
      mesh_.set_tet(t[1 + f], g, open);
    }
    // Link the five by shared faces (brute force over 5 tetrahedra).
    for (int a = 0; a < 5; ++a)
      for (int fa = 0; fa < 4; ++fa)
        for (int b = 0; b < 5; ++b) {
          if (a == b) continue;
          for (int fb = 0; fb < 4; ++fb)
            if (same_face(t[a], fa, t[b], fb)) mesh_.set_neighbour(t[a], fa, 4 * t[b] + fb);
        }
    for (int i = 0; i < 4; ++i) duplicate_of_[first[i]] = first[i];
    stats_.vertices = 4;
  }

  bool same_face(Index t, int f, Index u, int g) const {
    Index a[3], b[3];
    for (int i = 0, k = 0; i < 4; ++i)
      if (i != f) a[k++] = mesh_.vertex(t, i);
    for (int i = 0, k = 0; i < 4; ++i)
      if (i != g) b[k++] = mesh_.vertex(u, i);
    std::sort(a, a + 3);
    std::sort(b, b + 3);
    return a[0] == b[0] && a[1] == b[1] && a[2] == b[2];
  }

  // ---- predicates on the mesh ---------------------------------------------------------------

  /// The backend's orient3d and insphere, through its static filter when it has one
  /// (`StaticallyFiltered`): the same signs, most of them without stage A's permanent.
  Sign orient3d(const double* a, const double* b, const double* c, const double* d) const noexcept {
    if constexpr (predicates::StaticallyFiltered<B>)
      return B::orient3d(a, b, c, d, filter_);
    else
      return B::orient3d(a, b, c, d);
  }
  /// orient3d with the hull walk's apex among its points: the apex is inside the box of the static
  /// filter but need not be an integer point, so an integer run's exact shortcut does not hold.
  Sign orient3d_with_apex(const double* a, const double* b, const double* c, const double* d) const noexcept {
    if constexpr (predicates::StaticallyFiltered<B>)
      if (!filter_.integers) return B::orient3d(a, b, c, d, filter_);
    return B::orient3d(a, b, c, d);
  }
  Sign insphere(const double* a, const double* b, const double* c, const double* d,
                const double* e) const noexcept {
    if constexpr (predicates::StaticallyFiltered<B>)
      return B::insphere(a, b, c, d, e, filter_);
    else
      return B::insphere(a, b, c, d, e);
  }

  /// Widens the static filter's box to vertex v (a point a strategy moved) or to the ids not yet
  /// covered (new points). The box holds every point a predicate of the run can see: the filter's
  /// bound is only valid inside it (adaptive.hpp, "the static filter").
  void cover(Index v) noexcept {
    for (int k = 0; k < 3; ++k) {
      const double x = pt(v)[k];
      lo_[k] = std::min(lo_[k], x);
      hi_[k] = std::max(hi_[k], x);
      integers_ &= std::trunc(x) == x;  // false for NaN; ±∞ leaves an infinite extent
    }
  }
  void cover_new_points() noexcept {
    if constexpr (predicates::StaticallyFiltered<B>) {
      const std::size_t ids = coords_.size() / 3;
      if (covered_ids_ >= ids) return;
      for (std::size_t v = covered_ids_; v < ids; ++v) cover(static_cast<Index>(v));
      covered_ids_ = ids;
      refresh_filter();
    }
  }
  void refresh_filter() noexcept {
    if constexpr (predicates::StaticallyFiltered<B>) {
      // A NaN coordinate leaves lo_ > hi_ or a NaN extent, and so an infinite or NaN bound: no
      // call passes the filter (the staged evaluation decides, as without it).
      if (!(lo_[0] <= hi_[0] && lo_[1] <= hi_[1] && lo_[2] <= hi_[2])) {
        filter_ = predicates::StaticFilter{};
        return;
      }
      filter_ = B::static_filter(hi_[0] - lo_[0], hi_[1] - lo_[1], hi_[2] - lo_[2], integers_);
    }
  }

  /// Watson's test: is p inside the circumsphere of t (for a ghost: beyond its hull face)?
  /// `m`: the mesh, or a view of it in its layout (TetMesh::View), as in the functions below.
  template <class M>
  [[gnu::always_inline]] bool in_conflict(const M& m, Index t, const double* p) {
    ++stats_.conflict_tests;
    const Tet v = m.vertices(t);
    const int g = m.ghost_slot(t);
    if (g == 4) {
      const Sign s = insphere(pt(v[0]), pt(v[1]), pt(v[2]), pt(v[3]), p);
      if (s != Sign::zero) return s == Sign::positive;
      return strategy_.template sphere_tie<B>(pt(v[0]), pt(v[1]), pt(v[2]), pt(v[3]), p);
    }
    const double* q[4];
    for (int i = 0; i < 4; ++i) q[i] = i == g ? p : pt(v[i]);
    const Sign o = orient3d(q[0], q[1], q[2], q[3]);
    if (o != Sign::zero) return o == Sign::positive;
    const double* f[3];
    for (int i = 0, k = 0; i < 4; ++i)
      if (i != g) f[k++] = q[i];
    const Sign c = predicates::coplanar_side_of_circle<B>(f[0], f[1], f[2], p);
    if (c != Sign::zero) return c == Sign::positive;
    return strategy_.template circle_tie<B>(f[0], f[1], f[2], p);
  }

  /// Sign of t with vertex f replaced by p: negative when p is strictly across face f.
  template <class M>
  Sign side(const M& m, Index t, int f, const double* p) const {
    const Tet v = m.vertices(t);
    const double* q[4] = {pt(v[0]), pt(v[1]), pt(v[2]), pt(v[3])};
    q[f] = p;
    return orient3d(q[0], q[1], q[2], q[3]);
  }

  // ---- locate ---------------------------------------------------------------------------------

  /// Visibility walk. Returns the tetrahedron containing p (or a ghost whose face p sees), or
  /// no_index when the step bound is exceeded. `W`: a parallel worker's walk, which stops at a
  /// tetrahedron not its own (foreign); the sequential instance has no ownership test. From a ghost
  /// that start_towards chose, it first walks over the hull (walk_over_hull).
  template <bool W = false, class M>
  Index walk(const M& m, const double* p, Index t) {
    const double bound = options_.walk_step_factor * (4.0 + std::sqrt(double(mesh_.alive())));
    const std::size_t max_steps = static_cast<std::size_t>(std::min(bound, 4.0e9)) + 16 * mesh_.alive();
    Index previous = no_index;
    // (The workers never offer the hull walk, so theirs has no instance of it.)
    if (!W && hull_start_ && m.is_ghost(t)) {
      if constexpr (!W) {
        const Index found = walk_over_hull(m, p, t);
        if (found != no_index) return found;
      }
      previous = t;
      t = m.neighbour(t, m.ghost_slot(t)) >> 2;
    } else if (const int g = m.ghost_slot(t); g != 4) {
      t = m.neighbour(t, g) >> 2;
      if (W && !owned(m, t)) return foreign;
    }
    for (std::size_t step = 0; step < max_steps; ++step) {
      if (m.is_ghost(t)) return t;
      const Tet n = m.neighbours(t);
      for (int f = 0; f < 4; ++f) m.prefetch_neighbours(n[f] >> 2);
      const std::uint32_t r = next_random();
      bool moved = false;
      for (int k = 0; k < 4; ++k) {
        const int f = static_cast<int>((r + k) & 3u);
        const Index code = n[f], u = code >> 2;
        if (u == previous) continue;
        if (side(m, t, f, p) == Sign::negative) {
          if (W && !owned_across(m, code)) return foreign;
          previous = t;
          t = u;
          moved = true;
          break;
        }
      }
      ++stats_.walk_steps;
      if (!moved) return t;
    }
    return no_index;
  }

  /// The walk over the hull, for a point expected outside it (the last point was a hull vertex, and
  /// its star's nearest ghost is the start). Each ghost stands for the cone from the apex (a point
  /// inside every hull: the first tetrahedron's centroid) over its hull face; the cones tile space,
  /// and the one holding p is that of the face where the ray from the apex through p leaves the
  /// hull, a face p sees when p is outside. So the walk crosses a cone's side where p is beyond it
  /// (the ghost's orientation with the apex in the ghost's place and p in that side's opposite
  /// vertex's) and stops at the first ghost whose face p sees: that ghost is returned (foreign, for
  /// a worker that meets another's). Otherwise no_index, with `t` the ghost that the walk through
  /// the tetrahedra starts under: the start when p turned out to be inside the hull (the face of
  /// p's cone is where the ray leaves the hull beyond p — in a long column of points, at its far
  /// end — while the start is next to the last point) or on a probe; after the step bound, the
  /// ghost the walk got to.
  ///
  /// Points in convex position are all outside the hull when inserted. 1M points, one thread, walk
  /// steps: stacked contours 15.1M → 7.6M (the walk from the start's finite neighbour crossed the
  /// long tetrahedra that span each slice), a sphere's 5.4M → 1.6M; build −5% and −1.3%
  /// (interleaved). Where most points are inside (integer rings, a long column), hull_walk_ stops
  /// offering it after a miss, and its probes take 8 steps at most: rings' walk steps 7.0M before,
  /// 7.0M after (with neither the score nor a bound of its own, 66M).
  ///
  /// Not in the parallel rounds' workers: there a sphere's ownership aborts tripled (1M points, two
  /// threads: 51k → 160k, build +1%), and stacked contours' walks missed one time in five (a
  /// worker's consecutive points are those of its slab, further apart), so the score turned it off.
  template <class M>
  Index walk_over_hull(const M& m, const double* p, Index& t) {
    ++stats_.hull_walks;
    const Index start = t;
    const bool probing = hull_walk_.score < 0;
    const std::size_t bound = probing ? probe_hull_steps : max_hull_steps;
    Index behind = no_index;
    for (std::size_t step = 0;; ++step) {
      const Tet v = m.vertices(t), n = m.neighbours(t);
      const int g = ghost_slot_of(v.data());
      const double* q[4] = {pt(v[0]), pt(v[1]), pt(v[2]), pt(v[3])};
      q[g] = p;  // positive where p sees the ghost's face (build_initial's orientation of ghosts)
      if (orient3d(q[0], q[1], q[2], q[3]) == Sign::positive) {
        hull_walk_.count(true);
        return t;
      }
      q[g] = apex_.data();
      const std::uint32_t r = next_random();
      bool moved = false;
      for (int k = 0; k < 4 && step < bound; ++k) {
        const int f = static_cast<int>((r + k) & 3u);
        if (f == g || n[f] >> 2 == behind) continue;
        const double* const vertex = q[f];
        q[f] = p;
        // The cone is negatively oriented (the apex is on the inner side of the face), so p is
        // beyond side f where putting p in place of that side's opposite vertex makes it positive.
        const bool beyond = orient3d_with_apex(q[0], q[1], q[2], q[3]) == Sign::positive;
        q[f] = vertex;
        if (beyond) {
          behind = t;
          t = n[f] >> 2;
          moved = true;
          break;
        }
      }
      ++stats_.walk_steps;
      if (!moved) {
        hull_walk_.count(false);
        ++stats_.hull_walk_misses;
        if (step < bound || probing) t = start;
        return no_index;
      }
    }
  }

  // ---- insert ---------------------------------------------------------------------------------

  /// Inserts vertex pi. `W` = true is a parallel worker's insertion (ownership tests, rollback, its
  /// own slots, atomic vertex words); the sequential path is the `W` = false instance, which pays
  /// for none of it. `next`: the vertex to be inserted after pi, if known; the hint left for its
  /// walk is then the new tetrahedron nearest it (start_towards) instead of the last one made.
  template <bool W = false>
  bool insert(Index pi, Index& hint, Index next = no_index) {
    // One switch over the slot layouts per insertion, into an instance with the layout's shifts and
    // masks as constants and the arrays' addresses in locals (tet_mesh.hpp).
    return mesh_.dispatch(
        [&](auto l) { return insert_in<W>(mesh_.template view<decltype(l)::value>(), pi, hint, next); });
  }
  template <bool W, class M>
  bool insert_in(const M& m, Index pi, Index& hint, Index next) {
    const double* p = pt(pi);
    // Read once: the search loop's stores could alias the options, so the compiler reloads them.
    const bool walking = options_.locate == LocateMode::walk;
    Index start = no_index;
    if (walking) {
      start = walk<W>(m, p, hint);
      if (start == foreign) return abort_insertion();
      if (start == no_index) {
        failure_ = "walk did not terminate (step bound exceeded) inserting point " + std::to_string(pi);
        return false;
      }
      if (!m.is_ghost(start)) {
        const Tet v = m.vertices(start);
        for (int i = 0; i < 4; ++i)
          if (same_point(pt(v[i]), p)) {
            duplicate_of_[pi] = v[i];
            ++stats_.duplicates;
            return true;
          }
      }
    } else if (is_scan_duplicate(pi)) {
      return true;
    }

    // What this insertion visits: absent = not tested; 0 = tested and not in conflict; 1+i = the
    // i-th cavity tetrahedron. The last insertion's entries (rolled back or refused ones too) go now.
    visit_.clear();
    cavity_.clear();
    boundary_.clear();
    if (walking) {
      // The located tetrahedron contains p, so it is in conflict under exact predicates; an
      // inexact backend may disagree, and then p could not be inserted consistently.
      add_to_cavity(m, start);
    } else {
      for (Index t = 0; t < mesh_.slots(); ++t)
        if (!m.is_dead(t) && in_conflict(m, t, p)) add_to_cavity(m, t);
    }
    bool next_fetched = false;
    Tet next_codes{};
    for (std::size_t i = 0; i < cavity_.size(); ++i) {
      const Index c = cavity_[i];
      // The four neighbours are independent cache misses: start them all before waiting on one, and
      // those of the next cavity tetrahedron too (its neighbour row was fetched when it joined the
      // cavity), so that their latency overlaps this one's conflict tests.
      // (Each only once: c's were started, and unpacked, as the next one's unless c joined after.)
      const Tet n = next_fetched ? next_codes : m.neighbours(c);
      if (!next_fetched)
        for (int f = 0; f < 4; ++f) m.prefetch_neighbours(n[f] >> 2);
      next_fetched = i + 1 < cavity_.size();
      if (next_fetched) {
        next_codes = m.neighbours(cavity_[i + 1]);
        for (int f = 0; f < 4; ++f) m.prefetch_neighbours(next_codes[f] >> 2);
      }
      visit_.reserve_for(4);
      for (int f = 0; f < 4; ++f) {
        const Index code = n[f], u = code >> 2;
        // A worker tests a tetrahedron only once its vertices say it is the worker's own (the
        // outer ones too: the commit writes their neighbour words).
        if (W && !owned_across(m, code)) return abort_insertion();
        const std::uint32_t h = visit_.find(u);
        if (visit_.present(h)) {
          if (visit_.value(h) != 0) continue;  // in the cavity
        } else if (walking) {
          if (in_conflict(m, u, p)) {
            add_to_cavity(m, u, h);
            continue;
          }
          visit_.put(h, u, 0);
        }
        boundary_.push_back(4 * c + f);
        // The commit writes the outer tetrahedron's back pointer: fetch its line for writing now.
        m.prefetch_code_for_writing(code);
      }
    }
    stats_.cavity_tets += cavity_.size();
    stats_.max_cavity = std::max(stats_.max_cavity, cavity_.size());

    if (!build_new_tets(m, pi)) {
      if constexpr (W) return abort_insertion();  // the refusal path runs on one thread, after the rounds
      ++stats_.inconsistent_cavities;
      return refuse(pi, true, hint);
    }
    if (!strategy_.accept(
            CavityView{pi, std::span<const Index>(new_v_.data(), 4 * boundary_.size()), coords_.data()})) {
      if constexpr (W) return abort_insertion();
      return refuse(pi, false, hint);
    }
    if (W && boundary_.size() > cavity_.size() &&
        boundary_.size() - cavity_.size() > own_free_.size() + (bump_end_ - bump_)) {
      exhausted_ = true;  // out of slots of its own: leave the rest of the round
      return abort_insertion();
    }
    hint = commit<W>();
    if (walking && next != no_index) hint = start_towards(pt(next));
    duplicate_of_[pi] = pi;
    ++stats_.vertices;
    return true;
  }

  // ---- refusal path (never taken on a successful insertion) ------------------------------------

  /// A refused point: ask the strategy's `recover` (if it has one; otherwise the point is
  /// unresolved) and act on its answer. The mesh is untouched by the refused attempt.
  bool refuse(Index pi, bool inconsistent, Index& hint) {
    ++stats_.refused;
    const std::size_t refusals = ++refusals_[pi];
    RecoverAction action = RecoverAction::give_up;
    const std::size_t count_before = coords_.size();
    {
      action = strategy_.recover(RefusalView{pi, refusals, inconsistent, appended(pi)}, coords_);
      if (coords_.size() % 3 != 0 || (coords_.size() != count_before && action != RecoverAction::steiner)) {
        coords_.resize(count_before);  // a strategy bug: undo and give up rather than read garbage
        action = RecoverAction::give_up;
      }
    }
    if (refusals >= max_refusals) {
      coords_.resize(count_before);
      action = RecoverAction::give_up;
    }
    if (action != RecoverAction::give_up) {  // recover may move pi and append points (strategy.hpp)
      cover(pi);
      refresh_filter();
      cover_new_points();
    }
    switch (action) {
      case RecoverAction::defer:
        ++stats_.deferred;
        deferred_.push_back(pi);
        return true;
      case RecoverAction::retry:
        return insert(pi, hint);  // recursion bounded by max_refusals
      case RecoverAction::steiner: {
        const std::size_t first = duplicate_of_.size(), ids = coords_.size() / 3;
        if (ids >= std::size_t(infinite_vertex) - 16) {
          unresolved_.push_back(pi);
          return true;
        }
        duplicate_of_.resize(ids, no_index);
        local_of_.resize(ids, 0);
        appended_.resize(ids, 1);
        mesh_.ensure_vertex_ids(ids);
        for (std::size_t s = first; s < ids; ++s) {
          ++stats_.steiner_points;
          if (!insert(static_cast<Index>(s), hint)) return false;
        }
        ++stats_.deferred;
        deferred_.push_back(pi);
        return true;
      }
      case RecoverAction::give_up:
        break;
    }
    unresolved_.push_back(pi);
    return true;
  }

  bool is_scan_duplicate(Index pi) {
    // Scan mode has no located tetrahedron to compare with: look the point up among the vertices.
    const double* p = pt(pi);
    for (Index t = 0; t < mesh_.slots(); ++t) {
      if (mesh_.is_dead(t)) continue;
      for (int i = 0; i < 4; ++i) {
        const Index v = mesh_.vertex(t, i);
        if (v != infinite_vertex && same_point(pt(v), p)) {
          duplicate_of_[pi] = v;
          ++stats_.duplicates;
          return true;
        }
      }
    }
    return false;
  }

  /// Adds t to the cavity; `h` is t's free entry in the visit table (VisitTable::find).
  template <class M>
  [[gnu::always_inline]] void add_to_cavity(const M& m, Index t, std::uint32_t h) {
    visit_.put(h, t, 1 + static_cast<std::uint32_t>(cavity_.size()));
    cavity_.push_back(t);
    m.prefetch_neighbours(t);  // read when t's turn in the search comes
  }
  template <class M>
  void add_to_cavity(const M& m, Index t) {
    visit_.reserve_for(1);
    add_to_cavity(m, t, visit_.find(t));
  }
  bool in_cavity(Index t) const noexcept {
    const std::uint32_t h = visit_.find(t);
    return visit_.present(h) && visit_.value(h) != 0;
  }
  std::size_t cavity_position(Index t) const noexcept { return visit_.value(visit_.find(t)) - 1; }

  /// A growing list of indices whose append is always inlined (std::vector::push_back was an
  /// out-of-line call in the cavity search: 5% of a one-thread build's instructions, cachegrind):
  /// the storage only grows, by doubling, out of line.
  class IndexBuffer {
   public:
    [[gnu::always_inline]] void push_back(Index x) {
      if (size_ == data_.size()) [[unlikely]]
        grow();
      data_[size_++] = x;
    }
    void clear() noexcept { size_ = 0; }
    std::size_t size() const noexcept { return size_; }
    std::size_t capacity() const noexcept { return data_.size(); }
    Index operator[](std::size_t i) const noexcept { return data_[i]; }

   private:
    [[gnu::noinline]] void grow() { data_.resize(std::max<std::size_t>(64, 2 * data_.size())); }
    std::vector<Index> data_;
    std::size_t size_ = 0;
  };

  /// The tetrahedra one insertion visited: open addressing on the slot number (Fibonacci hashing,
  /// linear probing, at most half full, grown by doubling), the entries used listed for clearing.
  /// About 45 entries per insertion (20 cavity tetrahedra and the ones across its boundary): the
  /// table stays in L1, where a mark word per slot was a cache miss of its own and 4 bytes per slot.
  class VisitTable {
   public:
    VisitTable() { grow_to(256); }
    /// The entry holding t, or the empty entry where t would go.
    std::uint32_t find(Index t) const noexcept {
      std::uint32_t h = (t * 0x9E3779B1u) >> shift_;
      while (key_[h] != t && key_[h] != no_index) h = (h + 1) & mask_;
      return h;
    }
    bool present(std::uint32_t h) const noexcept { return key_[h] != no_index; }
    std::uint32_t value(std::uint32_t h) const noexcept { return value_[h]; }
    /// Fills empty entry h (from find, with no put or growth since).
    void put(std::uint32_t h, Index t, std::uint32_t v) noexcept {
      key_[h] = t;
      value_[h] = v;
      used_[used_count_++] = h;  // at most half full (reserve_for): room for every entry
    }
    /// Room for `more` entries without passing half full: find's entries stay valid until then.
    void reserve_for(std::size_t more) {
      if (2 * (used_count_ + more) > key_.size()) grow_to(2 * key_.size());
    }
    void clear() noexcept {
      for (std::size_t i = 0; i < used_count_; ++i) key_[used_[i]] = no_index;
      used_count_ = 0;
    }

   private:
    void grow_to(std::size_t n) {
      std::vector<Index> old_key;
      std::vector<std::uint32_t> old_value;
      old_key.swap(key_);
      old_value.swap(value_);
      std::vector<std::uint32_t> old_used;
      old_used.swap(used_);
      const std::size_t old_count = used_count_;
      key_.assign(n, no_index);
      value_.assign(n, 0);
      mask_ = static_cast<std::uint32_t>(n - 1);
      shift_ = static_cast<int>(32 - std::countr_zero(n));
      used_.assign(n / 2 + 1, 0);
      used_count_ = 0;
      for (std::size_t i = 0; i < old_count; ++i) {
        const std::uint32_t h = old_used[i];
        put(find(old_key[h]), old_key[h], old_value[h]);
      }
    }
    std::vector<Index> key_;
    std::vector<std::uint32_t> value_;
    std::vector<std::uint32_t> used_;  ///< entries put since the last clear, used_count_ of them
    std::size_t used_count_ = 0;
    std::uint32_t mask_ = 0;
    int shift_ = 32;
  };

  static int slot_of(const Index* v, Index x) noexcept {
    return v[0] == x ? 0 : v[1] == x ? 1 : v[2] == x ? 2 : v[3] == x ? 3 : 4;
  }

  /// Computes the new tetrahedra into new_v_/new_outer_/links_ without touching the mesh.
  /// Two new tetrahedra are neighbours across (a, b, p) when their boundary faces share the edge
  /// ab; the partner is found by turning around ab through the old cavity tetrahedra (which are
  /// still intact) until the rotation leaves the cavity — the face it leaves by is the partner's
  /// boundary face. Returns false when the cavity boundary is not a closed 2-manifold (only
  /// possible with inexact predicates).
  template <class M>
  bool build_new_tets(const M& m, Index pi) {
    const std::size_t nb = boundary_.size();
    if (nb == 0) return false;
    // Grown, never shrunk (their sizes are the largest cavity's): a resize to each insertion's size
    // was an out-of-line call that zero-filled whatever it grew by.
    if (new_v_.size() < 4 * nb) [[unlikely]] {
      new_v_.resize(4 * nb);
      new_outer_.resize(nb);
    }
    links_.assign(4 * nb + 1, no_index);  // + the edge table's spare entry
    star_has_ghost_ = false;
    for (std::size_t k = 0; k < nb; ++k) {
      const Index c = boundary_[k] >> 2;
      const int f = static_cast<int>(boundary_[k] & 3u);
      Index* nv = new_v_.data() + 4 * k;
      const Tet cv = m.vertices(c);
      for (int i = 0; i < 4; ++i) nv[i] = cv[i];
      nv[f] = pi;
      new_outer_[k] = m.neighbour(c, f);
      links_[4 * k + f] = outer_link;
    }
    const LinkResult r = link_by_edge_table();
    if (r == LinkResult::too_many_vertices) {
      ++stats_.huge_cavities;
      return link_by_rotation();
    }
    return r == LinkResult::linked;
  }

  enum class LinkResult { linked, inconsistent, too_many_vertices };
  static constexpr int edge_table_side = 64;

  /// The usual case: the cavity boundary has at most 63 vertices (the ghost included). Each gets a
  /// small local number, and a (side × side) table indexed by the local numbers of a *directed* edge
  /// pairs the new faces (after HXT's computeAdjacenciesFast, Marot et al. 2019). The boundary is a
  /// consistently oriented closed surface, so a face's edge a→b is b→a in its partner: a first pass
  /// writes each face's three directed edges, a second reads each edge's reverse. No entry is
  /// cleared between insertions.
  /// The local numbers live in a byte per vertex id (local_of_, 0 = none) and, for the ghost, in a
  /// byte of the instance's (ghost_local_), cleared after each insertion through the list of the
  /// vertices numbered. The boundary's vertices are the cavity's, whose coordinates the conflict
  /// tests have just read, and their bytes are 24 times denser than those: a 128-entry hash table
  /// cost more (its probe loop mispredicted). Parallel workers share local_of_: a worker's cavity
  /// vertices are all in its own slab, and the ghost, which is everyone's, has a byte per worker.
  LinkResult link_by_edge_table() {
    if (edge_table_.empty()) edge_table_.assign(edge_table_side * edge_table_side, 0);
    const std::size_t nb = boundary_.size();
    if (face_locals_.size() < nb) face_locals_.resize(2 * nb);
    int count = 1;
    // Branch-free: whether a vertex is met for the first time is a coin toss the branch predictor
    // loses. A number past the table's side is caught after the face (count > edge_table_side).
    std::uint8_t* const number = local_of_.data();
    std::uint8_t* const ghost = &ghost_local_;
    Index* const vertex_of = local_used_.data();
    auto local = [&](Index v) -> std::uint32_t {
      std::uint8_t* const slot = v == infinite_vertex ? ghost : number + v;  // a select, not a branch
      const int n = *slot;
      const int fresh = n == 0;
      const int l = n | (count & -fresh);  // n = 0 when fresh
      *slot = static_cast<std::uint8_t>(l);
      vertex_of[count] = v;  // kept only when fresh: the next number overwrites it otherwise
      count += fresh;
      return static_cast<std::uint32_t>(l);
    };
    auto clear_numbers = [&] {
      for (int i = 1; i < count; ++i) *(vertex_of[i] == infinite_vertex ? ghost : number + vertex_of[i]) = 0;
    };
    Index* const links = links_.data();
    Index* const edges = edge_table_.data();
    std::uint32_t* const locals = face_locals_.data();
    constexpr std::uint32_t side = edge_table_side;
    // Pass 1: the edge table entry of directed edge a→b is the new face holding it, the one
    // opposite the boundary face's third vertex c.
    for (std::size_t k = 0; k < nb; ++k) {
      const int f = static_cast<int>(boundary_[k] & 3u);
      const Index* nv = new_v_.data() + 4 * k;
      const std::uint8_t* s = oriented_face_slots[f];
      const std::uint32_t la = local(nv[s[0]]), lb = local(nv[s[1]]), lc = local(nv[s[2]]);
      if (count > edge_table_side) [[unlikely]] {
        clear_numbers();
        return LinkResult::too_many_vertices;
      }
      const Index code = static_cast<Index>(4 * k);
      edges[la * side + lb] = code + s[2];
      edges[lb * side + lc] = code + s[0];
      edges[lc * side + la] = code + s[1];
      locals[k] = la | lb << 8 | lc << 16;
    }
    star_has_ghost_ = ghost_local_ != 0;
    clear_numbers();
    const std::size_t vertices = static_cast<std::size_t>(count - 1);
    // Pass 2: each face's partner holds the reverse edge.
    //
    // With an exact backend and symbolic ties the cavity is the conflict region of the unique
    // perturbed Delaunay tetrahedralization, star-shaped from p: its boundary is a sphere, every
    // entry read was written by this insertion, and Euler's V − E + F = 2 (E = 3F/2) is checked as
    // a guard. Otherwise (inexact predicates, or ties a strategy decides) the boundary may be open,
    // or meet itself along an edge (four faces on it) or at a vertex, and the sphere's count can
    // hold by accident: there every pairing must also be mutual and in range (links_[4·nb] is a
    // spare entry for stale partners out of range).
    const Index spare = static_cast<Index>(4 * nb);
    constexpr bool sphere = B::is_exact && OrderIndependentStrategy<S>;
    for (std::size_t k = 0; k < nb; ++k) {
      const int f = static_cast<int>(boundary_[k] & 3u);
      const std::uint8_t* s = oriented_face_slots[f];
      const std::uint32_t la = locals[k] & 0xFFu, lb = locals[k] >> 8 & 0xFFu, lc = locals[k] >> 16;
      const Index code = static_cast<Index>(4 * k);
      if constexpr (sphere) {
        links[code + s[2]] = edges[lb * side + la];
        links[code + s[0]] = edges[lc * side + lb];
        links[code + s[1]] = edges[la * side + lc];
      } else {
        links[code + s[2]] = std::min(edges[lb * side + la], spare);
        links[code + s[0]] = std::min(edges[lc * side + lb], spare);
        links[code + s[1]] = std::min(edges[la * side + lc], spare);
      }
    }
    if (2 * vertices != nb + 4) return LinkResult::inconsistent;
    if constexpr (!sphere) {
      bool mutual = true;
      for (std::size_t k = 0; k < nb; ++k) {
        const int f = static_cast<int>(boundary_[k] & 3u);
        const std::uint8_t* s = oriented_face_slots[f];
        const Index code = static_cast<Index>(4 * k);
        for (int j = 0; j < 3; ++j) mutual &= links[links[code + s[j]]] == code + s[j];
      }
      if (!mutual) return LinkResult::inconsistent;
    }
    return LinkResult::linked;
  }

  /// The three slots other than f in the cyclic order of the face's orientation as part of the
  /// tetrahedron's boundary (face i of (v0 v1 v2 v3) is (−1)^i times the others in order), so that
  /// two tetrahedra of the same orientation give their shared face's edges opposite directions.
  static constexpr std::uint8_t oriented_face_slots[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};

  /// Any cavity size: turn around each edge through the old cavity tetrahedra (still intact) until
  /// the rotation leaves the cavity; the face it leaves by is the partner's boundary face.
  bool link_by_rotation() {
    const std::size_t nb = boundary_.size(), nc = cavity_.size();
    face_new_.assign(4 * nc, no_index);
    for (std::size_t k = 0; k < nb; ++k) {
      const Index c = boundary_[k] >> 2;
      face_new_[4 * cavity_position(c) + (boundary_[k] & 3u)] = static_cast<Index>(k);
    }
    for (std::size_t k = 0; k < nb; ++k) {
      const Index c = boundary_[k] >> 2;
      const int f = static_cast<int>(boundary_[k] & 3u);
      const Tet cv = mesh_.vertices(c);
      for (int j = 0; j < 4; ++j) {
        if (j == f || links_[4 * k + j] != no_index) continue;
        // Turn around the edge opposite faces f and j of c: cross face q of t, whose vertices
        // are the edge and z.
        Index t = c;
        int q = j;
        Index z = cv[f];
        for (std::size_t step = 0;; ++step) {
          if (step > nc) return false;
          const Index code = mesh_.neighbour(t, q);
          const Index u = code >> 2;
          if (!in_cavity(u)) {
            const Index kk = face_new_[4 * cavity_position(t) + q];
            const int sz = slot_of(mesh_.vertices(t).data(), z);
            if (kk == no_index || sz == 4 || links_[4 * kk + sz] != no_index) return false;
            links_[4 * k + j] = 4 * kk + sz;
            links_[4 * kk + sz] = static_cast<Index>(4 * k + j);
            break;
          }
          const Tet uv = mesh_.vertices(u);
          const int next = slot_of(uv.data(), z);
          if (next == 4) return false;
          z = uv[code & 3u];
          t = u;
          q = next;
        }
      }
    }
    return true;
  }

  /// The vertex a loop over `list` inserts after list[i] (start_towards' target), or none.
  static Index after(std::span<const Index> list, std::size_t i) noexcept {
    return i + 1 < list.size() ? list[i + 1] : no_index;
  }

  /// After commit: the finite new tetrahedron whose vertex sum is nearest 4·q, among every third
  /// (the star of the point just inserted, ~27 tetrahedra on 1M uniform points, whose coordinates
  /// the conflict tests have just read). Consecutive points of the insertion order are close, so
  /// the next walk starts on the side of the star that faces q instead of at the last one made:
  /// 1M uniform points, one thread, walk steps 7.67M → 4.56M and build −3% (every new tetrahedron
  /// tested: 3.98M steps but −1.5%, the distances costing most of what the steps saved).
  /// When the star has ghosts (the point is a hull vertex) and the hull walk is worth trying: the
  /// ghost whose hull face's vertex sum is nearest 3·q, every ghost of the star considered, and
  /// the next walk goes over the hull first (walk_over_hull).
  Index start_towards(const double* q) noexcept {
    const std::size_t nb = boundary_.size();
    std::size_t best = nb - 1;
    double nearest = std::numeric_limits<double>::infinity();
    hull_start_ = false;
    if (star_has_ghost_ && hull_walk_offered_ && hull_walk_.worth_trying()) {
      for (std::size_t k = 0; k < nb; ++k) {
        const Index* v = new_v_.data() + 4 * k;
        const int g = ghost_slot_of(v);
        if (g == 4) continue;
        const Index f0 = v[g ^ 1], f1 = v[g ^ 2], f2 = v[g ^ 3];
        double d = 0;
        for (int a = 0; a < 3; ++a) {
          const double c = pt(f0)[a] + pt(f1)[a] + pt(f2)[a] - 3 * q[a];
          d += c * c;
        }
        if (d < nearest) nearest = d, best = k;
      }
      hull_start_ = true;
      return slot_[best];
    }
    for (std::size_t k = 0; k < nb; k += 3) {
      const Index* v = new_v_.data() + 4 * k;
      if (ghost_slot_of(v) != 4) continue;
      double d = 0;
      for (int a = 0; a < 3; ++a) {
        const double c = pt(v[0])[a] + pt(v[1])[a] + pt(v[2])[a] + pt(v[3])[a] - 4 * q[a];
        d += c * c;
      }
      if (d < nearest) nearest = d, best = k;
    }
    return slot_[best];
  }

  template <bool W, class M>
  void write_new_tets(const M& m) {
    for (std::size_t k = 0, nb = boundary_.size(); k < nb; ++k) {
      const Index s = slot_[k];
      Index n[4];
      for (int i = 0; i < 4; ++i) {
        const Index l = links_[4 * k + i];
        if (l == outer_link) {
          n[i] = new_outer_[k];
          // Other workers read vertex words (owned()), which hold the codes' low bits: a worker's
          // writes of them are atomic stores.
          m.template set_neighbour_code<W>(new_outer_[k], 4 * s + i);
        } else {
          n[i] = 4 * slot_[l >> 2] + (l & 3u);
        }
      }
      m.template set_tet<W>(s, new_v_.data() + 4 * k, n);
    }
  }

  /// Replaces the cavity by the new tetrahedra; returns one of them (the next walk's start).
  template <bool W>
  Index commit() {
    const std::size_t nb = boundary_.size(), nc = cavity_.size();
    if (slot_.size() < nb) [[unlikely]]
      slot_.resize(nb);
    for (std::size_t k = 0; k < nb; ++k) slot_[k] = k < nc ? cavity_[k] : allocate<W>();
    for (std::size_t k = nb; k < nc; ++k) release<W>(cavity_[k]);
    // A view taken after the allocations, which may have grown (or widened) the mesh.
    mesh_.dispatch([&](auto l) { write_new_tets<W>(mesh_.template view<decltype(l)::value>()); });
    return slot_[nb - 1];
  }

  // ---- parallel insertion ----------------------------------------------------------------------
  //
  // After HXT (Marot, Pellerin, Remacle, "One machine, one minute, three billion tetrahedra", 2019):
  // the points of a batch are inserted in rounds by T workers. A round splits space into T slabs
  // along one axis at quantiles of the round's points; worker k inserts the points of slab k in
  // insertion order and may touch (walk through, test, mark, delete, relink) only tetrahedra whose
  // finite vertices all lie in slab k — the ghost vertex is anyone's. Such a tetrahedron is changed
  // by worker k alone for the whole round (what it writes has its vertices in slab k), so plain
  // accesses suffice except for the vertex words, which other workers read to decide ownership
  // (relaxed atomics). A point whose walk or cavity (outer tetrahedra included: their neighbour words
  // are written) meets a tetrahedron not its worker's is rolled back — nothing was committed — and
  // goes to the next round, whose slabs are cut along the next axis. When a round inserts too few,
  // the rest is inserted sequentially. Each worker is a Watson sharing this one's mesh, coordinates
  // and duplicate table, with its own buffers, visit table, random walk, statistics, strategy copy and
  // slots (a share of the free list and a block of dead slots appended before the round).
  //
  // With an exact backend and an order-independent strategy the result is the unique (symbolically
  // perturbed) Delaunay tetrahedralization whatever the schedule; of exact duplicates the one kept
  // may be a later one when the first was rolled back, which changes no output (names are the
  // group's smallest input index, basic_triangulation.hpp).

  static constexpr unsigned max_threads = 64;
  static constexpr std::size_t min_parallel_batch = 1024;
  /// Points whose coordinates along the round's axis give the slabs' quantiles (insert_parallel).
  static constexpr std::size_t sample_cap = std::size_t{1} << 15;
  static constexpr Index foreign = no_index - 2;  ///< walk: met a tetrahedron not the worker's

  struct Partition {
    int axis = 0;
    unsigned cuts = 0;
    std::array<double, max_threads> bound{};  ///< slab k: bound[k-1] <= x[axis] < bound[k]
  };

  /// A worker: shares `parent`'s mesh, coordinates and duplicate table.
  Watson(Watson& parent, S& strategy, unsigned owner)
      : coords_(parent.coords_),
        strategy_(strategy),
        options_(parent.options_),
        mesh_(parent.mesh_),
        duplicate_of_(parent.duplicate_of_),
        local_of_(parent.local_of_),
        started_(true),
        owner_(owner) {
    filter_ = parent.filter_;  // workers run no refusal path, so the parent's box holds for the batch
    // The parallel rounds keep the walk through the tetrahedra (see walk_over_hull).
    hull_walk_offered_ = false;
    rng_ = 0x9E3779B9u ^ (0x85EBCA6Bu * (owner + 1));
  }

  /// The slab of vertex v in the round's partition (the parent's; workers read the slab table).
  unsigned slab_of(Index v) const noexcept {
    const double x = pt(v)[partition_.axis];
    unsigned k = 0;
    while (k < partition_.cuts && x >= partition_.bound[k]) ++k;
    return k;
  }

  /// Whether every finite vertex of t is in this worker's slab (a dead slot is no one's). The slab
  /// of each vertex id is a byte of the round's table (written before the round, read-only during
  /// it): a worker asks about 45 tetrahedra per insertion, and the table spares it a coordinate
  /// load and the comparison with each cut per vertex.
  template <class M>
  bool owned(const M& m, Index t) noexcept {
    // The pointers and the owner in locals: GCC reloads members after each atomic load (a quarter
    // of the workers' insert samples were in this loop, 1M uniform points, two threads).
    const std::uint8_t* const slab = slab_table_;
    const unsigned me = owner_;
    for (int i = 0; i < 4; ++i) {
      const Index x = m.vertex_shared(t, i);
      if (x == infinite_vertex) continue;
      if (x == no_index || slab[x] != me) return false;
    }
    return true;
  }

  /// owned() of the tetrahedron across a face of one of this worker's own: the two share the face's
  /// three vertices, which are the worker's (or infinite), so only the fourth — vertex `code & 3` of
  /// tetrahedron `code >> 2`, `code` the face's neighbour code — is asked. The workers' walks and
  /// cavity searches only step from their own tetrahedra (the hint and every cavity member passed
  /// owned()), so this is the whole test at a quarter of its loads: the table lookups had been a
  /// fifth of the workers' insert samples (10M uniform points, two threads). Such a neighbour is not
  /// another worker's either, so no one writes its vertex words during the round.
  template <class M>
  bool owned_across(const M& m, Index code) const noexcept {
    const Index x = m.vertex_shared(code >> 2, static_cast<int>(code & 3u));
    return x == infinite_vertex || (x != no_index && slab_table_[x] == owner_);
  }

  /// The round's slab of the vertex ids below `ids` (every id the round can meet: the mesh's
  /// vertices and the round's points), on the round's threads. The early rounds meet a small share
  /// of the ids: filling all of them cost 0.02 s a round at 10M points.
  void fill_slab_table(unsigned threads, std::size_t ids) {
    slab_storage_.resize(std::max(slab_storage_.size(), ids));
    const auto fill = [&](unsigned k) {
      const std::size_t begin = ids * k / threads, end = ids * (k + 1) / threads;
      for (std::size_t v = begin; v < end; ++v)
        slab_storage_[v] = static_cast<std::uint8_t>(slab_of(Index(v)));
    };
    std::vector<std::thread> helpers;
    for (unsigned k = 1; k < threads; ++k) helpers.emplace_back(fill, k);
    fill(0);
    for (auto& h : helpers) h.join();
  }

  bool abort_insertion() noexcept {
    aborted_ = true;
    ++stats_.ownership_aborts;
    return true;
  }

  template <bool W>
  Index allocate() {
    if constexpr (!W) return mesh_.allocate();
    if (!own_free_.empty()) {
      const Index t = own_free_.back();
      own_free_.pop_back();
      return t;
    }
    return bump_++;
  }
  template <bool W>
  void release(Index t) {
    if constexpr (!W) return mesh_.release(t);
    mesh_.mark_dead_shared(t);
    own_free_.push_back(t);
  }

  /// A tetrahedron of worker k's near p (the walk from the last hint, then a breadth-first search
  /// for one whose vertices are all in slab k), or no_index.
  Index owned_start(Watson& w, const double* p) {
    Index t = walk(mesh_, p, hint_);
    if (t == no_index) return no_index;
    std::vector<Index> queue{t};
    std::unordered_map<Index, char> seen{{t, 1}};
    for (std::size_t i = 0; i < queue.size() && i < 4096; ++i) {
      const Index c = queue[i];
      if (w.owned(mesh_, c)) return c;
      for (int f = 0; f < 4; ++f) {
        const Index u = mesh_.neighbour(c, f) >> 2;
        if (seen.emplace(u, 1).second) queue.push_back(u);
      }
    }
    return no_index;
  }

  /// Inserts `order` in parallel rounds; what is left for one thread is returned in `rest`.
  bool insert_parallel(std::span<const Index> order, std::vector<Index>& rest, std::size_t& done,
                       std::size_t total) {
    if constexpr (!(B::is_exact && OrderIndependentStrategy<S>)) {
      rest.assign(order.begin(), order.end());
      (void)done, (void)total;
      return true;
    } else {
      const unsigned T = thread_count();
      stats_.threads = std::max<std::size_t>(stats_.threads, T);
      // A first sequential share, so that the mesh is fine enough for cavities to stay inside slabs.
      const std::size_t first = std::clamp<std::size_t>(order.size() / 100, 256, 65536);
      for (std::size_t i = 0; i < first && i < order.size(); ++i) {
        if (!insert(order[i], hint_, after(order, i))) return false;
        ++done;
      }
      std::size_t next = std::min(first, order.size());  // order[next..] not yet handed to a round
      // 1 + the largest vertex id in the mesh or handed to a round: the mesh's now, then each slice's.
      std::size_t id_end = 0;
      for (Index t = 0; t < mesh_.slots(); ++t)
        if (!mesh_.is_dead(t))
          for (int i = 0; i < 4; ++i)
            if (const Index x = mesh_.vertex(t, i); x != infinite_vertex)
              id_end = std::max<std::size_t>(id_end, x + 1);
      std::vector<Index> pending;  // the round's points: those carried over, then the next slice of order
      if (!deferred_.empty()) {    // a refusal: the deferred rounds need one thread
        rest.assign(order.begin() + std::ptrdiff_t(next), order.end());
        return true;
      }
      std::vector<S> strategies(T);
      std::vector<std::unique_ptr<Watson>> workers;
      for (unsigned k = 0; k < T; ++k)
        workers.push_back(std::unique_ptr<Watson>(new Watson(*this, strategies[k], k)));
      std::vector<std::vector<Index>> lists(T), carried(T);
      // Address space for the largest round up front: each round refills these from the start, so
      // only the largest round's pages are ever written, where growing them wrote a fresh
      // allocation in each of the doubling rounds (a fresh page costs about 1.4 ns a byte here,
      // prefault.hpp). 10M uniform points, two threads: the rounds' serial list making (the round's
      // points, then each worker's) 0.19 → 0.12 s.
      pending.reserve(order.size() - next);
      for (auto& l : lists) l.reserve((order.size() - next) / T + (order.size() - next) / (8 * T) + 1024);
      std::vector<predicates::PredicateStats> counts(T);
      std::vector<std::string> failures(T);
      std::vector<double> x;
      std::array<bool, 3> bad_axis{};
      std::size_t axis_turn = 0;
      // Slots handed to a worker per point of its list: 8 in the first round, then the most any
      // worker used per point it inserted in the last round, plus a sixteenth — doubled after each
      // round in which a worker ran out (it carries the rest of its list). What is left goes back
      // to the free list, but its pages were touched: with 8 per point a 1M uniform build on two
      // threads grew to 7.34M slots (one thread: 6.75M; 6.74 used per point), now 6.95M, and its
      // peak fell from 301 to 284 MB. Stacked contours use 6.3 to 13.4 per point from round to
      // round, so the margin has to grow there.
      double slots_per_point = 8, margin = 1.0 / 16;
      for (std::size_t round = 0; round < 64; ++round) {
        // A round inserts what the last one carried over and as many new points as the mesh has
        // vertices (the BRIO rounds' doubling): a point rolled back near a slab boundary is retried
        // before the finer points around it, so the boundary regions do not stay coarse.
        const std::size_t slice =
            std::min(order.size() - next, std::max<std::size_t>(stats_.vertices, min_parallel_batch));
        pending.insert(pending.end(), order.begin() + std::ptrdiff_t(next),
                       order.begin() + std::ptrdiff_t(next + slice));
        for (std::size_t i = next; i < next + slice; ++i)
          id_end = std::max<std::size_t>(id_end, order[i] + 1);
        next += slice;
        if (pending.size() < min_parallel_batch && next == order.size()) break;
        // Slabs at quantiles of the round's points along the round's axis (x, y, z in turn: a point
        // rolled back near one round's boundary is inside a slab in the next), skipping the axes
        // along which a round inserted too little (below). Stacked contours or rings cut across
        // their planes insert almost nothing (tens of thousands of rollbacks per point inserted)
        // while another axis inserts 95% of the round; the points of a sphere fail along every axis
        // (their tetrahedra all span the inside), and are left to one thread after three rounds.
        if (bad_axis[0] && bad_axis[1] && bad_axis[2]) break;
        while (bad_axis[axis_turn % 3]) ++axis_turn;
        partition_.axis = static_cast<int>(axis_turn++ % 3);
        partition_.cuts = T - 1;
        // The quantiles of every stride-th point: a sample of at most 2^15 (the lists' sizes then
        // differ from the quantiles' by about 0.3% of the round, their standard error). The whole
        // round's nth_element was 30 ms of the serial part of a 1M uniform build on two threads.
        const std::size_t stride = (pending.size() + sample_cap - 1) / sample_cap;
        x.clear();
        for (std::size_t i = 0; i < pending.size(); i += stride) x.push_back(pt(pending[i])[partition_.axis]);
        for (unsigned k = 0; k + 1 < T; ++k) {
          const std::size_t q =
              std::min(x.size() - 1, std::size_t((double(k) + 1) / double(T) * double(x.size())));
          std::nth_element(x.begin(), x.begin() + std::ptrdiff_t(q), x.end());
          partition_.bound[k] = x[q];
        }
        std::sort(partition_.bound.begin(), partition_.bound.begin() + partition_.cuts);
        fill_slab_table(T, id_end);
        for (auto& l : lists) l.clear();
        for (Index pi : pending) lists[slab_storage_[pi]].push_back(pi);
        // Hints and slots, handed out on this thread: a share of the free list, then dead slots
        // appended, whose pages are made resident first on the round's threads (TetMesh::prefault).
        const auto slots_for = [&](unsigned k) {  // also what a worker's use is counted against
          return lists[k].empty()
                     ? std::size_t{0}
                     : static_cast<std::size_t>(slots_per_point * double(lists[k].size())) + 1024;
        };
        std::vector<Index> hints(T, no_index);
        std::vector<std::size_t> more(T, 0);
        for (unsigned k = 0; k < T; ++k) {
          Watson& w = *workers[k];
          w.slab_table_ = slab_storage_.data();
          w.aborted_ = w.exhausted_ = false;
          w.own_free_.clear();
          if (lists[k].empty()) continue;
          hints[k] = owned_start(w, pt(lists[k].front()));
          const std::size_t need = slots_for(k);
          mesh_.take_free(need, w.own_free_);
          more[k] = need - std::min(need, w.own_free_.size());
        }
        mesh_.prefault(std::accumulate(more.begin(), more.end(), std::size_t{0}), T);
        for (unsigned k = 0; k < T; ++k) {
          if (more[k] == 0) continue;
          Watson& w = *workers[k];
          w.bump_ = mesh_.append_dead(more[k]);
          w.bump_end_ = w.bump_ + static_cast<Index>(more[k]);
        }
        const std::size_t before = pending.size();
        auto work = [&](unsigned k) {
          Watson& w = *workers[k];
          const predicates::StatsScope<B> scope;
          carried[k].clear();
          Index hint = hints[k];
          const std::vector<Index>& list = lists[k];
          for (std::size_t i = 0; i < list.size(); ++i) {
            const Index pi = list[i];
            if (hint == no_index || w.exhausted_) {
              carried[k].push_back(pi);
              continue;
            }
            w.aborted_ = false;
            if (!w.template insert<true>(pi, hint, after(list, i))) {
              failures[k] = w.failure_;
              break;
            }
            if (w.aborted_) carried[k].push_back(pi);
          }
          counts[k] = scope.counts();
          w.hint_ = hint;
        };
        {
          std::vector<std::thread> threads;
          for (unsigned k = 1; k < T; ++k) threads.emplace_back(work, k);
          work(0);
          for (auto& t : threads) t.join();
        }
        ++stats_.parallel_rounds;
        pending.clear();
        double most_per_point = 0;
        bool ran_out = false;
        for (unsigned k = 0; k < T; ++k) {
          Watson& w = *workers[k];
          if (!failures[k].empty()) {
            failure_ = failures[k];
            return false;
          }
          const std::size_t inserted_k = lists[k].size() - carried[k].size();
          const std::ptrdiff_t used_k =
              static_cast<std::ptrdiff_t>(slots_for(k)) -
              static_cast<std::ptrdiff_t>(w.own_free_.size() + (w.bump_end_ - w.bump_));
          ran_out = ran_out || w.exhausted_;
          stats_.slot_shortfalls += w.exhausted_ ? 1 : 0;
          if (inserted_k >= 256)
            most_per_point = std::max(most_per_point, double(used_k) / double(inserted_k));
          // The other threads' predicate calls count in this thread's run. Worker 0 runs on this
          // thread, and its StatsScope already put its calls back into this thread's counts (adding
          // them again counted them twice: 65.6 insphere calls per point on 1M uniform points on two
          // threads, 43.9 in fact).
          if (k != 0) B::stats() += counts[k];
          for (Index t : w.own_free_) mesh_.add_free(t);
          w.own_free_.clear();
          for (Index t = w.bump_; t < w.bump_end_; ++t) mesh_.add_free(t);
          w.bump_ = w.bump_end_ = 0;
          if (hints[k] != no_index && !mesh_.is_dead(w.hint_)) hint_ = w.hint_;
          pending.insert(pending.end(), carried[k].begin(), carried[k].end());
        }
        if (ran_out) margin = std::min(2 * margin, 1.0);
        if (most_per_point > 0) slots_per_point = std::clamp(most_per_point * (1 + margin), 1.0, 64.0);
        std::sort(pending.begin(), pending.end());  // insertion order
        const std::size_t inserted = before - pending.size();
        done += inserted;
        if (options_.progress) options_.progress(done, total);
        stats_.vertices += inserted;  // provisional (merge_stats counts the workers' own)
        vertices_provisional_ += inserted;
        // Fewer than a quarter went in: finish on one thread.
        if (next == order.size() && inserted * 4 < before) break;
        // An axis is dropped when its round inserted less than one thread would have in the same time
        // or less than a quarter of its points. A rollback costs about an insertion, so T workers that
        // insert a fraction e of a round go e·T times as fast as one thread: a sphere's rounds insert
        // e = 0.33–0.43 on two threads and made two threads slower than one (0.9×) until they stopped.
        if (inserted * std::min<std::size_t>(T, 4) < before) bad_axis[partition_.axis] = true;
      }
      stats_.vertices -= vertices_provisional_;
      vertices_provisional_ = 0;
      pending.insert(pending.end(), order.begin() + std::ptrdiff_t(next), order.end());
      for (unsigned k = 0; k < T; ++k) {
        merge_stats(workers[k]->stats_);
        strategy_.merge(strategies[k]);
      }
      std::vector<std::uint8_t>().swap(slab_storage_);
      rest = std::move(pending);
      return true;
    }
  }

  void merge_stats(const DelaunayStats& w) {
    stats_.vertices += w.vertices;
    stats_.duplicates += w.duplicates;
    stats_.walk_steps += w.walk_steps;
    stats_.hull_walks += w.hull_walks;
    stats_.hull_walk_misses += w.hull_walk_misses;
    stats_.conflict_tests += w.conflict_tests;
    stats_.cavity_tets += w.cavity_tets;
    stats_.max_cavity = std::max(stats_.max_cavity, w.max_cavity);
    stats_.huge_cavities += w.huge_cavities;
    stats_.ownership_aborts += w.ownership_aborts;
  }

  std::vector<double>& coords_;
  S& strategy_;
  const DelaunayOptions& options_;
  TetMesh own_mesh_;                     ///< a worker's is unused: it shares the parent's
  std::vector<Index> own_duplicate_of_;  ///< ditto
  TetMesh& mesh_;
  std::vector<Index>& duplicate_of_;
  std::vector<std::uint8_t> own_local_of_;  ///< ditto
  /// Per vertex id: its local number in link_by_edge_table, 0 outside it (1 byte per point).
  std::vector<std::uint8_t>& local_of_;
  std::vector<Index> unresolved_;
  // Refusal path only: points waiting for the next deferred round, and refusals per point.
  std::vector<Index> deferred_;
  std::unordered_map<Index, std::size_t> refusals_;
  /// Per vertex id: 1 for a Steiner point of the strategy (empty without a recover hook, which alone
  /// appends points: 1 byte per point less).
  std::vector<std::uint8_t> appended_;
  bool started_ = false;
  // Parallel insertion: worker state (read by the `W` = true instances of insert, walk, commit,
  // allocate and release only; the sequential core never reads it).
  unsigned owner_ = 0;
  Partition partition_;                       ///< the parent's: the round's slabs
  std::vector<std::uint8_t> slab_storage_;    ///< the parent's: the round's slab per vertex id
  const std::uint8_t* slab_table_ = nullptr;  ///< a worker's view of it
  bool aborted_ = false;    ///< the last insert was rolled back (foreign tetrahedron, no slots, refusal)
  bool exhausted_ = false;  ///< the worker ran out of slots: the rest of its round is carried
  std::vector<Index> own_free_;
  Index bump_ = 0, bump_end_ = 0;  ///< the worker's block of dead slots
  std::size_t vertices_provisional_ = 0;
  Index hint_ = 0;
  /// The static filter and the box it holds for: every coordinate of ids below covered_ids_ (and
  /// every point a strategy moved) is inside [lo_, hi_]; integers_: all those coordinates are
  /// integers (the filter is then exact for small extents, adaptive.hpp).
  predicates::StaticFilter filter_{};
  std::array<double, 3> lo_{}, hi_{};
  bool integers_ = true;
  std::size_t covered_ids_ = 0;
  Index first_[4] = {no_index, no_index, no_index, no_index};  ///< the first tetrahedron's vertices
  /// The hull walk's apex: the first tetrahedron's centroid, inside every later hull.
  std::array<double, 3> apex_{};
  static constexpr std::size_t max_hull_steps = 64, probe_hull_steps = 8;
  /// Whether start_towards offers the hull walk a ghost: a score, +1 for a walk that found its
  /// ghost, −8 for a miss (a miss costs its steps and a walk from the start; a find saves about
  /// ten), kept in [−64, 64]; tried while not negative, else on every 64th star with a ghost.
  struct HullWalkUse {
    int score = 0;
    unsigned skipped = 0;
    bool worth_trying() noexcept { return score >= 0 || (++skipped & 63u) == 0; }
    void count(bool found) noexcept { score = std::clamp(score + (found ? 1 : -8), -64, 64); }
  };
  HullWalkUse hull_walk_;
  bool hull_walk_offered_ = true;  ///< false in a parallel worker
  bool hull_start_ = false;        ///< start_towards chose a ghost: the next walk goes over the hull first
  bool star_has_ghost_ = false;    ///< the last insertion's new tetrahedra include ghosts
  std::string failure_;
  bool degenerate_input_ = false;
  DelaunayStats stats_;
  std::uint32_t rng_ = 0x9E3779B9u;
  static constexpr Index outer_link = no_index - 1;
  VisitTable visit_;
  JumpTable jumps_;  ///< the sequential walks' starts after long jumps (jump_table.hpp)
  IndexBuffer cavity_, boundary_;
  std::vector<Index> new_v_, new_outer_, links_, slot_, face_new_;
  std::vector<Index> edge_table_;           ///< edge_table_side² directed edges: the new face holding each
  std::vector<std::uint32_t> face_locals_;  ///< per boundary face: its three local numbers, a byte each
  /// The vertex of each local number of this insertion (entry `count` is scratch, written by every
  /// lookup: see link_by_edge_table), for clearing local_of_.
  std::array<Index, edge_table_side + 4> local_used_{};
  std::uint8_t ghost_local_ = 0;  ///< the ghost's local number (link_by_edge_table), 0 outside it

 public:
  bool degenerate_input() const noexcept { return degenerate_input_; }
};

}  // namespace molar::triangulation
