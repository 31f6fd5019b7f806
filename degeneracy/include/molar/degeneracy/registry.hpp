#pragma once
/// \file registry.hpp
/// Run-time choice, made once at the top (DESIGN.md): a backend name and a strategy name select one
/// instantiation of the Watson core from the product backends × strategies. Adding a backend or a
/// strategy is one file plus one line in each registry table (src/registry_*.cpp).
#include <string>
#include <vector>

#include "molar/degeneracy/driver.hpp"
#include "molar/triangulation/delaunay_types.hpp"

namespace molar::degeneracy {

const std::vector<std::string>& backend_names();
const std::vector<std::string>& strategy_names();
bool is_exact_backend(const std::string& backend);

/// Throws std::invalid_argument naming the option when a StrategyOptions value is out of range:
/// retries in [0, 50] (the core gives up after 64 refusals of one point whatever the strategy
/// says), perturbation and steiner_offset in (0, 1).
void validate(const triangulation::StrategyOptions& options);

/// Triangulates with options.predicates × options.strategy. Throws std::invalid_argument for an
/// unknown name and DegenerateInput for an input with no 3D triangulation.
triangulation::DelaunayResult triangulate(const triangulation::PointSet& points,
                                          const triangulation::DelaunayOptions& options);

namespace detail {
// One function per backend, each in its own translation unit so they compile in parallel.
triangulation::DelaunayResult triangulate_floating(const triangulation::PointSet&, const triangulation::DelaunayOptions&);
triangulation::DelaunayResult triangulate_adaptive(const triangulation::PointSet&, const triangulation::DelaunayOptions&);
triangulation::DelaunayResult triangulate_exact(const triangulation::PointSet&, const triangulation::DelaunayOptions&);
triangulation::DelaunayResult triangulate_cgal(const triangulation::PointSet&, const triangulation::DelaunayOptions&);
}  // namespace detail

}  // namespace molar::degeneracy
