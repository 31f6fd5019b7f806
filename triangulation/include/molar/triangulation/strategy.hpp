#pragma once
/// \file strategy.hpp
/// The DegeneracyStrategy plug point (DESIGN.md, "The two plug points"): what the Watson core calls
/// and when, as a C++20 concept that names every hook, and a base with the defaults of the optional
/// ones.
///
/// Hooks, in the order a run meets them:
/// - `prepare(coords, first, last)` (optional): before points [first, last) of the core's private
///   coordinates are inserted — once for the initial points, again for every batch inserted later
///   (e.g. perturb the batch, measure the bounding box).
/// - `sphere_tie<B>(p0, p1, p2, p3, p)` and `circle_tie<B>(p0, p1, p2, p)` (required): the conflict
///   answer when B's in-sphere (or, for a hull face, coplanar in-circle) sign is exactly zero.
/// - `accept(CavityView)` (required): the new tetrahedra of a cavity, before anything is committed.
/// - `recover(RefusalView, coords)` (optional): what to do with a refused point. It may move that
///   point and append points, and must not change any other coordinate: the core widens its static
///   filter's box (watson.hpp) by the refused point and the appended ones only.
/// - `stats()` (required): the strategy's own counters, as JSON.
///
/// Why the `overrides` declaration: with defaults in a base, a misspelt optional hook (`recovr`)
/// would compile and never be called. A strategy therefore states which optional hooks it defines
/// (`static constexpr StrategyHooks overrides{.prepare = true}`), and the concept checks that the
/// declaration and the class agree — a hook declared but not defined (or misspelt), defined but not
/// declared, or defined with another signature is a compile error where the registry instantiates
/// the strategy. Nothing in C++20 can reject an undeclared member with a misspelt name; that one is
/// an ordinary unused function.
#include <concepts>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <span>
#include <vector>

#include "molar/triangulation/mesh_data.hpp"

namespace molar::triangulation {

/// What a strategy's `accept` hook sees: the point and the tetrahedra about to be created.
struct CavityView {
  Index point;
  std::span<const Index> new_vertices;  ///< 4 per new tetrahedron (infinite_vertex for ghosts)
  const double* coords;                 ///< 3 per vertex id
  const double* at(Index v) const noexcept { return coords + 3 * std::size_t(v); }
};

/// What the core does with a refused point (the `recover` hook).
enum class RecoverAction {
  defer,    ///< retry after the other points (the deferred queue, processed after the main loop)
  retry,    ///< retry now: the strategy has moved the point's coordinates (a perturbation)
  steiner,  ///< insert the point(s) the strategy appended to the coordinates first, then defer
  give_up   ///< report the point as unresolved (never dropped silently)
};

/// What a strategy's `recover` hook sees when a point is refused.
struct RefusalView {
  Index point;
  std::size_t refusals;  ///< how many times this point has been refused, this one included
  bool inconsistent;     ///< the cavity was not a closed 2-manifold (no new tetrahedra to look at)
  bool appended;         ///< the point was appended during the run (a Steiner point)
};

/// Which optional hooks a strategy defines itself.
struct StrategyHooks {
  bool prepare = false;
  bool recover = false;
};

/// The defaults of the optional hooks. Every strategy derives from it (directly or through a helper
/// base) and declares `overrides`.
struct StrategyBase {
  static constexpr StrategyHooks overrides{};
  void prepare(std::vector<double>& /*coords*/, std::size_t /*first*/, std::size_t /*last*/) {}
  RecoverAction recover(const RefusalView& /*view*/, std::vector<double>& /*coords*/) {
    return RecoverAction::give_up;
  }
};

namespace strategy_detail {
template <class S>
using PrepareHook = void (S::*)(std::vector<double>&, std::size_t, std::size_t);
template <class S>
using RecoverHook = RecoverAction (S::*)(const RefusalView&, std::vector<double>&);

/// True when S's `Hook` is exactly `Signature` of S itself (declared == true) or is the base's
/// default, untouched (declared == false).
template <class S, bool declared, class Own, class Base, class Found>
constexpr bool hook_agrees() {
  if constexpr (declared) return std::same_as<Found, Own>;
  return std::same_as<Found, Base>;
}
}  // namespace strategy_detail

/// A degeneracy strategy for predicate backend B.
template <class S, class B>
concept DegeneracyStrategy = std::derived_from<S, StrategyBase> && std::move_constructible<S> &&
    requires(S& s, const S& cs, const double* p, const CavityView& view) {
  { S::name } -> std::convertible_to<const char*>;
  { S::description } -> std::convertible_to<const char*>;
  { S::overrides } -> std::convertible_to<StrategyHooks>;
  { s.template sphere_tie<B>(p, p, p, p, p) } -> std::same_as<bool>;
  { s.template circle_tie<B>(p, p, p, p) } -> std::same_as<bool>;
  { s.accept(view) } -> std::same_as<bool>;
  { cs.stats() } -> std::same_as<nlohmann::json>;
  // Exact signatures of the optional hooks, whether the strategy's own or the base's.
  requires strategy_detail::hook_agrees < S, S::overrides.prepare, strategy_detail::PrepareHook<S>,
      strategy_detail::PrepareHook<StrategyBase>,
  decltype(&S::prepare) > ();
  requires strategy_detail::hook_agrees < S, S::overrides.recover, strategy_detail::RecoverHook<S>,
      strategy_detail::RecoverHook<StrategyBase>,
  decltype(&S::recover) > ();
};

}  // namespace molar::triangulation
