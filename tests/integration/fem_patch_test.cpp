/// The `.inp` export checked by a real solve: CalculiX on a two-layer column whose answer is known
/// exactly (../shared/notes/tooth-meshing-references.md, "A patch test").
///
/// The column [0, a] x [0, b] x [0, L1 + L2], dentine below (L1, E1) and enamel above (L2, E2), both
/// with ν = 0, the interface a plane of element faces. Bottom: all three dofs held; top: axial
/// displacement δ prescribed, lateral dofs free. With ν = 0 the exact solution u = (0, 0, w(z)),
/// w piecewise linear with its kink at the interface, satisfies every boundary condition (no
/// lateral strain to restrain) and lies in the C3D4 and C3D10 spaces, so the solver must return the
/// series-spring reaction F = A·δ / (L1/E1 + L2/E2) up to round-off and the 7 digits of the `.dat`.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "calculix.hpp"
#include "layered_column.hpp"
#include "molar/tooth/fem_export.hpp"
#include "temp_dir.hpp"

namespace tooth = molar::tooth;
namespace ts = molar::test_support;
using tooth::Material;

namespace {

constexpr double a = 2.0, b = 1.5, l1 = 3.0, l2 = 1.0, e1 = 18600.0, e2 = 84100.0, delta = 0.01;

ts::LayeredColumn column() {
  return ts::layered_column(a, b, 2, 2, {{Material::dentine, 3, l1}, {Material::enamel, 2, l2}});
}

tooth::FemOptions patch_options(tooth::ElementOrder order) {
  tooth::FemOptions o;
  o.order = order;
  o.materials.dentine = {e1, 0.0};
  o.materials.enamel = {e2, 0.0};
  return o;
}

class FemPatch : public ::testing::TestWithParam<tooth::ElementOrder> {};

TEST_P(FemPatch, TwoLayerColumnReactionIsExact) {
  MOLAR_NEED_CCX();
  ts::TempDir dir;
  const ts::LayeredColumn col = column();
  tooth::FemOptions o = patch_options(GetParam());
  o.load_case = tooth::FemLoadCase{};
  o.load_case->fixed_nodes = col.bottom;
  o.load_case->displaced_nodes = col.top;
  o.load_case->displacement[2] = delta;
  o.print_displacements = true;
  tooth::write_material_mesh(dir / "patch.inp", col.mesh, o);
  const ts::CalculixRun r = ts::run_calculix(dir / "patch.inp");
  ASSERT_TRUE(r.ok()) << r.error << "\n" << r.log;
  ASSERT_TRUE(r.total_force.count("FIXED")) << r.log;

  const double exact = col.area * delta / (l1 / e1 + l2 / e2);
  const auto& rf = r.total_force.at("FIXED");
  const double error = std::abs(-rf[2] - exact) / exact;
  RecordProperty("reaction_relative_error", std::to_string(error));
  std::printf("patch test %s: reaction %.7g, exact %.7g, relative error %.3g\n",
              GetParam() == tooth::ElementOrder::linear ? "C3D4" : "C3D10", -rf[2], exact, error);
  EXPECT_LT(error, 1e-6);
  EXPECT_LT(std::abs(rf[0]), 1e-6 * exact);
  EXPECT_LT(std::abs(rf[1]), 1e-6 * exact);

  // The stress is uniaxial and the same in both layers: σzz = F/A, von Mises |σzz|.
  for (Material m : {Material::enamel, Material::dentine}) {
    const std::string set = m == Material::enamel ? "ENAMEL" : "DENTINE";
    ASSERT_TRUE(r.stresses.count(set)) << set;
    const std::size_t points = GetParam() == tooth::ElementOrder::linear ? 1 : 4;
    const auto& labels = col.mesh.mesh.labels;
    EXPECT_EQ(r.stresses.at(set).size(),
              points * std::count(labels.begin(), labels.end(), static_cast<int>(m)))
        << set;
    for (const ts::StressSample& s : r.stresses.at(set)) {
      EXPECT_NEAR(s.s[2], exact / col.area, 1e-5 * exact / col.area) << set << " element " << s.element;
      EXPECT_NEAR(s.von_mises(), exact / col.area, 1e-5 * exact / col.area) << set;
    }
  }
  // The top moved by δ, the interface plane by δ·(L1/E1)/(L1/E1 + L2/E2).
  const auto& u = r.displacements.at("NALL");
  const double w_interface = delta * (l1 / e1) / (l1 / e1 + l2 / e2);
  const auto& pts = col.mesh.mesh.points;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double w = pts[i][2] <= l1 ? w_interface * pts[i][2] / l1
                                     : w_interface + (delta - w_interface) * (pts[i][2] - l1) / l2;
    EXPECT_NEAR(u.at(static_cast<long>(i) + 1)[2], w, 1e-6 * delta) << "node " << i + 1;
  }
}

TEST_P(FemPatch, ReactionsBalanceTheAppliedForce) {
  MOLAR_NEED_CCX();
  ts::TempDir dir;
  const ts::LayeredColumn col = column();
  tooth::FemOptions o;  // the tooth's own materials, ν ≠ 0
  o.order = GetParam();
  o.load_case = tooth::FemLoadCase{};
  o.load_case->fixed_nodes = col.bottom;
  o.load_case->loaded_nodes = col.top;
  o.load_case->total_force = {30.0, -20.0, -100.0};
  tooth::write_material_mesh(dir / "force.inp", col.mesh, o);
  const ts::CalculixRun r = ts::run_calculix(dir / "force.inp");
  ASSERT_TRUE(r.ok()) << r.error << "\n" << r.log;
  const auto& rf = r.total_force.at("FIXED");
  const double norm = std::sqrt(30.0 * 30.0 + 20.0 * 20.0 + 100.0 * 100.0);
  double worst = 0;
  for (int d = 0; d < 3; ++d) worst = std::max(worst, std::abs(rf[d] + o.load_case->total_force[d]) / norm);
  std::printf("force balance %s: |RF + F|/|F| = %.3g\n",
              GetParam() == tooth::ElementOrder::linear ? "C3D4" : "C3D10", worst);
  EXPECT_LT(worst, 1e-6);
  EXPECT_GT(r.max_von_mises("ENAMEL"), 0.0);
  EXPECT_GT(r.max_von_mises("DENTINE"), 0.0);
}

TEST(FemSolverErrors, InvertedElementIsReportedAsError) {
  // The helper's error detection: a tetrahedron with two vertices swapped is refused by CalculiX.
  MOLAR_NEED_CCX();
  ts::TempDir dir;
  ts::LayeredColumn col = column();
  std::swap(col.mesh.mesh.tets[0][1], col.mesh.mesh.tets[0][2]);
  tooth::FemOptions o = patch_options(tooth::ElementOrder::linear);
  o.load_case = tooth::FemLoadCase{};
  o.load_case->fixed_nodes = col.bottom;
  o.load_case->displaced_nodes = col.top;
  o.load_case->displacement[2] = delta;
  tooth::write_material_mesh(dir / "bad.inp", col.mesh, o);
  const ts::CalculixRun r = ts::run_calculix(dir / "bad.inp");
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.error.find("*ERROR"), std::string::npos) << r.log;
}

INSTANTIATE_TEST_SUITE_P(Orders, FemPatch,
                         ::testing::Values(tooth::ElementOrder::linear, tooth::ElementOrder::quadratic),
                         [](const auto& info) {
                           return std::string(info.param == tooth::ElementOrder::linear ? "C3D4" : "C3D10");
                         });

}  // namespace
