#include "molar/degeneracy/registry.hpp"

#include <stdexcept>

namespace molar::degeneracy {

const std::vector<std::string>& backend_names() {
  static const std::vector<std::string> names{"floating", "adaptive", "exact", "cgal"};
  return names;
}
const std::vector<std::string>& strategy_names() {
  static const std::vector<std::string> names{"none", "symbolic", "reject", "perturb", "steiner"};
  return names;
}
bool is_exact_backend(const std::string& backend) { return backend != "floating"; }

void validate(const triangulation::StrategyOptions& o) {
  if (o.retries < 0 || o.retries > 50)
    throw std::invalid_argument("--retries " + std::to_string(o.retries) + ": expected 0..50");
  if (!(o.perturbation > 0 && o.perturbation < 1))
    throw std::invalid_argument("--perturbation " + std::to_string(o.perturbation) + ": expected a size in (0, 1)");
  if (!(o.steiner_offset > 0 && o.steiner_offset < 1))
    throw std::invalid_argument("--steiner-offset " + std::to_string(o.steiner_offset) +
                                ": expected a size in (0, 1)");
}

triangulation::DelaunayResult triangulate(const triangulation::PointSet& points,
                                          const triangulation::DelaunayOptions& options) {
  if (options.predicates == "floating") return detail::triangulate_floating(points, options);
  if (options.predicates == "adaptive") return detail::triangulate_adaptive(points, options);
  if (options.predicates == "exact") return detail::triangulate_exact(points, options);
  if (options.predicates == "cgal") return detail::triangulate_cgal(points, options);
  throw std::invalid_argument("unknown predicate backend '" + options.predicates + "'");
}

}  // namespace molar::degeneracy
