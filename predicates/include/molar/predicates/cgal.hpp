#pragma once
/// \file cgal.hpp
/// `cgal`: CGAL's Exact_predicates_inexact_constructions_kernel (Epick) predicates as a peer
/// backend. Epick answers with a static floating-point filter, then interval arithmetic, then exact
/// arithmetic; which of these answered is internal to CGAL, so statistics count calls and zeros in
/// one stage ("epick").
///
/// Sign mapping: CGAL's `orientation` and `side_of_oriented_sphere` already use molar's conventions
/// (sign.hpp): POSITIVE orientation = det[q−p, r−p, s−p] > 0; ON_POSITIVE_SIDE = inside the sphere of a
/// positively oriented tetrahedron. 2D: `orientation` and `side_of_oriented_circle` likewise.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include "molar/predicates/sign.hpp"
#include "molar/predicates/stats.hpp"

namespace molar::predicates {

struct Cgal {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  using P2 = Kernel::Point_2;
  using P3 = Kernel::Point_3;

  static constexpr std::string_view name = "cgal";
  static constexpr std::string_view description =
      "CGAL's Epick filtered predicates (interval filter, exact fallback): the reference";
  static constexpr bool is_exact = true;
  static constexpr StageNames stage_names{{"epick"}, 1};

  /// This thread's counts (stats.hpp).
  static PredicateStats& stats() noexcept {
    static thread_local PredicateStats s;
    return s;
  }

  static P2 p2(const double* a) { return P2(a[0], a[1]); }
  static P3 p3(const double* a) { return P3(a[0], a[1], a[2]); }
  static Sign from(int s) { return s > 0 ? Sign::positive : (s < 0 ? Sign::negative : Sign::zero); }

  static Sign orient2d(const double* a, const double* b, const double* c) {
    const Sign s = from(CGAL::orientation(p2(a), p2(b), p2(c)));
    record(stats(), Predicate::orient2d, 0, s);
    return s;
  }
  static Sign incircle(const double* a, const double* b, const double* c, const double* d) {
    const Sign s = from(CGAL::side_of_oriented_circle(p2(a), p2(b), p2(c), p2(d)));
    record(stats(), Predicate::incircle, 0, s);
    return s;
  }
  static Sign orient3d(const double* a, const double* b, const double* c, const double* d) {
    const Sign s = from(CGAL::orientation(p3(a), p3(b), p3(c), p3(d)));
    record(stats(), Predicate::orient3d, 0, s);
    return s;
  }
  static Sign insphere(const double* a, const double* b, const double* c, const double* d, const double* e) {
    const Sign s = from(CGAL::side_of_oriented_sphere(p3(a), p3(b), p3(c), p3(d), p3(e)));
    record(stats(), Predicate::insphere, 0, s);
    return s;
  }
  /// Coplanar in-circle through CGAL's own predicate; (i, j) only fix the sign convention shared
  /// with the other backends: the result is multiplied by the projected orientation of a, b, c.
  static Sign lifted_incircle(const double* a, const double* b, const double* c, const double* d, int i,
                              int j) {
    const Sign inside = from(CGAL::coplanar_side_of_bounded_circle(p3(a), p3(b), p3(c), p3(d)));
    const double a2[2] = {a[i], a[j]}, b2[2] = {b[i], b[j]}, c2[2] = {c[i], c[j]};
    const Sign s = inside * from(CGAL::orientation(p2(a2), p2(b2), p2(c2)));
    record(stats(), lifted_incircle_kind, 0, s);
    return s;
  }
};

}  // namespace molar::predicates
