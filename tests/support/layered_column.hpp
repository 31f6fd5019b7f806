#pragma once
/// \file layered_column.hpp
/// A structured multi-material test mesh: the box [0, a] x [0, b] x [0, L1 + L2 + ...] cut into
/// nx x ny hexahedra per layer of cells, each hexahedron split into 6 tetrahedra along its main
/// diagonal (Kuhn's subdivision, the same in every cell, so neighbouring cells share their faces'
/// diagonals and the mesh is conforming). Each layer of cells carries one material, so every
/// material interface is a plane of element faces.
#include <array>
#include <cstddef>
#include <utility>
#include <vector>

#include "molar/tooth/material_mesh.hpp"

namespace molar::test_support {

struct Layer {
  tooth::Material material;
  int cells;         ///< hexahedra along z
  double thickness;  ///< mm
};

struct LayeredColumn {
  tooth::MaterialMesh mesh;
  std::vector<triangulation::Index> bottom, top;  ///< the points at z = 0 and at the top
  double area = 0;                                ///< a·b
};

inline double signed_volume6(const triangulation::PointSet& p, const triangulation::Tet& t) {
  const double* a = p[t[0]];
  double u[3], v[3], w[3];
  for (int k = 0; k < 3; ++k) {
    u[k] = p[t[1]][k] - a[k];
    v[k] = p[t[2]][k] - a[k];
    w[k] = p[t[3]][k] - a[k];
  }
  return u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
         u[2] * (v[0] * w[1] - v[1] * w[0]);
}

/// Builds the column; every tetrahedron positively oriented. Interface flags mark the points on the
/// planes between layers and on the outer surface; the point nearest the middle of the bottom face
/// is flagged Steiner (so the flag fields are not all zero).
inline LayeredColumn layered_column(double a, double b, int nx, int ny, const std::vector<Layer>& layers) {
  LayeredColumn col;
  col.area = a * b;
  std::vector<double> z{0.0};
  std::vector<tooth::Material> cell_material;
  for (const Layer& l : layers)
    for (int k = 0; k < l.cells; ++k) {
      z.push_back(z.back() + l.thickness / l.cells);
      cell_material.push_back(l.material);
    }
  const int nz = static_cast<int>(cell_material.size());
  auto id = [&](int i, int j, int k) {
    return static_cast<triangulation::Index>((k * (ny + 1) + j) * (nx + 1) + i);
  };
  auto& pts = col.mesh.mesh.points;
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        pts.push_back(a * i / nx, b * j / ny, z[k]);
        bool on_plane = k == 0 || k == nz || (cell_material[k - 1] != cell_material[k]);
        bool on_side = i == 0 || i == nx || j == 0 || j == ny;
        col.mesh.interface.push_back(on_plane || on_side ? 1 : 0);
        pts.steiner.push_back(k == 0 && i == nx / 2 && j == ny / 2 ? 1 : 0);
        if (k == 0) col.bottom.push_back(id(i, j, k));
        if (k == nz) col.top.push_back(id(i, j, k));
      }
  // Kuhn: one tetrahedron per order in which the axes are crossed from corner 0 to corner 7.
  const std::array<std::array<int, 3>, 6> orders{
      {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        for (const auto& order : orders) {
          std::array<int, 3> c{i, j, k};
          triangulation::Tet t;
          t[0] = id(c[0], c[1], c[2]);
          for (int s = 0; s < 3; ++s) {
            ++c[order[s]];
            t[s + 1] = id(c[0], c[1], c[2]);
          }
          if (signed_volume6(pts, t) < 0) std::swap(t[1], t[2]);
          col.mesh.mesh.tets.push_back(t);
          col.mesh.mesh.labels.push_back(static_cast<int>(cell_material[k]));
        }
  col.mesh.source = "layered column";
  return col;
}

}  // namespace molar::test_support
