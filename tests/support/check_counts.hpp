#pragma once
/// \file check_counts.hpp
/// Asserting the exact checker's counts: every violation count zero except those named (the
/// sizes — vertices, tetrahedra, boundary and interior faces — are never violations).
#include <gtest/gtest.h>

#include <algorithm>
#include <initializer_list>
#include <span>
#include <stdexcept>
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

/// The checker on one thread and on two (CheckOptions::threads): the two reports, outcome and every
/// count, must be equal, or this throws (failing the gtest or RapidCheck test that called it).
/// Returns the one-thread report.
inline triangulation::CheckReport check_mesh_one_and_two_threads(
    const triangulation::PointSet& points, std::span<const triangulation::Tet> tets,
    triangulation::CheckOptions options = {}, std::span<const triangulation::Index> neighbours = {}) {
  options.threads = 1;
  const triangulation::CheckReport one = triangulation::check_mesh(points, tets, options, neighbours);
  options.threads = 2;
  const triangulation::CheckReport two = triangulation::check_mesh(points, tets, options, neighbours);
  const nlohmann::json a = triangulation::to_json(one), b = triangulation::to_json(two);
  if (a != b)
    throw std::logic_error("the checker's report differs between 1 and 2 threads: " + a.dump() + " vs " +
                           b.dump());
  return one;
}

}  // namespace molar::test_support
