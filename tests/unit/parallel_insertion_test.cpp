// Parallel insertion (watson.hpp, "parallel insertion"): with `symbolic` and an exact backend the
// Delaunay tetrahedralization is unique, so the canonical .tets (and the duplicate table) of a run on
// 2 or 4 threads must be those of the one-thread run, on every family, the degenerate ones included.
// Every case also checks that the run really went parallel (threads used, rounds, rollbacks): a
// silently sequential run, or one that never rolled a point back (the ownership rule switched off),
// fails.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <string>
#include <vector>

#include "molar/degeneracy/registry.hpp"
#include "molar/experiments/families.hpp"
#include "molar/io/io.hpp"
#include "molar/triangulation/checker.hpp"

namespace {

using namespace molar;
using triangulation::DelaunayOptions;
using triangulation::DelaunayResult;
using triangulation::PointSet;

DelaunayResult build(const PointSet& points, const std::string& backend, unsigned threads,
                     const std::string& strategy = "symbolic") {
  DelaunayOptions o;
  o.predicates = backend;
  o.strategy = strategy;
  o.threads = threads;
  return degeneracy::triangulate(points, o);
}

struct Case {
  std::string name;
  PointSet points;
};

std::vector<Case> cases() {
  namespace xp = experiments;
  std::vector<Case> c;
  // (lattice-sphere: n is the squared radius; 10001 has 1920 integer points, 6000 none.)
  for (const auto& f : xp::family_table)
    c.push_back({f.name, xp::family(f.name, std::string(f.name) == "lattice-sphere" ? 10001 : 6000, 11)});
  c.push_back({"lattice-sphere-big", xp::lattice_sphere(50625)});  // 2550 exactly cospherical points
  c.push_back({"uniform-20k", xp::uniform_cube(20000, 5)});
  c.push_back({"grid-translated", xp::translated(xp::grid(14), 0x1p30, -0x1p31, 0x1p29)});
  c.push_back({"rings-varied", xp::integer_rings(150, 0, true)});
  c.push_back({"duplicates", xp::with_duplicates(xp::grid(13), 3)});
  c.push_back({"uniform-duplicates", xp::with_duplicates(xp::uniform_cube(4000, 2), 2)});
  return c;
}

/// The parallel run of `points` equals the sequential one; returns the parallel run's rollbacks.
std::size_t expect_same_as_sequential(const PointSet& points, const std::string& backend, unsigned threads,
                                      const std::string& what) {
  const DelaunayResult one = build(points, backend, 1);
  const DelaunayResult many = build(points, backend, threads);
  EXPECT_EQ(one.stats.threads, 1u) << what;
  EXPECT_EQ(many.outcome, one.outcome) << what << ": " << many.failure;
  EXPECT_TRUE(io::canonical_tets(many.tets) == io::canonical_tets(one.tets))
      << what << ": " << threads << " threads built another mesh (" << many.tets.size() << " against "
      << one.tets.size() << " tetrahedra)";
  EXPECT_EQ(many.duplicate_of, one.duplicate_of) << what;
  EXPECT_EQ(many.stats.vertices, one.stats.vertices) << what;
  EXPECT_EQ(many.stats.duplicates, one.stats.duplicates) << what;
  if (points.size() >= 2000) {  // large enough for the parallel rounds (min_parallel_batch + the first share)
    EXPECT_EQ(many.stats.threads, threads) << what;
    EXPECT_GT(many.stats.parallel_rounds, 0u) << what;
  }
  return many.stats.ownership_aborts;
}

TEST(ParallelInsertion, IdenticalToOneThreadOnEveryFamily) {
  for (const Case& c : cases()) {
    for (const std::string backend : {"adaptive", "cgal"}) {
      for (unsigned threads : {2u, 4u}) {
        const std::string what = c.name + " " + backend + " x" + std::to_string(threads);
        const std::size_t aborts = expect_same_as_sequential(c.points, backend, threads, what);
        // Slab boundaries always cut some cavities: a run that never rolled back did not check ownership.
        if (c.points.size() >= 5000) {
          EXPECT_GT(aborts, 0u) << what;
        }
      }
    }
  }
}

TEST(ParallelInsertion, IdenticalWithTheGmpBackend) {
  namespace xp = experiments;
  for (const Case& c : {Case{"grid", xp::grid(12)}, Case{"uniform", xp::uniform_cube(2000, 9)},
                        Case{"rings", xp::family("rings", 2000, 1)}})
    expect_same_as_sequential(c.points, "exact", 2, c.name + " exact");
}

TEST(ParallelInsertion, TheParallelMeshPassesTheExactChecker) {
  const PointSet points = experiments::grid(16);
  const DelaunayResult r = build(points, "adaptive", 2);
  ASSERT_GT(r.stats.parallel_rounds, 0u);
  const auto check = triangulation::check_mesh(points, r.tets, {}, r.neighbours);
  EXPECT_EQ(check.outcome, triangulation::Outcome::valid_delaunay);
}

struct OneAndTwo {
  DelaunayResult one, two;
};

/// Builds `points` (adaptive/symbolic) on one and on two threads and expects the same mesh.
OneAndTwo on_one_and_two_threads(const PointSet& points) {
  OneAndTwo r{build(points, "adaptive", 1), build(points, "adaptive", 2)};
  EXPECT_TRUE(io::canonical_tets(r.two.tets) == io::canonical_tets(r.one.tets));
  EXPECT_EQ(r.two.duplicate_of, r.one.duplicate_of);
  return r;
}

// Catches: rounds cut across the planes of stacked rings again and again. Slabs across the rings
// insert almost nothing (thousands of rollbacks per point inserted, where another axis inserts 95%
// of a round), so the rounds skip an axis once a round along it inserted too little (session 10:
// less than a quarter). Measured at 133 320 points on two threads: 142 341 rollbacks before, 28 142
// after.
TEST(ParallelInsertion, RoundsSkipTheAxesThatOnlyRollBack) {
  const PointSet points = experiments::family("rings", 100000, 1);
  const auto [one, two] = on_one_and_two_threads(points);
  ASSERT_GT(two.stats.parallel_rounds, 1u);
  EXPECT_LT(two.stats.ownership_aborts, points.size() / 2);
}

// Catches: rounds that go on while they insert less than one thread would. A sphere's tetrahedra
// span its inside, so every slab boundary cuts most cavities: on two threads a round along any axis
// inserts a third to two fifths of its points. Each axis is dropped once a round along it inserts
// less than 1/min(T, 4) of its points (before, only below a quarter). Measured at 30 000 points on
// two threads: 41 772 rollbacks in 8 rounds before, 3 669 in 3 after (at 1M: 277 920 in 6 rounds,
// 40 510 in 3).
TEST(ParallelInsertion, RoundsStopWhenTheyInsertLessThanOneThreadWould) {
  const PointSet points = experiments::family("sphere", 30000, 1);
  const auto [one, two] = on_one_and_two_threads(points);
  ASSERT_GT(two.stats.parallel_rounds, 0u);
  EXPECT_LE(two.stats.parallel_rounds, 4u);
  EXPECT_LT(two.stats.ownership_aborts, points.size() / 4);
}

// Catches: workers handed 8 slots per point of their lists, as before; a 1M uniform build used
// 6.74, but the pages of the rest were touched (7.34M slots on two threads against 6.75M on one).
// Now the last round's use per point plus a sixteenth. Measured at 100 000 uniform points: 707 555
// slots on two threads against 672 640 on one with 8 per point (+5.2%), 685 705 now (+1.9%).
TEST(ParallelInsertion, WorkersAreHandedTheSlotsTheyUse) {
  const auto [one, two] = on_one_and_two_threads(experiments::uniform_cube(100000, 1));
  ASSERT_GT(two.stats.parallel_rounds, 1u);
  EXPECT_LE(double(two.stats.mesh_slots), 1.03 * double(one.stats.mesh_slots));
}

// Catches: worker 0's predicate calls counted twice. It runs on the calling thread, whose counts its
// StatsScope already holds when the round adds the workers' counts: 1M uniform points on two
// threads recorded 65.6 insphere calls per point against 43.3 on one thread, while the core's own
// conflict tests (every insertion's, rolled-back ones included) were 43.9. Two threads make the
// one-thread calls plus those of the rolled-back attempts (about 7% of the points, each stopped
// before its cavity was complete) and of a different insertion order within each slab.
TEST(ParallelInsertion, PredicateCallsAreCountedOnce) {
  const auto [one, two] = on_one_and_two_threads(experiments::uniform_cube(100000, 1));
  ASSERT_GT(two.stats.parallel_rounds, 1u);
  if (!one.predicate_stats.value("enabled", false)) GTEST_SKIP() << "built with MOLAR_STATS=OFF";
  const auto calls = [](const DelaunayResult& r, const char* p) {
    return r.predicate_stats[p]["calls"].get<double>();
  };
  EXPECT_NEAR(calls(two, "insphere") / calls(one, "insphere"), 1.0, 0.1);
  // The worker's own count of its conflict tests, merged separately, says the same.
  EXPECT_NEAR(calls(two, "insphere") / double(two.stats.conflict_tests), 1.0, 0.02);
}

// A worker that runs out of slots carries the rest of its list to the next round, and the margin
// doubles. Stacked contours use 6.3 to 13.4 slots per point from round to round, so at 100 000
// points one worker runs short (if none does, this case no longer covers the path: pick another).
TEST(ParallelInsertion, AWorkerShortOfSlotsCarriesItsRest) {
  const auto [one, two] = on_one_and_two_threads(experiments::family("contours", 100000, 1));
  EXPECT_GT(two.stats.slot_shortfalls, 0u);
  EXPECT_EQ(one.stats.slot_shortfalls, 0u);
}

TEST(ParallelInsertion, OrderDependentSetupsStaySequential) {
  const PointSet points = experiments::uniform_cube(5000, 3);
  for (const std::string strategy : {"none", "reject", "perturb", "steiner"})
    EXPECT_EQ(build(points, "adaptive", 2, strategy).stats.threads, 1u) << strategy;
  EXPECT_EQ(build(points, "floating", 2).stats.threads, 1u) << "floating is not exact";
  DelaunayOptions o;
  o.threads = 2;
  o.hull = triangulation::HullMode::box;
  EXPECT_EQ(degeneracy::triangulate(points, o).stats.threads, 1u) << "box";
  o.hull = triangulation::HullMode::infinite;
  EXPECT_EQ(degeneracy::triangulate(points, o).stats.threads, 2u) << "the default setup goes parallel";
}

/// Adversarial cospherical inputs: random subsets of a small integer cube (every unit cell and many
/// larger spheres cospherical), with exact duplicates, on 2 to 4 threads.
RC_GTEST_PROP(ParallelInsertion, CosphericalSubsetsMatchOneThread, ()) {
  const int k = *rc::gen::inRange(12, 18);
  const int n = *rc::gen::inRange(1500, 3000);
  const auto cells = *rc::gen::container<std::vector<int>>(std::size_t(n), rc::gen::inRange(0, k * k * k));
  const unsigned threads = *rc::gen::inRange(2u, 5u);
  PointSet points;  // a tetrahedron first, so that no subset is all coplanar
  points.push_back(0, 0, 0);
  points.push_back(k, 0, 0);
  points.push_back(0, k, 0);
  points.push_back(0, 0, k);
  for (int c : cells) points.push_back(c % k, (c / k) % k, c / (k * k));
  const DelaunayResult one = build(points, "adaptive", 1);
  const DelaunayResult many = build(points, "adaptive", threads);
  RC_ASSERT(many.outcome == one.outcome);
  RC_ASSERT(io::canonical_tets(many.tets) == io::canonical_tets(one.tets));
  RC_ASSERT(many.duplicate_of == one.duplicate_of);
  RC_ASSERT(many.stats.threads == std::size_t(threads));
}

}  // namespace
