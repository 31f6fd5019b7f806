#pragma once
/// \file cgal_oracle.hpp
/// CGAL's Delaunay_triangulation_3 (Epick) as the tests' oracle: the canonical `.tets` of the same
/// points, with duplicates merged into their first occurrence as molar does.
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <map>
#include <tuple>
#include <vector>

#include "molar/io/io.hpp"
#include "molar/triangulation/mesh_data.hpp"

namespace molar::test_support {

inline std::vector<triangulation::Tet> cgal_delaunay(const triangulation::PointSet& points) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Vb = CGAL::Triangulation_vertex_base_with_info_3<triangulation::Index, K>;
  using Tds = CGAL::Triangulation_data_structure_3<Vb>;
  using Dt = CGAL::Delaunay_triangulation_3<K, Tds>;
  std::map<std::tuple<double, double, double>, triangulation::Index> first;
  std::vector<std::pair<K::Point_3, triangulation::Index>> in;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double* p = points[i];
    if (first.emplace(std::make_tuple(p[0], p[1], p[2]), static_cast<triangulation::Index>(i)).second)
      in.emplace_back(K::Point_3(p[0], p[1], p[2]), static_cast<triangulation::Index>(i));
  }
  Dt dt(in.begin(), in.end());
  std::vector<triangulation::Tet> tets;
  for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c)
    tets.push_back({c->vertex(0)->info(), c->vertex(1)->info(), c->vertex(2)->info(), c->vertex(3)->info()});
  return io::canonical_tets(std::move(tets));
}

}  // namespace molar::test_support
