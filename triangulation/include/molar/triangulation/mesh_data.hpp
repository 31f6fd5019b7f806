#pragma once
/// \file mesh_data.hpp
/// The plain data every part exchanges: a point set (flat xyz), tetrahedra as 4 input indices,
/// and optional per-point (in PointSet) and per-tetrahedron fields. Indices are the input's (DESIGN.md):
/// vertex i is input point i; Steiner points follow the input points.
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
  /// Per point: an integer label (a material, region or boundary marker read from the input, e.g.
  /// the 4th column of an .xyz); empty = none, else exactly one per point.
  std::vector<std::int32_t> labels;
  /// Per point: 1 for a Steiner point (added by a strategy or by interface repair, not an input
  /// point), else 0; empty = none, else exactly one per point. Written by every format that can
  /// carry a flag, so `molar check POINTS MESH` can account for them.
  std::vector<std::uint8_t> steiner;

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

/// Prefetches the point at p (three doubles, 24 bytes) for reading: both of its ends, since one point
/// in four straddles two cache lines and a prefetch of its first byte leaves the second line to
/// whoever reads it (the checker's tetrahedron pass, 1M uniform points, one thread: 1.27–1.31 s with
/// the first line only, 1.16–1.17 s with both).
inline void prefetch_point(const double* p) noexcept {
  __builtin_prefetch(p);
  __builtin_prefetch(p + 2);
}

using Tet = std::array<Index, 4>;

/// A tetrahedral mesh as written to and read from files.
struct MeshData {
  PointSet points;
  std::vector<Tet> tets;
  /// Per tetrahedron: a material label (empty = none). Written as cell data / region attribute.
  std::vector<int> labels;
};

}  // namespace molar::triangulation
