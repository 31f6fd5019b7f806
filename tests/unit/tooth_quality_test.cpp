// Tetrahedron measures (tooth/quality.hpp) on shapes with known values, against CGAL's dihedral
// angle on random tetrahedra, and their per-material summary. VTK's Verdict checks the Verdict
// namesakes cell by cell in tests/integration/tooth_quality_vtk_test.cpp.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

#include "molar/tooth/quality.hpp"
#include "molar/triangulation/random.hpp"

namespace {

using molar::tooth::MaterialMesh;
using molar::tooth::TetQuality;
using molar::tooth::Vec3;
namespace tooth = molar::tooth;

const double deg = 180.0 / std::numbers::pi;

TetQuality of(const std::array<Vec3, 4>& p) { return tooth::tet_quality(p[0], p[1], p[2], p[3]); }

// Regular: every other corner of a cube (edge 2√2), ordered positively.
const std::array<Vec3, 4> regular{{{1, 1, 1}, {-1, 1, -1}, {1, -1, -1}, {-1, -1, 1}}};
// A corner of a box 2 × 1 × 3: three right dihedral angles at the origin.
const std::array<Vec3, 4> corner{{{0, 0, 0}, {2, 0, 0}, {0, 1, 0}, {0, 0, 3}}};
// A sliver: the square (0,0), (1,0), (1,1), (0,1) with opposite corners lifted by 0.01.
const std::array<Vec3, 4> sliver{{{0, 0, 0}, {1, 0, 0.01}, {1, 1, 0}, {0, 1, 0.01}}};

TEST(TetQuality, RegularTetrahedronIsOptimalInEveryMeasure) {
  const TetQuality q = of(regular);
  EXPECT_NEAR(q.volume, 8.0 / 3.0, 1e-14);  // (2√2)³ / (6√2)
  for (double a : q.dihedral) EXPECT_NEAR(a, std::acos(1.0 / 3.0) * deg, 1e-12);
  EXPECT_NEAR(q.min_dihedral, 70.528779365509308, 1e-12);
  EXPECT_NEAR(q.max_dihedral, 70.528779365509308, 1e-12);
  EXPECT_NEAR(q.radius_ratio, 1.0, 1e-14);
  EXPECT_NEAR(q.aspect_ratio, 1.0, 1e-14);
  EXPECT_NEAR(q.edge_ratio, 1.0, 1e-14);
  EXPECT_NEAR(q.scaled_jacobian, 1.0, 1e-14);
  EXPECT_NEAR(tooth::verdict_min_angle(regular[0], regular[1], regular[2], regular[3]), 70.528779365509308,
              1e-12);
}

TEST(TetQuality, BoxCornerByHand) {
  // Slanted face x/2 + y + z/3 = 1 with normal (1/2, 1, 1/3) of length 7/6: its dihedral angles with
  // the faces z = 0, y = 0, x = 0 have cosines 2/7, 6/7, 3/7. Circumcentre (1, 1/2, 3/2), R = √3.5;
  // face areas 1, 3, 3/2, 7/2 (sum 9), V = 1, r = 3V/9 = 1/3; ℓmax = √13, ℓmin = 1.
  const TetQuality q = of(corner);
  EXPECT_NEAR(q.volume, 1.0, 1e-15);
  EXPECT_NEAR(q.dihedral[0], 90.0, 1e-12);                        // 01
  EXPECT_NEAR(q.dihedral[1], 90.0, 1e-12);                        // 02
  EXPECT_NEAR(q.dihedral[2], 90.0, 1e-12);                        // 03
  EXPECT_NEAR(q.dihedral[3], std::acos(2.0 / 7.0) * deg, 1e-12);  // 12: 73.40°
  EXPECT_NEAR(q.dihedral[4], std::acos(6.0 / 7.0) * deg, 1e-12);  // 13: 31.00°
  EXPECT_NEAR(q.dihedral[5], std::acos(3.0 / 7.0) * deg, 1e-12);  // 23: 64.62°
  EXPECT_NEAR(q.min_dihedral, std::acos(6.0 / 7.0) * deg, 1e-12);
  EXPECT_NEAR(q.max_dihedral, 90.0, 1e-12);
  EXPECT_NEAR(q.radius_ratio, std::sqrt(3.5), 1e-14);
  EXPECT_NEAR(q.aspect_ratio, std::sqrt(13.0) / (2 * std::sqrt(6.0) / 3.0), 1e-14);
  EXPECT_NEAR(q.edge_ratio, std::sqrt(13.0), 1e-14);
  // The corner with the longest edges is (0,0,3): 3 · √13 · √10; det = 6.
  EXPECT_NEAR(q.scaled_jacobian, std::sqrt(2.0) * 6.0 / (3.0 * std::sqrt(130.0)), 1e-15);
  // Verdict's unoriented angle picks the supplement at edge 13 and reports 64.62°, not 31.00°.
  EXPECT_NEAR(tooth::verdict_min_angle(corner[0], corner[1], corner[2], corner[3]),
              std::acos(3.0 / 7.0) * deg, 1e-12);
}

TEST(TetQuality, UnitCornerByHand) {
  const TetQuality q = of({{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}});
  EXPECT_NEAR(q.min_dihedral, std::acos(1.0 / std::sqrt(3.0)) * deg, 1e-12);  // 54.74°
  EXPECT_NEAR(q.max_dihedral, 90.0, 1e-12);
  EXPECT_NEAR(q.radius_ratio, (1 + std::sqrt(3.0)) / 2, 1e-14);  // R = √3/2, r = 1/(3 + √3)
  EXPECT_NEAR(q.aspect_ratio, (1 + std::sqrt(3.0)) / 2, 1e-14);
  EXPECT_NEAR(q.scaled_jacobian, std::sqrt(0.5), 1e-15);
}

TEST(TetQuality, SliverHasNearFlatAnglesButModestEdges) {
  const TetQuality q = of(sliver);
  ASSERT_GT(q.volume, 0);
  EXPECT_NEAR(q.volume, 0.01 / 3.0, 1e-15);  // det = 2h = 0.02
  EXPECT_LT(q.min_dihedral, 2.0);
  EXPECT_GT(q.max_dihedral, 178.0);
  EXPECT_GT(q.radius_ratio, 30.0);
  EXPECT_GT(q.aspect_ratio, 30.0);
  EXPECT_LT(q.edge_ratio, 1.5);  // what an edge-only measure misses (Shewchuk 2002)
  EXPECT_LT(q.scaled_jacobian, 0.05);
  // The four side edges (01, 03, 12, 23) are near 0°, the two diagonals (02, 13) near 180°.
  for (int e : {0, 2, 3, 5}) EXPECT_LT(q.dihedral[e], 2.0) << e;
  for (int e : {1, 4}) EXPECT_GT(q.dihedral[e], 178.0) << e;
}

TEST(TetQuality, DegenerateAndInverted) {
  const TetQuality flat = of({{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}});
  EXPECT_EQ(flat.volume, 0.0);
  EXPECT_TRUE(std::isinf(flat.radius_ratio));
  EXPECT_TRUE(std::isinf(flat.aspect_ratio));
  EXPECT_EQ(flat.scaled_jacobian, 0.0);
  const TetQuality q = of(corner), m = of({corner[1], corner[0], corner[2], corner[3]});
  EXPECT_DOUBLE_EQ(m.volume, -q.volume);
  EXPECT_DOUBLE_EQ(m.scaled_jacobian, -q.scaled_jacobian);
  EXPECT_DOUBLE_EQ(m.radius_ratio, q.radius_ratio);
  EXPECT_NEAR(m.min_dihedral, q.min_dihedral, 1e-12);
}

TEST(TetQuality, DihedralAnglesMatchCgalAndAreShapeInvariants) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  molar::triangulation::SplitMix64 rng(7);
  for (int trial = 0; trial < 500; ++trial) {
    std::array<Vec3, 4> p;
    for (auto& v : p) v = {rng.symmetric(), rng.symmetric(), rng.symmetric()};
    const TetQuality q = of(p);
    if (std::fabs(q.volume) < 1e-6) continue;
    for (int e = 0; e < 6; ++e) {
      const auto [i, j] = tooth::tet_edges[e];
      int k = 0;
      while (k == i || k == j) ++k;
      const int l = 6 - i - j - k;
      auto P = [&](int v) { return K::Point_3(p[v][0], p[v][1], p[v][2]); };
      EXPECT_NEAR(q.dihedral[e], std::fabs(CGAL::approximate_dihedral_angle(P(i), P(j), P(k), P(l))), 1e-9)
          << trial << " edge " << e;
    }
    // Scaled and moved: the dimensionless measures stay (to rounding).
    std::array<Vec3, 4> s;
    for (int v = 0; v < 4; ++v)
      for (int c = 0; c < 3; ++c) s[v][c] = 1000.0 * p[v][c] + 12.5;
    const TetQuality t = of(s);
    EXPECT_NEAR(t.volume, 1e9 * q.volume, 1e-6 * std::fabs(t.volume));
    EXPECT_NEAR(t.radius_ratio, q.radius_ratio, 1e-8 * q.radius_ratio);
    EXPECT_NEAR(t.aspect_ratio, q.aspect_ratio, 1e-8 * q.aspect_ratio);
    EXPECT_NEAR(t.scaled_jacobian, q.scaled_jacobian, 1e-8);
    EXPECT_NEAR(t.min_dihedral, q.min_dihedral, 1e-7);
    // Radius ratio and aspect ratio bound each other's optimum: both ≥ 1.
    EXPECT_GE(q.radius_ratio, 1.0 - 1e-12);
    EXPECT_GE(q.aspect_ratio, 1.0 - 1e-12);
  }
}

/// Four separate tetrahedra per shape, labelled as given.
MaterialMesh mesh_of(const std::vector<std::pair<std::array<Vec3, 4>, int>>& tets) {
  MaterialMesh m;
  for (const auto& [p, label] : tets) {
    const auto base = static_cast<molar::triangulation::Index>(m.mesh.points.size());
    for (const auto& v : p) m.mesh.points.push_back(v[0], v[1], v[2]);
    m.mesh.tets.push_back({base, base + 1, base + 2, base + 3});
    m.mesh.labels.push_back(label);
  }
  return m;
}

TEST(QualityReport, AggregatesPerMaterialAndTotal) {
  const MaterialMesh m = mesh_of({{regular, 1}, {corner, 2}, {sliver, 3}, {regular, 1}, {corner, 1}});
  const tooth::QualityReport r = tooth::quality(m);
  ASSERT_EQ(r.materials.size(), 3u);
  const auto& enamel = r.materials[0];
  const auto& dentine = r.materials[1];
  const auto& pulp = r.materials[2];
  EXPECT_EQ(enamel.name, "enamel");
  EXPECT_EQ(pulp.code, 3);
  EXPECT_EQ(enamel.tets, 3u);
  EXPECT_EQ(dentine.tets, 1u);
  EXPECT_EQ(r.total.tets, 5u);
  EXPECT_NEAR(enamel.volume, 2 * 8.0 / 3.0 + 1.0, 1e-13);
  EXPECT_NEAR(r.total.volume, 2 * 8.0 / 3.0 + 2.0 + 0.01 / 3.0, 1e-13);
  EXPECT_NEAR(enamel.min_dihedral, std::acos(6.0 / 7.0) * deg, 1e-12);
  EXPECT_NEAR(enamel.max_dihedral, 90.0, 1e-12);
  EXPECT_EQ(enamel.below_5, 0u);
  EXPECT_EQ(pulp.below_5, 1u);
  EXPECT_EQ(pulp.above_175, 1u);
  EXPECT_EQ(r.total.below_5, 1u);
  // Nearest rank over enamel's {1, 1, √3.5}: p5 → rank 1, p50 → rank 2, p95 → rank 3.
  EXPECT_NEAR(enamel.radius_ratio_percentiles[0], 1.0, 1e-14);
  EXPECT_NEAR(enamel.radius_ratio_percentiles[1], 1.0, 1e-14);
  EXPECT_NEAR(enamel.radius_ratio_percentiles[2], std::sqrt(3.5), 1e-14);
  EXPECT_EQ(r.total.radius_ratio_percentiles[2], of(sliver).radius_ratio);
  EXPECT_NEAR(dentine.min_scaled_jacobian, of(corner).scaled_jacobian, 1e-15);
  EXPECT_EQ(r.total.min_scaled_jacobian, of(sliver).scaled_jacobian);
  for (const auto* s : {&enamel, &dentine, &pulp, &r.total})
    EXPECT_EQ(std::accumulate(s->dihedral_histogram.begin(), s->dihedral_histogram.end(), std::uint64_t{0}),
              6 * s->tets);
  // [70, 75): the regular tetrahedra's 12 angles of 70.5° and the box corner's 73.4°.
  EXPECT_EQ(enamel.dihedral_histogram[14], 13u);
  // The box corner's right angles, on the border of [85, 90) and [90, 95).
  EXPECT_EQ(enamel.dihedral_histogram[17] + enamel.dihedral_histogram[18], 3u);
  EXPECT_EQ(pulp.dihedral_histogram[35], 2u);  // the sliver's diagonals
}

TEST(QualityReport, JsonRoundTripAndTable) {
  MaterialMesh m = mesh_of({{regular, 1}, {sliver, 3}, {{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 2, 0}}}, 3}});
  const tooth::QualityReport r = tooth::quality(m);
  EXPECT_EQ(r.materials[1].inverted, 1u);
  EXPECT_TRUE(std::isinf(r.materials[1].radius_ratio_percentiles[2]));  // the flat one
  const nlohmann::json j = tooth::to_json(r);
  EXPECT_EQ(j["materials"][1]["radius_ratio_p95"], "inf");
  const tooth::QualityReport back = tooth::quality_report_from_json(nlohmann::json::parse(j.dump()));
  EXPECT_EQ(tooth::to_json(back), j);
  EXPECT_EQ(back.materials[1].radius_ratio_percentiles, r.materials[1].radius_ratio_percentiles);
  const std::string table = tooth::quality_table(r);
  EXPECT_NE(table.find("enamel"), std::string::npos);
  EXPECT_NE(table.find("pulp"), std::string::npos);
  EXPECT_NE(table.find("total"), std::string::npos);
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 4);
}

TEST(QualityReport, UnlabelledAndEmpty) {
  MaterialMesh m = mesh_of({{regular, 1}});
  m.mesh.labels.clear();
  const tooth::QualityReport r = tooth::quality(m);
  EXPECT_TRUE(r.materials.empty());
  EXPECT_EQ(r.total.tets, 1u);
  const tooth::QualityReport e = tooth::quality(MaterialMesh{});
  EXPECT_EQ(e.total.tets, 0u);
  EXPECT_EQ(e.total.min_dihedral, 0.0);
  EXPECT_EQ(e.total.radius_ratio_percentiles[1], 0.0);
  m.mesh.labels = {1, 2};
  EXPECT_THROW(tooth::quality(m), std::invalid_argument);
}

}  // namespace
