#pragma once
/// \file strategies.hpp
/// The strategy table: maps a strategy name to its type for a backend B. One line per strategy.
#include <stdexcept>
#include <string>

#include "molar/degeneracy/driver.hpp"
#include "molar/degeneracy/none.hpp"
#include "molar/degeneracy/perturb.hpp"
#include "molar/degeneracy/reject.hpp"
#include "molar/degeneracy/steiner.hpp"
#include "molar/degeneracy/symbolic.hpp"

namespace molar::degeneracy {

template <class B>
triangulation::DelaunayResult triangulate_with(const triangulation::PointSet& points,
                                               const triangulation::DelaunayOptions& options) {
  if (options.strategy == "none") return run_core<B>(points, options, NoneStrategy{});
  if (options.strategy == "symbolic") return run_core<B>(points, options, SymbolicStrategy{});
  if (options.strategy == "reject") return run_core<B>(points, options, RejectStrategy<B>{options.strategy_options});
  if (options.strategy == "perturb") return run_core<B>(points, options, PerturbStrategy{options.strategy_options});
  if (options.strategy == "steiner") return run_core<B>(points, options, SteinerStrategy<B>{options.strategy_options});
  throw std::invalid_argument("unknown strategy '" + options.strategy + "'");
}

}  // namespace molar::degeneracy
