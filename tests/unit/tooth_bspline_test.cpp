// Closed B-spline fitting and arc-length resampling (tooth/bspline.hpp, tooth/points.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "molar/tooth/bspline.hpp"
#include "molar/tooth/phantom.hpp"
#include "molar/tooth/points.hpp"

namespace molar::tooth {
namespace {

std::vector<Point2> ellipse(double a, double b, std::size_t n, double noise = 0.0, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-noise, noise);
  std::vector<Point2> pts;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
    pts.push_back({a * std::cos(t) + jitter(rng), b * std::sin(t) + jitter(rng)});
  }
  return pts;
}

TEST(ToothBSpline, CircleFitIsCloseAndPeriodic) {
  const auto pts = ellipse(5.0, 5.0, 200);
  const BSplineFit fit = fit_closed_bspline(pts);
  EXPECT_LT(fit.max_deviation, 1e-3);
  // Periodic: the curve closes on itself with matching position.
  const Point2 a = fit.curve.at(0.0), b = fit.curve.at(1.0 - 1e-12);
  EXPECT_NEAR(a[0], b[0], 1e-9);
  EXPECT_NEAR(a[1], b[1], 1e-9);
  // Every curve point lies on the circle.
  for (double u = 0; u < 1; u += 0.01) {
    const Point2 p = fit.curve.at(u);
    EXPECT_NEAR(std::hypot(p[0], p[1]), 5.0, 1e-3);
  }
  EXPECT_NEAR(fit.curve.length(), 2 * std::numbers::pi * 5.0, 1e-2);
}

TEST(ToothBSpline, ResamplingPreservesAreaWithinOnePercent) {
  for (auto [a, b] : {std::pair{5.0, 5.0}, std::pair{5.5, 3.0}, std::pair{0.4, 1.1}}) {
    const auto pts = ellipse(a, b, 150);
    const BSplineFit fit = fit_closed_bspline(pts);
    for (double spacing : {0.1, 0.25, 0.5}) {
      // As contours_to_points does: at least 32 points however small the contour.
      const auto res = resample_by_arc_length(fit.curve, std::min(spacing, fit.curve.length() / 32));
      const double exact = std::numbers::pi * a * b;
      EXPECT_NEAR(signed_area(res), exact, 0.01 * exact) << a << "x" << b << " at " << spacing;
    }
  }
}

TEST(ToothBSpline, ResampledSpacingIsEven) {
  const BSplineFit fit = fit_closed_bspline(ellipse(5.5, 3.0, 300));
  const auto res = resample_by_arc_length(fit.curve, 0.25);
  const double step = perimeter(res) / static_cast<double>(res.size());
  EXPECT_NEAR(step, 0.25, 0.25 * 0.05);
  for (std::size_t i = 0; i < res.size(); ++i) {
    const auto& p = res[i];
    const auto& q = res[(i + 1) % res.size()];
    EXPECT_NEAR(std::hypot(q[0] - p[0], q[1] - p[1]), step, 0.02 * step);
  }
}

TEST(ToothBSpline, NoisyContourIsSmoothedAndDeviationReported) {
  const auto pts = ellipse(5.0, 4.0, 400, 0.02, 7);
  const BSplineFit fit = fit_closed_bspline(pts);
  // The reported maximum equals an independent brute-force distance to a very dense sampling.
  const auto dense = fit.curve.polyline(400);
  double brute = 0;
  for (const auto& p : pts) {
    double best = 1e9;
    for (const auto& q : dense) best = std::min(best, std::hypot(p[0] - q[0], p[1] - q[1]));
    brute = std::max(brute, best);
  }
  EXPECT_NEAR(fit.max_deviation, brute, 2e-3);
  EXPECT_LT(fit.max_deviation, 0.05);
  EXPECT_GT(fit.max_deviation, 0.005) << "noise of ±0.02 cannot be fitted exactly by a smooth curve";
}

TEST(ToothBSpline, PhantomCloudHasAFewThousandPointsAndKeepsAreas) {
  const SliceSet set = phantom_slices(MolarPhantom{}, phantom_heights());
  const PointCloud cloud = contours_to_points(set);
  EXPECT_GE(cloud.points.size(), 2000u);
  EXPECT_LE(cloud.points.size(), 6000u);
  EXPECT_LT(cloud.max_area_change, 0.01);
  EXPECT_LT(cloud.max_deviation, 0.1) << "slice " << cloud.worst_slice << " contour " << cloud.worst_contour;
  const auto n = cloud.counts();
  EXPECT_GT(n[1], 0u);
  EXPECT_GT(n[2], 0u);
  EXPECT_GT(n[3], 0u);
  // Every resampled contour is still valid and nested: rebuild a slice set from the cloud.
  SliceSet again = set;
  for (auto& s : again.slices)
    for (auto& c : s.contours) c.points.clear();
  for (const auto& p : cloud.points)
    again.slices[p.slice].contours[p.contour].points.push_back({p.xyz[0], p.xyz[1]});
  EXPECT_NO_THROW(validate_slices(again, "resampled phantom"));
  // Raw keeps the digitised vertices.
  PointCloudOptions raw;
  raw.raw = true;
  EXPECT_EQ(contours_to_points(set, raw).points.size(), set.point_count());
}

}  // namespace
}  // namespace molar::tooth
