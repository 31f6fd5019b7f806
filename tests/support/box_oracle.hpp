#pragma once
/// \file box_oracle.hpp
/// What the paper's box mode must produce, computed without molar's core. Box mode inserts 8 box
/// corners first and deletes every tetrahedron touching one at the end, so its result is exactly
/// the Delaunay triangulation of P ∪ B restricted to the tetrahedra with no corner (`kept`). Since
/// a sphere empty of P ∪ B is empty of P, kept ⊆ DT(P) (the box never invents a tetrahedron), and a
/// tetrahedron of DT(P) is lost exactly when its circumsphere strictly contains a corner (for
/// inputs with no exact tie between a corner and a sphere; symbolic perturbation decides ties).
/// A lost tetrahedron need not have a hull face itself, but its sphere's part holding the corner
/// lies beyond one of its faces, inside the neighbour's sphere there: walking across such faces
/// reaches the hull, so every connected group of lost tetrahedra has a hull face.
#include <algorithm>
#include <cstddef>
#include <iterator>
#include <limits>
#include <map>
#include <vector>

#include "cgal_oracle.hpp"
#include "mesh_flips.hpp"
#include "molar/triangulation/bounding_box.hpp"

namespace molar::test_support {

/// The 8 corners by the documented rule (delaunay_types.hpp `box_scale`): half-width `scale` times
/// the points' largest half-extent (1 if they have none), around the bounding box's centre;
/// corner c has coordinate k at centre + h if bit k of c is set, else centre − h. The centre is
/// lo/2 + hi/2 (no overflow at the top of the double range).
inline PointSet box_corners(const PointSet& p, double scale) {
  const triangulation::BoundingBox box = triangulation::BoundingBox::of(p.xyz);
  const double* lo = box.lo;
  const double* hi = box.hi;
  double half = 0;
  for (int k = 0; k < 3; ++k) half = std::max(half, 0.5 * (hi[k] - lo[k]));
  if (!(half > 0)) half = 1;
  const double h = scale * half;
  PointSet corners;
  for (int c = 0; c < 8; ++c) {
    double x[3];
    for (int k = 0; k < 3; ++k)
      x[k] = ((c >> k) & 1) ? 0.5 * lo[k] + 0.5 * hi[k] + h : 0.5 * lo[k] + 0.5 * hi[k] - h;
    corners.push_back(x[0], x[1], x[2]);
  }
  return corners;
}

struct BoxOracle {
  std::vector<Tet> truth;       ///< canonical DT(P) (CGAL)
  std::vector<Tet> kept;        ///< canonical DT(P ∪ B) without the tetrahedra touching a corner (CGAL)
  std::vector<Tet> lost;        ///< truth ∖ kept
  std::vector<Tet> extra;       ///< kept ∖ truth (empty, by the argument in the file comment)
  std::size_t lost_points = 0;  ///< input points (first occurrences) in no kept tetrahedron
};

inline BoxOracle box_oracle(const PointSet& p, double scale) {
  BoxOracle o;
  o.truth = cgal_delaunay(p);
  PointSet all = p;
  const PointSet corners = box_corners(p, scale);
  all.xyz.insert(all.xyz.end(), corners.xyz.begin(), corners.xyz.end());
  for (const Tet& t : cgal_delaunay(all))
    if (std::all_of(t.begin(), t.end(), [&](Index v) { return v < p.size(); })) o.kept.push_back(t);
  std::set_difference(o.truth.begin(), o.truth.end(), o.kept.begin(), o.kept.end(),
                      std::back_inserter(o.lost));
  std::set_difference(o.kept.begin(), o.kept.end(), o.truth.begin(), o.truth.end(),
                      std::back_inserter(o.extra));
  std::vector<char> in_truth(p.size(), 0), in_kept(p.size(), 0);
  for (const Tet& t : o.truth)
    for (Index v : t) in_truth[v] = 1;
  for (const Tet& t : o.kept)
    for (Index v : t) in_kept[v] = 1;
  for (std::size_t i = 0; i < p.size(); ++i) o.lost_points += in_truth[i] && !in_kept[i];
  return o;
}

/// The tetrahedra of `truth` whose circumsphere strictly contains a corner (GMP in-sphere), and
/// whether any corner is exactly on one (a tie, decided by the perturbation, not by the sphere).
struct SphereLoss {
  std::vector<Tet> lost;
  bool tie = false;
};

inline SphereLoss lost_by_sphere(const PointSet& p, const std::vector<Tet>& truth, const PointSet& corners) {
  SphereLoss r;
  for (const Tet& canonical : truth) {
    const Tet t = oriented(p, canonical);
    bool in = false;
    for (std::size_t c = 0; c < corners.size(); ++c) {
      const auto s = predicates::Exact::insphere(p[t[0]], p[t[1]], p[t[2]], p[t[3]], corners[c]);
      r.tie = r.tie || s == predicates::Sign::zero;
      in = in || s == predicates::Sign::positive;
    }
    if (in) r.lost.push_back(canonical);
  }
  return r;
}

/// How many connected groups of `lost` (joined through faces shared within `lost`) have no
/// tetrahedron with a hull face of `truth` (a face on only one of its tetrahedra). 0 for box mode.
inline std::size_t lost_groups_off_the_hull(const std::vector<Tet>& truth, const std::vector<Tet>& lost) {
  std::map<FaceKey, int> truth_faces;
  for (const Tet& t : truth)
    for (int f = 0; f < 4; ++f) ++truth_faces[face_key(t, f)];
  const auto faces = face_map(lost);
  std::vector<int> group(lost.size(), -1);
  std::size_t off = 0;
  for (std::size_t s = 0; s < lost.size(); ++s) {
    if (group[s] >= 0) continue;
    bool hull = false;
    std::vector<std::size_t> stack{s};
    group[s] = static_cast<int>(s);
    while (!stack.empty()) {
      const std::size_t t = stack.back();
      stack.pop_back();
      for (int f = 0; f < 4; ++f) {
        const FaceKey k = face_key(lost[t], f);
        hull = hull || truth_faces[k] == 1;
        for (const auto& [u, g] : faces.at(k))
          if (group[u] < 0) group[u] = static_cast<int>(s), stack.push_back(u);
      }
    }
    off += !hull;
  }
  return off;
}

}  // namespace molar::test_support
