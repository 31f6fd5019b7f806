#include "molar/degeneracy/registry.hpp"

#include <stdexcept>

namespace molar::degeneracy {

const std::vector<std::string>& backend_names() {
  static const std::vector<std::string> names{"floating", "adaptive", "exact", "cgal"};
  return names;
}
const std::vector<std::string>& strategy_names() {
  static const std::vector<std::string> names{"none", "symbolic"};
  return names;
}
bool is_exact_backend(const std::string& backend) { return backend != "floating"; }

triangulation::DelaunayResult triangulate(const triangulation::PointSet& points,
                                          const triangulation::DelaunayOptions& options) {
  if (options.predicates == "floating") return detail::triangulate_floating(points, options);
  if (options.predicates == "adaptive") return detail::triangulate_adaptive(points, options);
  if (options.predicates == "exact") return detail::triangulate_exact(points, options);
  if (options.predicates == "cgal") return detail::triangulate_cgal(points, options);
  throw std::invalid_argument("unknown predicate backend '" + options.predicates + "'");
}

}  // namespace molar::degeneracy
