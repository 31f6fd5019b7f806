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
/// Branch-free: on a grid most ties have equal x or y, and the usual cascade of branches
/// mispredicted (the insertion sort of five points it served was 13% of a 1M grid build, perf).
inline bool lexicographically_less(const double* a, const double* b) noexcept {
  return (a[0] < b[0]) | ((a[0] == b[0]) & ((a[1] < b[1]) | ((a[1] == b[1]) & (a[2] < b[2]))));
}

/// Index of the lexicographically largest of `pts` whose bit in `taken` is clear: the next
/// coefficient of the expansion (largest point first). Of equal points the last, where a stable
/// ascending sort would put it (only an inexact backend can bring equal points to a tie).
template <int n>
int largest_remaining(const double* const (&pts)[n], unsigned taken) noexcept {
  int m = -1;
  for (int i = 0; i < n; ++i) {
    if (taken >> i & 1u) continue;
    if (m < 0 || !lexicographically_less(pts[i], pts[m])) m = i;
  }
  return m;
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
    unsigned taken = 0;
    for (int k = 0; k < 2; ++k) {
      // The coefficient of the largest remaining point: if it is the query, its lifted term alone
      // decides, and it places p outside; otherwise it is the orientation with that point replaced
      // by the query.
      const int m = largest_remaining(pts, taken);
      if (m == 4) return false;
      const double* q[4] = {p0, p1, p2, p3};
      q[m] = p;
      const Sign o = B::orient3d(q[0], q[1], q[2], q[3]);
      if (o != Sign::zero) return o == Sign::positive;
      taken |= 1u << m;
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
    const Sign local = coplanar_orientation<B>(p0, p1, p2);
    unsigned taken = 0;
    for (int k = 0; k < 3; ++k) {
      const int m = largest_remaining(pts, taken);
      if (m == 3) return false;
      const double* q[3] = {p0, p1, p2};
      q[m] = p;
      const Sign o = coplanar_orientation<B>(q[0], q[1], q[2]);
      if (o != Sign::zero) return o * local == Sign::positive;
      taken |= 1u << m;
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
