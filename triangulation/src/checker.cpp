// The exact checker (checker.hpp). It trusts nothing the builder computed: face adjacency is rebuilt
// here from the vertex indices or the builder's adjacency verified against them, and every sign comes from
// CGAL's Epick predicates, which are exact (static filter, then interval arithmetic, then exact arithmetic)
// and already use molar's sign conventions (sign.hpp): orientation > 0 = positively oriented,
// side_of_oriented_sphere > 0 = inside.
//
// Cost, for T tetrahedra on n vertices: one orientation per tetrahedron, one in-sphere per interior
// face, and then either of two ways to pair the faces — no hash maps in either:
// - the builder's adjacency, when given for a convex-hull mesh: the tetrahedron pass (check_tets)
//   also checks each face slot's entry — named back, the same three vertices — and makes the
//   pair's in-sphere test while the tetrahedron's points are at hand (a second pass read them all
//   again, by input id); no extra memory beyond 1 byte per tetrahedron and the boundary list.
//   Used only when it proves the mesh valid; otherwise, and without an adjacency (`molar check`
//   on a file), face matching:
// - a counting sort of the tetrahedra into vertex stars by the smallest rank of each face, and a
//   sort of each star's face entries in a small buffer (match_faces). Extra memory: 8 bytes per
//   tetrahedron, 1 per tetrahedron for the orientation, about 36 per vertex (ranks, a copy of the
//   coordinates in rank order): ≈ 100 bytes per point for a Delaunay mesh.
//
// Threads (CheckOptions::threads): the tetrahedron pass (with the adjacency's faces), the scatter into
// stars, the bucket pass (matching, overlap and in-sphere tests) and the winding sample's pass split
// their input into one contiguous range per thread; each thread keeps its own counts and
// boundary-face list, added and concatenated in range order afterwards. Buckets are sorted on
// (face, slot), so the order in which threads scatter tetrahedra into a star does not matter: every
// count, and the boundary faces' order, is the same for every thread count. The boundary surface's
// edge tests (edges bucketed by their smaller vertex, each bucket sorted, judged on ranges that split
// between edges) and vertex tests (ranges of vertices) run on the threads too: a hull has O(n^(2/3))
// faces for points filling a volume but up to 2n on a sphere or stacked contours, where they were the
// larger half of the check; so does their union-find (linking by compare-and-swap). Only the
// counting sort's scatter of the edges stays on one thread.
#include "molar/triangulation/checker.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <boost/multiprecision/gmp.hpp>
#include <cmath>
#include <cstdint>
#include <exception>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

#include "molar/triangulation/in_parallel.hpp"

namespace molar::triangulation {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using P3 = Kernel::Point_3;

/// Per-tetrahedron state: the exact orientation sign, or `bad` for a tetrahedron whose indices are
/// out of range or repeated (it takes part in no further check).
constexpr std::int8_t bad = 2;

/// Face slots 4t+f use the low 30 bits of an entry in match_faces; the top two hold a side.
constexpr Index slot_mask = 0x3FFFFFFFu;
constexpr Index side_positive = 0x40000000u;
constexpr Index side_negative = 0x80000000u;

/// The face of a tetrahedron opposite vertex f, its vertices ascending, and the sign of the
/// permutation taking the tetrahedron's order to (a, b, c, apex). Then
/// orientation(a, b, c, apex) = orientation(tet) * parity, without evaluating a predicate.
struct Face {
  Index a, b, c, apex;
  int parity;
};

inline Face face_of(const Tet& t, int f) {
  Index v[3];
  int k = 0;
  for (int i = 0; i < 4; ++i)
    if (i != f) v[k++] = t[i];
  // Moving the apex from position f to the end is 3 - f transpositions.
  int parity = ((3 - f) % 2 == 0) ? 1 : -1;
  if (v[0] > v[1]) std::swap(v[0], v[1]), parity = -parity;
  if (v[1] > v[2]) std::swap(v[1], v[2]), parity = -parity;
  if (v[0] > v[1]) std::swap(v[0], v[1]), parity = -parity;
  return {v[0], v[1], v[2], t[f], parity};
}

int sign_of(CGAL::Sign s) { return static_cast<int>(s); }

/// Runs body(c, begin, end) for the `chunks` contiguous ranges that split [0, n) evenly, claimed by
/// `threads` threads in turn (an atomic counter): for passes whose cost per element varies along
/// the array (the exact in-sphere fallbacks of a sphere's faces crowd into some ranges). The body
/// keeps its state per chunk, so what it produces is the same whichever thread ran a chunk.
template <class Body>
void in_chunks(unsigned threads, unsigned chunks, std::size_t n, const Body& body) {
  const auto bound = [&](unsigned c) { return n * c / chunks; };
  if (threads <= 1) {
    for (unsigned c = 0; c < chunks; ++c) body(c, bound(c), bound(c + 1));
    return;
  }
  std::atomic<unsigned> next{0};
  in_parallel(threads, threads, [&](unsigned, std::size_t, std::size_t) {
    for (unsigned c; (c = next.fetch_add(1, std::memory_order_relaxed)) < chunks;)
      body(c, bound(c), bound(c + 1));
  });
}

/// All cores, but no more threads than blocks of 2^15 tetrahedra: starting a thread costs about
/// what checking a few thousand tetrahedra does, and the property tests check many tiny meshes.
unsigned default_threads(std::size_t tets) {
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  return static_cast<unsigned>(std::clamp<std::size_t>(tets >> 15, 1, cores));
}

/// The counts that the parallel passes keep per thread, and their sum.
void add_counts(CheckCounts& to, const CheckCounts& c) {
  to.bad_tets += c.bad_tets;
  to.flat += c.flat;
  to.inverted += c.inverted;
  to.overshared_faces += c.overshared_faces;
  to.overlapping += c.overlapping;
  to.asymmetric_neighbours += c.asymmetric_neighbours;
  to.boundary_faces += c.boundary_faces;
  to.interior_faces += c.interior_faces;
  to.non_delaunay_faces += c.non_delaunay_faces;
}

class Checker {
 public:
  Checker(const PointSet& points, std::span<const Tet> tets, const CheckOptions& options,
          std::span<const Index> neighbours)
      : points_(points),
        tets_(tets),
        options_(options),
        neighbours_(neighbours),
        threads_(options.threads ? options.threads : default_threads(tets.size())) {}

  CheckReport run() {
    if (tets_.size() > (slot_mask >> 2))
      throw std::length_error("check_mesh: more than 2^28 tetrahedra do not fit 30-bit face slots");
    c_.tetrahedra = tets_.size();
    if (!neighbours_.empty() && neighbours_.size() != 4 * tets_.size()) {
      // An adjacency of the wrong size cannot be compared entry by entry: every entry is suspect.
      c_.asymmetric_neighbours = std::max<std::size_t>(1, 4 * tets_.size());
      neighbours_ = {};
    }
    // The builder's adjacency, when given, replaces face matching if it proves the mesh valid;
    // anything else is judged again by matching, so the report is the same either way. Its faces
    // are judged in the tetrahedron pass, which reads each tetrahedron's points once for both.
    const bool adjacency = !neighbours_.empty() && options_.use_adjacency && options_.require_convex_hull;
    CheckCounts faces;
    const bool verified = check_tets(adjacency ? &faces : nullptr);
    check_points();
    if (adjacency) {
      if (verified && !c_.bad_tets && !c_.flat && !c_.inverted) {
        const CheckCounts before = c_;
        add_counts(c_, faces);
        check_boundary();
        check_winding();
        if (outcome() != Outcome::invalid) return {outcome(), c_};
        c_ = before;
      }
      boundary_.clear();
      sides_.clear();
    }
    match_faces();
    if (options_.require_convex_hull) check_boundary();
    check_winding();
    return {outcome(), c_};
  }

 private:
  P3 point(Index i) const {
    const double* p = points_[i];
    return P3(p[0], p[1], p[2]);
  }

  /// Indices, distinctness and exact orientation of every tetrahedron, and with `faces` the
  /// builder's adjacency in place of face matching, in the same pass (each tetrahedron's points are
  /// read once, for its orientation and its faces): every face slot is either a boundary face
  /// (no_index) or paired with another slot that names it back, whose face has the same three
  /// vertices and the apex on the other side; each pair's in-sphere test is made by its lower slot,
  /// into `faces` (boundary, interior and non-Delaunay counts) and boundary_. Returns whether the
  /// adjacency held at every slot; it proves the faces' pairing only when every tetrahedron is good
  /// and positive too (run() checks the counts), and after the first slot that fails the pass
  /// judges tetrahedra alone, leaving the faces to face matching.
  ///
  /// Why a passing adjacency proves what matching would: the slots are then perfectly matched
  /// but for the boundary faces, and the paired faces cancel in the boundary of the chain Σ t, so
  /// the winding number Σ_t [x ∈ t] changes only across boundary faces. When the boundary tests
  /// (run afterwards) find them a closed, connected, locally convex surface and the sample's
  /// winding is 1, the winding is 1 inside the surface and 0 outside: the positive tetrahedra
  /// cover the hull once, so no vertex triple is a face of three tetrahedra (two would overlap at
  /// it) and matching would have paired the same slots. run() accepts this path only then.
  bool check_tets(CheckCounts* faces) {
    const std::size_t n = points_.size(), slots = 4 * tets_.size();
    orient_.assign(tets_.size(), bad);
    used_.assign(n, 0);
    const unsigned chunks = this->chunks();
    std::vector<CheckCounts> local(chunks), local_faces(chunks);
    std::vector<std::vector<Index>> boundary(chunks);
    // Cleared by the first slot that fails, in any chunk: the others then judge tetrahedra alone.
    std::atomic<bool> holds{faces != nullptr};
    // Slots naming a lower slot, and lower slots whose neighbour names them back: every slot that
    // names a higher one is checked for that, so the two counts are equal exactly when every
    // upper slot is named back by its lower one too, without reading the upper slots' partners.
    std::vector<std::size_t> down(chunks, 0), up(chunks, 0);
    in_chunks(threads_, chunks, tets_.size(), [&](unsigned k, std::size_t begin, std::size_t end) {
      CheckCounts& c = local[k];
      CheckCounts& cf = local_faces[k];
      std::size_t named_down = 0, named_up = 0;
      bool judging_faces = holds.load(std::memory_order_relaxed);
      const auto fail = [&] {
        judging_faces = false;
        holds.store(false, std::memory_order_relaxed);
      };
      // The pass is bound by memory latency: the points are indexed by input id, in no order the
      // tetrahedra follow, and the partner's entry and tetrahedron are far away in the arrays.
      // Prefetch them a few tetrahedra ahead, the partner's apex (which needs the partner's
      // tetrahedron) nearer (a point's two ends: prefetch_point, mesh_data.hpp).
      constexpr std::size_t far = 16, near = 6;
      const auto prefetch = [](const void* p) { __builtin_prefetch(p, 0, 1); };
      for (std::size_t t = begin; t < end; ++t) {
        if (t + far < end) {
          const std::size_t u = t + far;
          for (Index i : tets_[u])
            if (i < n) prefetch_point(points_[i]);
          if (judging_faces)
            for (int f = 0; f < 4; ++f) {
              const Index o = neighbours_[4 * u + f];
              if (o != no_index && o > 4 * u + f && o < slots)
                prefetch(&neighbours_[o]), prefetch(&tets_[o / 4]);
            }
        }
        if (judging_faces && t + near < end) {
          const std::size_t u = t + near;
          for (int f = 0; f < 4; ++f) {
            const Index o = neighbours_[4 * u + f];
            if (o != no_index && o > 4 * u + f && o < slots) {
              const Index apex = tets_[o / 4][o % 4];
              if (apex < n) prefetch_point(points_[apex]);
            }
          }
        }
        const Tet& v = tets_[t];
        bool ok = true;
        for (int i = 0; i < 4 && ok; ++i) {
          if (v[i] >= n) ok = false;
          for (int j = 0; j < i && ok; ++j)
            if (v[i] == v[j]) ok = false;
        }
        if (!ok) {
          ++c.bad_tets;
          if (judging_faces) fail();
          continue;
        }
        // Threads may mark one vertex at once; they all store the same value (a relaxed atomic
        // store: the builtin, since libc++ 14 has no std::atomic_ref).
        for (int i = 0; i < 4; ++i) __atomic_store_n(&used_[v[i]], std::uint8_t{1}, __ATOMIC_RELAXED);
        const P3 q[4] = {point(v[0]), point(v[1]), point(v[2]), point(v[3])};
        const int o = sign_of(CGAL::orientation(q[0], q[1], q[2], q[3]));
        orient_[t] = static_cast<std::int8_t>(o);
        if (o == 0) ++c.flat;
        if (o < 0) ++c.inverted;
        if (o <= 0 && judging_faces) fail();
        if (!judging_faces) continue;
        for (int f = 0; f < 4; ++f) {
          const Index slot = static_cast<Index>(4 * t + f), other = neighbours_[slot];
          if (other == no_index) {
            ++cf.boundary_faces;
            boundary[k].push_back(slot);
            continue;
          }
          if (other < slot) {
            ++named_down;  // judged by the lower slot
            continue;
          }
          if (other >= slots || other == slot || neighbours_[other] != slot) {
            fail();
            break;
          }
          ++named_up;
          const Face f1 = face_of(v, f), f2 = face_of(tets_[other / 4], static_cast<int>(other % 4));
          // Both tetrahedra are positive (the partner's own turn checks it, and a pass with a
          // negative one is not kept): parity is the side of each apex; they must differ.
          if (f1.a != f2.a || f1.b != f2.b || f1.c != f2.c || f1.parity == f2.parity || f2.apex >= n) {
            fail();
            break;
          }
          ++cf.interior_faces;
          // t's points were just read (its apex is q[f]); the partner's apex is the one far point.
          const P3 pa = point(f1.a), pb = point(f1.b), pc = point(f1.c), apex2 = point(f2.apex);
          const CGAL::Oriented_side side = f1.parity > 0
                                               ? CGAL::side_of_oriented_sphere(pa, pb, pc, q[f], apex2)
                                               : CGAL::side_of_oriented_sphere(pb, pa, pc, q[f], apex2);
          if (side == CGAL::ON_POSITIVE_SIDE) ++cf.non_delaunay_faces;
        }
      }
      down[k] = named_down;
      up[k] = named_up;
    });
    for (const CheckCounts& c : local) add_counts(c_, c);
    c_.vertices = static_cast<std::size_t>(std::count(used_.begin(), used_.end(), 1));
    if (!holds.load()) return false;
    std::size_t named_down = 0, named_up = 0;
    for (unsigned k = 0; k < chunks; ++k) named_down += down[k], named_up += up[k];
    if (named_down != named_up) return false;
    for (const CheckCounts& c : local_faces) add_counts(*faces, c);
    for (const std::vector<Index>& b : boundary) boundary_.insert(boundary_.end(), b.begin(), b.end());
    return true;
  }

  /// Every input point (below options.input_points) is a vertex or has the exact coordinates of one.
  void check_points() {
    const std::size_t inputs = std::min(options_.input_points, points_.size());
    std::vector<Index> unused;
    for (std::size_t i = 0; i < inputs; ++i)
      if (!used_[i]) unused.push_back(static_cast<Index>(i));
    if (unused.empty()) return;
    auto less = [this](Index i, Index j) {
      const double *p = points_[i], *q = points_[j];
      return std::lexicographical_compare(p, p + 3, q, q + 3);
    };
    std::vector<Index> vertices;
    vertices.reserve(c_.vertices);
    for (std::size_t i = 0; i < points_.size(); ++i)
      if (used_[i]) vertices.push_back(static_cast<Index>(i));
    std::sort(vertices.begin(), vertices.end(), less);
    for (Index i : unused) {
      auto it = std::lower_bound(vertices.begin(), vertices.end(), i, less);
      if (it != vertices.end() && !less(i, *it))
        ++c_.duplicates;
      else
        ++c_.missing_points;
    }
  }

  /// Groups the face slots 4t+f of all good tetrahedra by their vertex triple. Vertices are first
  /// renamed by rank, the order in which they first appear in the tetrahedron array, and their
  /// coordinates copied in that order: builders emit tetrahedra in a spatially coherent order while
  /// input ids are arbitrary, so in rank space the points a bucket's predicates read are near each
  /// other (on 1M uniform points, looking points up by id cost a cache miss per predicate argument,
  /// half of the bucket pass). Then a counting sort of the tetrahedra into vertex stars: each
  /// tetrahedron is listed under the smallest rank of each of its faces (its two smallest ranks),
  /// 4 bytes per listing. A bucket's face entries (b, c, slot, apex, neighbour), those with smallest
  /// rank a, are built from its star's tetrahedra into a small buffer, sorted on (b, c, slot) and
  /// judged at once: the sorted buckets are the ones a scatter of every face into one array would
  /// give (the order within a bucket is total), at 8 bytes per tetrahedron instead of 80.
  void match_faces() {
    const std::size_t n = points_.size();
    const bool shared = threads_ > 1;
    // Several threads count into (and later fill) one bucket: atomically then, plainly alone. The
    // GCC/Clang builtins rather than std::atomic_ref, which libc++ 14 (the toolchain check) lacks.
    const auto bump = [shared](Index& x) -> Index {
      return shared ? __atomic_fetch_add(&x, Index{1}, __ATOMIC_RELAXED) : x++;
    };
    // Vertices by first appearance: each thread lists the vertices it meets first within its own
    // range (a bit per vertex and thread); the lists, concatenated in range order without the
    // vertices an earlier range already had, are the first-appearance order of the whole array.
    std::vector<std::vector<Index>> met(threads_);
    in_parallel(threads_, tets_.size(), [&](unsigned k, std::size_t begin, std::size_t end) {
      std::vector<std::uint64_t> seen((n + 63) / 64, 0);
      std::vector<Index>& list = met[k];
      for (std::size_t t = begin; t < end; ++t) {
        if (orient_[t] == bad) continue;
        for (Index v : tets_[t]) {
          std::uint64_t& word = seen[v / 64];
          const std::uint64_t bit = std::uint64_t{1} << (v % 64);
          if (!(word & bit)) word |= bit, list.push_back(v);
        }
      }
    });
    std::vector<Index> order;
    if (threads_ == 1) {
      order = std::move(met[0]);
    } else {
      order.reserve(c_.vertices);
      std::vector<std::uint8_t> seen(n, 0);
      for (const std::vector<Index>& list : met)
        for (Index v : list)
          if (!seen[v]) seen[v] = 1, order.push_back(v);
    }
    met = {};
    const std::size_t m = order.size();
    rank_.assign(n, no_index);
    ranked_.resize(3 * m);
    in_parallel(threads_, m, [&](unsigned, std::size_t begin, std::size_t end) {
      for (std::size_t r = begin; r < end; ++r) {
        rank_[order[r]] = static_cast<Index>(r);
        for (int k = 0; k < 3; ++k) ranked_[3 * r + k] = points_[order[r]][k];
      }
    });
    const auto ranks = [this](std::size_t t) {
      const Tet& v = tets_[t];
      return sorted({rank_[v[0]], rank_[v[1]], rank_[v[2]], rank_[v[3]]});
    };
    // The star lists: tetrahedron t under its smallest rank s0, which is the smallest rank of three
    // of its faces, and under s1, the smallest of the fourth (s1, s2, s3). Counting, then filling.
    std::vector<Index> start(m + 1, 0);
    in_parallel(threads_, tets_.size(), [&](unsigned, std::size_t begin, std::size_t end) {
      for (std::size_t t = begin; t < end; ++t) {
        if (orient_[t] == bad) continue;
        const SortedTet st = ranks(t);
        bump(start[st.v[0]]);
        bump(start[st.v[1]]);
      }
    });
    Index total = 0;
    for (std::size_t r = 0; r <= m; ++r) {
      const Index size = start[r];
      start[r] = total;
      total += size;
    }
    std::vector<Index> star(total);
    {
      std::vector<Index> fill(start.begin(), start.end() - 1);
      in_parallel(threads_, tets_.size(), [&](unsigned, std::size_t begin, std::size_t end) {
        for (std::size_t t = begin; t < end; ++t) {
          if (orient_[t] == bad) continue;
          const SortedTet st = ranks(t);
          star[bump(fill[st.v[0]])] = static_cast<Index>(t);
          star[bump(fill[st.v[1]])] = static_cast<Index>(t);
        }
      });
    }

    // The buckets split into one run of whole buckets per thread with about as many star entries
    // each; each thread builds each bucket's face entries from the tetrahedra in its star, sorts and
    // judges them into its own counts and boundary list.
    std::vector<std::size_t> cut(threads_ + 1, m);
    cut[0] = 0;
    for (unsigned k = 1; k < threads_; ++k) {
      const std::uint64_t target = std::uint64_t{total} * k / threads_;
      cut[k] = static_cast<std::size_t>(std::lower_bound(start.begin(), start.end() - 1, target,
                                                         [](Index x, std::uint64_t y) { return x < y; }) -
                                        start.begin());
    }
    std::vector<CheckCounts> local(threads_);
    std::vector<std::vector<Index>> boundary(threads_);
    const bool has_neighbours = !neighbours_.empty();
    in_parallel(threads_, threads_, [&](unsigned k, std::size_t, std::size_t) {
      CheckCounts& c = local[k];
      std::vector<Entry> scratch;
      const std::size_t last = start[cut[k + 1]];
      // The star's tetrahedra were made at different times and sit apart in the array: prefetch
      // them, then their vertices' ranks, a few entries ahead.
      const auto prefetch = [](const void* p) { __builtin_prefetch(p, 0, 1); };
      const auto ahead = [&](std::size_t j) {
        if (j + 32 < last) {
          const Index t = star[j + 32];
          prefetch(&tets_[t]), prefetch(&orient_[t]);
          if (has_neighbours) prefetch(&neighbours_[4 * std::size_t{t}]);
        }
        if (j + 12 < last)
          for (Index v : tets_[star[j + 12]]) prefetch(&rank_[v]);
      };
      for (std::size_t r = cut[k]; r < cut[k + 1]; ++r) {
        scratch.clear();
        for (std::size_t j = start[r]; j < start[r + 1]; ++j) {
          ahead(j);
          const std::size_t t = star[j];
          const int o = orient_[t];
          const SortedTet st = ranks(t);
          // In bucket s0: the faces opposite s1, s2, s3; in bucket s1: the face opposite s0.
          const int from = st.v[0] == r ? 1 : 0, to = st.v[0] == r ? 4 : 1;
          for (int i = from; i < to; ++i) {
            // The face opposite the sorted vertex i: the other three ascending, apex s_i moved to
            // the end by 3 - i transpositions.
            Index f[3];
            for (int j2 = 0, q = 0; j2 < 4; ++j2)
              if (j2 != i) f[q++] = st.v[j2];
            const int side = o * st.parity * ((3 - i) % 2 ? -1 : 1);
            const Index code = side > 0 ? side_positive : (side < 0 ? side_negative : 0);
            const Index slot = static_cast<Index>(4 * t + st.pos[i]);
            scratch.push_back(
                {f[1], f[2], slot | code, st.v[i], has_neighbours ? neighbours_[slot] : no_index});
          }
        }
        Entry* const e = scratch.data();
        const std::size_t size = scratch.size();
        sort_bucket(e, size);
        for (std::size_t a = 0; a < size;) {
          std::size_t b = a + 1;
          while (b < size && e[b].b == e[a].b && e[b].c == e[a].c) ++b;
          if (b - a == 1)
            boundary_face(c, boundary[k], e[a]);
          else if (b - a == 2)
            interior_face(c, static_cast<Index>(r), e[a], e[a + 1]);
          else
            ++c.overshared_faces;
          a = b;
        }
      }
    });
    for (const CheckCounts& c : local) add_counts(c_, c);
    for (const std::vector<Index>& b : boundary) boundary_.insert(boundary_.end(), b.begin(), b.end());
    rank_ = {};
    ranked_ = {};
  }

  /// The point of rank r (match_faces).
  P3 ranked(Index r) const { return P3(ranked_[3 * r], ranked_[3 * r + 1], ranked_[3 * r + 2]); }

  /// A face (a, b, c) of ranks a < b < c, in bucket a: its other two ranks, its slot 4t+f, whose top two
  /// bits hold the apex's side (side_positive, side_negative), the apex, and the builder's
  /// neighbour entry of that slot if it gave one. Both are read in slot order by the scatter:
  /// looked up per face in bucket order, the neighbour entry and the apex's tetrahedron each cost
  /// a cache miss, together half of the bucket pass on 1M points.
  struct Entry {
    Index b, c, slot, apex, neighbour;
  };

  /// A tetrahedron's vertices ascending, the position in the tetrahedron of each, and the sign of
  /// the permutation from the tetrahedron's order to the ascending one.
  struct SortedTet {
    Index v[4];
    int pos[4];
    int parity;
  };
  static SortedTet sorted(const Tet& t) {
    SortedTet s{{t[0], t[1], t[2], t[3]}, {0, 1, 2, 3}, 1};
    const auto exchange = [&s](int i, int j) {
      if (s.v[i] > s.v[j]) std::swap(s.v[i], s.v[j]), std::swap(s.pos[i], s.pos[j]), s.parity = -s.parity;
    };
    exchange(0, 1);
    exchange(2, 3);
    exchange(0, 2);
    exchange(1, 3);
    exchange(1, 2);
    return s;
  }

  /// Sorts a bucket on (b, c, slot) by insertion, as buckets hold about 27 entries (4·6.7
  /// tetrahedra per vertex of a Delaunay mesh); std::sort beyond a few dozen.
  static void sort_bucket(Entry* e, std::size_t size) {
    const auto less = [](const Entry& x, const Entry& y) {
      if (x.b != y.b) return x.b < y.b;
      if (x.c != y.c) return x.c < y.c;
      return (x.slot & slot_mask) < (y.slot & slot_mask);
    };
    if (size > 48) {
      std::sort(e, e + size, less);
      return;
    }
    for (std::size_t i = 1; i < size; ++i) {
      const Entry x = e[i];
      std::size_t j = i;
      for (; j > 0 && less(x, e[j - 1]); --j) e[j] = e[j - 1];
      e[j] = x;
    }
  }

  void boundary_face(CheckCounts& c, std::vector<Index>& boundary, const Entry& e) const {
    ++c.boundary_faces;
    if (!neighbours_.empty() && e.neighbour != no_index) ++c.asymmetric_neighbours;
    boundary.push_back(e.slot & slot_mask);
  }

  static int side_bits(Index slot) { return (slot & side_positive) ? 1 : ((slot & side_negative) ? -1 : 0); }

  void interior_face(CheckCounts& c, Index a, const Entry& e1, const Entry& e2) const {
    const Index s1 = e1.slot & slot_mask, s2 = e2.slot & slot_mask;
    ++c.interior_faces;
    if (!neighbours_.empty()) {
      if (e1.neighbour != s2) ++c.asymmetric_neighbours;
      if (e2.neighbour != s1) ++c.asymmetric_neighbours;
    }
    // The two apexes must lie on opposite sides of the common face (a, b, c).
    const int side1 = side_bits(e1.slot);
    if (side1 != 0 && side1 == side_bits(e2.slot)) {
      ++c.overlapping;
      return;
    }
    if (orient_[s1 / 4] <= 0 || orient_[s2 / 4] <= 0) return;  // flat or inverted, counted already
    // (a, b, c, apex1) is positively oriented when side1 > 0, (b, a, c, apex1) otherwise: the in-sphere
    // sign of a positively oriented tetrahedron does not depend on which positive order it is in.
    const P3 pa = ranked(a), pb = ranked(e1.b), pc = ranked(e1.c);
    const P3 apex1 = ranked(e1.apex), apex2 = ranked(e2.apex);
    const CGAL::Oriented_side s = side1 > 0 ? CGAL::side_of_oriented_sphere(pa, pb, pc, apex1, apex2)
                                            : CGAL::side_of_oriented_sphere(pb, pa, pc, apex1, apex2);
    if (s == CGAL::ON_POSITIVE_SIDE) ++c.non_delaunay_faces;
  }

  /// The boundary faces form a closed surface (each boundary edge in exactly two of them) that is
  /// locally convex: across every boundary edge, the far vertex of each face is not strictly outside
  /// the other face's plane; and it is one piece (faces connected through edges). A closed,
  /// connected, locally convex surface bounds a convex body (Tietze 1928, Nakajima 1928); with every
  /// input point a vertex, that body is the convex hull of the points.
  void check_boundary() {
    struct Edge {
      std::uint64_t key;
      Index face;   // index into boundary_
      Index other;  // the face's third vertex
    };
    // The boundary faces' vertices and inner sides once: the edge and vertex tests revisit each
    // face many times, and looking its tetrahedron up each time cost more than the predicates.
    sides_.resize(boundary_.size());
    in_parallel(threads_, boundary_.size(), [&](unsigned, std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i) {
        const Index slot = boundary_[i];
        const Face f = face_of(tets_[slot / 4], static_cast<int>(slot % 4));
        sides_[i] = {f.a, f.b, f.c, orient_[slot / 4] * f.parity};
      }
    });
    // The edges (u, v), u < v, of every face, bucketed by u (a counting sort: the faces' vertices
    // are ascending, so u is a or b), each bucket then sorted on (v, face): the order a sort of all
    // edges on (key, face) gives, whatever the threads, in linear time but for the buckets' sorts.
    const std::size_t n = points_.size();
    std::vector<Index> first(n + 1, 0);
    for (const Side& f : sides_) first[f.a + 1] += 2, ++first[f.b + 1];
    for (std::size_t v = 0; v < n; ++v) first[v + 1] += first[v];
    std::vector<Edge> edges(3 * sides_.size());
    {
      std::vector<Index> fill(first.begin(), first.end() - 1);
      const auto key = [](Index u, Index v) { return (static_cast<std::uint64_t>(u) << 32) | v; };
      for (std::size_t i = 0; i < sides_.size(); ++i) {
        const Side& f = sides_[i];
        const auto fi = static_cast<Index>(i);
        edges[fill[f.a]++] = {key(f.a, f.b), fi, f.c};
        edges[fill[f.a]++] = {key(f.a, f.c), fi, f.b};
        edges[fill[f.b]++] = {key(f.b, f.c), fi, f.a};
      }
    }
    const auto before = [](const Edge& x, const Edge& y) {
      return x.key != y.key ? x.key < y.key : x.face < y.face;
    };
    in_parallel(threads_, n, [&](unsigned, std::size_t begin, std::size_t end) {
      for (std::size_t v = begin; v < end; ++v)
        std::sort(edges.begin() + first[v], edges.begin() + first[v + 1], before);
    });
    first = {};
    // Union-find over boundary faces joined by shared edges, for the component count: a root is
    // linked below a smaller root by compare-and-swap, paths are halved by compare-and-swap, so
    // whatever the interleaving the final partition, hence the count of roots, is the connectivity
    // of the faces.
    std::vector<Index> parent(boundary_.size());
    for (std::size_t i = 0; i < parent.size(); ++i) parent[i] = static_cast<Index>(i);
    const auto find = [&parent](Index x) {
      for (;;) {
        Index p = __atomic_load_n(&parent[x], __ATOMIC_RELAXED);
        if (p == x) return x;
        const Index g = __atomic_load_n(&parent[p], __ATOMIC_RELAXED);
        if (g != p) __atomic_compare_exchange_n(&parent[x], &p, g, false, __ATOMIC_RELAXED, __ATOMIC_RELAXED);
        x = g;
      }
    };
    const auto unite = [&](Index x, Index y) {
      for (;;) {
        x = find(x), y = find(y);
        if (x == y) return;
        if (x < y) std::swap(x, y);
        Index expected = x;  // x is still a root: link it below the smaller root y
        if (__atomic_compare_exchange_n(&parent[x], &expected, y, false, __ATOMIC_ACQ_REL, __ATOMIC_RELAXED))
          return;
      }
    };
    // One pass over the groups of equal keys, on ranges that start and end between groups: the edge
    // tests, and the faces of each edge joined.
    std::vector<CheckCounts> local(chunks());
    in_chunks(threads_, chunks(), edges.size(), [&](unsigned k, std::size_t begin, std::size_t end) {
      const auto group_start = [&](std::size_t i) {
        while (i > 0 && i < edges.size() && edges[i].key == edges[i - 1].key) ++i;
        return i;
      };
      CheckCounts& c = local[k];
      for (std::size_t i = group_start(begin), stop = group_start(end); i < stop;) {
        std::size_t j = i + 1;
        while (j < edges.size() && edges[j].key == edges[i].key) ++j;
        if (j - i != 2)
          ++c.open_boundary_edges;
        else if (!convex_across(edges[i], edges[i + 1]))
          ++c.nonconvex_boundary_edges;
        for (std::size_t e = i + 1; e < j; ++e) unite(edges[i].face, edges[e].face);
        i = j;
      }
    });
    for (const CheckCounts& c : local) {
      c_.open_boundary_edges += c.open_boundary_edges;
      c_.nonconvex_boundary_edges += c.nonconvex_boundary_edges;
    }
    std::vector<std::size_t> roots(threads_, 0);
    in_parallel(threads_, parent.size(), [&](unsigned k, std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i) roots[k] += parent[i] == i;
    });
    std::size_t components = 0;
    for (std::size_t r : roots) components += r;
    c_.extra_boundary_components = components > 1 ? components - 1 : 0;
    edges = {};  // released before the vertex tests build their own per-vertex lists
    parent = {};
    check_boundary_vertices();
  }

  /// Local convexity at the boundary's vertices. Convexity across every edge does not make a
  /// surface convex: the faces around a vertex can wind twice around it (a cluster of points a few
  /// ulps apart let floating/none build such a surface; found by scripts/fuzz --seed 9000, kept in
  /// tests/regression/). At a convex vertex v every neighbour of v on the surface lies on the inner
  /// side of (or in) every face at v; a link that winds twice puts some neighbour strictly outside
  /// a face — unless v is flat, all its faces in one plane: then every neighbour is in every face's
  /// plane and the faces may still turn twice around v (a pentagram fan, tests/unit/checker_test.cpp
  /// FlatVertexWhoseFacesTurnTwiceIsNotConvex). At a flat vertex the faces are counted instead:
  /// the edge test makes consecutive coplanar faces turn the same way round v, so every direction
  /// in the plane lies in as many faces as the faces turn around v, which must be once
  /// (flat_turns). Cost Σ deg(v)² over boundary vertices, linear for bounded degrees.
  void check_boundary_vertices() {
    const std::size_t n = points_.size();
    const std::vector<Side>& side = sides_;
    std::vector<Index> first(n + 1, 0);
    for (const Side& f : side) ++first[f.a + 1], ++first[f.b + 1], ++first[f.c + 1];
    for (std::size_t v = 0; v < n; ++v) first[v + 1] += first[v];
    std::vector<Index> faces(first[n]), fill(first.begin(), first.end() - 1);
    for (std::size_t i = 0; i < side.size(); ++i)
      for (Index v : {side[i].a, side[i].b, side[i].c}) faces[fill[v]++] = static_cast<Index>(i);
    // Each vertex judged alone, on contiguous ranges of vertices (the counts are added).
    std::vector<std::size_t> nonconvex(chunks(), 0);
    in_chunks(threads_, chunks(), n, [&](unsigned part, std::size_t begin, std::size_t end) {
      std::vector<Index> around;
      for (std::size_t v = begin; v < end; ++v) {
        if (first[v] == first[v + 1]) continue;
        around.clear();
        for (Index k = first[v]; k < first[v + 1]; ++k)
          for (Index w : {side[faces[k]].a, side[faces[k]].b, side[faces[k]].c})
            if (w != v) around.push_back(w);
        std::sort(around.begin(), around.end());
        around.erase(std::unique(around.begin(), around.end()), around.end());
        bool convex = true, flat = true;
        for (Index k = first[v]; k < first[v + 1] && convex; ++k) {
          const Side& f = side[faces[k]];
          if (f.inner == 0) continue;  // flat tetrahedron, counted already
          const P3 pa = point(f.a), pb = point(f.b), pc = point(f.c);
          for (Index w : around) {
            if (w == f.a || w == f.b || w == f.c) continue;
            const int s = sign_of(CGAL::orientation(pa, pb, pc, point(w)));
            if (s != 0) flat = false;
            if (s == -f.inner) {
              convex = false;
              break;
            }
          }
        }
        if (convex && flat)
          convex =
              flat_turns(static_cast<Index>(v), {faces.data() + first[v], faces.data() + first[v + 1]}) == 1;
        if (!convex) ++nonconvex[part];
      }
    });
    for (std::size_t c : nonconvex) c_.nonconvex_boundary_vertices += c;
  }

  /// How many times the boundary faces `at` (all containing v, all in one plane) turn around the
  /// flat vertex v: the number of faces whose wedge at v holds a fixed direction d of the plane,
  /// exactly (CGAL's coplanar_orientation and angle). d is the ray from v through one neighbour w,
  /// turned by an infinitesimal angle towards the side of the line (v, w) that holds r, the third
  /// vertex of a face (v, w, r); so d lies on no face's edge, and a wedge with an edge on the ray
  /// holds d exactly when its other edge is on r's side. 0 when every face at v is degenerate
  /// (their tetrahedra are flat, counted already).
  int flat_turns(Index v, std::span<const Index> at) const {
    const Side* base = nullptr;
    for (Index i : at)
      if (sides_[i].inner != 0) {
        base = &sides_[i];
        break;
      }
    if (!base) return 1;  // nothing to judge: only flat tetrahedra here
    const auto others = [v](const Side& f) {
      return f.a == v ? std::pair{f.b, f.c} : (f.b == v ? std::pair{f.a, f.c} : std::pair{f.a, f.b});
    };
    const auto [w, r] = others(*base);
    const P3 pv = point(v), pw = point(w), pr = point(r);
    // On the ray from v through w (not the opposite ray).
    const auto on_ray = [&](const P3& p) {
      return CGAL::coplanar_orientation(pv, pw, pr, p) == CGAL::COLLINEAR &&
             CGAL::angle(p, pv, pw) == CGAL::ACUTE;
    };
    int turns = 0;
    for (Index i : at) {
      const Side& f = sides_[i];
      if (f.inner == 0) continue;
      const auto [a, b] = others(f);
      const P3 pa = point(a), pb = point(b);
      if (on_ray(pa))
        turns += CGAL::coplanar_orientation(pv, pw, pr, pb) == CGAL::POSITIVE;
      else if (on_ray(pb))
        turns += CGAL::coplanar_orientation(pv, pw, pr, pa) == CGAL::POSITIVE;
      else  // w strictly inside the wedge: on b's side of (v, a) and on a's side of (v, b)
        turns += CGAL::coplanar_orientation(pv, pa, pb, pw) == CGAL::POSITIVE &&
                 CGAL::coplanar_orientation(pv, pb, pa, pw) == CGAL::POSITIVE;
    }
    return turns;
  }

  /// Whether the surface is locally convex across the boundary edge shared by the faces of e1 and
  /// e2: neither far vertex strictly outside the other face's plane and, where the two faces are
  /// coplanar, the far vertices on opposite sides of the edge. Coplanar faces on the *same* side
  /// are a fold (the surface turns back onto itself); a fold passes the plane test and lets a
  /// folded boundary of cluster points pass for a convex one (found by scripts/fuzz --seed 9000).
  template <class Edge>
  bool convex_across(const Edge& e1, const Edge& e2) const {
    const int s1 = side_of(e1.face, e2.other), s2 = side_of(e2.face, e1.other);
    if (s1 < 0 || s2 < 0) return false;  // strictly outside
    if (s1 != 0) return true;
    // Coplanar (so the face of e1 is not degenerate: a degenerate face's tetrahedron is flat and
    // side_of says 1): the edge (u, v) must separate the two far vertices within the plane.
    const Index u = static_cast<Index>(e1.key >> 32), v = static_cast<Index>(e1.key & 0xFFFFFFFFu);
    return CGAL::coplanar_orientation(point(u), point(v), point(e1.other), point(e2.other)) != CGAL::POSITIVE;
  }

  /// The side of boundary face `face`'s plane on which vertex v lies: +1 inner (the side of its
  /// tetrahedron's apex), −1 strictly outside, 0 in the plane (or a flat tetrahedron, which has no
  /// plane side to speak of and is counted already).
  int side_of(Index face, Index v) const {
    const Side& f = sides_[face];
    if (f.inner == 0) return 1;
    return sign_of(CGAL::orientation(point(f.a), point(f.b), point(f.c), point(v))) * f.inner;
  }

  /// A boundary face's ascending vertices and the sign of orientation(a, b, c, ·) on its inner
  /// side (its tetrahedron's apex side); 0 for a flat tetrahedron.
  struct Side {
    Index a, b, c;
    int inner;
  };
  std::vector<Side> sides_;  ///< per boundary_ entry, built by check_boundary

  /// The tetrahedra cover the region once: at a sample point strictly inside one tetrahedron and on
  /// no face of any, the signed count of tetrahedra containing it (inverted ones count -1) is 1.
  /// Local checks cannot see a mesh that wraps twice around its boundary; this can. Valid meshes
  /// always pass, in box mode too, so it runs for both modes.
  void check_winding() {
    // Candidate samples: weighted averages of a positively oriented tetrahedron's vertices, kept as
    // exact rationals — a rounded sample may fall outside a sliver (found by property fuzzing), an
    // exact one with positive weights is strictly inside its tetrahedron. A candidate is used only
    // if it lies on no face of any tetrahedron.
    static constexpr std::array<std::array<int, 4>, 4> weights{
        {{1, 1, 1, 1}, {1, 2, 3, 4}, {4, 3, 2, 1}, {3, 1, 4, 2}}};
    constexpr int max_attempts = 32;
    int attempts = 0;
    beyond_.resize(points_.size());
    for (std::size_t t = 0; t < tets_.size() && attempts < max_attempts; ++t) {
      if (orient_[t] != 1) continue;
      for (const auto& w : weights) {
        if (attempts++ >= max_attempts) break;
        ExactPoint q;
        const int total = w[0] + w[1] + w[2] + w[3];
        for (int k = 0; k < 3; ++k) {
          Rational sum = 0;
          for (int i = 0; i < 4; ++i) sum += Rational(points_[tets_[t][i]][k]) * w[i];
          q.x[k] = sum / total;
          q.approx[k] = q.x[k].convert_to<double>();
        }
        if (contains(t, q) != 1) continue;
        // The bounding-box rejection of contains() by a byte per vertex: bit k set when the vertex
        // is beyond the sample's widened coordinate k on the high side, bit 3+k on the low side. A
        // tetrahedron whose four vertices share a bit is rejected, as contains() would, but from 1
        // byte per vertex instead of 24.
        in_parallel(threads_, points_.size(), [&](unsigned, std::size_t begin, std::size_t end) {
          for (std::size_t i = begin; i < end; ++i) {
            std::uint8_t code = 0;
            for (int k = 0; k < 3; ++k) {
              const double margin = std::abs(q.approx[k]) * 0x1p-50 + 0x1p-1060;
              if (q.approx[k] + margin < points_[i][k]) code |= std::uint8_t(1u << k);
              if (q.approx[k] - margin > points_[i][k]) code |= std::uint8_t(8u << k);
            }
            beyond_[i] = code;
          }
        });
        std::vector<long> windings(threads_, 0);
        std::vector<std::uint8_t> degenerates(threads_, 0);
        in_parallel(threads_, tets_.size(), [&](unsigned k, std::size_t begin, std::size_t end) {
          long sum = 0;
          for (std::size_t u = begin; u < end; ++u) {
            if (orient_[u] == bad) continue;
            const Tet& v = tets_[u];
            if (beyond_[v[0]] & beyond_[v[1]] & beyond_[v[2]] & beyond_[v[3]]) continue;
            const int in = contains(u, q);
            if (in == 2) {
              degenerates[k] = 1;
              break;
            }
            sum += in;
          }
          windings[k] = sum;
        });
        if (std::find(degenerates.begin(), degenerates.end(), 1) != degenerates.end()) continue;
        long winding = 0;
        for (long w : windings) winding += w;
        c_.winding_errors = static_cast<std::size_t>(winding > 1 ? winding - 1 : 1 - winding);
        return;
      }
    }
    // No usable sample (no positive tetrahedron, or every candidate on a face): not verified, and an
    // unverified mesh is never called valid.
    c_.winding_errors = 1;
  }

  using Rational = boost::multiprecision::mpq_rational;
  struct ExactPoint {
    Rational x[3];
    double approx[3];  ///< nearest doubles, for a conservative bounding-box rejection
  };

  /// Exact sign of det[b−a, c−a, d−a] for rational points.
  static int orientation(const Rational* const p[4]) {
    Rational m[3][3];
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) m[r][k] = p[r + 1][k] - p[0][k];
    const Rational d = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                       m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                       m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    return d.sign();
  }

  /// +1 (-1) if q is strictly inside the positively (negatively) oriented tetrahedron t, 0 if
  /// strictly outside it or t is flat or bad, 2 if q is on its boundary.
  int contains(std::size_t t, const ExactPoint& q) const {
    const int o = orient_[t];
    if (o == 0 || o == bad) return 0;
    const Tet& v = tets_[t];
    // Bounding-box rejection on doubles, widened by the sample's rounding error.
    for (int k = 0; k < 3; ++k) {
      double lo = points_[v[0]][k], hi = lo;
      for (int i = 1; i < 4; ++i) {
        lo = std::min(lo, points_[v[i]][k]);
        hi = std::max(hi, points_[v[i]][k]);
      }
      const double margin = std::abs(q.approx[k]) * 0x1p-50 + 0x1p-1060;
      if (q.approx[k] + margin < lo || q.approx[k] - margin > hi) return 0;
    }
    Rational vx[4][3];
    for (int i = 0; i < 4; ++i)
      for (int k = 0; k < 3; ++k) vx[i][k] = points_[v[i]][k];
    bool on_boundary = false;
    for (int i = 0; i < 4; ++i) {
      const Rational* p[4] = {vx[0], vx[1], vx[2], vx[3]};
      p[i] = q.x;
      const int s = orientation(p);
      if (s == -o) return 0;
      if (s == 0) on_boundary = true;
    }
    return on_boundary ? 2 : o;
  }

  /// Chunks of the passes scheduled by in_chunks: 8 per thread, 1 alone.
  unsigned chunks() const noexcept { return threads_ > 1 ? 8 * threads_ : 1; }

  Outcome outcome() const {
    const bool invalid = c_.missing_points || c_.bad_tets || c_.flat || c_.inverted || c_.overshared_faces ||
                         c_.overlapping || c_.asymmetric_neighbours || c_.open_boundary_edges ||
                         c_.nonconvex_boundary_edges || c_.nonconvex_boundary_vertices ||
                         c_.extra_boundary_components || c_.winding_errors;
    if (invalid) return Outcome::invalid;
    return c_.non_delaunay_faces ? Outcome::valid_not_delaunay : Outcome::valid_delaunay;
  }

  const PointSet& points_;
  std::span<const Tet> tets_;
  const CheckOptions& options_;
  std::span<const Index> neighbours_;
  CheckCounts c_;
  std::vector<std::int8_t> orient_;
  std::vector<std::uint8_t> used_;
  std::vector<Index> boundary_;       // face slots 4t+f of boundary faces
  std::vector<std::uint8_t> beyond_;  // per vertex, for the winding sample: see check_winding
  std::vector<Index> rank_;           // match_faces: vertex id -> rank (first appearance)
  std::vector<double> ranked_;        // match_faces: coordinates by rank
  unsigned threads_;
};

}  // namespace

CheckReport check_mesh(const PointSet& points, std::span<const Tet> tets, const CheckOptions& options,
                       std::span<const Index> neighbours) {
  return Checker(points, tets, options, neighbours).run();
}

std::size_t orient_positively(const PointSet& points, std::span<Tet> tets) {
  const std::size_t n = points.size();
  const auto point = [&points](Index i) { return P3(points[i][0], points[i][1], points[i][2]); };
  std::size_t swapped = 0;
  for (Tet& t : tets) {
    if (t[0] >= n || t[1] >= n || t[2] >= n || t[3] >= n) continue;
    if (CGAL::orientation(point(t[0]), point(t[1]), point(t[2]), point(t[3])) == CGAL::NEGATIVE) {
      std::swap(t[0], t[1]);
      ++swapped;
    }
  }
  return swapped;
}

nlohmann::json to_json(const CheckCounts& c) { return nlohmann::json(c); }

nlohmann::json to_json(const CheckReport& r) {
  nlohmann::json j = to_json(r.counts);
  j["outcome"] = std::string(to_string(r.outcome));
  return j;
}

}  // namespace molar::triangulation
