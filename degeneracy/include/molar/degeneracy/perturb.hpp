#pragma once
/// \file perturb.hpp
/// `perturb`: random perturbation and reset, the published method's cure for the overlaps that
/// remain. Before triangulating (the `prepare` hook) every coordinate of every input point is moved
/// by a seeded uniform random amount of at most `StrategyOptions::perturbation` × the largest side
/// of the points' bounding box; the perturbed set is triangulated with Watson's plain tie rule (as
/// `none`); then the original coordinates are restored — the core works on the driver's private copy,
/// and the result refers to input indices only, so every output and the exact checker see the input
/// coordinates. The checker therefore judges the mesh on the *original* points: tetrahedra that are
/// flat there (four cospherical-and-coplanar grid points the perturbation separated), inverted, or
/// not locally Delaunay are counted, not hidden.
///
/// A move smaller than half an ulp of a coordinate rounds away (large translations): such
/// coordinates are counted as `perturbations_lost`. The perturbation may also separate exact
/// duplicates, which then become two vertices (counted by the checker as a flat tetrahedron if they
/// share one).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

#include "molar/degeneracy/cure_support.hpp"
#include "molar/triangulation/delaunay_types.hpp"

namespace molar::degeneracy {

struct PerturbStrategy : cure::PlainTies {
  static constexpr const char* name = "perturb";
  static constexpr const char* description =
      "the paper's random perturbation of every coordinate before triangulating; the mesh is Delaunay "
      "for the moved points, so the checker, which judges the input's, may find faces that are not "
      "(valid-not-delaunay, exit code 1)";
  static constexpr triangulation::StrategyHooks overrides{.prepare = true};

  explicit PerturbStrategy(const triangulation::StrategyOptions& o) : options(o), rng(o.seed) {}

  triangulation::StrategyOptions options;
  cure::SplitMix64 rng;  ///< one stream for the run: later batches continue it
  cure::Extent measure;
  double extent = 1.0;
  std::uint64_t perturbations = 0;       ///< points moved
  std::uint64_t perturbations_lost = 0;  ///< coordinates the move did not change (rounded away)

  void prepare(std::vector<double>& coords, std::size_t first, std::size_t last) {
    extent = measure.add(coords, first, last);
    for (std::size_t i = first; i < last; ++i) {
      ++perturbations;
      perturbations_lost += 3 - cure::perturb_point(coords, i, options.perturbation * extent, rng);
    }
  }

  bool accept(const triangulation::CavityView&) const noexcept { return true; }

  nlohmann::json stats() const {
    auto j = cure::table_columns(
        name, {.sphere_ties = sphere_ties, .circle_ties = circle_ties, .perturbations = perturbations});
    j.update({{"perturbations_lost", perturbations_lost},
              {"judged_on", "original coordinates"},
              {"options", {{"perturbation", options.perturbation}, {"seed", options.seed}}}});
    return j;
  }
};

}  // namespace molar::degeneracy
