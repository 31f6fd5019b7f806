#pragma once
/// \file none.hpp
/// `none`: no cure. A zero in-sphere (or coplanar in-circle) sign means "not in conflict", as in a
/// textbook Bowyer–Watson. With an exact backend the result is *a* Delaunay triangulation, but not a
/// unique one when points are cospherical.
#include <cstdint>

#include <nlohmann/json.hpp>

#include "molar/triangulation/watson.hpp"

namespace molar::degeneracy {

struct NoneStrategy {
  static constexpr const char* name = "none";
  std::uint64_t sphere_ties = 0;
  std::uint64_t circle_ties = 0;

  template <class B>
  bool sphere_tie(const double*, const double*, const double*, const double*, const double*) noexcept {
    ++sphere_ties;
    return false;
  }
  template <class B>
  bool circle_tie(const double*, const double*, const double*, const double*) noexcept {
    ++circle_ties;
    return false;
  }
  bool accept(const triangulation::CavityView&) const noexcept { return true; }

  nlohmann::json stats() const {
    // The cures' counters too, so every strategy's stats have the same columns (issue 4's table).
    return {{"name", name},          {"sphere_ties", sphere_ties}, {"circle_ties", circle_ties},
            {"rejections", 0},       {"retries", 0},               {"perturbations", 0},
            {"steiner_points", 0}};
  }
};

}  // namespace molar::degeneracy
