#pragma once
/// \file material_mesh.hpp
/// The multi-material tooth mesh every later stage exchanges: `molar mesh` produces it, the quality
/// measures (quality.hpp) judge it and the FEM writers (fem_export.hpp) write it.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "molar/triangulation/mesh_data.hpp"

namespace molar::tooth {

/// A tetrahedron's tissue. The codes are the ones every format stores (cell data "material",
/// physical tags, `*ELSET` names, Medit references, TetGen region attributes); `outside` never
/// appears in a finished mesh (carving removes it).
enum class Material : std::int32_t { outside = 0, enamel = 1, dentine = 2, pulp = 3 };

inline constexpr std::array<Material, 3> tissues{Material::enamel, Material::dentine, Material::pulp};

/// "outside", "enamel", "dentine", "pulp".
std::string_view material_name(Material m) noexcept;
/// The inverse of material_name (the three tissues only); nullopt otherwise.
std::optional<Material> parse_material(std::string_view name) noexcept;

/// A labelled tetrahedral mesh in millimetres (world coordinates):
/// - `mesh.points`, `mesh.tets` (every tetrahedron positively oriented: det[p1−p0, p2−p0, p3−p0] > 0);
/// - `mesh.labels`: one Material code per tetrahedron (1 enamel, 2 dentine, 3 pulp);
/// - `mesh.points.steiner`: 1 for a point the mesher added (slab, segment or interface repair);
/// - `interface`: per point, 1 when the point lies on a material interface or on the outer surface
///   (a vertex of a face between two materials or between a tissue and the outside).
/// Every point is a vertex of at least one tetrahedron.
struct MaterialMesh {
  triangulation::MeshData mesh;
  std::vector<std::uint8_t> interface;
  std::string source;  ///< where the input came from, for headers and captions

  std::size_t tet_count() const noexcept { return mesh.tets.size(); }
  Material material(std::size_t tet) const noexcept { return static_cast<Material>(mesh.labels[tet]); }
};

}  // namespace molar::tooth
