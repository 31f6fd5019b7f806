// Sliver flips (tooth/quality_flips.hpp): what a flip may never change — validity, the volume of
// each label, the interface and boundary faces, admissibility — and that it does remove slivers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <set>

#include "molar/degeneracy/registry.hpp"
#include "molar/tooth/quality.hpp"
#include "molar/tooth/quality_flips.hpp"
#include "molar/triangulation/checker.hpp"

namespace molar::tooth {
namespace {

using triangulation::Index;
using triangulation::Tet;
using P3 = std::array<double, 3>;

/// A jittered lattice: its Delaunay tetrahedralization is full of slivers (nearly cospherical cubes).
struct Sample {
  std::vector<P3> points;
  triangulation::PointSet set;
  std::vector<Tet> tets;
  std::vector<int> labels;  // 1 for x < 2.5, else 2 (by centroid)
};

Sample jittered_lattice(int n, double jitter, unsigned seed) {
  Sample s;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const P3 p{i + u(rng), j + u(rng), k + u(rng)};
        s.points.push_back(p);
        s.set.xyz.insert(s.set.xyz.end(), p.begin(), p.end());
      }
  triangulation::DelaunayOptions o;
  o.predicates = "adaptive";
  o.strategy = "symbolic";
  s.tets = degeneracy::triangulate(s.set, o).tets;
  for (const Tet& t : s.tets) {
    double x = 0;
    for (Index v : t) x += s.points[v][0] / 4;
    s.labels.push_back(x < 2.5 ? 1 : 2);
  }
  return s;
}

double volume(const std::vector<P3>& p, const Tet& t) {
  const auto& a = p[t[0]];
  const auto& b = p[t[1]];
  const auto& c = p[t[2]];
  const auto& d = p[t[3]];
  const double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
  const double vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
  const double wx = d[0] - a[0], wy = d[1] - a[1], wz = d[2] - a[2];
  return (ux * (vy * wz - vz * wy) - uy * (vx * wz - vz * wx) + uz * (vx * wy - vy * wx)) / 6.0;
}

/// Faces whose two sides differ (a label and another, or a label and nothing), as sorted triples
/// with the label of each side.
std::set<std::array<Index, 5>> interface_faces(const std::vector<Tet>& tets, const std::vector<int>& labels) {
  std::map<std::array<Index, 3>, std::vector<int>> sides;
  for (std::size_t t = 0; t < tets.size(); ++t)
    for (int f = 0; f < 4; ++f) {
      std::array<Index, 3> k{};
      for (int i = 0, w = 0; i < 4; ++i)
        if (i != f) k[static_cast<std::size_t>(w++)] = tets[t][static_cast<std::size_t>(i)];
      std::sort(k.begin(), k.end());
      sides[k].push_back(labels[t]);
    }
  std::set<std::array<Index, 5>> out;
  for (auto& [k, l] : sides) {
    if (l.size() == 2 && l[0] == l[1]) continue;
    std::sort(l.begin(), l.end());
    out.insert({k[0], k[1], k[2], static_cast<Index>(l[0]), l.size() == 2 ? static_cast<Index>(l[1]) : 0u});
  }
  return out;
}

std::array<double, 3> volume_per_label(const std::vector<P3>& p, const std::vector<Tet>& tets,
                                       const std::vector<int>& labels) {
  std::array<double, 3> v{};
  for (std::size_t t = 0; t < tets.size(); ++t) v[static_cast<std::size_t>(labels[t])] += volume(p, tets[t]);
  return v;
}

TEST(QualityFlips, MinDihedralSineAgreesWithTheQualityReportsAngles) {
  const Sample s = jittered_lattice(4, 0.2, 3);
  for (const Tet& t : s.tets) {
    const auto& a = s.points[t[0]];
    const auto& b = s.points[t[1]];
    const auto& c = s.points[t[2]];
    const auto& d = s.points[t[3]];
    const TetQuality q = tet_quality(a, b, c, d);
    const double expected =
        std::sin(std::min(q.min_dihedral, 180.0 - q.max_dihedral) * std::numbers::pi / 180.0);
    EXPECT_NEAR(min_dihedral_sine(a, b, c, d), expected, 1e-9);
  }
  EXPECT_EQ(min_dihedral_sine({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}), 0.0);  // flat
}

TEST(QualityFlips, FlipsKeepValidityVolumesAndInterfacesAndRemoveSlivers) {
  Sample s = jittered_lattice(6, 0.02, 7);
  const auto interfaces = interface_faces(s.tets, s.labels);
  const auto volumes = volume_per_label(s.points, s.tets, s.labels);
  FlipOptions o;
  const FlipReport r = improve_by_flips(
      s.points, s.tets, s.labels, [](const Tet&) { return true; }, [](int) { return true; }, o);
  // The lattice's slivers are there and many go (measured: 568 → 397 below 20°; the rest sit in
  // rings of more than four tetrahedra, which 3-2 and 4-4 flips cannot remove).
  EXPECT_GT(r.below_target_before, 100u);
  EXPECT_LT(r.below_target_after * 5, r.below_target_before * 4);
  EXPECT_GT(r.flips_23 + r.flips_32 + r.flips_44, 50u);
  EXPECT_GE(r.min_sine_after, r.min_sine_before);
  // Exactly valid: every tetrahedron positive, faces matched, the hull's boundary kept.
  const auto check = triangulation::check_mesh(s.set, s.tets);
  EXPECT_TRUE(check.outcome == triangulation::Outcome::valid_delaunay ||
              check.outcome == triangulation::Outcome::valid_not_delaunay)
      << triangulation::to_json(check).dump();
  EXPECT_EQ(interface_faces(s.tets, s.labels), interfaces);
  const auto after = volume_per_label(s.points, s.tets, s.labels);
  for (int l = 1; l < 3; ++l)
    EXPECT_NEAR(after[static_cast<std::size_t>(l)], volumes[static_cast<std::size_t>(l)], 1e-9);
}

TEST(QualityFlips, AFlipThatWouldInvertATetrahedronIsRefused) {
  // Two tetrahedra on the face pqr (z = 0): a flat one under a = (0.8, 0.8, 0.02) and one over
  // b = (0.2, 0.2, -1). The segment ab misses the triangle (it crosses z = 0 at x + y ≈ 1.58), so the
  // 2-3 flip would make an inverted tetrahedron — though by the unsigned quality it looks better.
  const std::vector<P3> p{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.8, 0.8, 0.02}, {0.2, 0.2, -1}};
  std::vector<Tet> tets{{0, 1, 2, 3}, {0, 2, 1, 4}};
  triangulation::PointSet set;
  for (const auto& q : p) set.xyz.insert(set.xyz.end(), q.begin(), q.end());
  triangulation::CheckOptions co;
  co.require_convex_hull = false;
  ASSERT_NE(triangulation::check_mesh(set, tets, co).outcome, triangulation::Outcome::invalid);
  std::vector<int> labels{1, 1};
  improve_by_flips(
      p, tets, labels, [](const Tet&) { return true; }, [](int) { return true; });
  EXPECT_NE(triangulation::check_mesh(set, tets, co).outcome, triangulation::Outcome::invalid);
  EXPECT_EQ(tets.size(), 2u);
}

TEST(QualityFlips, AdmissibilityAndMobilityAreRespected) {
  Sample s = jittered_lattice(5, 0.02, 11);
  const std::set<Tet> before(s.tets.begin(), s.tets.end());
  // No new tetrahedron may use a vertex of the lowest layer (z < 0.5); label 2 never moves.
  const auto admissible = [&](const Tet& t) {
    return std::none_of(t.begin(), t.end(), [&](Index v) { return s.points[v][2] < 0.5; });
  };
  std::vector<Tet> fixed;
  for (std::size_t t = 0; t < s.tets.size(); ++t)
    if (s.labels[t] == 2) fixed.push_back(s.tets[t]);
  const FlipReport r = improve_by_flips(s.points, s.tets, s.labels, admissible, [](int l) { return l == 1; });
  EXPECT_GT(r.flips_23 + r.flips_32 + r.flips_44, 0u);
  std::size_t fresh = 0;
  for (const Tet& t : s.tets)
    if (!before.count(t)) {
      ++fresh;
      EXPECT_TRUE(admissible(t));
    }
  EXPECT_GT(fresh, 0u);
  std::vector<Tet> still;
  for (std::size_t t = 0; t < s.tets.size(); ++t)
    if (s.labels[t] == 2) still.push_back(s.tets[t]);
  std::sort(fixed.begin(), fixed.end());
  std::sort(still.begin(), still.end());
  EXPECT_EQ(still, fixed);
}

/// A sliver in an interface: a twisted unit square (corners 0.01 above and below z = 0) between an
/// apex above (its two tetrahedra labelled 2) and one below (labelled 1, as the sliver). The flips
/// of label 1 that would remove it are made inadmissible (no new tetrahedron may hold the lower
/// apex), so only changing sides removes it: the 3-2 flip of label 2 around its top diagonal.
struct InterfaceSliver {
  std::vector<P3> points{{0, 0, 0.01},  {1, 0, -0.01}, {1, 1, 0.01},
                         {0, 1, -0.01}, {0.5, 0.5, 2}, {0.5, 0.5, -2}};
  std::vector<Tet> tets;
  std::vector<int> labels;
  InterfaceSliver() {
    triangulation::PointSet set;
    for (const P3& p : points) set.xyz.insert(set.xyz.end(), p.begin(), p.end());
    triangulation::DelaunayOptions o;
    o.predicates = "adaptive";
    o.strategy = "symbolic";
    tets = degeneracy::triangulate(set, o).tets;
    for (const Tet& t : tets) labels.push_back(std::count(t.begin(), t.end(), Index{4}) ? 2 : 1);
  }
  FlipReport flip(double max_move) {
    FlipOptions fo;
    fo.max_interface_move = max_move;
    return improve_by_flips(
        points, tets, labels, [](const Tet& t) { return std::count(t.begin(), t.end(), Index{5}) == 0; },
        [](int) { return true; }, fo);
  }
};

TEST(QualityFlips, AFlatTetrahedronInAnInterfaceChangesSidesOnlyWithinTheAllowedMove) {
  InterfaceSliver s;
  ASSERT_EQ(s.tets.size(), 5u);  // the sliver and two tetrahedra on each side
  const double sliver_volume = [&] {
    for (const Tet& t : s.tets)
      if (!std::count(t.begin(), t.end(), Index{4}) && !std::count(t.begin(), t.end(), Index{5}))
        return volume(s.points, t);
    return -1.0;
  }();
  ASSERT_GT(sliver_volume, 0.0);
  // Its thickness (least altitude, 3V/A) is 0.04: a move of 0.03 may not take it, nor no move.
  for (const double max_move : {0.0, 0.03}) {
    InterfaceSliver kept;
    const FlipReport r = kept.flip(max_move);
    EXPECT_EQ(r.interface_moves, 0u) << max_move;
    EXPECT_EQ(kept.tets.size(), 5u) << max_move;
  }
  const FlipReport r = s.flip(0.05);
  EXPECT_EQ(r.interface_moves, 1u);
  EXPECT_NEAR(r.interface_moved_volume, sliver_volume, 1e-15);
  ASSERT_EQ(s.tets.size(), 4u);
  for (std::size_t t = 0; t < s.tets.size(); ++t) {
    const bool upper = std::count(s.tets[t].begin(), s.tets[t].end(), Index{4});
    EXPECT_EQ(s.labels[t], upper ? 2 : 1);  // the sliver's volume went to label 2, nothing else moved
    EXPECT_GT(volume(s.points, s.tets[t]), 0.0);
  }
}

}  // namespace
}  // namespace molar::tooth
