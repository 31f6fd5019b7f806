// The Watson core instantiated for the `cgal` backend and every strategy.
#include "molar/degeneracy/registry.hpp"
#include "molar/degeneracy/strategies.hpp"
#include "molar/predicates/cgal.hpp"

namespace molar::degeneracy::detail {

triangulation::DelaunayResult triangulate_cgal(const triangulation::PointSet& points,
                                             const triangulation::DelaunayOptions& options) {
  return triangulate_with<predicates::Cgal>(points, options);
}

}  // namespace molar::degeneracy::detail
