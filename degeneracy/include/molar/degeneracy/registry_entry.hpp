#pragma once
/// \file registry_entry.hpp
/// `backend_entry<B>(description)`: the registry line of backend B — BasicTriangulation<B, S> for
/// every strategy S of the table, each checked against the DegeneracyStrategy concept (and B against
/// PredicateBackend) right here, where they are instantiated. Include it only where an entry is made
/// (one translation unit per backend: they compile in parallel).
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>

#include "molar/degeneracy/registry.hpp"
#include "molar/degeneracy/strategies.hpp"
#include "molar/predicates/backend.hpp"
#include "molar/triangulation/basic_triangulation.hpp"

namespace molar::degeneracy {

/// A strategy from the run's options: the cures take their knobs, the others nothing.
template <class S>
S make_strategy(const triangulation::StrategyOptions& o) {
  if constexpr (std::is_constructible_v<S, const triangulation::StrategyOptions&>)
    return S(o);
  else
    return S{};
}

/// The triangulation object for backend B and the strategy named o.strategy: strategy I of the
/// table, or the next one. (A recursion rather than a fold over lambdas: clang 14 crashes on the
/// nested generic lambda.)
template <class B, std::size_t I = 0>
std::unique_ptr<triangulation::Triangulation> make_for(const triangulation::DelaunayOptions& o) {
  if constexpr (I == std::tuple_size_v<Strategies<B>>) {
    throw std::invalid_argument("unknown strategy '" + o.strategy + "'");
  } else {
    using S = std::tuple_element_t<I, Strategies<B>>;
    static_assert(triangulation::DegeneracyStrategy<S, B>,
                  "a strategy of the table does not model DegeneracyStrategy (strategy.hpp)");
    if (o.strategy == S::name)
      return std::make_unique<triangulation::BasicTriangulation<B, S>>(o,
                                                                       make_strategy<S>(o.strategy_options));
    return make_for<B, I + 1>(o);
  }
}

template <predicates::PredicateBackend B>
BackendInfo backend_entry(std::string description) {
  BackendInfo e;
  e.name = std::string(B::name);
  e.is_exact = B::is_exact;
  e.description = std::move(description);
  e.make = &make_for<B>;
  return e;
}

/// A built-in backend's entry, its description from the type. Explicitly instantiated in
/// src/builtin_<backend>.cpp (registry.cpp sees only the declaration).
template <class B>
BackendInfo builtin_entry() {
  return backend_entry<B>(std::string(B::description));
}

}  // namespace molar::degeneracy
