#pragma once
/// \file delaunay_types.hpp
/// Options and results of one Delaunay run, shared by the core, the strategies, the registry and
/// the command line.
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "molar/triangulation/mesh_data.hpp"
#include "molar/triangulation/outcome.hpp"
#include "molar/triangulation/spatial_sort.hpp"

namespace molar::triangulation {

enum class HullMode { infinite, box };
enum class LocateMode { walk, scan };

/// Options of the degeneracy cures `reject`, `perturb` and `steiner` (degeneracy/), one struct so
/// every knob is recorded with the run. Defaults are the command line's.
struct StrategyOptions {
  /// reject, steiner: how many times a refused point is deferred (retried after the others) before it
  /// is given the paper's "small arbitrary perturbation". 0 = perturb at the first refusal.
  int retries = 2;
  /// perturb, reject, steiner: size of a random coordinate move, relative to the largest extent of the
  /// points' bounding box (each coordinate moves by at most this times the extent). In (0, 1).
  double perturbation = 1e-6;
  /// Seed of the perturbations (deterministic runs).
  std::uint64_t seed = 1;
  /// steiner: how far off the offending face the Steiner point is put, relative to the face's longest
  /// edge. In (0, 1).
  double steiner_offset = 1e-3;
};

struct DelaunayOptions {
  std::string predicates = "adaptive";  ///< floating | adaptive | exact | cgal
  std::string strategy = "symbolic";    ///< none | symbolic (| reject | perturb | steiner)
  HullMode hull = HullMode::infinite;
  LocateMode locate = LocateMode::walk;
  InsertionOrder order = InsertionOrder::brio;
  std::uint64_t seed = 1;
  /// Box mode: the box's half-width is `box_scale` times the points' largest half-extent, around
  /// the bounding box centre (the paper only says "far from them").
  double box_scale = 10.0;
  /// Walk: at most this many steps times (4 + sqrt(#tets)) before the run fails (a cycle under an
  /// inexact backend becomes `failed`, never a hang).
  double walk_step_factor = 64.0;
  /// Called every `progress_every` insertions with (inserted, total) when set.
  std::function<void(std::size_t, std::size_t)> progress;
  std::size_t progress_every = 1u << 15;
  /// Insertion threads (watson.hpp, "Parallel insertion"). Used only where the result cannot depend on
  /// the insertion order: an exact backend, an order-independent strategy (symbolic), the ghost hull
  /// and the walk; every other setup inserts on one thread. 0 = all cores.
  unsigned threads = 1;
  /// Whether the result carries the adjacency (DelaunayResult::neighbours, 16 bytes per tetrahedron
  /// beside the tetrahedra' 16). Without it the hand-out needs no memory beside the mesh's.
  bool neighbours = true;
  StrategyOptions strategy_options;
};

/// What the core measured. Times in seconds.
struct DelaunayStats {
  std::size_t points = 0;
  std::size_t vertices = 0;
  std::size_t duplicates = 0;
  std::size_t tetrahedra = 0;
  std::size_t unresolved = 0;  ///< points that could not be inserted (reported, not dropped)
  std::size_t walk_steps = 0;
  std::size_t hull_walks = 0;        ///< walks begun over the hull (from a ghost, watson.hpp)
  std::size_t hull_walk_misses = 0;  ///< those that went on through the tetrahedra (point inside the hull)
  std::size_t conflict_tests = 0;
  std::size_t cavity_tets = 0;  ///< total over insertions
  std::size_t max_cavity = 0;
  std::size_t huge_cavities = 0;  ///< cavities with more than 63 boundary vertices (linked by rotation)
  std::size_t inconsistent_cavities = 0;
  std::size_t refused = 0;         ///< refusals (by `accept` or an inconsistent cavity), retries included
  std::size_t deferred = 0;        ///< points put on the deferred queue
  std::size_t steiner_points = 0;  ///< Steiner points appended by the strategy
  std::size_t box_lost_points = 0;
  std::size_t threads = 1;           ///< insertion threads actually used (1: a sequential setup)
  std::size_t parallel_rounds = 0;   ///< rounds of parallel insertion
  std::size_t ownership_aborts = 0;  ///< parallel attempts rolled back on a foreign tetrahedron (retried)
  std::size_t slot_shortfalls = 0;   ///< parallel rounds' workers that ran out of slots (rest carried)
  double seconds_order = 0;
  double seconds_insert = 0;
  double cpu_seconds_build = 0;  ///< CPU time of ordering + insertion (robust on a busy machine)
  double seconds_extract = 0;
  std::size_t mesh_bytes = 0;
  std::size_t mesh_slots = 0;  ///< slots the mesh grew to (live, ghost and free)
};

struct DelaunayResult {
  Outcome outcome = Outcome::failed;  ///< the core's own verdict: failed if it gave up, else
                                      ///< provisional valid-delaunay until the checker speaks
  std::string failure;                ///< reason when failed
  std::vector<Tet> tets;              ///< finite tetrahedra, input indices, positively oriented
  std::vector<Index> neighbours;      ///< 4 per tet (4*t+f), no_index on the boundary; empty unless
                                      ///< DelaunayOptions::neighbours
  std::vector<Index> duplicate_of;    ///< per input point: the vertex it merged into, or itself
  std::vector<Index> unresolved;      ///< input points not inserted
  /// Steiner points added by the strategy, 3 doubles each; Steiner point k is vertex n + k of `tets`
  /// (n = input points), DESIGN.md "Indices are the input's".
  std::vector<double> steiner_points;
  /// take() after build(PointSet&&): the input points' coordinates handed back, in input order
  /// (3 doubles each, every batch); otherwise empty.
  std::vector<double> input_xyz;
  DelaunayStats stats;
  nlohmann::json predicate_stats;
  nlohmann::json strategy_stats;
};

// JSON forms, for run records (experiments/records.md).
NLOHMANN_JSON_SERIALIZE_ENUM(HullMode, {{HullMode::infinite, "infinite"}, {HullMode::box, "box"}})
NLOHMANN_JSON_SERIALIZE_ENUM(LocateMode, {{LocateMode::walk, "walk"}, {LocateMode::scan, "scan"}})
NLOHMANN_JSON_SERIALIZE_ENUM(InsertionOrder, {{InsertionOrder::brio, "brio"},
                                              {InsertionOrder::hilbert, "hilbert"},
                                              {InsertionOrder::input, "input"}})

// The core's counts at the top level of a record (the times are the record's `seconds`).
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(DelaunayStats, points, vertices, duplicates, tetrahedra,
                                                unresolved, walk_steps, hull_walks, hull_walk_misses,
                                                conflict_tests, cavity_tets, max_cavity, huge_cavities,
                                                inconsistent_cavities, refused, deferred, steiner_points,
                                                box_lost_points, threads, parallel_rounds, ownership_aborts,
                                                slot_shortfalls, mesh_bytes, mesh_slots)

}  // namespace molar::triangulation
