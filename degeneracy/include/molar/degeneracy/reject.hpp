#pragma once
/// \file reject.hpp
/// `reject`: determinant rejection, the published method's own cure. After the cavity of a point is
/// re-triangulated (the `accept` hook, before anything is committed), the orientation determinant of
/// every new finite tetrahedron is evaluated with the run's backend; if one is zero (flat) or
/// negative (inverted) the insertion is refused and the mesh is left as it was. The refused point is
/// deferred — retried after all other points, when the mesh around it has changed — at most
/// `StrategyOptions::retries` times; at the next refusal it is given "a small arbitrary
/// perturbation" (every coordinate moved by at most `perturbation` × the bounding box's largest
/// side, seeded) and inserted at once; if that insertion is refused too, the point is reported as
/// unresolved, never dropped silently. An inconsistent cavity (not a closed 2-manifold, which only
/// an inexact backend produces) is refused and recovered the same way.
///
/// Ties are Watson's (a zero in-sphere sign is "not in conflict", as `none`). With an exact backend
/// nothing is ever rejected: every boundary face of an exact Bowyer–Watson cavity is strictly
/// visible from the point (a point in a boundary face's plane would lie on the face's circumcircle,
/// hence on the conflicting tetrahedron's circumsphere — not strictly inside it). Rejections come
/// from inexact signs (`floating` on near-degenerate inputs).
///
/// The perturbed point keeps its input index; the mesh is judged on the original coordinates, so a
/// perturbation that mattered shows up in the checker's counts.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

#include "molar/degeneracy/cure_support.hpp"
#include "molar/triangulation/delaunay_types.hpp"

namespace molar::degeneracy {

template <class B>
struct RejectStrategy : cure::PlainTies {
  static constexpr const char* name = "reject";
  static constexpr const char* description =
      "the paper's determinant rejection: refuse flat or inverted new tetrahedra, defer, then perturb";
  static constexpr triangulation::StrategyHooks overrides{.prepare = true, .recover = true};

  explicit RejectStrategy(const triangulation::StrategyOptions& o) : options(o), rng(o.seed) {}

  triangulation::StrategyOptions options;
  cure::SplitMix64 rng;
  cure::Extent measure;
  double extent = 1.0;
  std::uint64_t rejections = 0;          ///< insertions refused by the orientation test
  std::uint64_t rejected_flat = 0;       ///< … because a new tetrahedron was flat
  std::uint64_t rejected_inverted = 0;   ///< … because one was inverted
  std::uint64_t inconsistent = 0;        ///< insertions refused because the cavity was inconsistent
  std::uint64_t refused_points = 0;      ///< distinct points refused at least once
  std::uint64_t retries = 0;             ///< deferrals (each is one retry after the other points)
  std::uint64_t perturbations = 0;       ///< points given the final perturbation
  std::uint64_t perturbations_lost = 0;  ///< coordinates the perturbation did not change (rounded away)
  std::uint64_t unresolved = 0;          ///< points given up
  long last_bad = -1;                    ///< the new tetrahedron the last `accept` refused (-1: none)

  /// Called by the driver once, on the core's coordinates: points [first, last) are the input's.
  void prepare(std::vector<double>& coords, std::size_t first, std::size_t last) {
    extent = measure.add(coords, first, last);
  }

  bool accept(const triangulation::CavityView& view) {
    bool flat = false;
    last_bad = cure::first_bad_tet<B>(view, flat);
    if (last_bad < 0) return true;
    ++rejections;
    ++(flat ? rejected_flat : rejected_inverted);
    return false;
  }

  triangulation::RecoverAction recover(const triangulation::RefusalView& v, std::vector<double>& coords) {
    note_refusal(v);
    return after_refusal(v, coords);
  }

  /// The counts every refusal adds.
  void note_refusal(const triangulation::RefusalView& v) {
    if (v.inconsistent) ++inconsistent;
    if (v.refusals == 1) ++refused_points;
  }

  /// The paper's rules after a refusal: defer up to `retries` times, then one perturbation, then
  /// give up (`steiner` falls back to them too).
  triangulation::RecoverAction after_refusal(const triangulation::RefusalView& v,
                                             std::vector<double>& coords) {
    using triangulation::RecoverAction;
    const std::size_t bound = static_cast<std::size_t>(options.retries);
    if (v.refusals <= bound) {
      ++retries;
      return RecoverAction::defer;
    }
    if (v.refusals == bound + 1) {
      ++perturbations;
      perturbations_lost += 3 - cure::perturb_point(coords, v.point, options.perturbation * extent, rng);
      return RecoverAction::retry;
    }
    ++unresolved;
    return RecoverAction::give_up;
  }

  nlohmann::json stats() const {
    auto j = cure::table_columns(name, {.sphere_ties = sphere_ties,
                                        .circle_ties = circle_ties,
                                        .rejections = rejections,
                                        .retries = retries,
                                        .perturbations = perturbations});
    j.update(
        {{"rejected_flat", rejected_flat},
         {"rejected_inverted", rejected_inverted},
         {"inconsistent", inconsistent},
         {"refused_points", refused_points},
         {"perturbations_lost", perturbations_lost},
         {"unresolved", unresolved},
         {"options",
          {{"retries", options.retries}, {"perturbation", options.perturbation}, {"seed", options.seed}}}});
    return j;
  }
};

}  // namespace molar::degeneracy
