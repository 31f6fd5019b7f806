// Delaunay at every magnitude: the same 1000 uniform points scaled by 10^k, from 1e-300 to 1e300,
// triangulated with adaptive/symbolic, must give byte-identical canonical tetrahedra to the exact
// backend (GMP rationals) and to CGAL's Delaunay_triangulation_3 (Epick). Before adaptive was exact
// at every magnitude, these runs ended in "all points are collinear/coplanar" (k ≤ −120 and
// k ≥ 200), valid-not-delaunay (70 ≤ |k| ≤ 100) or "walk did not terminate" (k = 62, 150).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "cgal_oracle.hpp"
#include "molar/degeneracy/registry.hpp"
#include "molar/io/io.hpp"

namespace {

using namespace molar;

triangulation::PointSet uniform_points(std::size_t n, double scale, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  triangulation::PointSet p;
  for (std::size_t i = 0; i < n; ++i) p.push_back(u(rng) * scale, u(rng) * scale, u(rng) * scale);
  return p;
}

triangulation::DelaunayResult run(const triangulation::PointSet& points, const std::string& backend) {
  triangulation::DelaunayOptions o;
  o.predicates = backend;
  o.strategy = "symbolic";
  return degeneracy::triangulate(points, o);
}

class DelaunayMagnitude : public ::testing::TestWithParam<int> {};

TEST_P(DelaunayMagnitude, AdaptiveEqualsExactAndCgal) {
  const int k = GetParam();
  const auto points = uniform_points(1000, std::pow(10.0, k), 1);
  const auto expected = test_support::cgal_delaunay(points);
  ASSERT_FALSE(expected.empty());
  for (const std::string backend : {"adaptive", "exact", "cgal"}) {
    const auto r = run(points, backend);
    ASSERT_NE(r.outcome, triangulation::Outcome::failed) << backend << " at 1e" << k << ": " << r.failure;
    EXPECT_EQ(r.unresolved.size(), 0u) << backend << " at 1e" << k;
    EXPECT_TRUE(io::canonical_tets(r.tets) == expected)
        << backend << "/symbolic at 1e" << k << ": " << r.tets.size() << " tets, CGAL " << expected.size();
  }
}

INSTANTIATE_TEST_SUITE_P(PowersOfTen, DelaunayMagnitude,
                         ::testing::Values(-300, -200, -150, -120, -100, -70, 62, 70, 100, 150, 200, 300),
                         [](const ::testing::TestParamInfo<int>& i) {
                           return (i.param < 0 ? "1em" : "1e") + std::to_string(std::abs(i.param));
                         });

}  // namespace
