#pragma once
/// \file registry.hpp
/// Run-time choice, made once at the top (DESIGN.md): a backend name and a strategy name select one
/// instantiation of the triangulation object, BasicTriangulation<B, S>, from the product backends ×
/// strategies. The table here is the only list of names: the command line's choices and --help, the
/// tests and the benches read it.
///
/// The built-in backends are predicates::Backends (backends.hpp), the strategies
/// degeneracy::Strategies (strategies.hpp). A further backend — a test double, a new arithmetic —
/// is one file that defines the type and registers it with one line:
///   `const bool registered =
///   molar::degeneracy::register_backend(molar::degeneracy::backend_entry<MyBackend>("…"));`
/// (registry_entry.hpp checks it against the PredicateBackend and DegeneracyStrategy concepts).
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "molar/triangulation/delaunay_types.hpp"
#include "molar/triangulation/triangulation.hpp"

namespace molar::degeneracy {

using triangulation::DegenerateInput;

struct StrategyInfo {
  std::string name;
  std::string description;
};

struct BackendInfo {
  std::string name;
  bool is_exact = false;  ///< B::is_exact
  std::string description;
  /// A new, empty triangulation object for this backend and options.strategy; throws
  /// std::invalid_argument for an unknown strategy.
  std::function<std::unique_ptr<triangulation::Triangulation>(const triangulation::DelaunayOptions&)> make;
};

/// Every backend, built-in ones first, then registered ones in registration order.
const std::vector<BackendInfo>& backends();
const std::vector<StrategyInfo>& strategies();
std::vector<std::string> backend_names();
std::vector<std::string> strategy_names();
/// The entry named `name`, or nullptr.
const BackendInfo* find_backend(std::string_view name);
bool is_exact_backend(std::string_view name);
/// "name: description" lines, for --help.
std::string describe_backends();
std::string describe_strategies();

/// Adds a backend to the table (a name already present is an error: std::invalid_argument).
/// Returns true, so it can initialise a namespace-scope constant.
bool register_backend(BackendInfo entry);

/// Throws std::invalid_argument naming the option when a StrategyOptions value is out of range:
/// retries in [0, 50] (the core gives up after 64 refusals of one point whatever the strategy
/// says), perturbation and steiner_offset in (0, 1).
void validate(const triangulation::StrategyOptions& options);

/// A new triangulation object for options.predicates × options.strategy. Throws
/// std::invalid_argument for an unknown name.
std::unique_ptr<triangulation::Triangulation> make_triangulation(
    const triangulation::DelaunayOptions& options);

/// Builds and extracts in one go: the triangulation of `points` with options.predicates ×
/// options.strategy. Throws std::invalid_argument for an unknown name and DegenerateInput for an
/// input with no 3D triangulation.
triangulation::DelaunayResult triangulate(const triangulation::PointSet& points,
                                          const triangulation::DelaunayOptions& options);
/// The same without a second copy of the coordinates (Triangulation::build(PointSet&&)): the
/// points' coordinates are taken over and come back in DelaunayResult::input_xyz.
triangulation::DelaunayResult triangulate(triangulation::PointSet&& points,
                                          const triangulation::DelaunayOptions& options);

}  // namespace molar::degeneracy
