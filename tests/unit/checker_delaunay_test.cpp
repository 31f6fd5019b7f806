// The checker's empty-sphere test, face by face: meshes with a known number of non-Delaunay interior
// faces, that face placed at every local face index 0–3 of both of its tetrahedra and with either
// tetrahedron first in the array, so a checker that skips the in-sphere test for one local face
// index (or one side of the pair) miscounts. The expected counts come from the construction and
// from an independent brute force (tests/support/mesh_flips.hpp: own face map, GMP signs).
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "cgal_oracle.hpp"
#include "check_counts.hpp"
#include "mesh_flips.hpp"
#include "molar/triangulation/checker.hpp"

namespace {

using namespace molar::triangulation;
using namespace molar::test_support;

/// Structure only: duplicates, neighbour symmetry and Delaunay faces are what these tests vary.
void expect_valid_structure(const CheckCounts& c) {
  expect_no_violations(c, {"duplicates", "asymmetric_neighbours", "non_delaunay_faces"});
}

/// The Delaunay triangulation of `ps` by CGAL, each tetrahedron positively oriented by GMP.
std::vector<Tet> delaunay(const PointSet& ps) {
  std::vector<Tet> tets = cgal_delaunay(ps);
  for (Tet& t : tets) t = oriented(ps, t);
  return tets;
}

PointSet random_points(std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  PointSet ps;
  for (std::size_t i = 0; i < n; ++i) ps.push_back(u(rng), u(rng), u(rng));
  return ps;
}

TEST(CheckerDelaunay, TwoTetBipyramidAtEveryLocalFaceIndex) {
  // Triangle a, b, c around the z axis, apexes d = (0, 0, 0.5) and e = (0, 0, −0.5). The circumsphere
  // of abcd: centre (0, 0, z0) with 1 + z0² = (0.5 − z0)² (from a and d), z0 = −0.75, radius² =
  // 1.5625; e is at distance 0.25 from the centre, strictly inside. So the pair {abcd, abce} has one
  // interior face (abc), and it is not locally Delaunay; every other face is on the hull.
  PointSet ps;
  ps.push_back(1, 0, 0);
  ps.push_back(-1, 1, 0);
  ps.push_back(-1, -1, 0);
  ps.push_back(0, 0, 0.5);
  ps.push_back(0, 0, -0.5);
  const Tet abcd = oriented(ps, {0, 1, 2, 3}), abce = oriented(ps, {0, 1, 2, 4});
  int cases = 0;
  for (int k1 = 0; k1 < 4; ++k1)
    for (int k2 = 0; k2 < 4; ++k2)
      for (bool swap_order : {false, true}) {
        std::vector<Tet> tets = {with_vertex_at(abcd, 3, k1), with_vertex_at(abce, 4, k2)};
        ASSERT_EQ(tets[0][k1], 3u);
        ASSERT_EQ(tets[1][k2], 4u);
        if (swap_order) std::swap(tets[0], tets[1]);
        const CheckReport r = check_mesh(ps, tets);
        EXPECT_EQ(r.outcome, Outcome::valid_not_delaunay) << k1 << " " << k2 << " " << swap_order;
        EXPECT_EQ(r.counts.interior_faces, 1u);
        EXPECT_EQ(r.counts.non_delaunay_faces, 1u)
            << "face abc at index " << k1 << " of abcd, " << k2 << " of abce, abce first: " << swap_order;
        expect_valid_structure(r.counts);
        ++cases;
      }
  EXPECT_EQ(cases, 32);
}

TEST(CheckerDelaunay, EveryRelabellingOfTheBipyramidCountsTheSame) {
  // The same pair under all 12 × 12 orientation-keeping relabellings of its two tetrahedra: the count
  // is a property of the mesh, not of the vertex order within a tetrahedron.
  PointSet ps;
  ps.push_back(1, 0, 0);
  ps.push_back(-1, 1, 0);
  ps.push_back(-1, -1, 0);
  ps.push_back(0, 0, 0.5);
  ps.push_back(0, 0, -0.5);
  const Tet abcd = oriented(ps, {0, 1, 2, 3}), abce = oriented(ps, {0, 1, 2, 4});
  for (const auto& p1 : even_permutations())
    for (const auto& p2 : even_permutations()) {
      const std::vector<Tet> tets = {permuted(abcd, p1), permuted(abce, p2)};
      EXPECT_EQ(check_mesh(ps, tets).counts.non_delaunay_faces, 1u);
    }
}

/// A 200-point Delaunay mesh with one 3-2 flip applied where the flip breaks exactly one face: the
/// new face abc (its apexes d, e are strictly inside each other's spheres, because the three
/// tetrahedra around d–e were the Delaunay side of the bipyramid) and none of the bipyramid's six
/// outer faces. Which flip qualifies is found by the brute force; the test then asserts it.
struct OneFlippedEdge : ::testing::Test {
  PointSet ps = random_points(200, 5);
  std::vector<Tet> tets;
  Flip flip{};
  void SetUp() override {
    const std::vector<Tet> base = delaunay(ps);
    ASSERT_EQ(brute_force_delaunay(ps, base).non_delaunay_faces, 0u);
    for (const auto& [d, e] : edges_of(base)) {
      std::vector<Tet> t = base;
      const auto f = flip32(ps, t, d, e);
      if (f && brute_force_delaunay(ps, t).non_delaunay_faces == 1) {
        tets = std::move(t);
        flip = *f;
        return;
      }
    }
    FAIL() << "no 3-2 flip breaks exactly one face";
  }
};

TEST_F(OneFlippedEdge, FlippedFaceAtEveryLocalIndex) {
  const std::size_t n = tets.size();
  const BruteDelaunay brute = brute_force_delaunay(ps, tets);
  ASSERT_TRUE(brute.symmetric);
  for (int k1 = 0; k1 < 4; ++k1)
    for (int k2 = 0; k2 < 4; ++k2)
      for (bool swap_order : {false, true}) {
        std::vector<Tet> t = tets;
        // The two new tetrahedra, abcd and abce: the face abc opposite d sits at k1, opposite e at k2.
        t[n - 2] = with_vertex_at(t[n - 2], flip.d, k1);
        t[n - 1] = with_vertex_at(t[n - 1], flip.e, k2);
        ASSERT_EQ(t[n - 2][k1], flip.d);
        ASSERT_EQ(t[n - 1][k2], flip.e);
        if (swap_order) std::swap(t[n - 2], t[n - 1]);
        // Also move the pair to the front of the array: the checker's slot order must not matter.
        std::rotate(t.begin(), t.end() - 2, t.end());
        const CheckReport r = check_mesh(ps, t);
        EXPECT_EQ(r.outcome, Outcome::valid_not_delaunay);
        EXPECT_EQ(r.counts.non_delaunay_faces, 1u) << k1 << " " << k2 << " " << swap_order;
        EXPECT_EQ(r.counts.interior_faces, brute.interior_faces);
        expect_valid_structure(r.counts);
      }
}

TEST_F(OneFlippedEdge, FlippingBackRestoresDelaunay) {
  // The 2-3 flip of the face abc undoes the 3-2 flip: three non-Delaunay-free tetrahedra again.
  const std::size_t n = tets.size();
  std::size_t t1 = n - 2, t2 = n - 1;
  int f1 = static_cast<int>(std::find(tets[t1].begin(), tets[t1].end(), flip.d) - tets[t1].begin());
  int f2 = static_cast<int>(std::find(tets[t2].begin(), tets[t2].end(), flip.e) - tets[t2].begin());
  ASSERT_TRUE(flip23(ps, tets, t1, f1, t2, f2));
  const CheckReport r = check_mesh(ps, tets);
  EXPECT_EQ(r.outcome, Outcome::valid_delaunay);
  EXPECT_EQ(r.counts.non_delaunay_faces, 0u);
  EXPECT_EQ(molar::io::canonical_tets(tets), cgal_delaunay(ps));
}

TEST(CheckerDelaunay, TwoThreeFlipBreaksItsThreeNewFaces) {
  // A 2-3 flip of a Delaunay face: the three new interior faces (ade, bde, cde) are all non-Delaunay
  // (the lifted bipyramid's upper side). Choose one whose outer faces stay Delaunay, then put the
  // vertex opposite ade — b, in abde — at every index k of its tetrahedron.
  const PointSet ps = random_points(200, 9);
  const std::vector<Tet> base = delaunay(ps);
  std::vector<Tet> tets;
  Flip flip{};
  for (const auto& [key, slots] : face_map(base)) {
    if (slots.size() != 2) continue;
    std::vector<Tet> t = base;
    const auto f = flip23(ps, t, slots[0].first, slots[0].second, slots[1].first, slots[1].second);
    if (f && brute_force_delaunay(ps, t).non_delaunay_faces == 3) {
      tets = std::move(t);
      flip = *f;
      break;
    }
  }
  ASSERT_FALSE(tets.empty()) << "no 2-3 flip breaks exactly its three faces";
  const std::size_t first = flip.first_new;
  for (int k = 0; k < 4; ++k) {
    std::vector<Tet> t = tets;
    // Tetrahedra abde, bcde, cade: in each, the vertex opposite its first new face goes to index k.
    t[first] = with_vertex_at(t[first], flip.b, k);          // face ade
    t[first + 1] = with_vertex_at(t[first + 1], flip.c, k);  // face bde
    t[first + 2] = with_vertex_at(t[first + 2], flip.a, k);  // face cde
    const CheckReport r = check_mesh(ps, t);
    EXPECT_EQ(r.outcome, Outcome::valid_not_delaunay);
    EXPECT_EQ(r.counts.non_delaunay_faces, 3u) << k;
    expect_valid_structure(r.counts);
  }
}

}  // namespace
