#pragma once
/// \file check_counts.hpp
/// Asserting the exact checker's counts: every violation count zero except those named (the
/// sizes — vertices, tetrahedra, boundary and interior faces — are never violations).
#include <gtest/gtest.h>

#include <algorithm>
#include <initializer_list>
#include <string>

#include "molar/triangulation/checker.hpp"

namespace molar::test_support {

inline void expect_no_violations(const triangulation::CheckCounts& c,
                                 std::initializer_list<const char*> except = {}) {
  const nlohmann::json j = c;
  for (const auto& [key, value] : j.items()) {
    if (key == "vertices" || key == "tetrahedra" || key == "boundary_faces" || key == "interior_faces")
      continue;
    if (std::any_of(except.begin(), except.end(), [&](const char* e) { return key == e; })) continue;
    EXPECT_EQ(value.get<std::size_t>(), 0u) << key;
  }
}

}  // namespace molar::test_support
