#include "molar/predicates/stats.hpp"

#include <nlohmann/json.hpp>

namespace molar::predicates {

PredicateStats& PredicateStats::operator+=(const PredicateStats& o) noexcept {
  for (int p = 0; p < counted_predicate_count; ++p) {
    calls[p] += o.calls[p];
    zeros[p] += o.zeros[p];
    for (int s = 0; s < max_stages; ++s) stage[p][s] += o.stage[p][s];
  }
  return *this;
}

std::uint64_t PredicateStats::total_calls() const noexcept {
  std::uint64_t t = 0;
  for (auto c : calls) t += c;
  return t;
}

nlohmann::json to_json(const PredicateStats& s, std::string_view backend, const StageNames& stages) {
  nlohmann::json j;
  j["backend"] = std::string(backend);
  j["enabled"] = static_cast<bool>(MOLAR_STATS);
  for (int p = 0; p < counted_predicate_count; ++p) {
    nlohmann::json e;
    e["calls"] = s.calls[p];
    e["zeros"] = s.zeros[p];
    nlohmann::json st = nlohmann::json::object();
    for (int k = 0; k < stages.count; ++k) st[std::string(stages.names[k])] = s.stage[p][k];
    e["stages"] = st;
    j[std::string(to_string(static_cast<Predicate>(p)))] = e;
  }
  return j;
}

}  // namespace molar::predicates
