#pragma once
/// \file coplanar.hpp
/// Predicates on coplanar 3D points, built from a backend's 2D predicates. They are needed only
/// where a 3D orientation is exactly zero: a point in the plane of a convex-hull face (the ghost
/// cells of an infinite-vertex triangulation).
///
/// `coplanar_orientation(p, q, r)` follows CGAL's rule (kernel_ftC3.h): the orient2d of the first
/// projection — on (x,y), then (y,z), then (x,z) — in which p, q, r are not collinear. For all
/// triples of one plane the same projection is chosen, so the signs are coherent within the plane.
#include "molar/predicates/sign.hpp"

namespace molar::predicates {

/// The projection axes (i, j) in CGAL's order: (0,1), (1,2), (0,2).
inline constexpr int projection_axes[3][2] = {{0, 1}, {1, 2}, {0, 2}};

template <class B>
Sign projected_orient2d(const double* p, const double* q, const double* r, int projection) {
  const int i = projection_axes[projection][0], j = projection_axes[projection][1];
  const double p2[2] = {p[i], p[j]}, q2[2] = {q[i], q[j]}, r2[2] = {r[i], r[j]};
  return B::orient2d(p2, q2, r2);
}

/// Sign of CGAL's coplanar_orientation(p, q, r); zero only for collinear points. `projection`
/// receives the projection used (the first non-degenerate one, or 2).
template <class B>
Sign coplanar_orientation(const double* p, const double* q, const double* r, int* projection = nullptr) {
  for (int k = 0; k < 3; ++k) {
    const Sign s = projected_orient2d<B>(p, q, r, k);
    if (s != Sign::zero || k == 2) {
      if (projection) *projection = k;
      return s;
    }
  }
  return Sign::zero;
}

/// Positive when d lies strictly inside the circle through the coplanar, non-collinear a, b, c,
/// negative outside, zero on it; independent of the order of a, b, c.
template <class B>
Sign coplanar_side_of_circle(const double* a, const double* b, const double* c, const double* d) {
  int k = 0;
  const Sign o = coplanar_orientation<B>(a, b, c, &k);
  return o * B::lifted_incircle(a, b, c, d, projection_axes[k][0], projection_axes[k][1]);
}

}  // namespace molar::predicates
