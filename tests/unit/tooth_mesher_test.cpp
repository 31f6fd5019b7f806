// The tooth mesh of the phantom, judged independently of the mesher: the exact checker, the cuts,
// the contour points, the regions of every slice, the volumes of the true solids, components and
// closed manifold interfaces.
#include "molar/tooth/tooth_mesher.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <set>

#include "molar/io/error.hpp"
#include "molar/tooth/phantom.hpp"
#include "molar/tooth/points.hpp"
#include "molar/tooth/quality_flips.hpp"
#include "molar/triangulation/checker.hpp"

namespace molar::tooth {
namespace {

using triangulation::Index;
using triangulation::Tet;
using Vec3 = std::array<double, 3>;

constexpr int faces[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};

struct Meshed {
  SliceSet set;
  MaterialMesh mesh;
  ToothMeshReport report;
  ToothMeshOptions options;
};

const std::shared_ptr<const MolarPhantom>& phantom_ptr() {
  static const auto p = std::make_shared<const MolarPhantom>();
  return p;
}

const MolarPhantom& phantom() { return *phantom_ptr(); }

/// How the phantom is meshed: labelled by the solids (default) or by the slices; points on the cuts
/// only (the published method) or also on layers between them (`--layers auto`).
struct Setup {
  bool slice_labels = false;
  bool layers = false;
  auto operator<=>(const Setup&) const = default;
};

/// The phantom at the paper's 12 cuts.
const Meshed& phantom_mesh(Setup setup) {
  static std::map<Setup, Meshed> cache;
  auto it = cache.find(setup);
  if (it != cache.end()) return it->second;
  Meshed m;
  m.set = phantom_slices(phantom(), phantom_heights());
  m.options.slice_labels = setup.slice_labels;
  m.options.layers = setup.layers ? -1 : 0;
  m.mesh = mesh_slices(m.set, m.options, m.report, phantom_solids(phantom_ptr()), "phantom");
  return cache.emplace(setup, std::move(m)).first->second;
}

Vec3 point(const MaterialMesh& m, Index v) {
  return {m.mesh.points[v][0], m.mesh.points[v][1], m.mesh.points[v][2]};
}

double triangle_area(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double ux = b[0] - a[0], uy = b[1] - a[1], vx = c[0] - a[0], vy = c[1] - a[1];
  return std::abs(ux * vy - uy * vx) / 2;
}

class PhantomMesh : public ::testing::TestWithParam<Setup> {};

TEST_P(PhantomMesh, IsValidAndPositivelyOrientedByTheExactChecker) {
  const auto& m = phantom_mesh(GetParam());
  triangulation::CheckOptions o;
  o.require_convex_hull = false;  // carved: the boundary is the tooth's, not a convex hull
  const auto r = triangulation::check_mesh(m.mesh.mesh.points, m.mesh.mesh.tets, o);
  EXPECT_NE(r.outcome, triangulation::Outcome::invalid);
  EXPECT_EQ(r.counts.flat, 0u);
  EXPECT_EQ(r.counts.inverted, 0u);
  EXPECT_EQ(r.counts.overlapping, 0u);
  EXPECT_EQ(r.counts.winding_errors, 0u);
  EXPECT_EQ(r.counts.missing_points, 0u);  // every point is a vertex of a kept tetrahedron
  EXPECT_GT(m.mesh.tet_count(), 10000u);
}

TEST_P(PhantomMesh, NoTwoVerticesAlmostCoincide) {
  // gmsh -check calls vertices within its tolerance (1e-8 of the box) duplicates; the mesher refuses
  // repair points within 0.2 point spacings of a vertex, so the closest pair is far above that.
  const auto& m = phantom_mesh(GetParam());
  std::vector<Vec3> p;
  for (Index v = 0; v < m.mesh.mesh.points.size(); ++v) p.push_back(point(m.mesh, v));
  std::sort(p.begin(), p.end());
  double closest = INFINITY;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size() && p[j][0] - p[i][0] < closest; ++j)
      closest = std::min(closest, std::hypot(p[j][0] - p[i][0], p[j][1] - p[i][1], p[j][2] - p[i][2]));
  EXPECT_GT(closest, 1e-6);
}

TEST_P(PhantomMesh, EveryContourPointIsAVertex) {
  const auto& m = phantom_mesh(GetParam());
  const PointCloud cloud = contours_to_points(m.set, m.options.points, "phantom");
  std::set<Vec3> vertices;
  for (Index v = 0; v < m.mesh.mesh.points.size(); ++v) vertices.insert(point(m.mesh, v));
  std::size_t missing = 0;
  for (const auto& p : cloud.points) missing += !vertices.count(p.xyz);
  EXPECT_EQ(missing, 0u) << "of " << cloud.points.size() << " contour points";
}

TEST_P(PhantomMesh, EveryTetrahedronLiesWithinOneSlab) {
  const auto& m = phantom_mesh(GetParam());
  std::vector<double> h;
  for (const auto& s : m.set.slices) h.push_back(s.height);
  std::size_t spanning = 0;
  for (const Tet& t : m.mesh.mesh.tets) {
    double lo = INFINITY, hi = -INFINITY;
    for (Index v : t) {
      lo = std::min(lo, m.mesh.mesh.points[v][2]);
      hi = std::max(hi, m.mesh.mesh.points[v][2]);
    }
    const auto k = std::upper_bound(h.begin(), h.end(), lo) - h.begin() - 1;
    ASSERT_GE(k, 0);
    spanning += static_cast<std::size_t>(k) + 1 >= h.size() || hi > h[static_cast<std::size_t>(k) + 1];
  }
  EXPECT_EQ(spanning, 0u);
  EXPECT_EQ(m.report.spanning_left, 0u);
  EXPECT_EQ(m.report.missing_segments_left, 0u);
}

/// Area of each material's region in a slice, from its contours: the contours' areas with the
/// even–odd rule (the phantom's contours do not nest within one boundary except as holes).
std::array<double, 4> region_areas(const Slice& slice) {
  std::array<double, 4> boundary{};  // by Boundary code
  bool has_enamel = false;
  for (const auto& c : slice.contours) has_enamel |= c.boundary == Boundary::enamel;
  for (const auto& c : slice.contours) boundary[static_cast<int>(c.boundary)] += signed_area(c.points);
  for (auto& a : boundary) a = std::abs(a);
  const double tooth = has_enamel ? boundary[1] : boundary[2];
  return {0.0, tooth - boundary[2], boundary[2] - boundary[3], boundary[3]};
}

TEST_P(PhantomMesh, FacesInEachCutReproduceThatSlicesMaterialRegions) {
  const auto& m = phantom_mesh(GetParam());
  // The regions of the resampled contours (the polygons the mesh reproduces).
  const PointCloud cloud = contours_to_points(m.set, m.options.points, "phantom");
  SliceSet resampled = m.set;
  for (auto& s : resampled.slices)
    for (auto& c : s.contours) c.points.clear();
  for (const auto& p : cloud.points)
    resampled.slices[p.slice].contours[p.contour].points.push_back({p.xyz[0], p.xyz[1]});
  for (std::size_t k = 0; k < m.set.slices.size(); ++k) {
    const double h = m.set.slices[k].height;
    std::map<std::array<Index, 3>, int> face_label;
    std::size_t disagreeing_sides = 0;
    for (std::size_t t = 0; t < m.mesh.tet_count(); ++t) {
      const Tet& q = m.mesh.mesh.tets[t];
      for (const auto& f : faces) {
        std::array<Index, 3> key{q[f[0]], q[f[1]], q[f[2]]};
        if (m.mesh.mesh.points[key[0]][2] != h || m.mesh.mesh.points[key[1]][2] != h ||
            m.mesh.mesh.points[key[2]][2] != h)
          continue;
        std::sort(key.begin(), key.end());
        const auto [it, fresh] = face_label.emplace(key, m.mesh.mesh.labels[t]);
        if (!fresh && it->second != m.mesh.mesh.labels[t]) ++disagreeing_sides;
      }
    }
    EXPECT_EQ(disagreeing_sides, 0u) << "cut " << k << ": the two tetrahedra of a face in the cut differ";
    std::array<double, 4> area{};
    for (const auto& [key, label] : face_label)
      area[static_cast<std::size_t>(label)] +=
          triangle_area(point(m.mesh, key[0]), point(m.mesh, key[1]), point(m.mesh, key[2]));
    const auto want = region_areas(resampled.slices[k]);
    double total = 0;
    for (int i = 1; i < 4; ++i) total += want[static_cast<std::size_t>(i)];
    for (int i = 1; i < 4; ++i)
      EXPECT_NEAR(area[static_cast<std::size_t>(i)], want[static_cast<std::size_t>(i)], 1e-9 * total)
          << "cut " << k << " (height " << h << "), " << material_name(static_cast<Material>(i));
  }
}

TEST_P(PhantomMesh, MaterialVolumesMatchTheSolidsBetweenTheFirstAndLastCut) {
  const auto& m = phantom_mesh(GetParam());
  const double z0 = m.set.slices.front().height, z1 = m.set.slices.back().height;
  // Midpoint rule on a 0.1 mm grid over the phantom's box between the cuts.
  const double step = 0.1;
  std::array<double, 4> solid{};
  for (double z = z0 + step / 2; z < z1; z += step)
    for (double y = -7 + step / 2; y < 7; y += step)
      for (double x = -7 + step / 2; x < 7; x += step) {
        const auto phi = phantom_solids(phantom_ptr())(x, y, z);
        const int mat = phi[2] < 0 ? 3 : phi[1] < 0 ? 2 : phi[0] < 0 ? 1 : 0;
        solid[static_cast<std::size_t>(mat)] += step * step * step;
      }
  // Tolerances (tooth/README.md, "The tooth mesh"): the cuts are 1 mm apart and the occlusal surface
  // and the pulp horns curve between them; the contours are B-spline fits within 0.05 mm. The slice
  // rule cannot see a horn that ends between two cuts (the trapezoid rule over the slices' pulp
  // areas is itself 16 % short of the solid's pulp), the solids can, down to the interface repair's
  // tolerance.
  const std::array<double, 4> tolerance{0, 0.03, 0.02, GetParam().slice_labels ? 0.20 : 0.10};
  for (int i = 1; i < 4; ++i) {
    const double v = m.report.volume_per_material[static_cast<std::size_t>(i)];
    EXPECT_NEAR(v / solid[static_cast<std::size_t>(i)], 1.0, tolerance[static_cast<std::size_t>(i)])
        << material_name(static_cast<Material>(i)) << ": mesh " << v << ", solid "
        << solid[static_cast<std::size_t>(i)];
  }
}

TEST_P(PhantomMesh, EachMaterialIsOneComponentWithAClosedManifoldSurface) {
  const auto& m = phantom_mesh(GetParam());
  for (Material mat : tissues) {
    const int code = static_cast<int>(mat);
    // Boundary faces of the material: faces of its tetrahedra not shared with another of its own.
    std::map<std::array<Index, 3>, int> count;
    for (std::size_t t = 0; t < m.mesh.tet_count(); ++t) {
      if (m.mesh.mesh.labels[t] != code) continue;
      const Tet& q = m.mesh.mesh.tets[t];
      for (const auto& f : faces) {
        std::array<Index, 3> key{q[f[0]], q[f[1]], q[f[2]]};
        std::sort(key.begin(), key.end());
        ++count[key];
      }
    }
    std::map<std::pair<Index, Index>, int> edges;
    std::size_t surface_faces = 0;
    for (const auto& [key, c] : count) {
      if (c != 1) continue;
      ++surface_faces;
      ++edges[{key[0], key[1]}];
      ++edges[{key[0], key[2]}];
      ++edges[{key[1], key[2]}];
    }
    std::size_t bad_edges = 0;
    for (const auto& [e, c] : edges) bad_edges += c != 2;
    EXPECT_GT(surface_faces, 100u) << material_name(mat);
    EXPECT_EQ(bad_edges, 0u) << material_name(mat) << ": surface edges not in exactly two faces";
    EXPECT_EQ(m.report.components_per_material[static_cast<std::size_t>(code)], 1u) << material_name(mat);
  }
  EXPECT_EQ(m.report.nonmanifold_left, 0u);
}

TEST_P(PhantomMesh, ReportsTheRepairItDidAndLeft) {
  const auto& r = phantom_mesh(GetParam()).report;
  EXPECT_GT(r.ruptures_found, 0u);  // the Delaunay mesh of the slices is not conforming by itself
  EXPECT_GT(r.repair_points, 0u);
  EXPECT_LT(r.ruptures_left, r.ruptures_found / 10);
  // What is left is mostly what the shortest-edge bound refuses to repair (62 of 66 on the
  // three-material phantom), not what the rounds did not reach.
  EXPECT_LE(r.ruptures_left_at_min_edge, r.ruptures_left);
  EXPECT_GE(2 * r.ruptures_left_at_min_edge, r.ruptures_left);
  if (!GetParam().slice_labels) {
    EXPECT_GT(r.labelled_by_solid, 0u);
    EXPECT_GT(r.slice_vs_solid_disagreements, 0u);
    EXPECT_LT(r.slice_vs_solid_disagreements, r.labelled_by_solid);
  }
}

INSTANTIATE_TEST_SUITE_P(Labels, PhantomMesh,
                         ::testing::Values(Setup{false, false}, Setup{true, false}, Setup{false, true},
                                           Setup{true, true}),
                         [](const auto& info) {
                           return std::string(info.param.slice_labels ? "BySlices" : "BySolids") +
                                  (info.param.layers ? "WithLayers" : "");
                         });

// Points between the cuts are what the slivers lacked: with layers about a point spacing apart
// fewer than a third as many tetrahedra have a dihedral angle below 5 degrees (1532 -> 230 on the
// phantom), in a mesh about twice as large, and the worst angle is larger. Without the layers'
// points (planted: add_layers returning early) both comparisons fail.
TEST(ToothMesh, LayersBetweenTheCutsLeaveFewerSlivers) {
  for (const bool slice_labels : {false, true}) {
    const auto& plain = phantom_mesh({slice_labels, false});
    const auto& layered = phantom_mesh({slice_labels, true});
    EXPECT_EQ(plain.report.layers, 0u);
    EXPECT_EQ(layered.report.layers, 3u);  // 1 mm cuts, 0.25 mm spacing
    EXPECT_GT(layered.report.layer_points, plain.report.contour_points);
    const auto below_5 = [](const Meshed& m) {
      std::size_t n = 0;
      for (std::size_t t = 0; t < m.mesh.mesh.tets.size(); ++t) {
        const Tet& q = m.mesh.mesh.tets[t];
        const double s = min_dihedral_sine(point(m.mesh, q[0]), point(m.mesh, q[1]), point(m.mesh, q[2]),
                                           point(m.mesh, q[3]));
        n += s < std::sin(5.0 * std::numbers::pi / 180);
      }
      return n;
    };
    const std::size_t a = below_5(plain), b = below_5(layered);
    RecordProperty(slice_labels ? "below_5_by_slices" : "below_5_by_solids",
                   std::to_string(a) + " -> " + std::to_string(b));
    EXPECT_LT(3 * b, a);
    EXPECT_GT(layered.report.flips.min_sine_after, plain.report.flips.min_sine_after);
  }
}

TEST(ToothMesh, IsDeterministic) {
  const SliceSet set = phantom_slices(phantom(), phantom_heights(4, 1.0, 0.0));
  ToothMeshOptions o;
  o.slice_labels = true;
  ToothMeshReport r1, r2;
  const auto a = mesh_slices(set, o, r1);
  const auto b = mesh_slices(set, o, r2);
  EXPECT_EQ(a.mesh.tets, b.mesh.tets);
  EXPECT_EQ(a.mesh.labels, b.mesh.labels);
  EXPECT_EQ(a.mesh.points.xyz, b.mesh.points.xyz);
}

// Pieces of a material apart from the rest are joined through tetrahedra between the cuts. A pulp
// contour that one cut has and its neighbours lack (a canal cut once, 0.3 mm beside the main one)
// is a piece made of tetrahedra with a face in that cut, which the island rule may not relabel:
// the bridge joins it to the main pulp through tetrahedra without a face in a cut, and the volume
// it moves is small and reported. Without bridges (max_bridge_tetrahedra 0) the piece stays apart.
TEST(ToothMesh, PiecesOfAMaterialAreJoinedThroughTetrahedraBetweenTheCuts) {
  SliceSet set = phantom_mesh({.slice_labels = true}).set;
  Slice& cut = set.slices[4];  // through the pulp chamber's canals
  const Contour* canal = nullptr;
  for (const auto& c : cut.contours)
    if (c.boundary == Boundary::pulp) canal = &c;
  ASSERT_NE(canal, nullptr);
  Point2 east = canal->points.front();
  for (const auto& p : canal->points)
    if (p[0] > east[0]) east = p;
  Contour island{Boundary::pulp, {}};
  for (int i = 0; i <= 24; ++i) {
    const double a = 2 * std::numbers::pi * (i % 24) / 24;
    island.points.push_back({east[0] + 0.45 + 0.15 * std::cos(a), east[1] + 0.15 * std::sin(a)});
  }
  cut.contours.push_back(island);
  const auto run = [&](std::size_t bridge) {
    Meshed m;
    m.options.slice_labels = true;
    m.options.max_bridge_tetrahedra = bridge;
    m.mesh = mesh_slices(set, m.options, m.report);
    return m;
  };
  const Meshed apart = run(0), joined = run(4);
  const auto pulp = static_cast<std::size_t>(Material::pulp);
  RecordProperty("pulp_pieces", std::to_string(apart.report.components_per_material[pulp]) + " -> " +
                                    std::to_string(joined.report.components_per_material[pulp]) +
                                    ", bridge " + std::to_string(joined.report.bridge_tetrahedra) +
                                    " tetrahedra, " + std::to_string(joined.report.bridge_volume) + " mm3");
  ASSERT_GT(apart.report.components_per_material[pulp], 1u) << "the extra canal should be a piece of its own";
  EXPECT_EQ(apart.report.bridged_pieces, 0u);
  EXPECT_EQ(joined.report.components_per_material[pulp], 1u);
  EXPECT_GT(joined.report.bridged_pieces, 0u);
  EXPECT_EQ(joined.report.unbridged_pieces, 0u);
  EXPECT_GT(joined.report.bridge_tetrahedra, 0u);
  EXPECT_LE(joined.report.bridge_tetrahedra, 4 * joined.report.bridged_pieces);
  EXPECT_GT(joined.report.bridge_volume, 0.0);
  EXPECT_LT(joined.report.bridge_volume, 0.01 * joined.report.volume_per_material[pulp]);
  triangulation::CheckOptions co;
  co.require_convex_hull = false;
  const auto check = triangulation::check_mesh(joined.mesh.mesh.points, joined.mesh.mesh.tets, co);
  EXPECT_NE(check.outcome, triangulation::Outcome::invalid);
}

// No vertex lies a hair off a cut: a repair point within a tenth of the shortest-edge bound of a
// cut is put on it. Six cuts 0.316 mm apart through the crown at 0.079 mm spacing (10x the paper's
// density) gave 162 such vertices without the rule, and tetrahedra flat against the cut.
TEST(ToothMesh, NoVertexLiesAHairOffACut) {
  Meshed m;
  m.set = phantom_slices(phantom(), phantom_heights(6, 0.316, 4.0));
  m.options.points.point_spacing = 0.079;
  m.mesh = mesh_slices(m.set, m.options, m.report, phantom_solids(phantom_ptr()), "phantom");
  ASSERT_GT(m.report.repair_points, 0u);
  const double bound = m.options.min_edge_fraction * m.options.points.point_spacing / 10;
  std::size_t on_cuts = 0, hair_off = 0;
  for (std::size_t v = 0; v < m.mesh.mesh.points.size(); ++v) {
    const Vec3 p = point(m.mesh, static_cast<Index>(v));
    double h = 0;  // height along the frame's axis
    for (int i = 0; i < 3; ++i) h += (p[i] - m.set.frame.origin[i]) * m.set.frame.axis[i];
    double nearest = INFINITY;
    for (const auto& s : m.set.slices) nearest = std::min(nearest, std::abs(h - s.height));
    on_cuts += nearest < 1e-12;
    hair_off += nearest >= 1e-12 && nearest < bound;
  }
  EXPECT_GT(on_cuts, m.report.contour_points);
  EXPECT_EQ(hair_off, 0u);
}

TEST(ToothMesh, EnamelOnlyIsOneSolidWithTheToothsVolume) {
  const auto& three = phantom_mesh({.slice_labels = true});
  ToothMeshOptions o;
  o.enamel_only = true;
  o.slice_labels = true;
  ToothMeshReport r;
  const auto m = mesh_slices(three.set, o, r);
  for (int label : m.mesh.labels) ASSERT_EQ(label, static_cast<int>(Material::enamel));
  const double whole = three.report.volume_per_material[1] + three.report.volume_per_material[2] +
                       three.report.volume_per_material[3];
  EXPECT_NEAR(r.volume_per_material[1] / whole, 1.0, 0.01);
  EXPECT_EQ(r.components_per_material[1], 1u);
}

TEST(ToothMesh, ASingleSliceIsBadInputNamingTheFile) {
  const SliceSet set = phantom_slices(phantom(), {0.0});
  ToothMeshReport r;
  try {
    mesh_slices(set, {}, r, {}, "one.json");
    FAIL() << "a single slice was meshed";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("one.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("single slice"), std::string::npos) << e.what();
  }
}

TEST(ToothMesh, ASliceWithoutContoursIsBadInputNamingTheSlice) {
  SliceSet set = phantom_slices(phantom(), {0.0, 1.0, 2.0});
  set.slices[1].contours.clear();
  ToothMeshReport r;
  try {
    mesh_slices(set, {}, r, {}, "gap.json");
    FAIL() << "a slice without contours was meshed";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("slice 1"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace molar::tooth
