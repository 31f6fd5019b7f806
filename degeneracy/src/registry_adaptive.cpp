// The Watson core instantiated for the `adaptive` backend and every strategy.
#include "molar/degeneracy/registry.hpp"
#include "molar/degeneracy/strategies.hpp"
#include "molar/predicates/adaptive.hpp"

namespace molar::degeneracy::detail {

triangulation::DelaunayResult triangulate_adaptive(const triangulation::PointSet& points,
                                             const triangulation::DelaunayOptions& options) {
  return triangulate_with<predicates::Adaptive>(points, options);
}

}  // namespace molar::degeneracy::detail
