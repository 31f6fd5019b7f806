// The real lower first molar (Open-Full-Jaw patient 26, tooth 19; ../shared/data/open-full-jaw,
// see PROVENANCE.md there) cut across its long axis at 1 mm and 0.5 mm. Skipped when absent, except
// under CI (the environment variable CI set), where missing data is a failure.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <utility>

#include "molar/tooth/points.hpp"
#include "molar/tooth/surface_slicer.hpp"

namespace molar::tooth {
namespace {

namespace fs = std::filesystem;

const fs::path data_dir = fs::path(MOLAR_SHARED_DATA_DIR) / "open-full-jaw";

class Tooth19 : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(data_dir / "tooth_19.stl") || !fs::exists(data_dir / "teeth_axes_mandible.json")) {
      // CI checks out ../shared beside the tree and sets CI (CI=true): there the data must be
      // present, and a missing copy fails instead of silently turning these tests into skips.
      if (std::getenv("CI") != nullptr)
        FAIL() << "CI is set but tooth_19.stl or teeth_axes_mandible.json is not in " << data_dir;
      GTEST_SKIP() << "tooth_19.stl or teeth_axes_mandible.json not found in " << data_dir;
    }
  }
  static const std::vector<Surface>& surfaces() {
    static const std::vector<Surface> s = [] {
      std::vector<Surface> v;
      v.push_back(Surface::load(data_dir / "tooth_19.stl"));
      return v;
    }();
    return s;
  }
  static SliceFrame frame() { return frame_from_teeth_axes(data_dir / "teeth_axes_mandible.json", "19"); }
};

TEST_F(Tooth19, SurfaceIsClosedAndLongAlongItsZAxis) {
  EXPECT_EQ(surfaces()[0].face_count(), 43980u);  // PROVENANCE.md
  const auto r = surfaces()[0].height_range(frame());
  EXPECT_NEAR(r[1] - r[0], 19.4, 0.3);  // PROVENANCE.md: about 19.4 mm long
}

void expect_clean_cuts(const SliceSet& set, double spacing, double length) {
  // Every cut holds at least one closed contour; reading validated closure, simplicity and nesting.
  ASSERT_FALSE(set.slices.empty()) << "no slice came out";
  EXPECT_GE(set.slices.size(), static_cast<std::size_t>(length / spacing) - 1);
  for (std::size_t s = 0; s < set.slices.size(); ++s) {
    EXPECT_FALSE(set.slices[s].contours.empty()) << "slice " << s;
    if (s > 0) {
      EXPECT_NEAR(set.slices[s].height - set.slices[s - 1].height, spacing, 1e-9);
    }
  }
  // Round trip through the file format re-validates everything.
  EXPECT_NO_THROW(parse_slices(slices_to_json(set), "tooth_19 slices"));
}

TEST_F(Tooth19, CutsAtOneMillimetreAreClosedAndNested) {
  SlicingOptions o;
  o.spacing = 1.0;
  const SliceSet set = slice_surfaces(surfaces(), {Boundary::enamel}, frame(), o);
  expect_clean_cuts(set, 1.0, 19.4);
  ASSERT_FALSE(set.slices.empty());
  // Two roots near the apex, one section through the crown.
  EXPECT_EQ(set.slices.front().contours.size(), 2u);
  std::size_t single = 0;
  for (const auto& s : set.slices) single += s.contours.size() == 1;
  EXPECT_GE(single, 8u);
}

TEST_F(Tooth19, CutsAtHalfAMillimetreAreClosedAndNested) {
  SlicingOptions o;
  o.spacing = 0.5;
  const SliceSet set = slice_surfaces(surfaces(), {Boundary::enamel}, frame(), o);
  expect_clean_cuts(set, 0.5, 19.4);
  EXPECT_GE(set.slices.size(), 37u);
}

TEST_F(Tooth19, CejRetagsTheRootAsDentine) {
  SlicingOptions o;
  o.cej = -1.0;
  const SliceSet set = slice_surfaces(surfaces(), {Boundary::enamel}, frame(), o);
  // Not vacuous: cuts on both sides of the junction, so both tags are checked.
  std::size_t dentine = 0, enamel = 0;
  for (const auto& s : set.slices)
    for (const auto& c : s.contours) {
      EXPECT_EQ(c.boundary, s.height < -1.0 ? Boundary::dentine : Boundary::enamel);
      (c.boundary == Boundary::dentine ? dentine : enamel) += 1;
    }
  EXPECT_GE(dentine, 10u);
  EXPECT_GE(enamel, 5u);
}

// On real slices of a scanned surface, thousands of contours changed area by more than 5 % (up to
// 572 %) while exit 0. Every contour of tooth 19 at 0.5 mm now keeps its area within the bound the
// tolerance implies (tolerance × perimeter + π·tolerance²), contour by contour.
TEST_F(Tooth19, EveryContourKeepsItsAreaWithinTheToleranceBound) {
  SlicingOptions o;
  o.spacing = 0.5;
  const SliceSet set = slice_surfaces(surfaces(), {Boundary::enamel}, frame(), o);
  const PointCloud cloud = contours_to_points(set);
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<Point2>> out;
  for (const auto& p : cloud.points) out[{p.slice, p.contour}].push_back({p.xyz[0], p.xyz[1]});
  ASSERT_EQ(out.size(), set.contour_count());
  const double tol = PointCloudOptions{}.fit.tolerance;
  for (std::size_t s = 0; s < set.slices.size(); ++s)
    for (std::size_t c = 0; c < set.slices[s].contours.size(); ++c) {
      const auto& poly = set.slices[s].contours[c].points;
      const double bound = tol * perimeter(poly) + 3.14159265358979 * tol * tol;
      const auto& res = out[{static_cast<std::uint32_t>(s), static_cast<std::uint32_t>(c)}];
      EXPECT_NEAR(std::abs(signed_area(res)), std::abs(signed_area(poly)), bound)
          << "slice " << s << " contour " << c;
      EXPECT_LT(std::abs(std::abs(signed_area(res)) / std::abs(signed_area(poly)) - 1.0), 0.05)
          << "slice " << s << " contour " << c;
    }
}

TEST_F(Tooth19, BSplineCloudKeepsAreas) {
  const SliceSet set = slice_surfaces(surfaces(), {Boundary::enamel}, frame());
  const PointCloud cloud = contours_to_points(set);
  EXPECT_LT(cloud.max_area_change, 0.01);
  EXPECT_LT(cloud.max_deviation, 0.2);
  EXPECT_LE(cloud.max_deviation, PointCloudOptions{}.fit.tolerance) << "measured along the whole curve";
  EXPECT_GT(cloud.points.size(), 1000u);
}

}  // namespace
}  // namespace molar::tooth
