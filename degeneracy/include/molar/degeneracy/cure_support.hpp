#pragma once
/// \file cure_support.hpp
/// Pieces shared by the three cures of the paper (`reject`, `perturb`, `steiner`): the
/// bounding-box extent that perturbation sizes are relative to, the orientation test
/// of a cavity's new tetrahedra, the tie rule of the plain Watson algorithm, and the statistics
/// columns every strategy reports.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <vector>

#include "molar/predicates/sign.hpp"
#include "molar/triangulation/bounding_box.hpp"
#include "molar/triangulation/random.hpp"
#include "molar/triangulation/strategy.hpp"
#include "molar/triangulation/tet_mesh.hpp"

namespace molar::degeneracy::cure {

using triangulation::SplitMix64;

/// The perturbation sizes' measure: the bounding box of every point a strategy has been given so far
/// (the initial points, then each batch inserted later), its largest side, 1 when it has none.
struct Extent {
  triangulation::BoundingBox box;
  double add(const std::vector<double>& coords, std::size_t first, std::size_t last) noexcept {
    box.add(coords, first, last);
    const double e = box.largest_side();
    return e > 0 && std::isfinite(e) ? e : 1.0;
  }
};

/// Moves point `v` of `coords` by at most `amount` per coordinate (uniform). Returns how many of its
/// coordinates actually changed: a move below half an ulp of a coordinate rounds away.
inline int perturb_point(std::vector<double>& coords, std::size_t v, double amount, SplitMix64& rng) {
  int changed = 0;
  for (int k = 0; k < 3; ++k) {
    double& x = coords[3 * v + k];
    const double moved = x + amount * rng.symmetric();
    changed += moved != x;
    x = moved;
  }
  return changed;
}

/// The first new *finite* tetrahedron of the cavity whose orientation with backend B is not
/// positive (zero: flat; negative: inverted), or -1. Ghost tetrahedra have no volume to test.
template <class B>
long first_bad_tet(const triangulation::CavityView& view, bool& flat) {
  const std::size_t count = view.new_vertices.size() / 4;
  for (std::size_t k = 0; k < count; ++k) {
    const triangulation::Index* v = view.new_vertices.data() + 4 * k;
    if (v[0] == triangulation::infinite_vertex || v[1] == triangulation::infinite_vertex ||
        v[2] == triangulation::infinite_vertex || v[3] == triangulation::infinite_vertex)
      continue;
    const predicates::Sign o = B::orient3d(view.at(v[0]), view.at(v[1]), view.at(v[2]), view.at(v[3]));
    if (o != predicates::Sign::positive) {
      flat = o == predicates::Sign::zero;
      return static_cast<long>(k);
    }
  }
  return -1;
}

/// Watson's own tie rule, as in `none`: a point on a circumsphere (or a hull face's circumcircle) is
/// not in conflict. The cures act after the cavity is built, not on its ties.
struct PlainTies : triangulation::StrategyBase {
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
};

/// The counters every strategy's stats JSON carries, zero where a strategy has no such event, so
/// the backend × strategy comparison table has the same columns for all; each strategy adds its own
/// keys to the object this returns.
struct TableColumns {
  std::uint64_t sphere_ties = 0, circle_ties = 0, rejections = 0, retries = 0, perturbations = 0,
                steiner_points = 0;
};
inline nlohmann::json table_columns(const char* name, const TableColumns& c) {
  return {{"name", name},
          {"sphere_ties", c.sphere_ties},
          {"circle_ties", c.circle_ties},
          {"rejections", c.rejections},
          {"retries", c.retries},
          {"perturbations", c.perturbations},
          {"steiner_points", c.steiner_points}};
}

}  // namespace molar::degeneracy::cure
