// The Watson core against CGAL's Delaunay_triangulation_3: with `symbolic` and any exact backend the
// canonical .tets must be identical to CGAL's, and the exact checker must say valid-delaunay.
#include <gtest/gtest.h>

#include <string>
#include <tuple>

#include "box_oracle.hpp"
#include "cgal_oracle.hpp"
#include "molar/degeneracy/registry.hpp"
#include "molar/experiments/families.hpp"
#include "molar/io/io.hpp"
#include "molar/triangulation/checker.hpp"

namespace {

using namespace molar;
using triangulation::DelaunayOptions;
using triangulation::PointSet;

struct Family {
  std::string name;
  PointSet (*make)(bool small);
};

const Family families[] = {
    {"uniform", [](bool s) { return experiments::uniform_cube(s ? 150 : 2000, 7); }},
    {"grid", [](bool s) { return experiments::grid(s ? 4 : 6); }},
    {"grid_translated",
     [](bool s) { return experiments::translated(experiments::grid(s ? 3 : 5), 0x1p30, -0x1p31, 0x1p29); }},
    {"lattice_sphere_81", [](bool) { return experiments::lattice_sphere(81); }},
    {"lattice_sphere_225", [](bool s) { return experiments::lattice_sphere(s ? 81 : 225); }},
    {"rings_equal", [](bool s) { return experiments::integer_rings(s ? 3 : 6, 325, false); }},
    {"rings_varied", [](bool s) { return experiments::integer_rings(s ? 3 : 8, 0, true); }},
    {"cube", [](bool) { return experiments::cube_vertices(2.0); }},
    {"octahedron", [](bool) { return experiments::octahedron_vertices(3.0); }},
    {"duplicates", [](bool s) { return experiments::with_duplicates(experiments::grid(s ? 3 : 4), 3); }},
    {"random_sphere", [](bool s) { return experiments::random_sphere(s ? 100 : 800, 3); }},
    {"contours", [](bool s) { return experiments::stacked_contours(s ? 4 : 10, s ? 16 : 40); }},
};

/// Random points in [0, 1]² × [0, thickness]: a thin slab, whose hull is nearly flat.
PointSet slab(std::size_t n, double thickness, unsigned seed) {
  const PointSet u = experiments::uniform_cube(n, seed);
  PointSet p;
  for (std::size_t i = 0; i < u.size(); ++i) p.push_back(u[i][0], u[i][1], thickness * u[i][2]);
  return p;
}

/// Box mode (the paper's 8 far corners, deleted at the end) judged against box_oracle.hpp: the run
/// does not fail; its tetrahedra are exactly CGAL's Delaunay triangulation of the points and the
/// corners without the corner tetrahedra; what it loses against the true triangulation is exactly
/// the tetrahedra whose circumsphere holds a corner (checked by GMP where no corner is on a
/// sphere), in groups that each reach the hull; the checker finds no flat, inverted or overlapping
/// tetrahedron and no non-Delaunay face, and its missing points are the points the box lost.
/// Returns the number of points the box lost (0 if the run failed).
std::size_t expect_box_mode_exact(const PointSet& points, const std::string& backend, double scale,
                                  const std::string& what) {
  DelaunayOptions o;
  o.predicates = backend;
  o.hull = triangulation::HullMode::box;
  o.box_scale = scale;
  const auto r = degeneracy::triangulate(points, o);
  EXPECT_NE(r.outcome, triangulation::Outcome::failed) << what << ": " << r.failure;
  if (r.outcome == triangulation::Outcome::failed) return 0;
  const test_support::BoxOracle oracle = test_support::box_oracle(points, scale);
  EXPECT_TRUE(oracle.extra.empty()) << what;  // the oracle itself: DT(P u B) minus corners is in DT(P)
  const auto boxed = io::canonical_tets(r.tets);
  EXPECT_EQ(boxed.size(), oracle.kept.size()) << what;
  EXPECT_TRUE(boxed == oracle.kept) << what << ": box mode is not DT(points + corners) minus the corners";
  std::vector<triangulation::Tet> lost;
  std::set_difference(oracle.truth.begin(), oracle.truth.end(), boxed.begin(), boxed.end(),
                      std::back_inserter(lost));
  const auto by_sphere =
      test_support::lost_by_sphere(points, oracle.truth, test_support::box_corners(points, scale));
  if (!by_sphere.tie) {
    EXPECT_TRUE(lost == by_sphere.lost)
        << what << ": lost " << lost.size() << ", corner inside the sphere of " << by_sphere.lost.size();
  }
  EXPECT_EQ(test_support::lost_groups_off_the_hull(oracle.truth, lost), 0u) << what;
  EXPECT_EQ(r.stats.box_lost_points, oracle.lost_points) << what;
  triangulation::CheckOptions co;
  co.require_convex_hull = false;
  const auto report = triangulation::check_mesh(points, r.tets, co, r.neighbours);
  EXPECT_EQ(report.counts.flat, 0u) << what;
  EXPECT_EQ(report.counts.inverted, 0u) << what;
  EXPECT_EQ(report.counts.overlapping, 0u) << what;
  EXPECT_EQ(report.counts.overshared_faces, 0u) << what;
  EXPECT_EQ(report.counts.winding_errors, 0u) << what;
  EXPECT_EQ(report.counts.non_delaunay_faces, 0u) << what;
  EXPECT_EQ(report.counts.missing_points, oracle.lost_points) << what;
  EXPECT_EQ(report.outcome, oracle.lost_points == 0 ? triangulation::Outcome::valid_delaunay
                                                    : triangulation::Outcome::invalid)
      << what;
  return oracle.lost_points;
}

class WatsonOracle : public ::testing::TestWithParam<std::tuple<std::string, int>> {};

TEST_P(WatsonOracle, SymbolicMatchesCgalAndChecks) {
  const auto& [backend, fi] = GetParam();
  const Family& fam = families[fi];
  const PointSet points = fam.make(backend == "exact");
  DelaunayOptions o;
  o.predicates = backend;
  o.strategy = "symbolic";
  const auto r = degeneracy::triangulate(points, o);
  ASSERT_EQ(r.outcome, triangulation::Outcome::valid_delaunay) << r.failure;
  EXPECT_EQ(r.stats.unresolved, 0u);
  const auto expected = test_support::cgal_delaunay(points);
  const auto got = io::canonical_tets(r.tets);
  EXPECT_EQ(got.size(), expected.size());
  EXPECT_TRUE(got == expected) << fam.name << ": molar's .tets differs from CGAL's";
  const auto report = triangulation::check_mesh(points, r.tets, {}, r.neighbours);
  EXPECT_EQ(report.outcome, triangulation::Outcome::valid_delaunay) << fam.name;
}

/// Every exact backend of the registry (its one list), so a new backend is tested without an edit here.
std::vector<std::string> exact_backends() {
  std::vector<std::string> v;
  for (const auto& e : degeneracy::backends())
    if (e.is_exact) v.push_back(e.name);
  return v;
}

INSTANTIATE_TEST_SUITE_P(Families, WatsonOracle,
                         ::testing::Combine(::testing::ValuesIn(exact_backends()),
                                            ::testing::Range(0, int(sizeof(families) / sizeof(families[0])))),
                         [](const auto& info) {
                           return std::get<0>(info.param) + "_" + families[std::get<1>(info.param)].name;
                         });

TEST(Watson, OrdersAndLocateModesAgree) {
  // The perturbed triangulation is unique: every insertion order and both locate modes give it.
  const PointSet points = experiments::integer_rings(4, 65, true);
  DelaunayOptions o;
  o.predicates = "adaptive";
  const auto reference = io::canonical_tets(degeneracy::triangulate(points, o).tets);
  for (auto order : {triangulation::InsertionOrder::hilbert, triangulation::InsertionOrder::input})
    for (auto locate : {triangulation::LocateMode::walk, triangulation::LocateMode::scan}) {
      o.order = order;
      o.locate = locate;
      EXPECT_EQ(io::canonical_tets(degeneracy::triangulate(points, o).tets), reference);
    }
  for (std::uint64_t seed : {2u, 3u, 99u}) {
    o.order = triangulation::InsertionOrder::brio;
    o.locate = triangulation::LocateMode::walk;
    o.seed = seed;
    EXPECT_EQ(io::canonical_tets(degeneracy::triangulate(points, o).tets), reference);
  }
}

TEST(Watson, EachWalkStartsOnTheSideOfTheLastStarFacingItsPoint) {
  // start_towards: the hint left after an insertion is the new tetrahedron nearest the next point,
  // on one thread and in the parallel rounds (the first share and each worker's list). `molar
  // delaunay --random-points 20000`, walk steps per point, one thread: uniform 7.67 → 4.64, sphere
  // 7.24 → 5.51; two threads: uniform 10.99 → 7.52, sphere 8.12 → 6.41 (the last new tetrahedron
  // as the start, as before, fails every bound).
  DelaunayOptions o;
  o.predicates = "adaptive";
  for (const auto& [threads, name, points, bound] :
       {std::tuple{1u, "uniform", experiments::uniform_cube(20000, 1), 6.0},
        std::tuple{1u, "sphere", experiments::random_sphere(20000, 1), 6.5},
        std::tuple{2u, "uniform", experiments::uniform_cube(20000, 1), 9.0},
        std::tuple{2u, "sphere", experiments::random_sphere(20000, 1), 7.3}}) {
    o.threads = threads;
    const auto r = degeneracy::triangulate(points, o);
    EXPECT_EQ(r.stats.threads, threads) << name;
    EXPECT_LT(double(r.stats.walk_steps) / double(points.size()), bound)
        << name << ", " << threads << " threads";
    EXPECT_EQ(r.stats.vertices, points.size()) << name;
  }
}

TEST(Watson, AWalkAfterALongJumpStartsFromTheJumpTable) {
  // jump_table.hpp: on stacked contours the Hilbert order crosses the empty inside of the shape
  // and lands further along the same ring, and the walk from the last star crosses every wedge
  // between. `molar delaunay --random-points 50000 --family contours`, one thread, walk steps per
  // point: 13.33 from the last star alone, 11.32 with the table (1M points: 19.06 → 15.12); since
  // the walk over the hull (walk_over_hull), 6.02 without the table and 4.70 with it. The table
  // only moves the walk's start: the mesh is the same tetrahedra.
  DelaunayOptions o;
  o.predicates = "adaptive";
  o.threads = 1;
  const PointSet points = experiments::family("contours", 50000, 1);
  const auto r = degeneracy::triangulate(points, o);
  ASSERT_EQ(r.outcome, triangulation::Outcome::valid_delaunay) << r.failure;
  EXPECT_EQ(r.stats.vertices, points.size());
  EXPECT_LT(double(r.stats.walk_steps) / double(points.size()), 5.4);
  EXPECT_TRUE(io::canonical_tets(r.tets) == test_support::cgal_delaunay(points));
}

TEST(Watson, AWalkFromAHullVertexGoesOverTheHull) {
  // walk_over_hull: points in convex position are outside the hull when inserted, and the walk
  // from a ghost of the last star crosses the cones over the hull faces until the point sees one.
  // One thread, walk steps per point before it: sphere 5.30, stacked contours 11.32; with it 1.54
  // and 4.70. A miss (the point inside the hull, or the walk's bound) is rare on both.
  DelaunayOptions o;
  o.predicates = "adaptive";
  o.threads = 1;
  for (const auto& [name, points, bound] :
       {std::tuple{"sphere", experiments::random_sphere(20000, 1), 2.5},
        std::tuple{"contours", experiments::family("contours", 50000, 1), 6.5}}) {
    const auto r = degeneracy::triangulate(points, o);
    ASSERT_EQ(r.outcome, triangulation::Outcome::valid_delaunay) << name << ": " << r.failure;
    EXPECT_EQ(r.stats.vertices, points.size()) << name;
    EXPECT_LT(double(r.stats.walk_steps) / double(points.size()), bound) << name;
    EXPECT_GT(r.stats.hull_walks, 9 * points.size() / 10) << name;
    EXPECT_LT(r.stats.hull_walk_misses, points.size() / 100) << name;
    EXPECT_TRUE(io::canonical_tets(r.tets) == test_support::cgal_delaunay(points)) << name;
  }
}

TEST(Watson, AHullWalkThatMissesGoesOnThroughTheTetrahedra) {
  // Integer rings: a column of rings of several radii, most points inside the hull of the others,
  // so hull walks offered after a hull vertex miss (the walk then goes on from under the start);
  // stacked contours miss after the walk's bound or at an exact zero of a cone's side. Either way
  // the located tetrahedron, and so the mesh, is CGAL's.
  DelaunayOptions o;
  o.predicates = "adaptive";
  o.threads = 1;
  for (const auto& [name, points] : {std::tuple{"rings", experiments::family("rings", 20000, 1)},
                                     std::tuple{"contours", experiments::family("contours", 50000, 1)}}) {
    const auto r = degeneracy::triangulate(points, o);
    ASSERT_EQ(r.outcome, triangulation::Outcome::valid_delaunay) << name << ": " << r.failure;
    EXPECT_GT(r.stats.hull_walk_misses, 10u) << name;
    EXPECT_TRUE(io::canonical_tets(r.tets) == test_support::cgal_delaunay(points)) << name;
  }
}

TEST(Watson, BoxModeKeepsTheInteriorAndLosesOnlyHullTetrahedra) {
  // Points well inside a convex hull made of a few extreme points: the box does not change the
  // triangulation far from the hull; what it changes is counted, never hidden.
  PointSet points = experiments::uniform_cube(400, 5);
  DelaunayOptions o;
  o.predicates = "adaptive";
  const auto truth = io::canonical_tets(degeneracy::triangulate(points, o).tets);
  o.hull = triangulation::HullMode::box;
  o.box_scale = 1e4;
  const auto r = degeneracy::triangulate(points, o);
  ASSERT_NE(r.outcome, triangulation::Outcome::failed);
  const auto boxed = io::canonical_tets(r.tets);
  std::vector<triangulation::Tet> common;
  std::set_intersection(truth.begin(), truth.end(), boxed.begin(), boxed.end(), std::back_inserter(common));
  // A box far away (1e4) leaves every tetrahedron of the Delaunay triangulation that is not near
  // the hull; everything the box produced is a true Delaunay tetrahedron.
  EXPECT_EQ(common.size(), boxed.size());
  EXPECT_GT(boxed.size(), truth.size() * 8 / 10);
  triangulation::CheckOptions co;
  co.require_convex_hull = false;
  const auto report = triangulation::check_mesh(points, r.tets, co, r.neighbours);
  EXPECT_EQ(report.counts.flat + report.counts.inverted + report.counts.overlapping, 0u);
  EXPECT_EQ(report.counts.non_delaunay_faces, 0u);
  expect_box_mode_exact(points, "adaptive", 1e4, "uniform 400, box 1e4");
}

TEST(Watson, BoxModeEqualsDefaultWhenTheBoxDoesNotTouchTheHull) {
  // The unit cube's corners are input points around an inner cloud, so the true hull is the cube.
  // The box result may lose tetrahedra at the hull but must never invent one.
  PointSet points = experiments::cube_vertices(1.0);
  const PointSet inner = experiments::uniform_cube(200, 11);
  for (std::size_t i = 0; i < inner.size(); ++i)
    points.push_back(0.25 + 0.5 * inner[i][0], 0.25 + 0.5 * inner[i][1], 0.25 + 0.5 * inner[i][2]);
  DelaunayOptions o;
  o.predicates = "exact";
  const auto truth = io::canonical_tets(degeneracy::triangulate(points, o).tets);
  o.hull = triangulation::HullMode::box;
  o.box_scale = 1e6;
  const auto r = degeneracy::triangulate(points, o);
  ASSERT_NE(r.outcome, triangulation::Outcome::failed) << r.failure;
  const auto boxed = io::canonical_tets(r.tets);
  std::vector<triangulation::Tet> lost;
  std::set_difference(truth.begin(), truth.end(), boxed.begin(), boxed.end(), std::back_inserter(lost));
  std::vector<triangulation::Tet> extra;
  std::set_difference(boxed.begin(), boxed.end(), truth.begin(), truth.end(), std::back_inserter(extra));
  EXPECT_TRUE(extra.empty());
  if (lost.empty()) {
    EXPECT_EQ(boxed, truth);
  }
  // (Was: boxed.size() + lost.size() >= truth.size(), true by construction since lost = truth minus
  // boxed.) What the box loses is exactly what box_oracle.hpp says, and the mesh checks clean.
  expect_box_mode_exact(points, "exact", 1e6, "cube corners + inner cloud, box 1e6");
}

TEST(Watson, BoxModeIsTheRestrictedTriangulationOfPointsAndCorners) {
  // Every exact backend, near and far boxes, random and exactly degenerate inputs (grids: the
  // corners' ties with the grid's spheres are decided by symbolic perturbation, as CGAL does).
  struct Input {
    const char* name;
    PointSet points;
  };
  const Input inputs[] = {{"uniform", experiments::uniform_cube(300, 3)},
                          {"grid", experiments::grid(4)},
                          {"contours", experiments::stacked_contours(4, 16)},
                          {"slab", slab(120, 1e-3, 8)}};
  std::size_t slab_lost = 0;
  for (const auto& in : inputs)
    for (const char* backend : {"adaptive", "exact", "cgal"})
      for (double scale : {1.5, 10.0, 1e4}) {
        const std::size_t lost =
            expect_box_mode_exact(in.points, backend, scale,
                                  std::string(in.name) + " " + backend + " box " + std::to_string(scale));
        if (std::string(in.name) == "slab") slab_lost += lost;
      }
  // The thin slab's tetrahedra are slivers with huge spheres: the box loses whole points there,
  // so the lost-point count (and the checker's missing points) is exercised, not only zero.
  EXPECT_GT(slab_lost, 0u);
}

TEST(Watson, DuplicatesMergeIntoTheFirstOccurrence) {
  PointSet points = experiments::uniform_cube(50, 2);
  PointSet with_dups;
  // Put a copy of point 10 *before* the others: index 0 is the first occurrence.
  with_dups.push_back(points[10][0], points[10][1], points[10][2]);
  for (std::size_t i = 0; i < points.size(); ++i)
    with_dups.push_back(points[i][0], points[i][1], points[i][2]);
  DelaunayOptions o;
  const auto r = degeneracy::triangulate(with_dups, o);
  EXPECT_EQ(r.stats.duplicates, 1u);
  EXPECT_EQ(r.duplicate_of[11], 0u);
  for (const auto& t : r.tets)
    for (auto v : t) EXPECT_NE(v, 11u);
}

TEST(Watson, DegenerateInputsAreRejected) {
  PointSet flat;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) flat.push_back(i, j, 0);
  DelaunayOptions o;
  EXPECT_THROW(degeneracy::triangulate(flat, o), degeneracy::DegenerateInput);
  PointSet line;
  for (int i = 0; i < 6; ++i) line.push_back(i, 2 * i, 3 * i);
  EXPECT_THROW(degeneracy::triangulate(line, o), degeneracy::DegenerateInput);
  PointSet three = experiments::uniform_cube(3, 1);
  EXPECT_THROW(degeneracy::triangulate(three, o), degeneracy::DegenerateInput);
}

}  // namespace

namespace {

TEST(Watson, HugeCavitiesAreLinkedToo) {
  // The centre of a lattice sphere, inserted last, conflicts with every tetrahedron: the cavity
  // boundary is the whole hull, with far more vertices than the edge table's 63, so the core falls
  // back to linking by rotation around edges. The result must still be CGAL's.
  molar::triangulation::PointSet points = molar::experiments::lattice_sphere(225);
  ASSERT_GT(points.size(), 100u);
  points.push_back(0.5, 0.25, 0.125);
  for (const std::string& backend : exact_backends()) {
    if (backend == "exact") continue;  // GMP on a 500-point cospherical set: minutes, no new information
    molar::triangulation::DelaunayOptions o;
    o.predicates = backend;
    o.order = molar::triangulation::InsertionOrder::input;
    const auto r = molar::degeneracy::triangulate(points, o);
    ASSERT_EQ(r.outcome, molar::triangulation::Outcome::valid_delaunay) << r.failure;
    EXPECT_GT(r.stats.max_cavity, 100u);
    EXPECT_GT(r.stats.huge_cavities, 0u);
    EXPECT_EQ(molar::io::canonical_tets(r.tets), molar::test_support::cgal_delaunay(points)) << backend;
  }
}

}  // namespace

namespace {

TEST(Watson, PinchedCavityBoundariesAreRefused) {
  // `floating` on points of a sphere makes cavities whose boundary meets itself along an edge (the
  // edge on four boundary faces, two each way). Filling such a cavity gives an edge of the new
  // point whose faces do not close up: the mesh is no longer a manifold and a later walk can cycle.
  // The linking pairs faces by directed edges and requires every pairing to be mutual, so these
  // points are refused (with `none`: unresolved) and the run ends with a mesh. Measured: 104 of
  // 200 points refused; pairing edges in order of arrival, as the core did before, accepted them
  // all and failed at point 121 with a walk past its step bound.
  const PointSet points = experiments::random_sphere(200, 1);
  DelaunayOptions o;
  o.predicates = "floating";
  o.strategy = "none";
  o.threads = 1;
  const auto r = degeneracy::triangulate(points, o);
  EXPECT_NE(r.outcome, triangulation::Outcome::failed) << r.failure;
  EXPECT_GT(r.stats.inconsistent_cavities, 0u);
  EXPECT_EQ(r.stats.inconsistent_cavities, r.stats.refused);
  EXPECT_EQ(r.stats.unresolved, r.stats.refused);
}

}  // namespace
