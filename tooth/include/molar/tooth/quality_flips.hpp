#pragma once
/// \file quality_flips.hpp
/// Sliver removal by topological flips (2-3, and edge removal: 3-2, 4-4 and rings of 5 to 7), the first tool
/// of TetGen's `-O` and of Klingner and Shewchuk's Stellar ("Aggressive tetrahedral mesh improvement", IMR
/// 2007): a Delaunay mesh of given points keeps flat tetrahedra (four nearly cospherical points, as stacked
/// contours and grids give in abundance), and replacing the tetrahedra around a face or an edge by another
/// tessellation of the same polyhedron often removes them without moving or adding a point.
///
/// A flip is made only when
///  - every tetrahedron it removes has the same label (material interfaces, the outer surface and
///    the boundary are made of faces it never touches: a face is removed only between two
///    tetrahedra of one label, an edge only when its whole ring is one label and closed);
///  - every tetrahedron it creates is positively oriented by an exact orientation predicate
///    (CGAL's Epick) in the order inherited from the removed tetrahedron whose outer face it keeps —
///    then the new tetrahedra tile the same polyhedron exactly (their boundary chain is the old one,
///    and a positive tiling of a chain covers its inside once);
///  - `admissible` accepts each new tetrahedron (the tooth mesher: all four vertices within one slab,
///    so no tetrahedron crosses a cut, and no face in a cut or edge in a cut is ever removed);
///  - the smallest quality (the least sine of the six dihedral angles: small for angles near 0° and
///    near 180° alike) of the new tetrahedra exceeds that of the removed ones by `min_gain`.
/// Every flip raises the local minimum, so the process ends; the rounds bound it anyway.
/// With `max_interface_move`, a flat tetrahedron lying in an interface may first take the label of
/// the other side (its own volume moves, never more than its thickness away from the interface),
/// so that the flips of that label can remove it; each such move is counted with its volume.
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "molar/triangulation/mesh_data.hpp"

namespace molar::tooth {

struct FlipOptions {
  /// Tetrahedra whose least dihedral sine is below sin(this angle) are worked on.
  double target_degrees = 20.0;
  double min_gain = 1e-6;  ///< a flip must raise the local least sine by this much
  std::size_t max_rounds = 8;
  std::size_t max_ring = 7;  ///< edge removal for rings of 3 to this many tetrahedra (at most 7)
  /// A flat tetrahedron lying in an interface (two faces towards its own label, two towards one
  /// other mobile label) and thinner than this (mm; its least altitude) may change sides when no
  /// flip of its own label removes it: it takes the other label and the flips of that label are
  /// tried; the interface moves by at most the tetrahedron's thickness. 0: never.
  double max_interface_move = 0.0;
  /// Which tetrahedra may change sides (the tooth mesher: not those with a face in a cut, whose
  /// label the slice fixes). Empty: all.
  std::function<bool(const triangulation::Tet&)> may_change_sides;
};

struct FlipReport {
  std::size_t flips_23 = 0, flips_32 = 0, flips_44 = 0;
  std::size_t edge_removals = 0;        ///< edges with rings of 5 to 7 tetrahedra removed
  std::size_t interface_moves = 0;      ///< flat tetrahedra that changed sides to be flipped away
  double interface_moved_volume = 0.0;  ///< their total volume (mm³): the material moved
  std::size_t rounds = 0;
  std::size_t below_target_before = 0, below_target_after = 0;
  double min_sine_before = 0.0, min_sine_after = 0.0;
  double seconds = 0.0;
};

/// Improves `tets` (positively oriented, face-conforming, over `points`) in place; `labels` (one per
/// tetrahedron) follow. Only tetrahedra whose label `mobile` accepts are worked on. Returns what was done.
FlipReport improve_by_flips(const std::vector<std::array<double, 3>>& points,
                            std::vector<triangulation::Tet>& tets, std::vector<int>& labels,
                            const std::function<bool(const triangulation::Tet&)>& admissible,
                            const std::function<bool(int label)>& mobile, const FlipOptions& options = {});

/// The least sine of the six dihedral angles of a tetrahedron (0 for a flat one).
double min_dihedral_sine(const std::array<double, 3>& a, const std::array<double, 3>& b,
                         const std::array<double, 3>& c, const std::array<double, 3>& d) noexcept;

}  // namespace molar::tooth
