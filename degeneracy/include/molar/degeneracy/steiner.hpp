#pragma once
/// \file steiner.hpp
/// `steiner`: point insertion "in specific places", the published method's other cure. When the
/// re-triangulated cavity of a point p would contain a flat or inverted finite tetrahedron (the
/// backend's orientation test, as `reject`), the insertion is refused and, instead of waiting, a
/// Steiner point s is inserted first and p is deferred (retried after the other points).
///
/// Where s goes (documented place): the offending tetrahedron is a cavity-boundary face (a, b, c)
/// joined to p. s is the centroid of (a, b, c) moved off the face's plane by
/// `StrategyOptions::steiner_offset` × the face's longest edge, to the side from which (a, b, c, s)
/// is positively oriented — the cavity's side, where p should have been. Since the centroid lies
/// strictly inside the face's circumcircle, a point that close to it is strictly inside the
/// circumsphere of both tetrahedra sharing the face, so inserting s removes the face p could not be
/// joined to — the degeneracy is broken, not moved.
///
/// Bounds: at most `retries` Steiner points per refused input point (one per refusal; `retries` 0
/// means none, and `steiner` then behaves as `reject`), and never more Steiner points
/// than input points; a Steiner point that is itself refused never spawns another. After that the
/// rules of `reject` apply: deferral, one perturbation, then unresolved. An inconsistent cavity
/// (no new tetrahedra to look at) goes straight to those rules.
///
/// Steiner points follow the input points in every output (vertex n, n+1, … in order of creation),
/// flagged in .vtu point data "steiner" and counted in the stats (DESIGN.md).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

#include "molar/degeneracy/cure_support.hpp"
#include "molar/degeneracy/reject.hpp"
#include "molar/triangulation/delaunay_types.hpp"

namespace molar::degeneracy {

template <class B>
struct SteinerStrategy : RejectStrategy<B> {
  static constexpr const char* name = "steiner";
  static constexpr const char* description =
      "rejection, then a Steiner point near the offending face (the paper's midpoint insertion)";
  static constexpr triangulation::StrategyHooks overrides{.prepare = true, .recover = true};

  using RejectStrategy<B>::RejectStrategy;

  std::size_t max_steiner = 0;  ///< never more Steiner points than input points
  std::uint64_t steiner_points = 0;
  std::uint64_t steiner_refused = 0;  ///< refusals of Steiner points themselves

  // The offending face of the last refusal by `accept`: 3 points and where p sits in the new tet.
  bool have_face_ = false;
  double face_[3][3] = {};
  int p_slot_ = 0;
  double tet_[4][3] = {};

  void prepare(std::vector<double>& coords, std::size_t first, std::size_t last) {
    RejectStrategy<B>::prepare(coords, first, last);
    max_steiner += last - first;
  }

  bool accept(const triangulation::CavityView& view) {
    if (RejectStrategy<B>::accept(view)) return true;
    const triangulation::Index* v = view.new_vertices.data() + 4 * this->last_bad;
    for (int i = 0, j = 0; i < 4; ++i) {
      for (int c = 0; c < 3; ++c) tet_[i][c] = view.at(v[i])[c];
      if (v[i] == view.point) {
        p_slot_ = i;
      } else if (j < 3) {
        for (int c = 0; c < 3; ++c) face_[j][c] = view.at(v[i])[c];
        ++j;
      }
    }
    have_face_ = true;
    return false;
  }

  triangulation::RecoverAction recover(const triangulation::RefusalView& v, std::vector<double>& coords) {
    const bool face = have_face_ && !v.inconsistent;
    have_face_ = false;
    this->note_refusal(v);
    if (v.appended) ++steiner_refused;
    if (face && !v.appended && v.refusals <= static_cast<std::size_t>(this->options.retries) &&
        steiner_points < max_steiner) {
      double s[3];
      place(s);
      if (std::isfinite(s[0]) && std::isfinite(s[1]) && std::isfinite(s[2])) {
        coords.insert(coords.end(), s, s + 3);
        ++steiner_points;
        return triangulation::RecoverAction::steiner;
      }
    }
    return this->after_refusal(v, coords);
  }

  /// The documented place (file comment): centroid of the face, off its plane by offset × longest
  /// edge, on the side where the tetrahedron with s in p's slot is positive.
  void place(double s[3]) const {
    double g[3], e[3][3];
    for (int c = 0; c < 3; ++c) g[c] = (face_[0][c] + face_[1][c] + face_[2][c]) / 3.0;
    for (int c = 0; c < 3; ++c) {
      e[0][c] = face_[1][c] - face_[0][c];
      e[1][c] = face_[2][c] - face_[0][c];
      e[2][c] = face_[2][c] - face_[1][c];
    }
    double n[3] = {e[0][1] * e[1][2] - e[0][2] * e[1][1], e[0][2] * e[1][0] - e[0][0] * e[1][2],
                   e[0][0] * e[1][1] - e[0][1] * e[1][0]};
    const double nn = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    double longest = 0;
    for (auto& d : e) longest = std::max(longest, std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]));
    const double h = this->options.steiner_offset * longest;
    if (!(nn > 0)) {  // a degenerate face (collinear corners): off the centroid along the largest axis
      for (int c = 0; c < 3; ++c) s[c] = g[c];
      s[0] += h;
      return;
    }
    for (int c = 0; c < 3; ++c) s[c] = g[c] + h * n[c] / nn;
    const double* q[4] = {tet_[0], tet_[1], tet_[2], tet_[3]};
    q[p_slot_] = s;
    if (B::orient3d(q[0], q[1], q[2], q[3]) != predicates::Sign::positive)
      for (int c = 0; c < 3; ++c) s[c] = g[c] - h * n[c] / nn;
  }

  nlohmann::json stats() const {
    nlohmann::json j = RejectStrategy<B>::stats();
    j["name"] = name;
    j["steiner_points"] = steiner_points;
    j["steiner_refused"] = steiner_refused;
    j["options"]["steiner_offset"] = this->options.steiner_offset;
    return j;
  }
};

}  // namespace molar::degeneracy
