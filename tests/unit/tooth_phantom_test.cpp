// The lower first molar phantom against the literature targets for a lower first molar (tooth/README.md):
// measured from the implicit fields and from traced cuts, never from the parameter values.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "molar/tooth/phantom.hpp"

namespace molar::tooth {
namespace {

const MolarPhantom& phantom() {
  static const MolarPhantom p{};
  return p;
}

std::vector<std::vector<Point2>> cut(Boundary b, double z) {
  return trace_zero_set([&](double x, double y) { return phantom().field(b, x, y, z); }, -8, -8, 8, 8);
}

/// Crossing-number point-in-polygon test (the point is never on the boundary here).
bool inside(const Point2& p, const std::vector<Point2>& poly) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Point2& a = poly[i];
    const Point2& b = poly[j];
    if ((a[1] > p[1]) != (b[1] > p[1]) && p[0] < (b[0] - a[0]) * (p[1] - a[1]) / (b[1] - a[1]) + a[0])
      in = !in;
  }
  return in;
}

/// The parameter t in [lo, hi] where f changes sign (f(lo) < 0 ≤ f(hi) or the reverse), by bisection.
double crossing(const std::function<double(double)>& f, double lo, double hi) {
  const bool lo_inside = f(lo) < 0;
  EXPECT_NE(lo_inside, f(hi) < 0) << "no sign change in [" << lo << ", " << hi << "]";
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    ((f(mid) < 0) == lo_inside ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(ToothPhantom, CrownWidthsMatchLeeEtAl2016) {
  double md = 0, bl = 0;
  for (double z = 0.1; z < 7.5; z += 0.1)
    for (const auto& loop : cut(Boundary::enamel, z)) {
      double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
      for (const auto& p : loop) {
        x0 = std::min(x0, p[0]);
        x1 = std::max(x1, p[0]);
        y0 = std::min(y0, p[1]);
        y1 = std::max(y1, p[1]);
      }
      md = std::max(md, x1 - x0);
      bl = std::max(bl, y1 - y0);
    }
  EXPECT_NEAR(md, 11.1, 0.15);
  EXPECT_NEAR(bl, 10.5, 0.15);
}

TEST(ToothPhantom, CrownHeightIsSevenAndAHalf) {
  double top = 0;
  for (double z = 6.0; z < 9.0; z += 0.01)
    if (!cut(Boundary::enamel, z).empty()) top = z;
  EXPECT_NEAR(top, 7.5, 0.05);
  EXPECT_TRUE(cut(Boundary::enamel, -0.01).empty()) << "enamel must end at the CEJ";
}

TEST(ToothPhantom, TwoRootsAboutThirteenMillimetres) {
  double mesial_apex = 0, distal_apex = 0;
  for (double z = -8.0; z > -16.0; z -= 0.05)
    for (const auto& loop : cut(Boundary::dentine, z)) {
      if (loop[0][0] > 0)
        mesial_apex = std::min(mesial_apex, z);
      else
        distal_apex = std::min(distal_apex, z);
    }
  EXPECT_NEAR(-mesial_apex, 13.0, 0.5);
  EXPECT_NEAR(-distal_apex, 13.0, 0.6);
  EXPECT_EQ(cut(Boundary::dentine, -5.0).size(), 2u) << "two roots below the furcation";
  EXPECT_EQ(cut(Boundary::dentine, -1.5).size(), 1u) << "one root trunk above the furcation";
}

TEST(ToothPhantom, EnamelThickOverCuspsAndVanishingAtTheCej) {
  // Over each cusp tip: vertical distance between the enamel's top and the dentine's top.
  for (const auto& c : phantom().parameters().cusps) {
    const double top = crossing([&](double z) { return phantom().enamel(c.x, c.y, z); }, 1.0, 9.0);
    const double dentine_top = crossing([&](double z) { return phantom().dentine(c.x, c.y, z); }, 1.0, 9.0);
    EXPECT_GE(top - dentine_top, 2.0) << "cusp at " << c.x << ", " << c.y;
    EXPECT_LE(top - dentine_top, 2.5) << "cusp at " << c.x << ", " << c.y;
  }
  // Lateral thickness along the mesial, buccal and lingual directions.
  auto lateral = [&](double z, double dx, double dy) {
    const double e = crossing([&](double t) { return phantom().enamel(t * dx, t * dy, z); }, 0.0, 8.0);
    const double d = crossing([&](double t) { return phantom().dentine(t * dx, t * dy, z); }, 0.0, 8.0);
    return e - d;
  };
  for (auto [dx, dy] : {std::pair{1.0, 0.0}, std::pair{0.0, 1.0}, std::pair{0.0, -1.0}}) {
    EXPECT_LT(lateral(0.02, dx, dy), 0.05);
    EXPECT_GT(lateral(0.02, dx, dy), 0.0);
    EXPECT_GT(lateral(3.0, dx, dy), 1.0);
  }
}

TEST(ToothPhantom, PulpChamberHeightRoofAndHorns) {
  const double roof = crossing([&](double z) { return phantom().pulp(0, 0, z); }, -0.3, 3.0);
  const double floor = crossing([&](double z) { return phantom().pulp(0, 0, z); }, -0.3, -3.0);
  EXPECT_NEAR(roof - floor, 1.6, 0.1);
  EXPECT_LT(std::abs(roof), 1.0) << "roof near the cervical line";
  EXPECT_EQ(cut(Boundary::pulp, 1.2).size(), 4u) << "four pulp horns";
}

TEST(ToothPhantom, TwoMesialCanalsAndOneDistal) {
  const auto canals = cut(Boundary::pulp, -5.0);
  ASSERT_EQ(canals.size(), 3u);
  const auto mesial = std::count_if(canals.begin(), canals.end(), [](const auto& l) { return l[0][0] > 0; });
  EXPECT_EQ(mesial, 2);
}

TEST(ToothPhantom, DefaultCutsArePaperLike) {
  const auto heights = phantom_heights();
  ASSERT_EQ(heights.size(), 12u);
  for (std::size_t i = 1; i < heights.size(); ++i) EXPECT_NEAR(heights[i] - heights[i - 1], 1.0, 1e-12);
  const SliceSet set = phantom_slices(phantom(), heights);  // validates nesting, closure, simplicity
  ASSERT_EQ(set.slices.size(), 12u);
  std::size_t with_enamel = 0, with_pulp = 0, holes = 0;
  for (const auto& s : set.slices) {
    EXPECT_FALSE(s.contours.empty()) << "height " << s.height;
    bool e = false, p = false;
    for (const auto& c : s.contours) {
      e |= c.boundary == Boundary::enamel;
      p |= c.boundary == Boundary::pulp;
    }
    // Outer boundaries come out counter-clockwise and holes clockwise (tooth/README.md): a contour
    // inside an even number of contours of its own boundary has positive area, inside an odd
    // number negative. (Nothing asserted this before; a tracer emitting clockwise loops passed.)
    for (std::size_t i = 0; i < s.contours.size(); ++i) {
      std::size_t depth = 0;
      for (std::size_t j = 0; j < s.contours.size(); ++j)
        if (j != i && s.contours[j].boundary == s.contours[i].boundary &&
            inside(s.contours[i].points.front(), s.contours[j].points))
          ++depth;
      const double area = signed_area(s.contours[i].points);
      if (depth % 2 == 0) {
        EXPECT_GT(area, 0.0) << "height " << s.height << " contour " << i << ": outer loop clockwise";
      } else {
        EXPECT_LT(area, 0.0) << "height " << s.height << " contour " << i << ": hole counter-clockwise";
      }
      holes += depth % 2;
    }
    with_enamel += e;
    with_pulp += p;
  }
  EXPECT_GE(with_enamel, 5u);
  EXPECT_GE(with_pulp, 6u);
  EXPECT_GE(holes, 1u) << "the fossa at 5.5 mm is a hole: the clockwise rule was exercised";
}

TEST(ToothPhantom, TraceOfACircleIsACircle) {
  const auto loops =
      trace_zero_set([](double x, double y) { return std::hypot(x - 0.3, y + 0.2) - 2.0; }, -3, -3, 3, 3);
  ASSERT_EQ(loops.size(), 1u);
  for (const auto& p : loops[0]) EXPECT_NEAR(std::hypot(p[0] - 0.3, p[1] + 0.2), 2.0, 1e-3);
  EXPECT_GT(signed_area(loops[0]), 0.0) << "outer loops counter-clockwise";
  EXPECT_NEAR(signed_area(loops[0]), std::acos(-1.0) * 4.0, 0.01);
  // An annulus: an outer loop counter-clockwise and a hole clockwise.
  const auto ring =
      trace_zero_set([](double x, double y) { return std::abs(std::hypot(x, y) - 2.0) - 0.5; }, -3, -3, 3, 3);
  ASSERT_EQ(ring.size(), 2u);
  EXPECT_LT(signed_area(ring[0]) * signed_area(ring[1]), 0.0);
}

}  // namespace
}  // namespace molar::tooth
