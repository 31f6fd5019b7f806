// The exact checker on meshes whose verdict is known independently: CGAL's Delaunay_triangulation_3
// (the oracle) for valid ones, and the same meshes broken on purpose, each break caught and counted.
#include "molar/triangulation/checker.hpp"

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <utility>
#include <vector>

#include "check_counts.hpp"

namespace {

using namespace molar::triangulation;

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<Index, K>;
using Tds = CGAL::Triangulation_data_structure_3<Vb>;
using Dt = CGAL::Delaunay_triangulation_3<K, Tds>;

K::Point_3 p3(const PointSet& ps, Index i) { return {ps[i][0], ps[i][1], ps[i][2]}; }

/// The oracle's triangulation: finite cells as molar tetrahedra (CGAL cells are positively
/// oriented), the neighbour array in molar's 4*t+f encoding, and which vertices touch the hull.
struct Oracle {
  std::vector<Tet> tets;
  std::vector<Index> neighbours;
  std::vector<bool> on_hull;
  std::vector<bool> hull_tet;  ///< has a face on the hull
};

Oracle oracle(const PointSet& ps, std::size_t count = static_cast<std::size_t>(-1)) {
  count = std::min(count, ps.size());
  std::vector<std::pair<K::Point_3, Index>> input;
  for (std::size_t i = 0; i < count; ++i)
    input.emplace_back(p3(ps, static_cast<Index>(i)), static_cast<Index>(i));
  Dt dt(input.begin(), input.end());
  EXPECT_EQ(dt.number_of_vertices(), count) << "oracle inputs must be distinct";
  std::map<Dt::Cell_handle, Index> id;
  Oracle o;
  for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c) {
    id[c] = static_cast<Index>(o.tets.size());
    o.tets.push_back(
        {c->vertex(0)->info(), c->vertex(1)->info(), c->vertex(2)->info(), c->vertex(3)->info()});
  }
  o.on_hull.assign(ps.size(), false);
  o.hull_tet.assign(o.tets.size(), false);
  for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c) {
    for (int f = 0; f < 4; ++f) {
      const auto n = c->neighbor(f);
      if (dt.is_infinite(n)) {
        o.neighbours.push_back(no_index);
        o.hull_tet[id[c]] = true;
        for (int i = 0; i < 4; ++i)
          if (i != f) o.on_hull[c->vertex(i)->info()] = true;
      } else {
        o.neighbours.push_back(4 * id[n] + static_cast<Index>(n->index(c)));
      }
    }
  }
  return o;
}

PointSet random_points(std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  PointSet ps;
  for (std::size_t i = 0; i < n; ++i) ps.push_back(u(rng), u(rng), u(rng));
  return ps;
}

PointSet grid(int k) {
  PointSet ps;
  for (int x = 0; x < k; ++x)
    for (int y = 0; y < k; ++y)
      for (int z = 0; z < k; ++z) ps.push_back(x, y, z);
  return ps;
}

/// Orders a tetrahedron's vertices positively (by the test's own CGAL call, not the checker's).
Tet positive(const PointSet& ps, Tet t) {
  if (CGAL::orientation(p3(ps, t[0]), p3(ps, t[1]), p3(ps, t[2]), p3(ps, t[3])) == CGAL::NEGATIVE)
    std::swap(t[0], t[1]);
  return t;
}

void expect_all_zero(const CheckCounts& c) { molar::test_support::expect_no_violations(c); }

/// A random 200-point set and its oracle triangulation, shared by the break-on-purpose tests.
struct RandomMesh : ::testing::Test {
  PointSet ps = random_points(200, 7);
  Oracle o = oracle(ps);
};

TEST_F(RandomMesh, OracleIsValidDelaunay) {
  const CheckReport r = check_mesh(ps, o.tets, {}, o.neighbours);
  EXPECT_EQ(r.outcome, Outcome::valid_delaunay);
  expect_all_zero(r.counts);
  EXPECT_EQ(r.counts.vertices, 200u);
  EXPECT_EQ(r.counts.tetrahedra, o.tets.size());
  // Euler-type identity for a tetrahedralisation: 4T = 2 * interior + boundary.
  EXPECT_EQ(4 * o.tets.size(), 2 * r.counts.interior_faces + r.counts.boundary_faces);
  const auto hull_faces =
      static_cast<std::size_t>(std::count(o.neighbours.begin(), o.neighbours.end(), no_index));
  EXPECT_EQ(r.counts.boundary_faces, hull_faces);
}

TEST(Checker, GridIsValidDelaunay) {
  // 4x4x4 grid: massively cospherical, so many in-sphere signs are exactly zero (allowed: <= 0).
  const PointSet ps = grid(4);
  const Oracle o = oracle(ps);
  const CheckReport r = check_mesh(ps, o.tets, {}, o.neighbours);
  EXPECT_EQ(r.outcome, Outcome::valid_delaunay);
  expect_all_zero(r.counts);
  EXPECT_EQ(r.counts.vertices, 64u);
}

TEST_F(RandomMesh, FlippedTetIsInverted) {
  o.tets[17] = {o.tets[17][1], o.tets[17][0], o.tets[17][2], o.tets[17][3]};
  const CheckReport r = check_mesh(ps, o.tets);
  EXPECT_EQ(r.outcome, Outcome::invalid);
  EXPECT_EQ(r.counts.inverted, 1u);
  EXPECT_EQ(r.counts.flat, 0u);
  EXPECT_EQ(r.counts.overlapping, 0u);  // same faces, same sides: only the orientation is wrong
}

TEST(Checker, FlatTetIsCounted) {
  // A proper tetrahedron plus a flat one on its face (1, 2, 3): point 4 lies in that face's plane.
  PointSet ps;
  ps.push_back(0, 0, 1);
  ps.push_back(0, 0, 0);
  ps.push_back(1, 0, 0);
  ps.push_back(0, 1, 0);
  ps.push_back(1, 1, 0);
  const std::vector<Tet> tets = {positive(ps, {0, 1, 2, 3}), {1, 2, 3, 4}};
  const CheckReport r = check_mesh(ps, tets);
  EXPECT_EQ(r.outcome, Outcome::invalid);
  EXPECT_EQ(r.counts.flat, 1u);
  EXPECT_EQ(r.counts.inverted, 0u);
}

TEST_F(RandomMesh, MissingInteriorPointLeavesAHole) {
  // A vertex none of whose neighbours is on the hull: removing its star leaves a cavity whose
  // surface shares not even a vertex with the hull's.
  std::vector<bool> near_hull(ps.size(), false);
  for (const Tet& t : o.tets)
    if (std::any_of(t.begin(), t.end(), [&](Index u) { return o.on_hull[u]; }))
      for (Index u : t) near_hull[u] = true;
  Index v = 0;
  while (v < ps.size() && near_hull[v]) ++v;
  ASSERT_LT(v, ps.size());
  std::vector<Tet> kept;
  for (const Tet& t : o.tets)
    if (std::find(t.begin(), t.end(), v) == t.end()) kept.push_back(t);
  const CheckReport r = check_mesh(ps, kept);
  EXPECT_EQ(r.outcome, Outcome::invalid);
  EXPECT_EQ(r.counts.missing_points, 1u);
  EXPECT_EQ(r.counts.vertices, 199u);
  // The hole's surface is a second, closed boundary component, not convex seen from the mesh.
  EXPECT_EQ(r.counts.extra_boundary_components, 1u);
  EXPECT_EQ(r.counts.open_boundary_edges, 0u);
  EXPECT_GT(r.counts.nonconvex_boundary_edges, 0u);
}

TEST_F(RandomMesh, DuplicatePointIsCountedNotMissing) {
  PointSet more = ps;
  more.push_back(ps[5][0], ps[5][1], ps[5][2]);  // index 200: an exact copy of point 5
  CheckReport r = check_mesh(more, o.tets);
  EXPECT_EQ(r.outcome, Outcome::valid_delaunay);
  EXPECT_EQ(r.counts.duplicates, 1u);
  EXPECT_EQ(r.counts.missing_points, 0u);

  more.push_back(ps[5][0], ps[5][1], std::nextafter(ps[5][2], 2.0));  // one ulp away: not a duplicate
  r = check_mesh(more, o.tets);
  EXPECT_EQ(r.outcome, Outcome::invalid);
  EXPECT_EQ(r.counts.duplicates, 1u);
  EXPECT_EQ(r.counts.missing_points, 1u);

  // A point beyond input_points is a Steiner slot: it need not be used.
  CheckOptions steiner;
  steiner.input_points = 201;
  r = check_mesh(more, o.tets, steiner);
  EXPECT_EQ(r.outcome, Outcome::valid_delaunay);
  EXPECT_EQ(r.counts.missing_points, 0u);
}

/// Five points: a triangle (a, b, c) around the z axis and apexes d, e above and below it. The two
/// triangulations of their convex hull are {abcd, abce} and {abde, bcde, cade} (a 2-3 flip apart).
struct Bipyramid {
  PointSet ps;
  std::vector<Tet> two, three;
  explicit Bipyramid(double height) {
    ps.push_back(1, 0, 0);
    ps.push_back(-1, 1, 0);
    ps.push_back(-1, -1, 0);
    ps.push_back(0, 0, height);
    ps.push_back(0, 0, -height);
    two = {positive(ps, {0, 1, 2, 3}), positive(ps, {0, 1, 2, 4})};
    three = {positive(ps, {0, 1, 3, 4}), positive(ps, {1, 2, 3, 4}), positive(ps, {2, 0, 3, 4})};
  }
};

TEST(Checker, NonDelaunayFaceAfterFlip) {
  for (double height : {0.5, 2.0}) {
    const Bipyramid b(height);
    // Which of the two is Delaunay is the oracle's answer (by hand: height 0.5 puts e inside the
    // sphere of abcd, so the three-tetrahedron side; height 2 the two-tetrahedron side).
    const std::size_t delaunay_cells = oracle(b.ps).tets.size();
    ASSERT_TRUE(delaunay_cells == 2 || delaunay_cells == 3);
    EXPECT_EQ(delaunay_cells, height < 1 ? 3u : 2u);
    const auto& good = delaunay_cells == 2 ? b.two : b.three;
    const auto& bad = delaunay_cells == 2 ? b.three : b.two;
    const CheckReport rg = check_mesh(b.ps, good);
    EXPECT_EQ(rg.outcome, Outcome::valid_delaunay) << height;
    expect_all_zero(rg.counts);
    const CheckReport rb = check_mesh(b.ps, bad);
    EXPECT_EQ(rb.outcome, Outcome::valid_not_delaunay) << height;
    // Every interior face of the wrong side is illegal: 1 for the pair, 3 for the triple.
    EXPECT_EQ(rb.counts.non_delaunay_faces, bad.size() == 2 ? 1u : 3u) << height;
    EXPECT_EQ(rb.counts.interior_faces, bad.size() == 2 ? 1u : 3u) << height;
  }
}

TEST(Checker, OverlappingPairOnOneSide) {
  // abcd and abce with d and e on the same side of abc: both positive, sharing face abc, overlapping.
  PointSet ps;
  ps.push_back(0, 0, 0);
  ps.push_back(1, 0, 0);
  ps.push_back(0, 1, 0);
  ps.push_back(0.2, 0.2, 1);
  ps.push_back(0.3, 0.2, 2);
  const std::vector<Tet> tets = {positive(ps, {0, 1, 2, 3}), positive(ps, {0, 1, 2, 4})};
  const CheckReport r = check_mesh(ps, tets);
  EXPECT_EQ(r.outcome, Outcome::invalid);
  EXPECT_EQ(r.counts.overlapping, 1u);
  EXPECT_EQ(r.counts.inverted, 0u);
  EXPECT_EQ(r.counts.flat, 0u);
}

TEST_F(RandomMesh, DuplicatedTetIsCaught) {
  std::size_t hull = 0;
  while (!o.hull_tet[hull]) ++hull;
  std::vector<Tet> tets = o.tets;
  tets.push_back(tets[hull]);
  const CheckReport r = check_mesh(ps, tets);
  EXPECT_EQ(r.outcome, Outcome::invalid);
  // Its hull face(s) pair up with the same orientation; its interior faces now have three tetrahedra.
  EXPECT_GE(r.counts.overlapping, 1u);
  EXPECT_GE(r.counts.overshared_faces, 1u);
  EXPECT_EQ(r.counts.overlapping + r.counts.overshared_faces, 4u);
}

TEST_F(RandomMesh, DoubleCoverIsAWindingError) {
  std::vector<Tet> tets = o.tets;
  tets.insert(tets.end(), o.tets.begin(), o.tets.end());
  const CheckReport r = check_mesh(ps, tets);
  EXPECT_EQ(r.outcome, Outcome::invalid);
  EXPECT_EQ(r.counts.winding_errors, 1u);
}

TEST_F(RandomMesh, RemovedHullTetDentsTheBoundary) {
  // A hull tetrahedron with exactly one hull face whose opposite vertex is interior: removing it
  // leaves a dent with three reflex edges (from the interior vertex), and no vertex lost.
  std::size_t t = 0;
  int face = -1;
  for (; t < o.tets.size(); ++t) {
    int hull_faces = 0;
    for (int f = 0; f < 4; ++f)
      if (o.neighbours[4 * t + f] == no_index) ++hull_faces, face = f;
    if (hull_faces == 1 && !o.on_hull[o.tets[t][face]]) break;
  }
  ASSERT_LT(t, o.tets.size());
  std::vector<Tet> tets = o.tets;
  tets.erase(tets.begin() + static_cast<std::ptrdiff_t>(t));
  CheckReport r = check_mesh(ps, tets);
  EXPECT_EQ(r.outcome, Outcome::invalid);
  EXPECT_EQ(r.counts.nonconvex_boundary_edges, 3u);
  EXPECT_EQ(r.counts.open_boundary_edges, 0u);
  EXPECT_EQ(r.counts.missing_points, 0u);
  // Without the convex-hull requirement (box mode) this is a valid Delaunay mesh of its region.
  CheckOptions box;
  box.require_convex_hull = false;
  r = check_mesh(ps, tets, box);
  EXPECT_EQ(r.outcome, Outcome::valid_delaunay);
  expect_all_zero(r.counts);
}

TEST(Checker, BowtieHasOpenBoundaryEdge) {
  // Two tetrahedra sharing only the edge (0, 1): that edge lies in four boundary faces.
  PointSet ps;
  ps.push_back(0, 0, 0);
  ps.push_back(0, 0, 1);
  ps.push_back(1, 0, 0);
  ps.push_back(0, 1, 0);
  ps.push_back(-1, 0, 0);
  ps.push_back(0, -1, 0);
  const std::vector<Tet> tets = {positive(ps, {0, 1, 2, 3}), positive(ps, {0, 1, 4, 5})};
  CheckReport r = check_mesh(ps, tets);
  EXPECT_EQ(r.outcome, Outcome::invalid);
  EXPECT_EQ(r.counts.open_boundary_edges, 1u);
  CheckOptions box;
  box.require_convex_hull = false;
  r = check_mesh(ps, tets, box);
  EXPECT_EQ(r.outcome, Outcome::valid_delaunay);
}

TEST(Checker, BoxModeMeshIsValidWithoutHull) {
  // The paper's box mode: triangulate the points with 8 far box vertices, then drop every
  // tetrahedron touching a box vertex. The result is Delaunay but need not cover the hull.
  PointSet ps = random_points(300, 11);
  for (int i = 0; i < 8; ++i) ps.push_back(i & 1 ? 10 : -9, i & 2 ? 10 : -9, i & 4 ? 10 : -9);
  const Oracle o = oracle(ps);
  std::vector<Tet> kept;
  std::vector<bool> used(300, false);
  for (const Tet& t : o.tets)
    if (std::all_of(t.begin(), t.end(), [](Index v) { return v < 300; })) {
      kept.push_back(t);
      for (Index v : t) used[v] = true;
    }
  ps.xyz.resize(3 * 300);  // box vertices never appear in output
  const auto lost = static_cast<std::size_t>(std::count(used.begin(), used.end(), false));
  CheckOptions box;
  box.require_convex_hull = false;
  const CheckReport r = check_mesh(ps, kept, box);
  EXPECT_EQ(r.counts.missing_points, lost);
  EXPECT_EQ(r.counts.non_delaunay_faces, 0u);
  EXPECT_EQ(r.counts.winding_errors, 0u);
  EXPECT_EQ(r.outcome, lost == 0 ? Outcome::valid_delaunay : Outcome::invalid);
}

TEST_F(RandomMesh, BadIndicesAreCounted) {
  std::vector<Tet> tets = o.tets;
  tets[3][2] = 200;         // out of range
  tets[8][1] = tets[8][0];  // repeated vertex
  tets[9][3] = no_index;    // out of range
  const CheckReport r = check_mesh(ps, tets);
  EXPECT_EQ(r.outcome, Outcome::invalid);
  EXPECT_EQ(r.counts.bad_tets, 3u);
}

TEST_F(RandomMesh, AsymmetricNeighbours) {
  std::vector<Index> nb = o.neighbours;
  // Point an interior face of tet 0 at another face of the same neighbour: that one entry disagrees
  // with the rebuilt adjacency (and is no longer symmetric: the face it names points elsewhere).
  int f = 0;
  while (nb[f] == no_index) ++f;
  nb[f] = nb[f] ^ 1;  // another face of the same neighbour
  CheckReport r = check_mesh(ps, o.tets, {}, nb);
  EXPECT_EQ(r.outcome, Outcome::invalid);
  EXPECT_EQ(r.counts.asymmetric_neighbours, 1u);

  nb = o.neighbours;
  std::size_t hull_slot = 0;
  while (nb[hull_slot] != no_index) ++hull_slot;
  nb[hull_slot] = 0;  // a boundary face claiming a neighbour
  r = check_mesh(ps, o.tets, {}, nb);
  EXPECT_EQ(r.counts.asymmetric_neighbours, 1u);

  nb.pop_back();  // wrong size
  r = check_mesh(ps, o.tets, {}, nb);
  EXPECT_EQ(r.outcome, Outcome::invalid);
  EXPECT_GT(r.counts.asymmetric_neighbours, 0u);
}

/// The builder's adjacency replaces face matching only when it proves the mesh valid: planted
/// wrong neighbour entries that stay reciprocal, and a double cover whose adjacency is consistent,
/// must be caught and give the report face matching gives (CheckOptions::use_adjacency = false).
TEST_F(RandomMesh, AdjacencyPathGivesTheMatchingReport) {
  // Two interior pairs, (s1, s2) and (s3, s4), rewired as (s1, s4) and (s3, s2): still reciprocal,
  // and each new pair's apexes on opposite sides of its first face, but the paired faces differ.
  const auto apex_side = [&](std::size_t slot) {
    const Tet& t = o.tets[slot / 4];
    std::array<Index, 3> f{};
    for (std::size_t i = 0, k = 0; i < 4; ++i)
      if (i != slot % 4) f[k++] = t[i];
    std::sort(f.begin(), f.end());
    return CGAL::orientation(p3(ps, f[0]), p3(ps, f[1]), p3(ps, f[2]), p3(ps, t[slot % 4]));
  };
  std::vector<Index> swapped = o.neighbours;
  std::size_t s1 = 0;
  while (swapped[s1] == no_index) ++s1;
  const Index s2 = swapped[s1];
  std::size_t s3 = s1 + 1;
  while (swapped[s3] == no_index || swapped[s3] == s1 || s3 == s2 || swapped[s3] / 4 == s2 / 4 ||
         s3 / 4 == s2 / 4 || s3 / 4 == s1 / 4 || apex_side(s3) != apex_side(s1))
    ++s3;
  const Index s4 = swapped[s3];
  swapped[s1] = s4, swapped[s4] = static_cast<Index>(s1);
  swapped[s3] = s2, swapped[s2] = static_cast<Index>(s3);
  // An interior pair both marked boundary: reciprocal (no entry names another), two faces too many
  // on the boundary.
  std::vector<Index> unpaired = o.neighbours;
  unpaired[unpaired[s1]] = no_index;
  unpaired[s1] = no_index;
  // One side of an interior pair marked boundary while the other still names it.
  std::vector<Index> one_sided = o.neighbours;
  one_sided[std::max<Index>(static_cast<Index>(s1), o.neighbours[s1])] = no_index;
  // Two copies of the mesh, each with its own (correct) adjacency: every slot named back by a slot
  // of the same face, yet every face has four tetrahedra or lies twice on the boundary.
  std::vector<Tet> doubled = o.tets;
  doubled.insert(doubled.end(), o.tets.begin(), o.tets.end());
  std::vector<Index> doubled_nb = o.neighbours;
  const Index shift = static_cast<Index>(4 * o.tets.size());
  for (Index x : o.neighbours) doubled_nb.push_back(x == no_index ? no_index : x + shift);
  // Tetrahedra whose faces the pass cannot judge, beside the correct adjacency (it judges faces in
  // the tetrahedron pass): an index far out of range at the apex of a pair's upper slot, which the
  // lower slot's in-sphere test would read (a crash, 96 GB past the points), and an inverted one.
  std::vector<Tet> bad_apex = o.tets;
  const Index upper = o.neighbours[s1] > s1 ? o.neighbours[s1] : static_cast<Index>(s1);
  bad_apex[upper / 4][upper % 4] = no_index - 1;
  std::vector<Tet> inverted = o.tets;
  std::swap(inverted[upper / 4][0], inverted[upper / 4][1]);
  struct Case {
    const char* name;
    std::vector<Tet> tets;
    std::vector<Index> nb;
    Outcome outcome;
  };
  const std::vector<Case> cases{{"correct", o.tets, o.neighbours, Outcome::valid_delaunay},
                                {"bad apex", bad_apex, o.neighbours, Outcome::invalid},
                                {"inverted", inverted, o.neighbours, Outcome::invalid},
                                {"swapped pairs", o.tets, swapped, Outcome::invalid},
                                {"unpaired", o.tets, unpaired, Outcome::invalid},
                                {"one-sided", o.tets, one_sided, Outcome::invalid},
                                {"double cover", doubled, doubled_nb, Outcome::invalid}};
  for (const Case& c : cases) {
    CheckOptions matching;
    matching.use_adjacency = false;
    const CheckReport expected =
        molar::test_support::check_mesh_one_and_two_threads(ps, c.tets, matching, c.nb);
    const CheckReport r = molar::test_support::check_mesh_one_and_two_threads(ps, c.tets, {}, c.nb);
    EXPECT_EQ(r.outcome, c.outcome) << c.name;
    EXPECT_EQ(to_json(r), to_json(expected)) << c.name;
  }
  EXPECT_EQ(check_mesh(ps, o.tets, {}, swapped).counts.asymmetric_neighbours, 4u);
  EXPECT_EQ(check_mesh(ps, o.tets, {}, unpaired).counts.asymmetric_neighbours, 2u);
}

TEST(Checker, EmptyMeshIsInvalid) {
  const PointSet ps = random_points(10, 3);
  const CheckReport r = check_mesh(ps, {});
  EXPECT_EQ(r.outcome, Outcome::invalid);
  EXPECT_EQ(r.counts.missing_points, 10u);
}

TEST_F(RandomMesh, JsonHasEveryCountAndTheOutcome) {
  std::vector<Tet> tets = o.tets;
  std::swap(tets[0][0], tets[0][1]);
  const CheckReport r = check_mesh(ps, tets);
  const nlohmann::json j = to_json(r);
  EXPECT_EQ(j.at("outcome").get<std::string>(), "invalid");
  EXPECT_EQ(j.at("inverted").get<std::size_t>(), 1u);
  EXPECT_EQ(j.at("tetrahedra").get<std::size_t>(), tets.size());
  EXPECT_EQ(j.at("missing_points").get<std::size_t>(), 0u);
  EXPECT_EQ(to_json(r.counts).size() + 1, j.size());
}

TEST_F(RandomMesh, CanonicalTetsAreOrientedBeforeChecking) {
  // Ascending indices (the .tets form) lose the orientation: about half come out inverted.
  std::vector<Tet> canonical = o.tets;
  std::size_t negative = 0;
  for (Tet& t : canonical) {
    std::sort(t.begin(), t.end());
    if (CGAL::orientation(p3(ps, t[0]), p3(ps, t[1]), p3(ps, t[2]), p3(ps, t[3])) == CGAL::NEGATIVE)
      ++negative;
  }
  ASSERT_GT(negative, 0u);
  EXPECT_EQ(check_mesh(ps, canonical).counts.inverted, negative);
  EXPECT_EQ(orient_positively(ps, canonical), negative);
  const CheckReport r = check_mesh(ps, canonical);
  EXPECT_EQ(r.outcome, Outcome::valid_delaunay);
  expect_all_zero(r.counts);
  EXPECT_EQ(orient_positively(ps, canonical), 0u);
}

// Found by fuzzing (tests/regression/checker_folded_boundary_false_valid.xyz): floating/none's mesh
// of 4 sphere points and a 2x2x2 grid of adjacent doubles. Every tetrahedron positive, every face
// matched, the boundary closed, connected and convex across every edge, yet it winds twice around
// two vertices and covers a fifth of the hull. Only the vertex test sees it.
TEST(Checker, BoundaryWindingTwiceAroundAVertexIsNotConvex) {
  PointSet ps;
  for (const auto& p :
       std::vector<std::array<double, 3>>{{-0.96741419506431081, -0.10731921848167349, -0.22933024338833768},
                                          {-0.89055486032342235, -0.042084187784062532, -0.45292489652577661},
                                          {-0.78201991542009064, -0.37495892002134995, 0.49784602055532912},
                                          {-0.53113137130442822, -0.70137647782756896, -0.47536354799928798},
                                          {-0.53113137130442822, -0.70137647782756896, -0.47536354799928793},
                                          {-0.53113137130442822, -0.70137647782756884, -0.47536354799928798},
                                          {-0.53113137130442822, -0.70137647782756884, -0.47536354799928793},
                                          {-0.53113137130442811, -0.70137647782756896, -0.47536354799928798},
                                          {-0.53113137130442811, -0.70137647782756896, -0.47536354799928793},
                                          {-0.16936188375956238, 0.95374457622839803, -0.24837035983451353}})
    ps.push_back(p[0], p[1], p[2]);
  std::vector<Tet> tets = {{0, 1, 3, 5}, {0, 1, 5, 6}, {0, 1, 6, 9}, {0, 2, 3, 4}, {0, 2, 4, 5}, {0, 2, 5, 6},
                           {0, 2, 6, 8}, {0, 3, 4, 5}, {0, 6, 7, 8}, {1, 5, 6, 9}, {1, 5, 7, 9}, {2, 4, 5, 6},
                           {2, 4, 6, 8}, {3, 4, 5, 7}, {4, 5, 6, 7}, {4, 6, 7, 8}, {5, 6, 7, 9}};
  orient_positively(ps, tets);
  const CheckReport r = check_mesh(ps, tets);
  EXPECT_EQ(r.outcome, Outcome::invalid);
  EXPECT_EQ(r.counts.nonconvex_boundary_vertices, 2u);
  EXPECT_EQ(r.counts.nonconvex_boundary_edges, 0u);
  EXPECT_EQ(r.counts.flat + r.counts.inverted + r.counts.overlapping + r.counts.open_boundary_edges +
                r.counts.extra_boundary_components + r.counts.winding_errors,
            0u);
}

}  // namespace

/// A star prism: a pentagram (w0..w4, each 144° on from the last, w1 twice as far out as the
/// others) in the plane z = 0 and a copy w0'..w4' in z = -1, with centres v and v'. Its five wedge prisms (v,
/// wi, wi+1) x [-1, 0] turn twice around the axis v v'. The boundary is the top fan around v, the bottom fan
/// around v' and the vertical quads on the pentagram's edges: closed, connected, convex across every edge
/// (the fans' coplanar neighbours lie on opposite sides of each spoke), every neighbour of a vertex on the
/// inner side of that vertex's faces — and v, v' flat (all their faces in one plane) with their faces turning
/// twice around them. The tetrahedra cover the inner pentagon twice and the star's five spikes once; the
/// winding sample, the centroid of the first tetrahedron, lies in w1's long spike, so the winding test
/// passes. Only an in-plane turning count at the flat vertices sees it.
TEST(Checker, FlatVertexWhoseFacesTurnTwiceIsNotConvex) {
  PointSet ps;
  const double pi = std::acos(-1.0);
  ps.push_back(0, 0, 0);   // v
  ps.push_back(0, 0, -1);  // v'
  for (double z : {0.0, -1.0})
    for (int i = 0; i < 5; ++i) {
      const double a = pi / 2 + i * 4 * pi / 5, radius = i == 1 ? 2000 : 1000;
      ps.push_back(std::round(radius * std::cos(a)), std::round(radius * std::sin(a)), z);
    }
  const Index v = 0, vb = 1;
  const auto w = [](int i) { return static_cast<Index>(2 + i % 5); };
  const auto wb = [](int i) { return static_cast<Index>(7 + i % 5); };
  // Prism (A, B, C) x (A', B', C') as ABCA', BCA'B', CA'B'C': each spoke quad (v, wi, wi', v') gets
  // the diagonal (v', wi) from both prisms that share it. The spike tetrahedra come first.
  std::vector<Tet> tets;
  for (int i = 0; i < 5; ++i) tets.push_back({w(i + 1), vb, wb(i), wb(i + 1)});
  for (int i = 0; i < 5; ++i) {
    tets.push_back({v, w(i), w(i + 1), vb});
    tets.push_back({w(i), w(i + 1), vb, wb(i)});
  }
  orient_positively(ps, tets);
  for (unsigned threads : {1u, 2u, 3u}) {
    CheckOptions o;
    o.threads = threads;
    const CheckReport r = check_mesh(ps, tets, o);
    EXPECT_EQ(r.outcome, Outcome::invalid) << threads;
    EXPECT_EQ(r.counts.nonconvex_boundary_vertices, 2u) << threads;  // v and v'
    EXPECT_EQ(r.counts.boundary_faces, 20u) << threads;
    molar::test_support::expect_no_violations(r.counts,
                                              {"nonconvex_boundary_vertices", "non_delaunay_faces"});
  }
}

// Every count and the outcome are the same for every thread count, on valid meshes and on meshes
// broken in each way the tests above break them (threads split the tetrahedra, the face buckets
// and the winding pass into ranges; more threads than tetrahedra leave some ranges empty).
TEST_F(RandomMesh, ReportIsTheSameForEveryThreadCount) {
  std::vector<std::vector<Tet>> meshes{o.tets};
  meshes.push_back(o.tets);
  std::swap(meshes.back()[5][0], meshes.back()[5][1]);  // inverted
  meshes.push_back(o.tets);
  meshes.back().insert(meshes.back().end(), o.tets.begin(), o.tets.end());  // double cover
  meshes.push_back(o.tets);
  meshes.back().erase(meshes.back().begin() + 40, meshes.back().begin() + 60);  // holes
  meshes.push_back(o.tets);
  meshes.back()[3][2] = 500;  // bad index
  meshes.push_back({o.tets.begin(), o.tets.begin() + 3});
  for (const auto& tets : meshes) {
    CheckOptions one;
    one.threads = 1;
    const nlohmann::json expected = to_json(
        check_mesh(ps, tets, one, tets.size() == o.tets.size() ? o.neighbours : std::vector<Index>{}));
    for (unsigned threads : {2u, 3u, 5u, 16u}) {
      CheckOptions many;
      many.threads = threads;
      EXPECT_EQ(to_json(check_mesh(ps, tets, many,
                                   tets.size() == o.tets.size() ? o.neighbours : std::vector<Index>{})),
                expected)
          << threads << " threads, " << tets.size() << " tetrahedra";
    }
  }
}

// The boundary surface's passes on threads (edges bucketed and judged on ranges, vertices on ranges):
// a hull-heavy mesh (1500 points on a sphere, 300 inside) with hull tetrahedra removed all over it, so
// that open, reflex and non-convex vertex counts fall into every thread's range; the report is the one
// of one thread for every count, with and without the builder's adjacency.
TEST(Checker, BoundaryPassesGiveTheSameReportOnEveryThreadCount) {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> unit(-0.5, 0.5);
  PointSet ps;
  for (int i = 0; i < 1500; ++i) {
    const double x = normal(rng), y = normal(rng), z = normal(rng), l = std::sqrt(x * x + y * y + z * z);
    ps.push_back(x / l, y / l, z / l);
  }
  for (int i = 0; i < 300; ++i) ps.push_back(unit(rng), unit(rng), unit(rng));
  const Oracle o = oracle(ps);
  std::vector<std::vector<Tet>> meshes{o.tets};
  std::vector<Tet> dented;
  for (std::size_t t = 0; t < o.tets.size(); ++t) {
    int hull_faces = 0;
    for (int f = 0; f < 4; ++f) hull_faces += o.neighbours[4 * t + f] == no_index;
    if (!(hull_faces > 0 && t % 37 == 0)) dented.push_back(o.tets[t]);
  }
  meshes.push_back(dented);
  std::vector<Tet> bowtie = o.tets;  // a second copy of some hull tetrahedra: overshared, open edges
  for (std::size_t t = 0; t < o.tets.size(); t += 101) bowtie.push_back(o.tets[t]);
  meshes.push_back(bowtie);
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    const std::vector<Tet>& tets = meshes[m];
    const std::vector<Index> nb = m == 0 ? o.neighbours : std::vector<Index>{};
    CheckOptions one;
    one.threads = 1;
    const CheckReport first = check_mesh(ps, tets, one, nb);
    if (m == 0) {
      EXPECT_EQ(first.outcome, Outcome::valid_delaunay);
    }
    if (m == 1) {
      EXPECT_GT(first.counts.nonconvex_boundary_edges, 10u);
      EXPECT_GT(first.counts.nonconvex_boundary_vertices, 10u);
    }
    if (m == 2) {
      EXPECT_GT(first.counts.open_boundary_edges, 0u);
    }
    for (unsigned threads : {2u, 3u, 5u, 16u}) {
      CheckOptions many;
      many.threads = threads;
      EXPECT_EQ(to_json(check_mesh(ps, tets, many, nb)), to_json(first))
          << "mesh " << m << ", " << threads << " threads";
    }
  }
}
