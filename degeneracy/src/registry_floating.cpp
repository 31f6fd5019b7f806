// The Watson core instantiated for the `floating` backend and every strategy.
#include "molar/degeneracy/registry.hpp"
#include "molar/degeneracy/strategies.hpp"
#include "molar/predicates/floating.hpp"

namespace molar::degeneracy::detail {

triangulation::DelaunayResult triangulate_floating(const triangulation::PointSet& points,
                                             const triangulation::DelaunayOptions& options) {
  return triangulate_with<predicates::Floating>(points, options);
}

}  // namespace molar::degeneracy::detail
