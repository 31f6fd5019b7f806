#include "molar/degeneracy/registry.hpp"

#include <mutex>
#include <stdexcept>

#include "molar/degeneracy/registry_entry.hpp"
#include "molar/predicates/backends.hpp"

namespace molar::degeneracy {

// Defined by explicit instantiation in builtin_<backend>.cpp, one translation unit per backend so
// the Watson core's instantiations compile in parallel.
template <class B>
BackendInfo builtin_entry();

namespace {

std::vector<BackendInfo>& table() {
  static std::vector<BackendInfo> t = [] {
    std::vector<BackendInfo> v;
    predicates::for_each_backend([&]<class B>() { v.push_back(builtin_entry<B>()); });
    return v;
  }();
  return t;
}

std::mutex& table_mutex() {
  static std::mutex m;
  return m;
}

/// The strategies' names and descriptions, from the table (the same for every backend).
std::vector<StrategyInfo> strategy_table() {
  std::vector<StrategyInfo> out;
  using Table = Strategies<predicates::Floating>;
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (out.push_back({std::tuple_element_t<I, Table>::name, std::tuple_element_t<I, Table>::description}), ...);
  }
  (std::make_index_sequence<std::tuple_size_v<Table>>{});
  return out;
}

std::string describe(const auto& entries) {
  std::string s;
  for (const auto& e : entries) s += "  " + e.name + ": " + e.description + "\n";
  return s;
}

}  // namespace

const std::vector<BackendInfo>& backends() { return table(); }

const std::vector<StrategyInfo>& strategies() {
  static const std::vector<StrategyInfo> t = strategy_table();
  return t;
}

std::vector<std::string> backend_names() {
  std::vector<std::string> v;
  for (const auto& e : backends()) v.push_back(e.name);
  return v;
}
std::vector<std::string> strategy_names() {
  std::vector<std::string> v;
  for (const auto& e : strategies()) v.push_back(e.name);
  return v;
}
const BackendInfo* find_backend(std::string_view name) {
  for (const auto& e : backends())
    if (e.name == name) return &e;
  return nullptr;
}
bool is_exact_backend(std::string_view name) {
  const BackendInfo* e = find_backend(name);
  return e && e->is_exact;
}
std::string describe_backends() { return describe(backends()); }
std::string describe_strategies() { return describe(strategies()); }

bool register_backend(BackendInfo entry) {
  const std::lock_guard lock(table_mutex());
  if (find_backend(entry.name))
    throw std::invalid_argument("backend '" + entry.name + "' is already registered");
  table().push_back(std::move(entry));
  return true;
}

void validate(const triangulation::StrategyOptions& o) {
  if (o.retries < 0 || o.retries > 50)
    throw std::invalid_argument("--retries " + std::to_string(o.retries) + ": expected 0..50");
  if (!(o.perturbation > 0 && o.perturbation < 1))
    throw std::invalid_argument("--perturbation " + std::to_string(o.perturbation) +
                                ": expected a size in (0, 1)");
  if (!(o.steiner_offset > 0 && o.steiner_offset < 1))
    throw std::invalid_argument("--steiner-offset " + std::to_string(o.steiner_offset) +
                                ": expected a size in (0, 1)");
}

std::unique_ptr<triangulation::Triangulation> make_triangulation(
    const triangulation::DelaunayOptions& options) {
  const BackendInfo* e = find_backend(options.predicates);
  if (!e) throw std::invalid_argument("unknown predicate backend '" + options.predicates + "'");
  return e->make(options);
}

triangulation::DelaunayResult triangulate(const triangulation::PointSet& points,
                                          const triangulation::DelaunayOptions& options) {
  const auto t = make_triangulation(options);
  t->build(points);
  return t->take();
}

triangulation::DelaunayResult triangulate(triangulation::PointSet&& points,
                                          const triangulation::DelaunayOptions& options) {
  const auto t = make_triangulation(options);
  t->build(std::move(points));
  return t->take();
}

}  // namespace molar::degeneracy
