#include "molar/experiments/mesh3_reference.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/make_mesh_3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace molar::experiments {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Domain = CGAL::Labeled_mesh_domain_3<K>;
using Tr = CGAL::Mesh_triangulation_3<Domain, CGAL::Default, CGAL::Sequential_tag>::type;
using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Tr>;
using Criteria = CGAL::Mesh_criteria_3<Tr>;

void require_positive(double v, const char* name) {
  if (!(v > 0) || !std::isfinite(v))
    throw std::invalid_argument(std::string("mesh3: ") + name + " must be a positive number, not " +
                                std::to_string(v));
}

/// The complex's cells as a MaterialMesh: vertices numbered in first-use order, tetrahedra turned
/// positive if CGAL's were not, subdomain index as material, interface flags from the complex's
/// facets (every facet in the complex separates two different subdomains, one possibly outside).
Mesh3Result to_material_mesh(const C3t3& c3t3) {
  Mesh3Result r;
  auto& m = r.mesh.mesh;
  const Tr& tr = c3t3.triangulation();
  const auto point = tr.geom_traits().construct_point_3_object();
  std::unordered_map<const void*, triangulation::Index> index;
  index.reserve(c3t3.number_of_vertices_in_complex());
  auto index_of = [&](Tr::Vertex_handle v) {
    const auto [it, added] = index.try_emplace(&*v, static_cast<triangulation::Index>(m.points.size()));
    if (added) {
      const K::Point_3& p = point(v->point());
      m.points.push_back(p.x(), p.y(), p.z());
    }
    return it->second;
  };
  m.tets.reserve(c3t3.number_of_cells_in_complex());
  m.labels.reserve(c3t3.number_of_cells_in_complex());
  for (auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c) {
    triangulation::Tet t;
    for (int i = 0; i < 4; ++i) t[i] = index_of(c->vertex(i));
    auto at = [&](int i) { return m.points[t[i]]; };
    double e[3][3];
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) e[i][k] = at(i + 1)[k] - at(0)[k];
    const double det = e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
                       e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
                       e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
    if (det < 0) {
      std::swap(t[0], t[1]);
      ++r.reoriented;
    }
    m.tets.push_back(t);
    m.labels.push_back(c3t3.subdomain_index(c));
  }
  r.mesh.interface.assign(m.points.size(), 0);
  for (auto f = c3t3.facets_in_complex_begin(); f != c3t3.facets_in_complex_end(); ++f) {
    ++r.surface_facets;
    for (int i = 0; i < 4; ++i) {
      if (i == f->second) continue;
      const auto it = index.find(&*f->first->vertex(i));
      if (it != index.end()) r.mesh.interface[it->second] = 1;
    }
  }
  return r;
}

}  // namespace

int phantom_subdomain(const tooth::MolarPhantom& phantom, double x, double y, double z) {
  if (phantom.pulp(x, y, z) < 0) return static_cast<int>(tooth::Material::pulp);
  if (phantom.dentine(x, y, z) < 0) return static_cast<int>(tooth::Material::dentine);
  if (phantom.enamel(x, y, z) < 0) return static_cast<int>(tooth::Material::enamel);
  return 0;
}

Box phantom_box(const tooth::MolarPhantom& phantom) {
  const auto& p = phantom.parameters();
  const double hx = 0.5 * std::max(p.crown_md, p.cervix_md) + p.root_splay + 1.0;
  const double hy = 0.5 * std::max(p.crown_bl, p.cervix_bl) + 1.0;
  const double root = std::max(p.mesial_root, p.distal_root);
  double top = p.crown_height;
  for (const auto& c : p.cusps) top = std::max(top, c.tip);
  return {{-hx, -hy, -root - 1.0}, {hx, hy, top + 1.0}};
}

Mesh3Result mesh3_phantom(const tooth::MolarPhantom& phantom, const Mesh3Options& o) {
  require_positive(o.facet_angle, "facet_angle");
  require_positive(o.facet_size, "facet_size");
  require_positive(o.facet_distance, "facet_distance");
  require_positive(o.cell_radius_edge_ratio, "cell_radius_edge_ratio");
  require_positive(o.cell_size, "cell_size");
  require_positive(o.relative_error_bound, "relative_error_bound");
  if (!(o.perturb_time_limit >= 0) || !(o.exude_time_limit >= 0))
    throw std::invalid_argument("mesh3: time limits must be non-negative");

  const Box b = phantom_box(phantom);
  CGAL::Random rng(o.seed);
  // The domain keeps a copy of the function; the phantom outlives the call.
  const Domain domain(
      [&phantom](const K::Point_3& p) { return phantom_subdomain(phantom, p.x(), p.y(), p.z()); },
      K::Iso_cuboid_3(b.lo[0], b.lo[1], b.lo[2], b.hi[0], b.hi[1], b.hi[2]), o.relative_error_bound,
      CGAL::Null_subdomain_index(), &rng);
  namespace params = CGAL::parameters;
  const Criteria criteria(params::facet_angle = o.facet_angle, params::facet_size = o.facet_size,
                          params::facet_distance = o.facet_distance,
                          params::cell_radius_edge_ratio = o.cell_radius_edge_ratio,
                          params::cell_size = o.cell_size);

  const auto wall0 = std::chrono::steady_clock::now();
  const std::clock_t cpu0 = std::clock();
  // time_limit 0 disables CGAL's limit (Sliver_perturber and Slivers_exuder stop at time_limit > 0 only).
  const C3t3 c3t3 = CGAL::make_mesh_3<C3t3>(
      domain, criteria,
      o.perturb ? params::perturb(params::time_limit = o.perturb_time_limit) : params::no_perturb(),
      o.exude ? params::exude(params::time_limit = o.exude_time_limit) : params::no_exude());
  const double cpu = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  Mesh3Result r = to_material_mesh(c3t3);
  r.seconds_mesh = wall;
  r.cpu_seconds_mesh = cpu;
  r.mesh.source = "CGAL Mesh_3 of the phantom molar";
  return r;
}

}  // namespace molar::experiments
