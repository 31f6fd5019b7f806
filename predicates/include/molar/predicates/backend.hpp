#pragma once
/// \file backend.hpp
/// The `PredicateBackend` concept: what the Watson core, the strategies, the benches and the tests
/// may call on a predicate backend `B`, every member named with its exact signature, so that a
/// misspelt member or a wrong parameter type is a compile error where a backend is instantiated,
/// not a silently different overload.
///
/// A backend is a type with only static members (it is never instantiated):
/// - `orient2d(a, b, c)`, `incircle(a, b, c, d)` on 2D points and `orient3d(a, b, c, d)`,
///   `insphere(a, b, c, d, e)` on 3D points, each point a `const double*`, returning `Sign` with the
///   conventions of sign.hpp;
/// - `lifted_incircle(a, b, c, d, i, j)`: the in-circle test of coplanar 3D points projected on
///   axes (i, j) (determinants.hpp, coplanar.hpp);
/// - `name` and `description` (`std::string_view` constants: the registry's name and its one-line
///   description for --help), `is_exact` (a `bool` constant: whether every sign is
///   exact for every finite input), `stage_names` (a `StageNames` constant);
/// - `stats()`: this thread's statistics sink, `PredicateStats&` (stats.hpp).
///
/// Optionally (`StaticallyFiltered`), a backend offers a static filter: `static_filter(x, y, z,
/// integers)` makes a `StaticFilter` for points inside a box of extents x, y, z (`integers`: all
/// their coordinates are integers), and `orient3d(a, b, c, d, f)`
/// and `insphere(a, b, c, d, e, f)` take it and return the sign the plain calls return, for points
/// inside that box, usually sooner. The Watson core keeps one per run (watson.hpp).
///
/// The signatures are checked by conversion to a function pointer of exactly that type (a
/// `noexcept` function converts too), which a template, a default argument or a different
/// parameter type would fail.
#include <concepts>
#include <limits>
#include <string_view>
#include <type_traits>

#include "molar/predicates/sign.hpp"
#include "molar/predicates/stats.hpp"

namespace molar::predicates {

/// Per-predicate bounds of a backend's static filter (`StaticallyFiltered`); infinite: no filter.
struct StaticFilter {
  double orient3d = std::numeric_limits<double>::infinity();
  double insphere = std::numeric_limits<double>::infinity();
  /// Every coordinate the predicates see is an integer (adaptive's exact small-integer cases).
  bool integers = false;
};

namespace backend_detail {
using P = const double*;
using Orient2d = Sign (*)(P, P, P);
using Incircle = Sign (*)(P, P, P, P);
using Orient3d = Sign (*)(P, P, P, P);
using Insphere = Sign (*)(P, P, P, P, P);
using LiftedIncircle = Sign (*)(P, P, P, P, int, int);
using Stats = PredicateStats& (*)();

template <bool>
struct Constant {};

/// Whether a (constant) member's type is T.
template <class M, class T>
inline constexpr bool is = std::is_same_v<std::remove_cv_t<M>, T>;
}  // namespace backend_detail

template <class B>
concept PredicateBackend = requires {
  static_cast<backend_detail::Orient2d>(&B::orient2d);
  static_cast<backend_detail::Incircle>(&B::incircle);
  static_cast<backend_detail::Orient3d>(&B::orient3d);
  static_cast<backend_detail::Insphere>(&B::insphere);
  static_cast<backend_detail::LiftedIncircle>(&B::lifted_incircle);
  static_cast<backend_detail::Stats>(&B::stats);
  // Constants, usable at compile time (tables, registry).
  typename backend_detail::Constant<B::is_exact>;
  requires backend_detail::is<decltype(B::name), std::string_view>;
  requires backend_detail::is<decltype(B::description), std::string_view>;
  requires backend_detail::is<decltype(B::is_exact), bool>;
  requires backend_detail::is<decltype(B::stage_names), StageNames>;
  requires B::stage_names.count >= 1 && B::stage_names.count <= max_stages;
  requires !B::name.empty();
};

template <class B>
concept StaticallyFiltered = PredicateBackend<B> &&
    requires(const double* p, double x, bool integers, const StaticFilter& f) {
  { B::static_filter(x, x, x, integers) } -> std::same_as<StaticFilter>;
  { B::orient3d(p, p, p, p, f) } -> std::same_as<Sign>;
  { B::insphere(p, p, p, p, p, f) } -> std::same_as<Sign>;
};

}  // namespace molar::predicates
