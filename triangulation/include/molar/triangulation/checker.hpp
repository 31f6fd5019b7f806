#pragma once
/// \file checker.hpp
/// The exact checker. It judges a tetrahedral mesh independently of the code that built it: it
/// rebuilds face adjacency itself (or verifies the builder's against the vertex indices, entry by
/// entry) and evaluates every sign with CGAL's exact predicates (Epick), never with a molar backend.
///
/// Checks (counts per violation kind, see CheckCounts):
/// - every input point is a vertex or an exact duplicate of one (`missing_points`, `duplicates`);
/// - indices in range, four distinct vertices per tetrahedron (`bad_tets`);
/// - each face shared by at most two tetrahedra (`overshared_faces`), the two inducing opposite
///   orientations (`overlapping` otherwise: both apexes on one side);
/// - if the builder's adjacency is given: it is symmetric and agrees with the faces
/// (`asymmetric_neighbours`); for a convex-hull mesh it then replaces face matching whenever it
/// proves the mesh valid (CheckOptions::use_adjacency), which makes the check a single pass;
/// - every tetrahedron exactly positively oriented (`flat`, `inverted`);
/// - when `require_convex_hull`: the boundary faces form a closed surface (`open_boundary_edges`)
///   that is connected (`extra_boundary_components`) and locally convex at its edges
///   (`nonconvex_boundary_edges`, coplanar folds included) and at its vertices
///   (`nonconvex_boundary_vertices`: no neighbour of a boundary vertex strictly outside a boundary
///   face at that vertex, edge convexity alone passes a vertex whose link winds twice; and at a
///   flat vertex, all of whose faces lie in one plane, an exact in-plane count of how often its
///   faces turn around it, which must be once), hence bounds the convex hull of the points;
/// - the tetrahedra cover their region once (`winding_errors`: signed count of tetrahedra containing a
///   sample point; in both modes);
/// - every interior face locally Delaunay: exact insphere of one tetrahedron against the opposite
///   apex ≤ 0 (`non_delaunay_faces`).
/// Every pass but the boundary surface's runs on `CheckOptions::threads` threads; the report is the
/// same for every thread count.
/// Outcome: `invalid` if any structural or orientation count is non-zero, else `valid-not-delaunay`
/// if a face is not locally Delaunay, else `valid-delaunay`.
#include <cstddef>
#include <nlohmann/json.hpp>
#include <span>

#include "molar/triangulation/mesh_data.hpp"
#include "molar/triangulation/outcome.hpp"

namespace molar::triangulation {

struct CheckOptions {
  /// The boundary must be the convex hull (infinite-vertex mode). Off for box mode, whose
  /// boundary need not be convex.
  bool require_convex_hull = true;
  /// Vertices at or above this index are Steiner points: they need not be input points
  /// (`missing_points` counts input points only). Default: the point count.
  std::size_t input_points = static_cast<std::size_t>(-1);
  /// Threads for the tetrahedron, face-matching and winding passes; 0 = all cores
  /// (std::thread::hardware_concurrency), fewer for small meshes (one per 2^15 tetrahedra). The
  /// report is the same for every thread count.
  unsigned threads = 0;
  /// With the builder's adjacency (check_mesh's `neighbours`) and `require_convex_hull`: verify the
  /// adjacency in one pass over the face slots instead of rebuilding it by face matching, and match
  /// faces only when that pass cannot prove the mesh valid. The report is the same either way
  /// (checker.cpp, verify_adjacency); false always matches, for tests that compare the two.
  bool use_adjacency = true;
};

struct CheckCounts {
  std::size_t vertices = 0;  ///< distinct vertices used by tetrahedra
  std::size_t tetrahedra = 0;
  std::size_t missing_points = 0;  ///< input points neither vertex nor duplicate of a vertex
  std::size_t duplicates = 0;      ///< input points not used but equal to a vertex
  std::size_t bad_tets = 0;        ///< index out of range or repeated vertex
  std::size_t flat = 0;
  std::size_t inverted = 0;
  std::size_t overshared_faces = 0;
  std::size_t overlapping = 0;
  std::size_t asymmetric_neighbours = 0;
  std::size_t open_boundary_edges = 0;
  std::size_t nonconvex_boundary_edges = 0;
  std::size_t nonconvex_boundary_vertices = 0;
  std::size_t winding_errors = 0;
  std::size_t boundary_faces = 0;
  std::size_t non_delaunay_faces = 0;
  std::size_t interior_faces = 0;  ///< faces shared by exactly two tetrahedra
  /// Boundary surface components (connected through edges) beyond the first; checked with
  /// `require_convex_hull` only: the convex hull's boundary is one sphere.
  std::size_t extra_boundary_components = 0;
};

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(CheckCounts, vertices, tetrahedra, missing_points, duplicates,
                                                bad_tets, flat, inverted, overshared_faces, overlapping,
                                                asymmetric_neighbours, open_boundary_edges,
                                                nonconvex_boundary_edges, nonconvex_boundary_vertices,
                                                winding_errors, boundary_faces, non_delaunay_faces,
                                                interior_faces, extra_boundary_components)

struct CheckReport {
  Outcome outcome = Outcome::failed;
  CheckCounts counts;
};

/// `neighbours`, if not empty, holds 4 entries per tetrahedron: 4*t+f of the tetrahedron across
/// face f (the face opposite vertex f), or no_index on the boundary.
CheckReport check_mesh(const PointSet& points, std::span<const Tet> tets, const CheckOptions& options = {},
                       std::span<const Index> neighbours = {});

/// Swaps the first two vertices of every tetrahedron whose exact orientation is negative, and
/// returns how many it swapped. For canonical `.tets` (DESIGN.md), whose ascending indices carry no
/// orientation: after this, `inverted` cannot occur, while flat tetrahedra are still counted.
/// Tetrahedra with out-of-range or repeated indices are left alone (check_mesh counts them).
std::size_t orient_positively(const PointSet& points, std::span<Tet> tets);

nlohmann::json to_json(const CheckCounts& c);
nlohmann::json to_json(const CheckReport& r);

}  // namespace molar::triangulation
