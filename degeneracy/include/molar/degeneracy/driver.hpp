#pragma once
/// \file driver.hpp
/// One Delaunay run for a fixed backend B and strategy S: order, insert, extract. The registry
/// instantiates it over the product of backends × strategies (registry.hpp).
#include <chrono>
#include <ctime>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "molar/predicates/stats.hpp"
#include "molar/triangulation/delaunay_types.hpp"
#include "molar/triangulation/spatial_sort.hpp"
#include "molar/triangulation/watson.hpp"

namespace molar::degeneracy {

/// The input cannot be triangulated at all (fewer than 4 distinct points, all coplanar): exit code 2.
class DegenerateInput : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {

inline double cpu_now() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// The 8 corners of the paper's bounding box, `scale` times the points' half-extent around their
/// centre (at least 1 when the points have no extent).
inline void append_box(std::vector<double>& coords, std::size_t n, double scale) {
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) {
    lo[k] = std::numeric_limits<double>::infinity();
    hi[k] = -lo[k];
  }
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], coords[3 * i + k]);
      hi[k] = std::max(hi[k], coords[3 * i + k]);
    }
  double half = 0;
  for (int k = 0; k < 3; ++k) half = std::max(half, 0.5 * (hi[k] - lo[k]));
  if (!(half > 0)) half = 1;
  const double h = scale * half;
  for (int c = 0; c < 8; ++c)
    for (int k = 0; k < 3; ++k) {
      const double mid = 0.5 * (lo[k] + hi[k]);
      coords.push_back(((c >> k) & 1) ? mid + h : mid - h);
    }
}

}  // namespace detail

/// Triangulates `input` with backend B and strategy S. Throws DegenerateInput for inputs that have
/// no 3D triangulation.
template <class B, class S>
triangulation::DelaunayResult run_core(const triangulation::PointSet& input,
                                       const triangulation::DelaunayOptions& options, S strategy) {
  using namespace triangulation;
  using clock = std::chrono::steady_clock;
  DelaunayResult r;
  const std::size_t n = input.size();
  r.stats.points = n;
  if (n < 4) throw DegenerateInput("fewer than 4 points (" + std::to_string(n) + ")");
  if (n >= std::size_t(infinite_vertex) - 16) throw DegenerateInput("too many points for 32-bit indices");
  const bool box = options.hull == HullMode::box;

  auto t0 = clock::now();
  const double cpu0 = detail::cpu_now();
  // Box mode: the 8 corners get ids n..n+7 and are inserted first.
  std::vector<double> extended;
  if (box) {
    extended = input.xyz;
    detail::append_box(extended, n, options.box_scale);
  }
  const std::vector<double>& coords = box ? extended : input.xyz;
  const std::size_t ids = coords.size() / 3;
  std::vector<Index> order = insertion_order(input, options.order, options.seed);
  if (box) {
    std::vector<Index> with_box;
    with_box.reserve(ids);
    for (Index c = 0; c < 8; ++c) with_box.push_back(static_cast<Index>(n + c));
    with_box.insert(with_box.end(), order.begin(), order.end());
    order = std::move(with_box);
  }
  // The core numbers vertices by insertion rank and reads coordinates copied in that order: points
  // near in space are then near in memory, which is what makes the walk and the cavity search
  // cache-friendly (CGAL gets the same from allocating vertices in spatial-sort order).
  std::vector<double> local(3 * ids);
  for (std::size_t k = 0; k < ids; ++k)
    for (int c = 0; c < 3; ++c) local[3 * k + c] = coords[3 * std::size_t(order[k]) + c];
  std::vector<double>().swap(extended);
  std::vector<Index> sequence(ids);
  for (std::size_t k = 0; k < ids; ++k) sequence[k] = static_cast<Index>(k);
  // A strategy's `prepare` hook (perturb: move every point) sees the core's private copy only; the
  // input is never modified, so "restoring the original coordinates" is returning input indices.
  if constexpr (requires(S& s, std::vector<double>& c) { s.prepare(c, std::size_t{}, std::size_t{}); })
    strategy.prepare(local, box ? 8 : 0, ids);
  r.stats.seconds_order = detail::seconds_since(t0);

  B::stats().reset();
  auto t1 = clock::now();
  Watson<B, S> core(local, strategy, options);
  const bool ok = core.run(sequence, ids);
  r.stats.seconds_insert = detail::seconds_since(t1);
  r.stats.cpu_seconds_build = detail::cpu_now() - cpu0;
  std::vector<Index>().swap(sequence);
  if (!ok && core.degenerate_input()) throw DegenerateInput(core.failure());

  auto t2 = clock::now();
  TetMesh& mesh = core.mesh();
  r.stats.mesh_bytes = mesh.bytes() + core.buffer_bytes();
  // Steiner points the strategy appended: local ids ids.. become vertices n.. (DESIGN.md).
  const std::size_t all_ids = local.size() / 3;
  r.steiner_points.assign(local.begin() + 3 * std::ptrdiff_t(ids), local.end());
  std::vector<double>().swap(local);
  // Back to input ids: local id k is input point order[k].
  std::vector<Index> dup(ids, no_index);
  // A point can duplicate a Steiner point (local id ≥ ids, named n + its rank among them).
  std::vector<char> onto_steiner(ids, 0);
  for (std::size_t k = 0; k < ids; ++k) {
    const Index d = core.duplicate_of()[k];
    if (d == no_index) continue;
    onto_steiner[order[k]] = d >= ids;
    dup[order[k]] = d < ids ? order[d] : static_cast<Index>(n + (d - ids));
  }
  // Duplicates merge into the first occurrence: the group's smallest input index names the vertex.
  std::vector<Index> rep(ids);
  for (std::size_t i = 0; i < ids; ++i) rep[i] = static_cast<Index>(i);
  for (std::size_t i = 0; i < n; ++i)
    if (dup[i] != no_index && dup[i] != i && !onto_steiner[i])
      rep[dup[i]] = std::min<Index>(rep[dup[i]], static_cast<Index>(i));
  r.duplicate_of.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    r.duplicate_of[i] = dup[i] == no_index ? no_index : onto_steiner[i] ? dup[i] : rep[dup[i]];
  for (Index k : core.unresolved())
    if (k < ids) r.unresolved.push_back(order[k]);  // unresolved Steiner points are the strategy's count
  r.stats.unresolved = r.unresolved.size();
  r.stats.duplicates = core.stats().duplicates;
  // Local id → final vertex name.
  for (std::size_t k = 0; k < ids; ++k) order[k] = rep[order[k]];
  for (std::size_t k = ids; k < all_ids; ++k) order.push_back(static_cast<Index>(n + (k - ids)));
  const std::vector<Index>& name = order;

  // Compact the finite tetrahedra in place (the mark array becomes the old → new index map) and
  // hand the arrays over without a copy: peak memory stays that of the mesh.
  auto& tv = mesh.vertex_array();
  auto& tn = mesh.neighbour_array();
  auto& map = mesh.mark_array();
  const std::size_t slots = mesh.slots();
  Index kept = 0;
  for (std::size_t t = 0; t < slots; ++t) {
    const Tet& v = tv[t];
    bool keep = v[0] != no_index;
    for (int i = 0; i < 4 && keep; ++i) keep = v[i] != infinite_vertex && (!box || v[i] >= 8);
    map[t] = keep ? kept++ : no_index;
  }
  for (std::size_t t = 0; t < slots; ++t) {
    const Index k = map[t];
    if (k == no_index) continue;
    Tet v = tv[t];
    for (auto& x : v) x = name[x];
    tv[k] = v;
    for (int f = 0; f < 4; ++f) {
      const Index code = tn[4 * t + f];
      const Index u = map[code >> 2];
      tn[4 * k + f] = u == no_index ? no_index : 4 * u + (code & 3u);
    }
  }
  tv.resize(kept);
  tn.resize(4 * std::size_t(kept));
  std::vector<Index>().swap(order);
  r.tets = std::move(tv);
  r.neighbours = std::move(tn);
  r.stats.tetrahedra = kept;
  r.stats.vertices = core.stats().vertices - (box ? 8 : 0);
  if (box) {
    std::vector<char> used(n, 0);
    for (const Tet& t : r.tets)
      for (Index x : t)
        if (x < n) used[x] = 1;
    for (std::size_t i = 0; i < n; ++i) r.stats.box_lost_points += (dup[i] == i && !used[i]);
  }
  const DelaunayStats& cs = core.stats();
  r.stats.walk_steps = cs.walk_steps;
  r.stats.conflict_tests = cs.conflict_tests;
  r.stats.cavity_tets = cs.cavity_tets;
  r.stats.max_cavity = cs.max_cavity;
  r.stats.huge_cavities = cs.huge_cavities;
  r.stats.inconsistent_cavities = cs.inconsistent_cavities;
  r.stats.refused = cs.refused;
  r.stats.deferred = cs.deferred;
  r.stats.steiner_points = all_ids - ids;
  r.stats.seconds_extract = detail::seconds_since(t2);

  r.predicate_stats = predicates::to_json(B::stats(), B::name, B::stage_names);
  r.strategy_stats = strategy.stats();
  if (!ok) {
    r.outcome = Outcome::failed;
    r.failure = core.failure();
  } else {
    r.outcome = Outcome::valid_delaunay;  // provisional: the checker decides
  }
  return r;
}

}  // namespace molar::degeneracy
