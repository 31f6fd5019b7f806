#pragma once
/// \file tooth_mesher.hpp
/// `molar mesh`: slices → labelled, carved, repaired multi-material tetrahedral mesh. The stages
/// (tooth/README.md, "The tooth mesh", gives each rule and why):
///  1. points: the resampled contour points of every slice, and interior points on each cut;
///  2. Delaunay through the triangulation object (any backend × strategy);
///  3. slab conformity: every tetrahedron between two adjacent cuts (a point on the crossed cut
///     killing each one that spans a cut) and every contour segment an edge of the mesh (encroached
///     segments split at their midpoints), each point inserted through the core;
///  4. labels: a tetrahedron with a face in a cut takes that face's region in the slice; every other
///     one the shape-based interpolation of the slice fields at its centroid (slice_fields.hpp), or
///     the true solids when there are some (the phantom);
///  5. carving: the outside removed, detached fragments and material islands below a volume dropped
///     or absorbed;
///  6. interface repair: tetrahedra whose label disagrees with the field at an edge midpoint by more
///     than a tolerance, and material surfaces that are not closed manifolds, repaired by inserting
///     the field's zero crossing on the longest offending edge, within a bound on rounds and on the
///     shortest edge.
#include <array>
#include <cstddef>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "molar/tooth/material_mesh.hpp"
#include "molar/tooth/points.hpp"
#include "molar/tooth/quality_flips.hpp"
#include "molar/tooth/slices.hpp"
#include "molar/tooth/solids.hpp"

namespace molar::tooth {

struct ToothMeshOptions {
  /// Which tissues the mesh keeps: all three, or the enamel-only mesh of the paper (every tissue
  /// labelled enamel: the tooth as one solid).
  bool enamel_only = false;
  std::string predicates = "adaptive";
  std::string strategy = "symbolic";
  PointCloudOptions points;  ///< contour resampling (point_spacing, fit tolerance)
  /// Interior points on each cut: a square grid of this spacing (mm) over the frame, kept at least
  /// half a spacing from every contour. 0: none (the frame only). Negative: auto, the mean distance
  /// between cuts (tetrahedra then have roughly equal extent along and across the cuts). The frame, a
  /// rectangle around the contours sampled at this spacing (or the mean distance between cuts) on
  /// every cut, is always added.
  double interior_spacing = -1.0;
  /// Layers of points between adjacent cuts (tooth/README.md, "Points between the cuts"): each
  /// slab gets this many planes at equal heights, and on each the zero sets of the labelling fields
  /// (the two cuts' contour points moved onto them), a point every point spacing; the middle layer
  /// also gets the interior grid. 0: none (the published method: points on the cuts only). Negative:
  /// auto, as many as make the layers about one point spacing apart (slab thickness / spacing − 1).
  int layers = 0;
  bool repair = true;
  /// Sliver removal by 2-3, 3-2 and 4-4 flips inside each material after the repair
  /// (quality_flips.hpp): the mesh then is no longer Delaunay, but keeps every point, the cuts'
  /// faces, the interfaces and the outer surface.
  bool improve = true;
  double flip_target_degrees = 20.0;
  /// Flips may move an interface across a flat tetrahedron thinner than this fraction of the point
  /// spacing (FlipOptions::max_interface_move; a quarter of the repair tolerance at the paper's
  /// spacing); 0: interfaces never move. Larger moves remove more slivers but leave more ruptures
  /// (tooth/README.md, stage 7).
  double interface_move_fraction = 0.05;  ///< tetrahedra with a dihedral angle below this (or above 180 − it)
  /// Labels from the slices only, even when a SolidOracle is given.
  bool slice_labels = false;
  std::size_t max_conformity_rounds = 40;
  std::size_t max_repair_rounds = 8;
  /// A sample disagrees with a label only when the field there is beyond this distance (mm) from
  /// the boundary: below it the disagreement is the piecewise-linear interface's own approximation.
  double repair_tolerance = 0.05;
  /// Repair never creates an edge shorter than this fraction of the point spacing.
  double min_edge_fraction = 0.2;
  /// Connected pieces of the tooth, and islands of one material inside another, with less than
  /// this fraction of the tooth's volume are removed (pieces) or take their neighbours' material
  /// (islands).
  double min_fragment_fraction = 1e-3;
  /// A piece of a material apart from the rest of it is joined to another piece through at most
  /// this many tetrahedra without a face in a cut, which take its material (0: never).
  std::size_t max_bridge_tetrahedra = 4;
  /// Refuse to insert more points than this in total (conformity and repair together).
  std::size_t max_points = 20'000'000;
  std::function<void(const std::string& stage)> progress;
};

/// What each stage did; to_json for `--stats`.
struct ToothMeshReport {
  std::size_t slices = 0;
  std::size_t contour_points = 0;
  std::size_t interior_points = 0;        ///< grid points on the cuts inside the tooth
  std::size_t scaffold_points = 0;        ///< grid points on the cuts outside the tooth (carved away)
  std::size_t frame_points = 0;           ///< the rectangle around the contours on every cut
  std::size_t layers = 0;                 ///< layers of points per slab (ToothMeshOptions::layers resolved)
  std::size_t layer_points = 0;           ///< on the material boundaries between the cuts (layers)
  std::size_t layer_interior_points = 0;  ///< grid points inside the tooth on the middle layer
  std::size_t slab_points = 0;            ///< inserted on cuts to kill tetrahedra spanning a cut
  std::size_t segment_points = 0;         ///< midpoints of encroached contour segments
  std::size_t repair_points = 0;          ///< interface zero crossings and midpoints
  std::size_t conformity_rounds = 0;
  std::size_t spanning_left = 0;  ///< tetrahedra still spanning a cut (0 unless the bound hit)
  std::size_t missing_segments_left = 0;
  std::size_t delaunay_tetrahedra = 0;  ///< before carving
  std::size_t carved_outside = 0;
  std::size_t carved_fragments = 0;    ///< tetrahedra of detached pieces removed
  std::size_t relabelled_islands = 0;  ///< tetrahedra of small material islands relabelled
  std::size_t bridged_pieces = 0;      ///< pieces of a material joined to another piece of it
  std::size_t bridge_tetrahedra = 0;   ///< tetrahedra relabelled to join them
  double bridge_volume = 0.0;          ///< their volume (mm³): material moved against the field
  std::size_t unbridged_pieces = 0;    ///< pieces no bridge within the bound reached
  std::size_t ruptures_found = 0;      ///< in the first repair round
  std::size_t ruptures_left = 0;       ///< after the last
  /// Of ruptures_left, those whose repair point would come within the shortest-edge bound
  /// (min_edge_fraction of the point spacing) of a vertex: left by that bound, not by the rounds.
  std::size_t ruptures_left_at_min_edge = 0;
  std::size_t nonmanifold_found = 0;  ///< non-manifold edges and vertices of material surfaces, first round
  std::size_t nonmanifold_left = 0;
  std::size_t relabelled_nonmanifold = 0;  ///< tetrahedra relabelled around non-manifold edges at the end
  std::size_t repair_rounds = 0;
  std::size_t slice_vs_solid_disagreements = 0;  ///< tetrahedra whose slice label differs from the solid's
  std::size_t labelled_by_solid = 0;
  FlipReport flips;                                      ///< sliver flips (zero when options.improve is off)
  std::array<std::size_t, 4> tets_per_material{};        ///< indexed by Material
  std::array<std::size_t, 4> components_per_material{};  ///< face-connected components
  std::array<double, 4> volume_per_material{};
  std::array<double, 4> trapezoid_volume{};  ///< trapezoid rule over the slice regions' areas
  double seconds_delaunay = 0, seconds_conformity = 0, seconds_labels = 0, seconds_repair = 0,
         seconds_total = 0;
  std::string failure;  ///< why the core gave up, when it did
};

nlohmann::json to_json(const ToothMeshReport& r);
/// A few lines for the terminal.
std::string summary_text(const ToothMeshReport& r);

/// Meshes a validated slice set. `solid`, when given and options.slice_labels is off, labels the
/// tetrahedra that have no face in a cut. Throws io::InputError (naming `file`, slice and contour)
/// for input that cannot be meshed, triangulation::DegenerateInput for a single slice or a flat
/// stack, std::runtime_error when the core gives up.
MaterialMesh mesh_slices(const SliceSet& set, const ToothMeshOptions& options, ToothMeshReport& report,
                         const SolidOracle& solid = {}, const std::string& file = "slices");

}  // namespace molar::tooth
