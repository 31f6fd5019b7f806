// The symbolic tie rule (degeneracy/symbolic.hpp) on cases computed by hand, so that a wrong order
// of the perturbation (for instance the lexicographic ranks reversed, which CGAL comparisons catch
// only where a CGAL run is at hand) or a wrong sign fails here without CGAL.
//
// The rule (Devillers & Teillaud 2011, §3; symbolic.hpp): point q is lifted by ε^(n − rank(q)), rank
// the lexicographic (x, y, z) order, so the lexicographically largest point is perturbed most and
// its coefficient is the first of the expansion in ε. For sphere_tie(p0, p1, p2, p3, p) with
// (p0..p3) positively oriented and p on their sphere: take the five points from the largest down;
// if the largest is p itself, its own lift moves it off the paraboloid upwards: outside (no
// conflict); otherwise the coefficient of that point p_k is orient3d of the tetrahedron with p_k
// replaced by p, and a non-zero one decides (positive = conflict); a zero one passes to the next
// largest point. For circle_tie(p0, p1, p2, p) with p on the circle of the coplanar face: the
// same with coplanar orientations, multiplied by the face's own coplanar orientation.
//
// Orientations below are worked out by hand: orient3d(a, b, c, d) = det[b − a, c − a, d − a] and
// the coplanar orientation of points in z = 0 is orient2d on (x, y) = det[b − a, c − a] (sign.hpp,
// coplanar.hpp); for points in x = 0 the (x, y) projection is collinear and (y, z) is used.
#include <gtest/gtest.h>

#include "molar/degeneracy/symbolic.hpp"
#include "molar/predicates/backends.hpp"

namespace {

using molar::degeneracy::SymbolicStrategy;

struct P {
  double x[3];
};

template <class B>
bool sphere(const P& p0, const P& p1, const P& p2, const P& p3, const P& p) {
  // Preconditions of the hook, checked by the exact backend: positive tetrahedron, p on its sphere.
  EXPECT_EQ(molar::predicates::Exact::orient3d(p0.x, p1.x, p2.x, p3.x), molar::predicates::Sign::positive);
  EXPECT_EQ(molar::predicates::Exact::insphere(p0.x, p1.x, p2.x, p3.x, p.x), molar::predicates::Sign::zero);
  SymbolicStrategy s;
  const bool conflict = s.template sphere_tie<B>(p0.x, p1.x, p2.x, p3.x, p.x);
  EXPECT_EQ(s.sphere_ties, 1u);
  EXPECT_EQ(s.unresolved_ties, 0u);
  return conflict;
}

template <class B>
bool circle(const P& p0, const P& p1, const P& p2, const P& p) {
  SymbolicStrategy s;
  const bool conflict = s.template circle_tie<B>(p0.x, p1.x, p2.x, p.x);
  EXPECT_EQ(s.circle_ties, 1u);
  return conflict;
}

template <class B>
void sphere_cases() {
  // All eight corners of the unit cube lie on one sphere (centre (½, ½, ½), radius² ¾). Ranks, least
  // to largest, of the corners used: 000 < 001 < 010 < 011 < 100 < 101 < 110 < 111 (xyz digits).

  // (a) T = (000, 001, 101, 011), orient3d = det[(0,0,1), (1,0,1), (0,1,1)] = 1 > 0; p = 110.
  // Order: 000 < 001 < 011 < 101 < 110 = p. The largest is the query: outside.
  // (With the ranks reversed, 000 = p0 would lead, coefficient orient3d(p, p1, p2, p3) = +1: a conflict.)
  EXPECT_FALSE(sphere<B>({0, 0, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 0}));

  // (b) T = (000, 001, 101, 110), orient3d = det[(0,0,1), (1,0,1), (1,1,0)] = 1 > 0; p = 011.
  // Order: 000 < 001 < 011 = p < 101 < 110 = p3. Coefficient of p3: orient3d(p0, p1, p2, p) =
  // det[(0,0,1), (1,0,1), (0,1,1)] = +1: conflict. (Reversed: p0 first, orient3d(p, p1, p2, p3) =
  // det[(0,-1,0), (1,-1,0), (1,0,-1)] = −1: no conflict.)
  EXPECT_TRUE(sphere<B>({0, 0, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 0}, {0, 1, 1}));

  // (c) T = (000, 011, 101, 110), the regular tetrahedron of the cube, orient3d = det[(0,1,1),
  // (1,0,1), (1,1,0)] = 2 > 0; p = 001. Order: 000 < 001 = p < 011 < 101 < 110 = p3. Coefficient of
  // p3: orient3d(p0, p1, p2, p) = det[(0,1,1), (1,0,1), (0,0,1)] = −1: no conflict. (Reversed: p0
  // first, orient3d(p, p1, p2, p3) = det[(0,1,0), (1,0,0), (1,1,-1)] = +1: a conflict.)
  EXPECT_FALSE(sphere<B>({0, 0, 0}, {0, 1, 1}, {1, 0, 1}, {1, 1, 0}, {0, 0, 1}));

  // (d) Two coefficients: T = (000, 001, 100, 011), orient3d = det[(0,0,1), (1,0,0), (0,1,1)] = 1 > 0;
  // p = 010. Order: 000 < 001 < 010 = p < 011 = p3 < 100 = p2. Coefficient of p2: orient3d(p0, p1, p,
  // p3) = 0 (000, 001, 010, 011 all have x = 0). Next, p3: orient3d(p0, p1, p2, p) =
  // det[(0,0,1), (1,0,0), (0,1,0)] = +1: conflict. A rule that stops after one coefficient fails.
  EXPECT_TRUE(sphere<B>({0, 0, 0}, {0, 0, 1}, {1, 0, 0}, {0, 1, 1}, {0, 1, 0}));
}

template <class B>
void circle_cases() {
  // Points of the circle x² + y² = 25 in z = 0; ranks: (−4, 3) < (0, 5) < (3, 4) < (5, 0).

  // (e) Face (5,0), (3,4), (0,5), local = det[(−2,4), (−5,5)] = 10 > 0; p = (−4,3). The largest is
  // p0 = (5,0); its coefficient orient2d(p, p1, p2) = det[(7,1), (4,2)] = 10, times local > 0:
  // conflict. (Reversed: p leads: no conflict.)
  EXPECT_TRUE(circle<B>({5, 0, 0}, {3, 4, 0}, {0, 5, 0}, {-4, 3, 0}));

  // (f) Face (5,0), (3,4), (−4,3), local = det[(−2,4), (−9,3)] = 30 > 0; p = (0,5). Largest p0:
  // orient2d(p, p1, p2) = det[(3,−1), (−4,−2)] = −10: no conflict. (Reversed: p2 = (−4,3) leads,
  // orient2d(p0, p1, p) = det[(−2,4), (−5,5)] = +10: a conflict.)
  EXPECT_FALSE(circle<B>({5, 0, 0}, {3, 4, 0}, {-4, 3, 0}, {0, 5, 0}));

  // (g) Face (3,4), (5,0), (0,5), local = det[(2,−4), (−3,1)] = −10 < 0; p = (−4,3). Largest p1 =
  // (5,0): orient2d(p0, p, p2) = det[(−7,−1), (−3,1)] = −10, times local > 0: conflict.
  EXPECT_TRUE(circle<B>({3, 4, 0}, {5, 0, 0}, {0, 5, 0}, {-4, 3, 0}));

  // (h) Face (0,5), (−4,3), (5,0), local = det[(−4,−2), (5,−5)] = 30 > 0; p = (3,4). Largest p2 =
  // (5,0): orient2d(p0, p1, p) = det[(−4,−2), (3,−1)] = 10: conflict. (Reversed: p1 = (−4,3) leads,
  // orient2d(p0, p, p2) = det[(3,−1), (5,−5)] = −10: no conflict.)
  EXPECT_TRUE(circle<B>({0, 5, 0}, {-4, 3, 0}, {5, 0, 0}, {3, 4, 0}));

  // (i) Face (−4,3), (0,5), (3,4); p = (5,0) is the largest: outside. (Reversed: p0 leads,
  // orient2d(p, p1, p2) = det[(−5,5), (−2,4)] = −10, local = det[(4,2), (7,1)] = −10: a conflict.)
  EXPECT_FALSE(circle<B>({-4, 3, 0}, {0, 5, 0}, {3, 4, 0}, {5, 0, 0}));

  // (j) Case (e) in the plane x = 0, (x, y, z) → (0, x, y): the (x, y) projection is collinear, so
  // the coplanar orientations are taken on (y, z) with the same values, and the ranks (x ties,
  // then y) are the same: conflict.
  EXPECT_TRUE(circle<B>({0, 5, 0}, {0, 3, 4}, {0, 0, 5}, {0, -4, 3}));
}

TEST(SymbolicTies, SphereTieByHand) {
  sphere_cases<molar::predicates::Exact>();
  sphere_cases<molar::predicates::Adaptive>();
  sphere_cases<molar::predicates::Cgal>();
}

TEST(SymbolicTies, CircleTieByHand) {
  circle_cases<molar::predicates::Exact>();
  circle_cases<molar::predicates::Adaptive>();
  circle_cases<molar::predicates::Cgal>();
}

}  // namespace
