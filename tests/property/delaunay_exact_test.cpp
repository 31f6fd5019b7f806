// Properties of the exact backends with `symbolic`: on every adversarial family the
// result is valid-delaunay by the exact checker, its canonical .tets is CGAL's, and it does not
// depend on the insertion order, an exact translation or a power-of-two scaling — all because
// symbolic perturbation (Devillers & Teillaud 2011) makes the triangulation unique and defines it
// from the lexicographic order of the points only, which these changes keep.
#include "delaunay_support.hpp"

namespace {

using namespace molar;
using namespace molar::test_support;
namespace xp = molar::experiments;

std::vector<std::string> exact_backends() {
  std::vector<std::string> b;
  for (const auto& n : degeneracy::backend_names())
    if (degeneracy::is_exact_backend(n)) b.push_back(n);
  return b;
}

MOLAR_PROP(DelaunayExact, SymbolicIsValidDelaunay, 60, 100, ()) {
  const Cloud c = *xp::gen_any_cloud();
  recorded(c, [&] {
    for (const auto& b : exact_backends()) {
      const RunResult x = run(c.points, b, "symbolic");
      RC_ASSERT(!x.degenerate);
      RC_ASSERT(x.outcome == triangulation::Outcome::valid_delaunay);
      RC_ASSERT(x.result.unresolved.empty());
    }
  });
}

MOLAR_PROP(DelaunayExact, SymbolicMatchesCgal, 60, 100, ()) {
  const Cloud c = *xp::gen_any_cloud();
  recorded(c, [&] {
    const auto expected = cgal_delaunay(c.points);
    for (const auto& b : exact_backends()) {
      const RunResult x = run(c.points, b, "symbolic");
      RC_ASSERT(!x.degenerate);
      RC_ASSERT(io::canonical_tets(x.result.tets) == expected);
    }
  });
}

MOLAR_PROP(DelaunayExact, SymbolicIsIndependentOfInsertionOrder, 40, 100, ()) {
  const Cloud c = *xp::gen_any_cloud();
  recorded(c, [&] {
    // A shuffled copy, triangulated in its own (input) order; its indices mapped back.
    std::vector<triangulation::Index> perm(c.size());
    std::iota(perm.begin(), perm.end(), 0);
    triangulation::SplitMix64 rng(c.seed);
    triangulation::shuffle(std::span(perm), rng);
    PointSet shuffled;
    for (auto i : perm) shuffled.push_back(c.points[i][0], c.points[i][1], c.points[i][2]);
    for (const auto& b : exact_backends()) {
      const RunResult x = run(c.points, b, "symbolic");
      const RunResult y = run(shuffled, b, "symbolic", triangulation::InsertionOrder::input);
      RC_ASSERT(!x.degenerate && !y.degenerate);
      std::vector<Tet> back = y.result.tets;
      for (auto& t : back)
        for (auto& v : t) v = perm[v];
      RC_ASSERT(canonical_by_first_occurrence(c.points, back) ==
                canonical_by_first_occurrence(c.points, x.result.tets));
    }
  });
}

/// 2^e for the lowest set bit of x (x ≠ 0, finite).
double quantum(double x) {
  int e;
  double m = std::frexp(std::abs(x), &e);  // x = m·2^e, m in [0.5, 1)
  std::uint64_t bits = static_cast<std::uint64_t>(std::ldexp(m, 53));
  int tz = 0;
  while (!(bits & 1)) bits >>= 1, ++tz;
  return std::ldexp(1.0, e - 53 + tz);
}

/// An offset near `want` such that x + offset is exact for every coordinate x: a multiple of the
/// coordinates' common quantum q, with |x + offset| < 2^53·q. Zero if only zero qualifies.
double exact_offset(const PointSet& p, double want) {
  double q = std::numeric_limits<double>::infinity(), ext = 0;
  for (double x : p.xyz)
    if (x != 0) q = std::min(q, quantum(x)), ext = std::max(ext, std::abs(x));
  if (!std::isfinite(q)) return std::floor(want);
  const double room = std::ldexp(q, 53) - ext - q;
  if (room < q) return 0;
  return std::floor(std::min(std::abs(want), room) / q) * q * (want < 0 ? -1 : 1);
}

bool sum_is_exact(double a, double b) {
  // Knuth's TwoSum error term (Shewchuk 1997, Thm. 7): zero iff a + b was exact.
  const double s = a + b, bv = s - a, av = s - bv;
  return (a - av) + (b - bv) == 0;
}

MOLAR_PROP(DelaunayExact, SymbolicIsInvariantUnderExactTranslationAndScaling, 40, 100, ()) {
  const Cloud c = *xp::gen_any_cloud();
  const int k = *rc::gen::inRange(-30, 31);
  const double want = std::pow(10.0, *rc::gen::inRange(5, 16)) * (*rc::gen::arbitrary<bool>() ? 1 : -1);
  recorded(c, [&] {
    double o[3];
    for (int a = 0; a < 3; ++a) o[a] = exact_offset(c.points, want * (a + 1) / 3.0);
    PointSet moved = c.points;
    for (std::size_t i = 0; i < moved.size(); ++i)
      for (int a = 0; a < 3; ++a) {
        RC_ASSERT(sum_is_exact(c.points[i][a], o[a]));
        moved[i][a] = std::ldexp(c.points[i][a] + o[a], k);
      }
    RC_TAG(o[0] != 0 ? "translated" : "scaled only");
    for (const auto& b : exact_backends()) {
      const RunResult x = run(c.points, b, "symbolic");
      const RunResult y = run(moved, b, "symbolic");
      RC_ASSERT(!x.degenerate && !y.degenerate);
      RC_ASSERT(io::canonical_tets(y.result.tets) == io::canonical_tets(x.result.tets));
    }
  });
}

// The generators must produce what they claim: every family appears, every cloud has a 3D
// triangulation and at least 5 points, and the sizes span 5 … thousands.
TEST(DelaunayGenerators, EveryFamilyIsNonCoplanarAndSizesSpanTheRange) {
  std::size_t smallest = SIZE_MAX, largest = 0;
  for (auto k : xp::all_kinds)
    for (std::size_t target : {5u, 40u, 700u, 3000u}) {
      const Cloud c = xp::make_cloud(k, 17 * target + static_cast<int>(k), target);
      EXPECT_TRUE(xp::generators_detail::acceptable(c.points)) << c.recipe;
      smallest = std::min(smallest, c.size());
      largest = std::max(largest, c.size());
    }
  EXPECT_LE(smallest, 12u);
  EXPECT_GE(largest, 2000u);
}

TEST(DelaunayGenerators, ExactFamiliesAreExactlyCospherical) {
  // Lattice-sphere and pythagorean clouds without transforms: all points on one origin sphere.
  xp::Transforms none{false, false, false, false};
  for (auto k : {xp::Kind::lattice_sphere, xp::Kind::pythagorean})
    for (std::uint64_t seed = 1; seed < 6; ++seed) {
      const Cloud c = xp::make_cloud(k, seed, 200, none);
      const double* p = c.points[0];
      const double r2 = p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
      for (std::size_t i = 0; i < c.size(); ++i) {
        const double* q = c.points[i];
        EXPECT_EQ(q[0] * q[0] + q[1] * q[1] + q[2] * q[2], r2) << c.recipe;
      }
    }
}

TEST(DelaunayGenerators, ShrinkingRemovesPointsOnly) {
  const Cloud c =
      xp::make_cloud(xp::Kind::lattice_sphere, 3, 100, xp::Transforms{false, false, false, false});
  std::set<std::tuple<double, double, double>> original;
  for (std::size_t i = 0; i < c.size(); ++i) original.emplace(c.points[i][0], c.points[i][1], c.points[i][2]);
  auto seq = xp::generators_detail::removal_shrinks(c);
  int count = 0;
  while (auto s = seq.next()) {
    ++count;
    EXPECT_LT(s->size(), c.size());
    EXPECT_TRUE(xp::generators_detail::acceptable(s->points));
    for (std::size_t i = 0; i < s->size(); ++i)
      EXPECT_TRUE(original.count({s->points[i][0], s->points[i][1], s->points[i][2]}));
  }
  EXPECT_GT(count, 10);
  EXPECT_LT(count, 4 * static_cast<int>(c.size()));  // O(n), not O(n²), candidates per step
}

}  // namespace
