#pragma once
/// \file quality.hpp
/// Shape measures of linear tetrahedra and their per-material summary (tooth/README.md, "Quality",
/// states every definition with its source). The measures that have a Verdict namesake follow the
/// Verdict manual (Stimpson, Ernst, Knupp, Pébay, Thompson 2007) so that VTK's vtkMeshQuality, which
/// calls Verdict, can check them cell by cell (tests/integration/tooth_quality_vtk_test.cpp).
#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "molar/tooth/material_mesh.hpp"

namespace molar::tooth {

using Vec3 = std::array<double, 3>;

/// The edges of a tetrahedron (v0 v1 v2 v3) in the order every per-edge array below uses:
/// 01, 02, 03, 12, 13, 23.
inline constexpr std::array<std::array<int, 2>, 6> tet_edges{
    {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}}};

/// The measures of one tetrahedron. For a degenerate tetrahedron (zero volume) the ratios are
/// +infinity and the scaled Jacobian is 0; an inverted one (negative volume) has a negative volume
/// and scaled Jacobian, and its angles and ratios are those of its mirror image.
struct TetQuality {
  double volume = 0;  ///< det[v1−v0, v2−v0, v3−v0] / 6 (signed; Verdict "Volume")
  /// Interior dihedral angle at each edge (tet_edges order), degrees in [0, 180]: π minus the angle
  /// between the outward normals of the edge's two faces (Shewchuk 2002, section 3).
  std::array<double, 6> dihedral{};
  double min_dihedral = 0;     ///< degrees; 70.53 (acos 1/3) for the regular tetrahedron
  double max_dihedral = 0;     ///< degrees
  double radius_ratio = 0;     ///< R / (3r): circumradius over 3 × inradius, ≥ 1 (Verdict "Radius Ratio")
  double aspect_ratio = 0;     ///< ℓmax / (2√6 r), ≥ 1 (Verdict "Aspect Ratio")
  double edge_ratio = 0;       ///< ℓmax / ℓmin, ≥ 1 (Verdict "Edge Ratio")
  double scaled_jacobian = 0;  ///< min over corners of √2 · det / (product of its 3 edges) (Verdict)
};

/// All measures but the Verdict angle. Cost: 6 cross products, 6 atan2, a few square roots.
TetQuality tet_quality(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& p3) noexcept;

/// VTK's tetrahedron "MinAngle" (Verdict `tet_minimum_angle`), degrees: the smallest angle between
/// the *unoriented* normals ab×bc, ab×ad, ad×cd, bc×cd of the four faces, taken over all six pairs.
/// Each pair's angle is a dihedral angle or its supplement depending on the cross products' order,
/// so this is not the minimum dihedral angle (it is for the regular and the right-corner
/// tetrahedron; for (0,0,0), (2,0,0), (0,1,0), (0,0,3) it is 64.6° where the true minimum is 31.0°).
/// Provided only to compare with VTK; use TetQuality::min_dihedral.
double verdict_min_angle(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& p3) noexcept;

/// The measures of tetrahedron `t` of a mesh.
TetQuality tet_quality(const triangulation::MeshData& mesh, std::size_t t) noexcept;

/// Width of the dihedral histogram's bins (degrees); the histogram covers [0, 180] in 36 bins, the
/// last one closed.
inline constexpr double dihedral_bin_width = 5.0;
inline constexpr int dihedral_bins = 36;

/// The summary of one material (or of the whole mesh).
struct MaterialQuality {
  int code = 0;                ///< Material code (1 enamel, 2 dentine, 3 pulp); −1 for the total
  std::string name;            ///< material_name(code), "total", or "label N" for another code
  std::uint64_t tets = 0;      ///< tetrahedra
  std::uint64_t inverted = 0;  ///< tetrahedra with volume ≤ 0
  double volume = 0;           ///< sum of signed volumes (mm³)
  double min_dihedral = 0;     ///< degrees (0 when there are no tetrahedra)
  double max_dihedral = 0;     ///< degrees
  /// Radius ratio at the 5th, 50th and 95th percentile, nearest rank: the value of rank ⌈p·n/100⌉
  /// in ascending order (0 when there are no tetrahedra; +infinity where degenerate ones reach it).
  std::array<double, 3> radius_ratio_percentiles{};
  std::uint64_t below_5 = 0;       ///< tetrahedra with a dihedral angle below 5°
  std::uint64_t above_175 = 0;     ///< tetrahedra with a dihedral angle above 175°
  double min_scaled_jacobian = 0;  ///< (0 when there are no tetrahedra)
  /// All six dihedral angles of every tetrahedron, in bins of dihedral_bin_width degrees.
  std::array<std::uint64_t, dihedral_bins> dihedral_histogram{};
};

inline constexpr std::array<double, 3> radius_ratio_percentile_levels{5.0, 50.0, 95.0};

struct QualityReport {
  std::vector<MaterialQuality> materials;  ///< one per label present, ascending code
  MaterialQuality total;                   ///< every tetrahedron (code −1, name "total")
};

/// One pass over the tetrahedra plus three selections (std::nth_element) per material for the
/// percentiles: O(n) time, one double per tetrahedron of extra memory. Without labels (empty
/// `mesh.labels`) the report has the total only.
QualityReport quality(const MaterialMesh& mesh);
QualityReport quality(const triangulation::MeshData& mesh);

/// JSON form: {"materials": [...], "total": {...}}; each entry has the fields of MaterialQuality
/// (radius ratio percentiles as "radius_ratio_p5", "_p50", "_p95"; non-finite numbers as the
/// strings "inf", "-inf", "nan", which JSON has no numbers for). from_json reads it back exactly.
nlohmann::json to_json(const QualityReport& report);
QualityReport quality_report_from_json(const nlohmann::json& j);

/// A short fixed-width table, one line per material and one for the total.
std::string quality_table(const QualityReport& report);

}  // namespace molar::tooth
