#pragma once
/// \file outcome.hpp
/// Every run ends in exactly one outcome (DESIGN.md, "Never a silent bad mesh").
#include <optional>
#include <string_view>

namespace molar::triangulation {

/// `unchecked`: the checker was not run (--no-check). `out_of_memory`: an isolated run exhausted its
/// memory limit (an allocation failed under RLIMIT_AS).
enum class Outcome {
  valid_delaunay,
  valid_not_delaunay,
  invalid,
  failed,
  crashed,
  timeout,
  unchecked,
  out_of_memory
};

constexpr std::string_view to_string(Outcome o) noexcept {
  constexpr std::string_view names[] = {
      "valid-delaunay", "valid-not-delaunay", "invalid",      "failed", "crashed",
      "timeout",        "unchecked",          "out-of-memory"};
  return names[static_cast<int>(o)];
}

inline std::optional<Outcome> outcome_from_string(std::string_view s) noexcept {
  for (int i = 0; i <= static_cast<int>(Outcome::out_of_memory); ++i)
    if (to_string(static_cast<Outcome>(i)) == s) return static_cast<Outcome>(i);
  return std::nullopt;
}

constexpr bool is_valid(Outcome o) noexcept {
  return o == Outcome::valid_delaunay || o == Outcome::valid_not_delaunay;
}

}  // namespace molar::triangulation
