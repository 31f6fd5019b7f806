#pragma once
/// \file sign.hpp
/// The one place where molar's sign conventions are written. Every predicate backend obeys them.
///
/// Points are `const double*` to 2 (2D) or 3 (3D) consecutive coordinates.
///
/// - `orient2d(a, b, c)` is **positive** when a, b, c turn counter-clockwise (c lies to the left of
///   the directed line a→b), negative when clockwise, zero when collinear. It is the sign of
///   det[b−a, c−a].
/// - `incircle(a, b, c, d)` is **positive** when d lies strictly inside the circle through a, b, c
///   *and* a, b, c are counter-clockwise; the sign flips when a, b, c are clockwise; zero when the
///   four points are cocircular.
/// - `orient3d(a, b, c, d)` is **positive** when d lies on the side of the plane through a, b, c
///   towards which the right-hand normal (b−a)×(c−a) points; equivalently det[b−a, c−a, d−a] > 0;
///   equivalently a, b, c appear counter-clockwise when seen from d. A tetrahedron (a, b, c, d) with
///   positive orient3d is *positively oriented*. This is CGAL's `orientation` and the opposite of
///   the sign returned by Shewchuk's `orient3d` (which is det[a−d, b−d, c−d]).
/// - `insphere(a, b, c, d, e)` is **positive** when e lies strictly inside the circumsphere of the
///   positively oriented tetrahedron (a, b, c, d); the sign flips for a negatively oriented one; zero
///   when the five points are cospherical. This is CGAL's `side_of_oriented_sphere` (positive =
///   ON_POSITIVE_SIDE) and again the opposite of Shewchuk's `insphere`.
///
/// Permutations: every predicate is alternating in its arguments — an odd permutation flips the sign,
/// an even one keeps it.
///
/// Preconditions: coordinates are finite (non-finite input is rejected where it enters: readers and
/// CLI). The exact backends (`is_exact`: adaptive, exact, cgal) then give the exact sign for every
/// input, subnormal, huge (up to 1.7e308) and mixed magnitudes included; `floating` is exact only
/// where nothing overflows or underflows and the rounding errors do not reach the sign.
#include <cstdint>
#include <string_view>

namespace molar::predicates {

enum class Sign : signed char { negative = -1, zero = 0, positive = 1 };

constexpr Sign sign_of(double x) noexcept {
  return x > 0 ? Sign::positive : (x < 0 ? Sign::negative : Sign::zero);
}
constexpr Sign operator-(Sign s) noexcept { return static_cast<Sign>(-static_cast<int>(s)); }
constexpr Sign operator*(Sign a, Sign b) noexcept {
  return static_cast<Sign>(static_cast<int>(a) * static_cast<int>(b));
}
constexpr int to_int(Sign s) noexcept { return static_cast<int>(s); }
constexpr std::string_view to_string(Sign s) noexcept {
  return s == Sign::positive ? "positive" : (s == Sign::negative ? "negative" : "zero");
}

/// The four predicates of the study, for statistics, tables, benches and input families.
enum class Predicate : std::uint8_t { orient2d = 0, incircle = 1, orient3d = 2, insphere = 3 };
inline constexpr int predicate_count = 4;

/// Statistics count a fifth kind: `lifted_incircle`, the in-circle test of coplanar 3D points
/// (coplanar.hpp), which a 3D run calls for points in the plane of a hull face. It has its own row,
/// apart from the 2D incircle, because counting it there would mix two different tests in one row.
/// It is a value of `Predicate` outside the enumerators, so that the exhaustive switches over the
/// four predicates (input families, benches) stay exhaustive; only statistics index by it.
inline constexpr Predicate lifted_incircle_kind = static_cast<Predicate>(4);
/// The number of kinds statistics count (`predicate_count` + lifted_incircle).
inline constexpr int counted_predicate_count = 5;

constexpr std::string_view to_string(Predicate p) noexcept {
  constexpr std::string_view names[] = {"orient2d", "incircle", "orient3d", "insphere", "lifted_incircle"};
  return names[static_cast<int>(p)];
}

}  // namespace molar::predicates
