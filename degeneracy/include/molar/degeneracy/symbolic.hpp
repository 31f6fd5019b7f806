#pragma once
/// \file symbolic.hpp
/// `symbolic`: symbolic perturbation after Devillers and Teillaud, "Perturbations for Delaunay and
/// weighted Delaunay 3D triangulations" (CGTA 44(3), 2011), the rule CGAL's
/// Delaunay_triangulation_3 applies (read from its installed header: side_of_oriented_sphere and
/// coplanar_side_of_bounded_circle with `perturb = true`).
///
/// Each point p_i is lifted with a perturbation ε^(n − rank(p_i)) where rank is the lexicographic
/// (x, y, z) order of the points, so the lexicographically largest point is perturbed most. When the
/// exact in-sphere determinant is zero, the sign of the perturbed determinant is the sign of the
/// first non-vanishing coefficient of its expansion in ε. Those coefficients are, in order of the
/// points from largest to smallest, the orientation of the tetrahedron with that point replaced by
/// the query — so the tie is decided by orientation tests, and two of them always suffice for five
/// points with the first four non-coplanar (paper, §3). Hence the triangulation is the unique
/// Delaunay triangulation of the perturbed points for any input that is not all coplanar, and is
/// identical to CGAL's whatever the insertion order.
///
/// For a query in the plane of a convex-hull face and on its circumcircle (a ghost cell), the same
/// rule in one dimension less uses coplanar orientations and three coefficients.
///
/// Only meaningful with an exact backend: with `floating` the zero it is asked to break may not be
/// a true zero, and nothing is guaranteed.
#include <algorithm>
#include <cstdint>
#include <nlohmann/json.hpp>

#include "molar/degeneracy/cure_support.hpp"
#include "molar/predicates/coplanar.hpp"
#include "molar/triangulation/strategy.hpp"

namespace molar::degeneracy {

/// Lexicographic order of coordinates: the perturbation's ranking (CGAL's Perturbation_order).
inline bool lexicographically_less(const double* a, const double* b) noexcept {
  if (a[0] != b[0]) return a[0] < b[0];
  if (a[1] != b[1]) return a[1] < b[1];
  return a[2] < b[2];
}

struct SymbolicStrategy : triangulation::StrategyBase {
  static constexpr const char* name = "symbolic";
  static constexpr const char* description =
      "symbolic perturbation (Devillers-Teillaud 2011, CGAL's rule): the unique Delaunay triangulation";
  std::uint64_t sphere_ties = 0;
  std::uint64_t circle_ties = 0;
  std::uint64_t unresolved_ties = 0;  ///< ties no coefficient decided (impossible with exact input)

  /// Perturbed in-sphere for cospherical p0..p3, p with p0..p3 positively oriented: is p in conflict?
  template <class B>
  bool sphere_tie(const double* p0, const double* p1, const double* p2, const double* p3, const double* p) {
    using predicates::Sign;
    ++sphere_ties;
    const double* pts[5] = {p0, p1, p2, p3, p};
    std::sort(pts, pts + 5, lexicographically_less);
    for (int i = 4; i > 2; --i) {
      // The coefficient of the largest remaining point: if it is the query, its lifted term alone
      // decides, and it places p outside.
      if (pts[i] == p) return false;
      Sign o = Sign::zero;
      if (pts[i] == p3)
        o = B::orient3d(p0, p1, p2, p);
      else if (pts[i] == p2)
        o = B::orient3d(p0, p1, p, p3);
      else if (pts[i] == p1)
        o = B::orient3d(p0, p, p2, p3);
      else if (pts[i] == p0)
        o = B::orient3d(p, p1, p2, p3);
      if (o != Sign::zero) return o == Sign::positive;
    }
    ++unresolved_ties;
    return false;
  }

  /// Perturbed in-circle for p coplanar with the hull face (p0, p1, p2) and on its circumcircle.
  template <class B>
  bool circle_tie(const double* p0, const double* p1, const double* p2, const double* p) {
    using predicates::coplanar_orientation;
    using predicates::Sign;
    ++circle_ties;
    const double* pts[4] = {p0, p1, p2, p};
    std::sort(pts, pts + 4, lexicographically_less);
    const Sign local = coplanar_orientation<B>(p0, p1, p2);
    for (int i = 3; i > 0; --i) {
      if (pts[i] == p) return false;
      Sign o = Sign::zero;
      if (pts[i] == p2)
        o = coplanar_orientation<B>(p0, p1, p);
      else if (pts[i] == p1)
        o = coplanar_orientation<B>(p0, p, p2);
      else if (pts[i] == p0)
        o = coplanar_orientation<B>(p, p1, p2);
      if (o != Sign::zero) return o * local == Sign::positive;
    }
    // Only the query's own coefficient is left; it is −local (CGAL's final case).
    return -local == Sign::positive;
  }

  bool accept(const triangulation::CavityView&) const noexcept { return true; }

  /// A parallel worker's counters (watson.hpp): the ties are decided by coordinates alone, so the
  /// result does not depend on the insertion order and the core may insert in parallel.
  void merge(const SymbolicStrategy& o) noexcept {
    sphere_ties += o.sphere_ties;
    circle_ties += o.circle_ties;
    unresolved_ties += o.unresolved_ties;
  }

  nlohmann::json stats() const {
    auto j = cure::table_columns(name, {.sphere_ties = sphere_ties, .circle_ties = circle_ties});
    j["unresolved_ties"] = unresolved_ties;
    return j;
  }
};

}  // namespace molar::degeneracy
