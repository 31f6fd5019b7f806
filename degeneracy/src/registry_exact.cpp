// The Watson core instantiated for the `exact` backend and every strategy.
#include "molar/degeneracy/registry.hpp"
#include "molar/degeneracy/strategies.hpp"
#include "molar/predicates/exact.hpp"

namespace molar::degeneracy::detail {

triangulation::DelaunayResult triangulate_exact(const triangulation::PointSet& points,
                                             const triangulation::DelaunayOptions& options) {
  return triangulate_with<predicates::Exact>(points, options);
}

}  // namespace molar::degeneracy::detail
