#pragma once
/// \file triangulation.hpp
/// The triangulation object: a 3D Delaunay triangulation built from points with a predicate backend
/// × degeneracy strategy chosen once at run time, that accepts more points after it is built,
/// answers queries and hands out the finite mesh with the input's indices.
///
/// The interface is virtual (one call per query or batch, never per predicate); the implementation
/// `BasicTriangulation<B, S>` (basic_triangulation.hpp) is the Watson core templated on both plug
/// points, and the degeneracy registry (degeneracy/registry.hpp) maps the names to one of its
/// instantiations — the same split as CGAL's triangulation over a traits class, chosen here at run
/// time because the testbed's point is to swap backends and strategies from the command line.
///
/// Vertex names follow DESIGN.md, "Indices are the input's": input point i (counted over every batch
/// inserted, in the order given) is vertex i; Steiner points a strategy added follow all input points,
/// in the order they were created, so their names shift when more input points arrive. Exact
/// duplicates merge into the first occurrence (the smallest input index of the group names the
/// vertex). Cell ids are slots of the current mesh and stay valid until the next insertion.
#include <array>
#include <cstddef>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "molar/triangulation/delaunay_types.hpp"
#include "molar/triangulation/mesh_data.hpp"
#include "molar/triangulation/tet_mesh.hpp"

namespace molar::triangulation {

/// The input cannot be triangulated at all (fewer than 4 distinct points, all coplanar): exit code 2.
class DegenerateInput : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using CellId = Index;

/// Where a point lies with respect to the triangulation (exact with an exact backend).
struct Location {
  enum class Kind { inside, on_face, on_edge, on_vertex, outside_hull, failed };
  Kind kind = Kind::failed;
  CellId cell = no_index;  ///< a finite cell containing the point, or a ghost cell whose hull face it sees
  /// on_vertex: that vertex's name.
  Index vertex = no_index;
};

class Triangulation {
 public:
  virtual ~Triangulation() = default;

  /// Inserts the first points (at least 4 affinely independent ones) in the configured order.
  /// Throws DegenerateInput when they have no 3D triangulation. Returns false with `failure()` set
  /// when the core gives up (a weak backend: walk bound exceeded).
  virtual bool build(const PointSet& points) = 0;
  /// The same triangulation without a second copy of the coordinates (24 bytes per point less at
  /// the peak): the triangulation takes `points.xyz` over (moved from; the labels stay the
  /// caller's) and `take()` hands it back, bit-identical and in input order, in
  /// DelaunayResult::input_xyz — with every point inserted later by `insert` after them. A strategy
  /// that moves or adds points (a `prepare` or `recover` hook) and the box hull work on a copy, as
  /// build(const PointSet&) does, and hand the caller's buffer back unchanged all the same. When it
  /// throws, the points are lost with the triangulation.
  virtual bool build(PointSet&& points) = 0;
  /// Inserts more points into the built triangulation; they become input points size()…, in order.
  virtual bool insert(const PointSet& points) = 0;

  /// Input points given so far (every batch), and the Steiner points the strategy added.
  virtual std::size_t input_count() const = 0;
  virtual std::size_t steiner_count() const = 0;
  /// Steiner point k (3 doubles), vertex input_count() + k.
  virtual std::array<double, 3> steiner_point(std::size_t k) const = 0;
  /// Whether the core gave up, and why.
  virtual bool failed() const = 0;
  virtual const std::string& failure() const = 0;

  // ---- queries ---------------------------------------------------------------------------------
  virtual Location locate(const double* p) = 0;
  /// Every live cell id (finite and ghost).
  virtual std::vector<CellId> cells() const = 0;
  virtual bool is_ghost(CellId c) const = 0;
  /// The cell's four vertex names (infinite_vertex for a ghost's apex; box corners as box_vertex).
  virtual std::array<Index, 4> cell_vertices(CellId c) const = 0;
  /// The cell across face f (opposite vertex slot f) and that face's index in it.
  virtual std::pair<CellId, int> neighbour(CellId c, int f) const = 0;
  /// Cells (finite and ghost) with vertex `name`; empty for a name that is no vertex.
  virtual std::vector<CellId> cells_around_vertex(Index name) const = 0;
  /// Cells with edge (a, b), in turning order around it; empty when (a, b) is no edge.
  virtual std::vector<CellId> cells_around_edge(Index a, Index b) const = 0;
  /// The convex hull faces (box mode: the box's), each as three names seen counter-clockwise from
  /// outside — the finite faces of the ghost cells.
  virtual std::vector<std::array<Index, 3>> hull_faces() const = 0;

  // ---- results ---------------------------------------------------------------------------------
  /// The finite mesh with final names (box corners and their cells dropped), the statistics, the
  /// strategy's counters and the predicate statistics of this object's work. The triangulation is
  /// unchanged and can take more points.
  virtual DelaunayResult extract() const = 0;
  /// Like extract, but hands the arrays over without a copy (peak memory stays that of the mesh);
  /// the triangulation is empty afterwards and `insert` throws std::logic_error. After
  /// build(PointSet&&), DelaunayResult::input_xyz holds the input coordinates.
  virtual DelaunayResult take() = 0;
};

/// Box corners' names in cell_vertices (never in an extracted mesh): box_vertex + corner (0..7).
inline constexpr Index box_vertex = 0xFFFFFFF0u;

}  // namespace molar::triangulation
