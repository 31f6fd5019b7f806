#pragma once
/// \file mesh_data.hpp
/// The plain data every part exchanges: a point set (flat xyz), tetrahedra as 4 input indices,
/// and optional per-vertex and per-tetrahedron fields. Indices are the input's (DESIGN.md): vertex i
/// is input point i; Steiner points follow the input points.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace molar::triangulation {

using Index = std::uint32_t;
inline constexpr Index no_index = 0xFFFFFFFFu;

struct PointSet {
  std::vector<double> xyz;  ///< x0 y0 z0 x1 y1 z1 ...

  std::size_t size() const noexcept { return xyz.size() / 3; }
  bool empty() const noexcept { return xyz.empty(); }
  const double* operator[](std::size_t i) const noexcept { return xyz.data() + 3 * i; }
  double* operator[](std::size_t i) noexcept { return xyz.data() + 3 * i; }
  void push_back(double x, double y, double z) {
    xyz.push_back(x);
    xyz.push_back(y);
    xyz.push_back(z);
  }
  void reserve(std::size_t n) { xyz.reserve(3 * n); }
};

using Tet = std::array<Index, 4>;

/// A tetrahedral mesh as written to and read from files.
struct MeshData {
  PointSet points;
  std::vector<Tet> tets;
  /// Per vertex: 1 for a Steiner point added by a strategy (empty = none). Written to .vtu as
  /// point data "steiner".
  std::vector<std::uint8_t> steiner;
  /// Per tetrahedron: a material label (empty = none). Written as cell data / region attribute.
  std::vector<int> labels;
};

}  // namespace molar::triangulation
