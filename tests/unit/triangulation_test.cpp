// The triangulation object: built through the registry, extended with more points, queried.
// Each test names the wrong behaviour it would catch.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <map>
#include <numeric>
#include <random>
#include <set>

#include "cgal_oracle.hpp"
#include "molar/degeneracy/registry.hpp"
#include "molar/experiments/families.hpp"
#include "molar/io/io.hpp"
#include "molar/predicates/exact.hpp"
#include "molar/triangulation/basic_triangulation.hpp"
#include "molar/triangulation/checker.hpp"
#include "molar/triangulation/strategy.hpp"

namespace {

using namespace molar;
using triangulation::DelaunayOptions;
using triangulation::Index;
using triangulation::Location;
using triangulation::PointSet;

std::string hull_name(triangulation::HullMode hull) {
  return hull == triangulation::HullMode::box ? "box hull" : "infinite hull";
}

PointSet slice(const PointSet& p, std::size_t first, std::size_t last) {
  PointSet s;
  s.xyz.assign(p.xyz.begin() + 3 * std::ptrdiff_t(first), p.xyz.begin() + 3 * std::ptrdiff_t(last));
  return s;
}

std::vector<std::string> exact_backends() {
  std::vector<std::string> v;
  for (const auto& e : degeneracy::backends())
    if (e.is_exact) v.push_back(e.name);
  return v;
}

DelaunayOptions symbolic(const std::string& backend) {
  DelaunayOptions o;
  o.predicates = backend;
  o.strategy = "symbolic";
  return o;
}

// Catches: a later batch numbered or linked wrongly (names shifted, stale walk hint, prepare hook
// skipped), which would make the extended mesh differ from the one built at once — under symbolic
// perturbation with an exact backend the Delaunay triangulation is unique, so they must be equal.
TEST(TriangulationObject, ExtendingEqualsBuildingAtOnce) {
  const std::vector<PointSet> inputs = {experiments::grid(6), experiments::lattice_sphere(81),
                                        experiments::stacked_contours(6, 24),
                                        experiments::uniform_cube(700, 4)};
  for (const std::string& backend : exact_backends()) {
    for (const PointSet& all : inputs) {
      const std::size_t n = all.size(), a = n / 3, b = 2 * n / 3;
      auto t = degeneracy::make_triangulation(symbolic(backend));
      ASSERT_TRUE(t->build(slice(all, 0, a)));
      ASSERT_TRUE(t->insert(slice(all, a, b)));
      ASSERT_TRUE(t->insert(slice(all, b, n)));
      EXPECT_EQ(t->input_count(), n);
      const auto extended = t->extract();
      const auto at_once = degeneracy::triangulate(all, symbolic(backend));
      EXPECT_EQ(extended.stats.points, n);
      EXPECT_EQ(extended.stats.vertices, at_once.stats.vertices);
      EXPECT_EQ(io::canonical_tets(extended.tets), io::canonical_tets(at_once.tets)) << backend;
      EXPECT_EQ(io::canonical_tets(extended.tets), test_support::cgal_delaunay(all)) << backend;
      const auto report = triangulation::check_mesh(all, extended.tets, {}, extended.neighbours);
      EXPECT_EQ(report.outcome, triangulation::Outcome::valid_delaunay) << backend;
    }
  }
}

// Catches: extract() consuming the mesh (a second extract or a later insert would see an empty one).
TEST(TriangulationObject, ExtractLeavesTheTriangulationUsable) {
  const PointSet all = experiments::uniform_cube(300, 2);
  auto t = degeneracy::make_triangulation(symbolic("adaptive"));
  ASSERT_TRUE(t->build(slice(all, 0, 200)));
  const auto first = t->extract();
  const auto again = t->extract();
  EXPECT_EQ(first.tets, again.tets);
  EXPECT_EQ(first.neighbours, again.neighbours);
  ASSERT_TRUE(t->insert(slice(all, 200, 300)));
  EXPECT_EQ(io::canonical_tets(t->take().tets), test_support::cgal_delaunay(all));
}

// Catches: duplicates of a later batch named by their own index instead of the first occurrence.
TEST(TriangulationObject, DuplicatesInALaterBatchMergeIntoTheFirstOccurrence) {
  const PointSet base = experiments::grid(3);
  PointSet more;
  more.push_back(base[5][0], base[5][1], base[5][2]);
  more.push_back(0.5, 0.5, 0.25);
  auto t = degeneracy::make_triangulation(symbolic("exact"));
  ASSERT_TRUE(t->build(base));
  ASSERT_TRUE(t->insert(more));
  const auto r = t->extract();
  const Index n = static_cast<Index>(base.size());
  ASSERT_EQ(r.duplicate_of.size(), base.size() + 2);
  EXPECT_EQ(r.duplicate_of[n], 5u);
  EXPECT_EQ(r.duplicate_of[n + 1], n + 1);
  EXPECT_EQ(r.stats.duplicates, 1u);
}

// Catches: the borrowing build (build(PointSet&&), the run pipeline's, one coordinate copy fewer)
// giving another mesh, other names or duplicates than the copying one, or handing the coordinates
// back permuted or changed — for every strategy (those that move or add points copy instead),
// both hulls, duplicate groups whose smallest index is not the first inserted, and a later batch.
TEST(TriangulationObject, BorrowingTheCoordinatesChangesNothing) {
  PointSet points = experiments::uniform_cube(600, 7);
  for (std::size_t i = 0; i < 600; i += 37) points.push_back(points[i][0], points[i][1], points[i][2]);
  for (std::size_t i = 599; i > 500; i -= 23) {  // a copy before its original in the input
    const std::array<double, 3> p{points[i][0], points[i][1], points[i][2]};
    points.xyz.insert(points.xyz.begin(), p.begin(), p.end());
  }
  const PointSet later = experiments::uniform_cube(150, 8);
  for (const auto& strategy : degeneracy::strategies()) {
    for (const auto hull : {triangulation::HullMode::infinite, triangulation::HullMode::box}) {
      DelaunayOptions o;
      o.predicates = "adaptive";
      o.strategy = strategy.name;
      o.hull = hull;
      const std::string what =
          std::string(strategy.name) + (hull == triangulation::HullMode::box ? " box" : "");
      auto copying = degeneracy::make_triangulation(o);
      auto borrowing = degeneracy::make_triangulation(o);
      PointSet lent = points;
      ASSERT_TRUE(copying->build(points)) << what;
      ASSERT_TRUE(borrowing->build(std::move(lent))) << what;
      EXPECT_TRUE(lent.xyz.empty()) << what;
      ASSERT_TRUE(copying->insert(later)) << what;
      ASSERT_TRUE(borrowing->insert(later)) << what;
      const auto a = copying->take(), b = borrowing->take();
      EXPECT_EQ(a.stats.duplicates, b.stats.duplicates) << what;
      if (strategy.name == "symbolic") {
        EXPECT_GT(b.stats.duplicates, 20u) << what;  // perturb moves them apart
      }
      EXPECT_EQ(a.tets, b.tets) << what;
      EXPECT_EQ(a.neighbours, b.neighbours) << what;
      EXPECT_EQ(a.duplicate_of, b.duplicate_of) << what;
      EXPECT_EQ(a.unresolved, b.unresolved) << what;
      EXPECT_EQ(a.steiner_points, b.steiner_points) << what;
      EXPECT_TRUE(a.input_xyz.empty()) << what;
      std::vector<double> all = points.xyz;
      all.insert(all.end(), later.xyz.begin(), later.xyz.end());
      EXPECT_EQ(b.input_xyz, all) << what;  // bit-identical doubles, in input order
    }
  }
}

// Catches: take()'s compaction on threads (each part compacted to its front, then moved down to its
// ranks) losing, repeating or misplacing a part, or renumbering a neighbour across parts wrongly.
// The strategies and hull chosen here insert on one thread whatever the thread count, so the mesh's
// slots are the same and the arrays taken must be too — for the borrowing path (reject, infinite
// hull, with a duplicate group) and the copying one (box hull). 60k points: about 400k slots, three
// parts on three threads.
TEST(TriangulationObject, TakeOnThreadsHandsBackTheOneThreadArrays) {
  PointSet points = experiments::uniform_cube(60000, 12);
  for (std::size_t i = 0; i < 60000; i += 997) points.push_back(points[i][0], points[i][1], points[i][2]);
  for (const auto hull : {triangulation::HullMode::infinite, triangulation::HullMode::box}) {
    std::vector<triangulation::DelaunayResult> runs;
    for (const unsigned threads : {1u, 2u, 3u}) {
      DelaunayOptions o;
      o.predicates = "adaptive";
      o.strategy = hull == triangulation::HullMode::box ? "symbolic" : "reject";
      o.hull = hull;
      o.threads = threads;
      auto t = degeneracy::make_triangulation(o);
      PointSet lent = points;
      ASSERT_TRUE(t->build(std::move(lent)));
      runs.push_back(t->take());
      ASSERT_EQ(runs.back().stats.threads, 1u) << "the insertion is sequential here";
    }
    const auto& one = runs.front();
    EXPECT_GT(one.stats.duplicates, 50u);
    for (std::size_t k = 1; k < runs.size(); ++k) {
      const std::string what = std::to_string(k + 1) + " threads, " + hull_name(hull);
      EXPECT_EQ(runs[k].tets, one.tets) << what;
      EXPECT_EQ(runs[k].neighbours, one.neighbours) << what;
      EXPECT_EQ(runs[k].duplicate_of, one.duplicate_of) << what;
      EXPECT_EQ(runs[k].input_xyz, one.input_xyz) << what;
    }
    // And the arrays are a mesh: every neighbour code names a tetrahedron whose face is this one's.
    std::size_t wrong = 0;
    for (std::size_t t = 0; t < one.tets.size(); ++t)
      for (int f = 0; f < 4; ++f) {
        const Index code = one.neighbours[4 * t + f];
        if (code == triangulation::no_index) continue;
        wrong += one.neighbours[code] != 4 * t + f;
      }
    EXPECT_EQ(wrong, 0u) << hull_name(hull);
  }
}

// Catches: the in-place permutation of take() after borrowing leaving a record short of its
// destination or overwriting one — in the one-block case and in the two-pass one (more than 2^14
// records: blocks, then cycles within each), for random, reversed and identity permutations, and
// with the cycles within blocks on 1 to 3 threads (262144 records: 16 blocks, so two or three parts;
// 1M: 62 blocks).
TEST(TriangulationObject, RecordsReachTheirDestinationsInPlace) {
  std::mt19937 rng(11);
  for (const std::size_t n : {0, 1, 7, 16384, 16385, 100003, 262144, 1000000}) {
    for (int kind = 0; kind < 3; ++kind) {
      for (const unsigned threads : {1u, 2u, 3u}) {
        std::vector<Index> to(n);
        std::iota(to.begin(), to.end(), Index{0});
        if (kind == 0) std::shuffle(to.begin(), to.end(), rng);
        if (kind == 1) std::reverse(to.begin(), to.end());
        std::vector<std::uint64_t> payload(n);
        for (std::size_t i = 0; i < n; ++i) payload[i] = 1000000007ull * i + 3;
        std::vector<std::uint64_t> expected(n);
        for (std::size_t i = 0; i < n; ++i) expected[to[i]] = payload[i];
        triangulation::permute_to_destinations(
            std::span<Index>(to),
            [&](std::size_t i, std::size_t j) {
              std::swap(to[i], to[j]);
              std::swap(payload[i], payload[j]);
            },
            threads);
        EXPECT_EQ(payload, expected) << n << " " << kind << " " << threads << " threads";
        for (std::size_t i = 0; i < n; ++i)
          ASSERT_EQ(to[i], i) << n << " " << kind << " " << threads << " threads";
      }
    }
  }
}

// The DegeneracyStrategy concept (strategy.hpp) turns hook mistakes into compile errors. These
// static_asserts catch a concept that would let them through (e.g. one that only asks for `accept`).
struct Valid : triangulation::StrategyBase {
  static constexpr const char* name = "valid";
  static constexpr const char* description = "test";
  static constexpr triangulation::StrategyHooks overrides{.recover = true};
  template <class B>
  bool sphere_tie(const double*, const double*, const double*, const double*, const double*) {
    return false;
  }
  template <class B>
  bool circle_tie(const double*, const double*, const double*, const double*) {
    return false;
  }
  bool accept(const triangulation::CavityView&) { return true; }
  triangulation::RecoverAction recover(const triangulation::RefusalView&, std::vector<double>&) {
    return triangulation::RecoverAction::defer;
  }
  nlohmann::json stats() const { return {}; }
};
struct MisspeltRecover : Valid {  // declares recover, defines `recovr`: the base's recover would run
  static constexpr triangulation::StrategyHooks overrides{.recover = true};
  triangulation::RecoverAction recovr(const triangulation::RefusalView&, std::vector<double>&) {
    return triangulation::RecoverAction::defer;
  }
};
struct UndeclaredPrepare : Valid {  // defines prepare without saying so
  void prepare(std::vector<double>&, std::size_t, std::size_t) {}
};
struct WrongPrepareSignature : Valid {  // takes the coordinates by value: its moves would be lost
  static constexpr triangulation::StrategyHooks overrides{.prepare = true, .recover = true};
  void prepare(std::vector<double>, std::size_t, std::size_t) {}
};
using predicates::Exact;
static_assert(triangulation::DegeneracyStrategy<Valid, Exact>);
static_assert(!triangulation::DegeneracyStrategy<MisspeltRecover, Exact>);
static_assert(!triangulation::DegeneracyStrategy<UndeclaredPrepare, Exact>);
static_assert(!triangulation::DegeneracyStrategy<WrongPrepareSignature, Exact>);

class Queries : public ::testing::Test {
 protected:
  void SetUp() override {
    points_ = experiments::integer_rings(4, 65, true);
    t_ = degeneracy::make_triangulation(symbolic("exact"));
    ASSERT_TRUE(t_->build(points_));
  }
  bool has(triangulation::CellId c, Index v) const {
    const auto cv = t_->cell_vertices(c);
    return std::find(cv.begin(), cv.end(), v) != cv.end();
  }
  PointSet points_;
  std::unique_ptr<triangulation::Triangulation> t_;
};

// Catches: locate answering a cell that does not contain the point, or misclassifying a vertex.
TEST_F(Queries, LocateFindsVerticesInteriorsAndTheOutside) {
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const Location l = t_->locate(points_[i]);
    ASSERT_EQ(l.kind, Location::Kind::on_vertex) << i;
    EXPECT_EQ(l.vertex, i);
    EXPECT_TRUE(has(l.cell, static_cast<Index>(i)));
  }
  int inside = 0;
  for (const auto c : t_->cells()) {
    if (t_->is_ghost(c)) continue;
    const auto v = t_->cell_vertices(c);
    double centroid[3] = {0, 0, 0};
    for (Index x : v)
      for (int k = 0; k < 3; ++k) centroid[k] += 0.25 * points_[x][k];
    const Location l = t_->locate(centroid);
    ASSERT_EQ(l.kind, Location::Kind::inside);
    EXPECT_EQ(t_->cell_vertices(l.cell), v);
    if (++inside == 50) break;
  }
  const double far[3] = {1e3, -2e3, 5e2};
  EXPECT_EQ(t_->locate(far).kind, Location::Kind::outside_hull);
}

// Catches: a star or an edge ring that misses cells or includes foreign ones (compared with a scan).
TEST_F(Queries, StarsAndEdgeRingsMatchAScan) {
  const auto all = t_->cells();
  for (Index v = 0; v < 20; ++v) {
    std::vector<triangulation::CellId> expected;
    for (const auto c : all)
      if (has(c, v)) expected.push_back(c);
    EXPECT_EQ(t_->cells_around_vertex(v), expected) << v;
    // Every edge from v: the ring is the scan's set, and consecutive cells share a face.
    std::set<Index> others;
    for (const auto c : expected)
      for (Index x : t_->cell_vertices(c))
        if (x != v && x != triangulation::infinite_vertex) others.insert(x);
    for (Index w : others) {
      auto ring = t_->cells_around_edge(v, w);
      std::set<triangulation::CellId> got(ring.begin(), ring.end()), want;
      for (const auto c : expected)
        if (has(c, w)) want.insert(c);
      EXPECT_EQ(got, want) << v << "-" << w;
      EXPECT_EQ(got.size(), ring.size()) << "a cell repeated in the ring";
      for (std::size_t k = 0; k < ring.size(); ++k) {
        const auto next = ring[(k + 1) % ring.size()];
        bool adjacent = false;
        for (int f = 0; f < 4; ++f) adjacent |= t_->neighbour(ring[k], f).first == next;
        EXPECT_TRUE(adjacent) << "ring order broken around " << v << "-" << w;
      }
    }
  }
  EXPECT_TRUE(t_->cells_around_vertex(static_cast<Index>(points_.size() + 5)).empty());
}

// Catches: hull faces missing, repeated, or oriented inwards.
TEST_F(Queries, HullFacesAreTheBoundaryOrientedOutwards) {
  const auto faces = t_->hull_faces();
  const auto mesh = t_->extract();
  const auto report = triangulation::check_mesh(points_, mesh.tets, {}, mesh.neighbours);
  EXPECT_EQ(faces.size(), report.counts.boundary_faces);
  // Counter-clockwise seen from outside: orient3d(f0, f1, f2, p) > 0 for p outside, so every input
  // point is on the other side (or on the plane).
  for (const auto& f : faces)
    for (std::size_t i = 0; i < points_.size(); i += 7)
      EXPECT_NE(predicates::Exact::orient3d(points_[f[0]], points_[f[1]], points_[f[2]], points_[i]),
                predicates::Sign::positive);
}

}  // namespace
