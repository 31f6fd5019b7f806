#pragma once
/// \file backends.hpp
/// All four predicate backends and the two ways to iterate over them:
///
/// - at compile time: `for_each_backend([]<class B>() { ... })` calls the lambda once per type in
///   `Backends`, in order floating, adaptive, exact, cgal;
/// - at run time: `dispatch_backend("adaptive", f)` calls `f.template operator()<Adaptive>()` (or
///   a generic lambda `[]<class B>() {...}`) for the backend with that name and returns its result;
///   an unknown name throws std::invalid_argument (callers at the CLI map it to a usage error).
#include <array>
#include <stdexcept>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>

#include "molar/predicates/adaptive.hpp"
#include "molar/predicates/backend.hpp"
#include "molar/predicates/cgal.hpp"
#include "molar/predicates/exact.hpp"
#include "molar/predicates/floating.hpp"

namespace molar::predicates {

static_assert(PredicateBackend<Floating>);
static_assert(PredicateBackend<Adaptive>);
static_assert(PredicateBackend<AdaptiveShewchuk>);
static_assert(PredicateBackend<Exact>);
static_assert(PredicateBackend<Cgal>);

/// The backends, in the order tables list them.
using Backends = std::tuple<Floating, Adaptive, Exact, Cgal>;
inline constexpr std::size_t backend_count = std::tuple_size_v<Backends>;

/// The names accepted by dispatch_backend, in `Backends` order (derived from the type list, which is
/// the only list of backends).
inline constexpr auto backend_names = []<std::size_t... I>(std::index_sequence<I...>) {
  return std::array<std::string_view, sizeof...(I)>{std::tuple_element_t<I, Backends>::name...};
}
(std::make_index_sequence<backend_count>{});

/// "floating|adaptive|exact|cgal", for --help texts and error messages.
inline std::string backend_names_joined(std::string_view sep = "|") {
  std::string s;
  for (auto n : backend_names) {
    if (!s.empty()) s += sep;
    s += n;
  }
  return s;
}

/// Calls `f.template operator()<B>()` for every backend B in `Backends`, in order.
template <class F>
void for_each_backend(F&& f) {
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (f.template operator()<std::tuple_element_t<I, Backends>>(), ...);
  }
  (std::make_index_sequence<backend_count>{});
}

/// Calls `f.template operator()<B>()` for the backend B whose `name` equals `name` and returns what
/// it returns. Throws std::invalid_argument for an unknown name.
template <class F, std::size_t I = 0>
decltype(auto) dispatch_backend(std::string_view name, F&& f) {
  if constexpr (I == backend_count) {
    throw std::invalid_argument("unknown predicate backend '" + std::string(name) + "' (expected " +
                                backend_names_joined() + ")");
    return f.template operator()<std::tuple_element_t<0, Backends>>();  // the return type
  } else {
    using B = std::tuple_element_t<I, Backends>;
    if (name == B::name) return f.template operator()<B>();
    return dispatch_backend<F, I + 1>(name, std::forward<F>(f));
  }
}

/// Whether `name` is one of the backend names.
inline bool is_backend_name(std::string_view name) {
  for (auto n : backend_names)
    if (n == name) return true;
  return false;
}

}  // namespace molar::predicates
