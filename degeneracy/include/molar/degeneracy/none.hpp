#pragma once
/// \file none.hpp
/// `none`: no cure. A zero in-sphere (or coplanar in-circle) sign means "not in conflict", as in a
/// textbook Bowyer–Watson. With an exact backend the result is *a* Delaunay triangulation, but not a
/// unique one when points are cospherical.
#include <cstdint>
#include <nlohmann/json.hpp>

#include "molar/degeneracy/cure_support.hpp"
#include "molar/triangulation/strategy.hpp"

namespace molar::degeneracy {

struct NoneStrategy : cure::PlainTies {
  static constexpr const char* name = "none";
  static constexpr const char* description =
      "no cure: a zero in-sphere sign means no conflict (textbook Bowyer-Watson)";

  bool accept(const triangulation::CavityView&) const noexcept { return true; }

  nlohmann::json stats() const {
    return cure::table_columns(name, {.sphere_ties = sphere_ties, .circle_ties = circle_ties});
  }
};

}  // namespace molar::degeneracy
