// Every backend × strategy: no crash, terminates, and the outcome the pipeline reports
// (the core's `failed`, or the exact checker's verdict on its mesh, as `molar delaunay` reports
// it) agrees with an independent exact verdict that shares no code with the checker: global
// empty circumspheres and exact volumes (brute force, delaunay_support.hpp). Strategy names are
// read from the registry at run time, so strategies added later are covered without an edit.
#include "delaunay_support.hpp"

namespace {

using namespace molar;
using namespace molar::test_support;
namespace xp = molar::experiments;

/// The brute-force verdict is O(n·T): keep the clouds of this property at a few hundred points.
constexpr std::size_t max_points = 400;

/// One backend × strategy on one cloud, in the calling process.
void check_combination(const Cloud& c, const std::string& b, const std::string& s) {
  const RunResult x = run(c.points, b, s);
  if (x.degenerate) {
    // Only an inexact backend may misjudge a 3D set as having no 3D triangulation, and it must
    // say so (exit code 2 at the CLI), which is a report, not a silent bad mesh.
    RC_ASSERT(!degeneracy::is_exact_backend(b));
    return;
  }
  if (x.outcome == triangulation::Outcome::failed) {
    RC_ASSERT(!x.message.empty());  // a failure names its reason
    return;
  }
  const BruteVerdict v = brute_force_verdict(c.points, x.result.tets);
  if (triangulation::is_valid(x.outcome)) RC_ASSERT(v.structurally_valid);
  RC_ASSERT((x.outcome == triangulation::Outcome::valid_delaunay) == v.valid_delaunay());
}

/// "No crash, terminates": every combination runs in a forked child with a time limit (bounded
/// walks make a run on ≤ 400 points take milliseconds; 60 s means a loop no bound cut).
void check_every_combination(const Cloud& c) {
  RC_ASSERT(xp::generators_detail::has_3d_triangulation(c.points));  // the generators promise it
  const double limit = MOLAR_UNDER_ASAN ? 240.0 : 60.0;
  for (const auto& b : degeneracy::backend_names())
    for (const auto& s : degeneracy::strategy_names()) {
      const Isolated r = isolated([&] { check_combination(c, b, s); }, limit);
      if (r.kind != Isolated::Kind::passed) RC_FAIL(b + "/" + s + ": " + r.message);
    }
}

MOLAR_PROP(DelaunayStrategies, ReportedOutcomeEqualsExactVerdictOnExactFamilies, 40, 100, ()) {
  const Cloud c = *xp::gen_exact_cloud(max_points);
  recorded(c, [&] { check_every_combination(c); });
}

MOLAR_PROP(DelaunayStrategies, ReportedOutcomeEqualsExactVerdictOnNearDegenerateFamilies, 40, 100, ()) {
  const Cloud c = *xp::gen_near_degenerate_cloud(max_points);
  recorded(c, [&] { check_every_combination(c); });
}

// The independent verdict itself must be able to say no: a valid mesh with one tetrahedron
// dropped, or one tetrahedron's orientation flipped, or a non-Delaunay flip.
TEST(DelaunayVerdict, BruteForceVerdictRejectsBrokenMeshes) {
  const PointSet p = experiments::uniform_cube(60, 4);
  const auto tets = cgal_delaunay(p);
  std::vector<Tet> oriented = tets;
  triangulation::orient_positively(p, oriented);
  EXPECT_TRUE(brute_force_verdict(p, oriented).valid_delaunay());
  auto dropped = oriented;
  dropped.pop_back();
  EXPECT_FALSE(brute_force_verdict(p, dropped).structurally_valid);
  auto flipped = oriented;
  std::swap(flipped[3][0], flipped[3][1]);
  EXPECT_FALSE(brute_force_verdict(p, flipped).structurally_valid);
  // Five points, two tetrahedra sharing a face, where the flip to three is the Delaunay one:
  // the two-tetrahedron version is a valid triangulation whose spheres are not empty.
  PointSet q;
  q.push_back(0, 0, 0);
  q.push_back(1, 0, 0);
  q.push_back(0, 1, 0);
  q.push_back(0.3, 0.3, 0.125);
  q.push_back(0.3, 0.3, -0.125);
  std::vector<Tet> two = {{0, 1, 2, 3}, {0, 2, 1, 4}};
  triangulation::orient_positively(q, two);
  const auto v = brute_force_verdict(q, two);
  // By hand: the sphere through 0..3 has centre (0.5, 0.5, z) with 0.5 + z² = 0.08 + (0.125 − z)²,
  // z ≈ −1.6, and point 4 lies inside it; so the Delaunay triangulation has 3 tetrahedra.
  EXPECT_EQ(cgal_delaunay(q).size(), 3u);
  EXPECT_TRUE(v.structurally_valid);
  EXPECT_FALSE(v.empty_spheres);
}

}  // namespace
