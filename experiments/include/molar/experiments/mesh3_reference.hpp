#pragma once
/// \file mesh3_reference.hpp
/// A reference mesh of the phantom molar by CGAL Mesh_3 (5.5), to compare `molar mesh` with side by
/// side (tooth/README.md, "Quality"; the program is `molar-mesh3-phantom`). The three implicit
/// solids become one labelling function point → subdomain, `Labeled_mesh_domain_3` finds the
/// surfaces between subdomains by bisection, and `make_mesh_3` refines (Delaunay refinement of the
/// restricted Delaunay surface and of the volume), then perturbs and exudes slivers. Sequential
/// (CGAL::Sequential_tag), seeded and without time limits, so a run is repeatable.
///
/// No 1D features are protected: the curve where enamel thins to nothing at the CEJ (enamel,
/// dentine and the outside meet there) is approximated by the surface criteria only.
#include <cstdint>

#include "molar/tooth/material_mesh.hpp"
#include "molar/tooth/phantom.hpp"

namespace molar::experiments {

/// Mesh_3's criteria and settings. Defaults suit the phantom's millimetre scale: canals 0.16–0.4 mm
/// in radius, enamel 0–2.3 mm thick, about 700 mm³ of tooth.
struct Mesh3Options {
  double facet_angle = 25.0;            ///< lower bound on surface facet angles (degrees; ≤ 30 terminates)
  double facet_size = 0.6;              ///< upper bound on surface Delaunay ball radii (mm)
  double facet_distance = 0.03;         ///< upper bound on facet-centre to surface distance (mm)
  double cell_radius_edge_ratio = 3.0;  ///< upper bound on circumradius / shortest edge (> 2 terminates)
  double cell_size = 0.8;               ///< upper bound on circumradii of tetrahedra (mm)
  /// Bisection of a segment crossing a surface stops when it is shorter than this times half the
  /// bounding box's diagonal (CGAL Labeled_mesh_domain_3): 1e-6 of about 15 mm is 15 nm, far below
  /// facet_distance. CGAL's default is 1e-3 (15 µm here).
  double relative_error_bound = 1e-6;
  bool perturb = true;  ///< sliver perturbation (Tournois et al. 2009)
  bool exude = true;    ///< sliver exudation (Cheng et al. 2000)
  /// Time limits of perturbation and exudation (seconds; 0 = none, they stop when no sliver
  /// improves). CGAL's default is the refinement's own wall time, which makes the output depend on
  /// the machine's load: two runs gave 43 306 and 43 332 tetrahedra.
  double perturb_time_limit = 0;
  double exude_time_limit = 0;
  std::uint32_t seed = 0;  ///< CGAL::Random seed for the initial surface points
};

/// The subdomain of a point, as Mesh_3 sees the phantom: pulp (3) if pulp < 0, else dentine (2) if
/// dentine < 0, else enamel (1) if enamel < 0, else 0 (outside). Codes are tooth::Material codes.
int phantom_subdomain(const tooth::MolarPhantom& phantom, double x, double y, double z);

/// The box Mesh_3 searches: the phantom's crown widths and root lengths plus 1 mm on every side.
struct Box {
  double lo[3], hi[3];
};
Box phantom_box(const tooth::MolarPhantom& phantom);

struct Mesh3Result {
  tooth::MaterialMesh mesh;        ///< positively oriented, labelled 1/2/3, interface flags set
  double seconds_mesh = 0;         ///< wall time of make_mesh_3 (refine, perturb, exude)
  double cpu_seconds_mesh = 0;     ///< its CPU time (robust on a busy machine)
  std::size_t surface_facets = 0;  ///< facets in the complex (between different subdomains)
  std::size_t reoriented = 0;      ///< tetrahedra CGAL gave negatively oriented (expected 0)
};

/// Meshes the phantom. Throws std::invalid_argument for a non-positive criterion.
Mesh3Result mesh3_phantom(const tooth::MolarPhantom& phantom, const Mesh3Options& options = {});

}  // namespace molar::experiments
