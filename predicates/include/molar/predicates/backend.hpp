#pragma once
/// \file backend.hpp
/// The PredicateBackend plug point (DESIGN.md): static, inlinable predicates returning a Sign under
/// the conventions of sign.hpp, a name, a one-line description, whether it is exact, its stage
/// names and its statistics sink.
#include <concepts>
#include <string_view>

#include "molar/predicates/sign.hpp"
#include "molar/predicates/stats.hpp"

namespace molar::predicates {

template <class B>
concept PredicateBackend = requires(const double* p, int i) {
  { B::name } -> std::convertible_to<std::string_view>;
  { B::description } -> std::convertible_to<std::string_view>;
  { B::is_exact } -> std::convertible_to<bool>;
  { B::stage_names } -> std::convertible_to<StageNames>;
  { B::stats() } -> std::same_as<PredicateStats&>;
  { B::orient2d(p, p, p) } -> std::same_as<Sign>;
  { B::incircle(p, p, p, p) } -> std::same_as<Sign>;
  { B::orient3d(p, p, p, p) } -> std::same_as<Sign>;
  { B::insphere(p, p, p, p, p) } -> std::same_as<Sign>;
  { B::lifted_incircle(p, p, p, p, i, i) } -> std::same_as<Sign>;
};

}  // namespace molar::predicates
