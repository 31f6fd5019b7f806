// Closed B-spline fitting and arc-length resampling (tooth/bspline.hpp, tooth/points.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "molar/io/io.hpp"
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

/// A unit circle (60-gon) pulled out to a sharp tip at (3, 0): one corner (the tip) and two kinks
/// below the corner angle where the straight flanks meet the circle.
std::vector<Point2> teardrop() {
  std::vector<Point2> p{{3, 0}};
  for (int i = 1; i < 60; ++i) {
    const double t = 2 * std::numbers::pi * i / 60;
    if (std::abs(std::sin(t)) < 0.5 && std::cos(t) > 0) continue;
    p.push_back({std::cos(t), std::sin(t)});
  }
  return p;
}

/// Distance from p to the closed polygon's edges (brute force, every edge).
double distance_to_polygon(const Point2& p, const std::vector<Point2>& poly) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Point2& a = poly[i];
    const Point2& b = poly[(i + 1) % poly.size()];
    const double dx = b[0] - a[0], dy = b[1] - a[1];
    const double t = std::clamp(((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / (dx * dx + dy * dy), 0.0, 1.0);
    best = std::min(best, std::hypot(p[0] - a[0] - t * dx, p[1] - a[1] - t * dy));
  }
  return best;
}

/// The slice set of one slice holding the given contours.
SliceSet one_slice(const std::vector<Contour>& contours) {
  SliceSet set;
  set.slices.push_back({0.0, contours});
  return set;
}

/// The points of one contour of a cloud, in order.
std::vector<Point2> contour_points(const PointCloud& cloud, std::size_t contour) {
  std::vector<Point2> out;
  for (const auto& p : cloud.points)
    if (p.contour == contour) out.push_back({p.xyz[0], p.xyz[1]});
  return out;
}

// A hand-digitised 10 × 2 rectangle with 6 vertices came back with area 69.6 instead of 20 (the
// spline through 6 points balloons between them), and the reported deviation, measured only at the
// vertices, was 0.003 mm. With a tolerance of δ along the whole curve the area can change by at
// most δ·perimeter + πδ²; every resampled point lies within δ of the polygon.
TEST(ToothBSpline, SparseRectangleKeepsItsArea) {
  const std::vector<Point2> rect{{0, 0}, {5, 0}, {10, 0}, {10, 2}, {5, 2}, {0, 2}};
  const double delta = 0.05;  // the documented default tolerance
  ASSERT_EQ(PointCloudOptions{}.fit.tolerance, delta);
  const PointCloud cloud = contours_to_points(one_slice({{Boundary::dentine, rect}}));
  const auto pts = contour_points(cloud, 0);
  EXPECT_NEAR(signed_area(pts), 20.0, delta * 24.0 + std::numbers::pi * delta * delta);
  for (const auto& p : pts) EXPECT_LE(distance_to_polygon(p, rect), delta + 1e-12) << p[0] << ", " << p[1];
  EXPECT_LE(cloud.max_area_change, (delta * 24.0 + std::numbers::pi * delta * delta) / 20.0);
}

// An L-shape of area 13 came back as 41.2.
TEST(ToothBSpline, SparseLShapeKeepsItsArea) {
  const std::vector<Point2> ell{{0, 0}, {5, 0}, {5, 2}, {2, 2}, {2, 3.5}, {0, 3.5}};
  ASSERT_DOUBLE_EQ(signed_area(ell), 13.0);
  const double delta = 0.05;
  const PointCloud cloud = contours_to_points(one_slice({{Boundary::enamel, ell}}));
  const auto pts = contour_points(cloud, 0);
  EXPECT_NEAR(signed_area(pts), 13.0, delta * perimeter(ell) + std::numbers::pi * delta * delta);
  for (const auto& p : pts) EXPECT_LE(distance_to_polygon(p, ell), delta + 1e-12) << p[0] << ", " << p[1];
  // The corners the data have are points of the output.
  for (const auto& corner : ell)
    EXPECT_NE(std::find(pts.begin(), pts.end(), corner), pts.end()) << corner[0] << ", " << corner[1];
}

// A slice that passes validation (pulp inside dentine, both sparse) gave most pulp points outside
// the dentine after fitting (69 of 93 in the reported file). The resampled contours now pass the
// same validation as the input, and every pulp point lies inside the digitised dentine.
TEST(ToothBSpline, SparsePulpStaysInsideSparseDentine) {
  const std::vector<Point2> dentine{{0, 0}, {5, 0}, {10, 0}, {10, 2}, {5, 2}, {0, 2}};
  const std::vector<Point2> pulp{{1, 0.5}, {5, 0.5}, {9, 0.5}, {9, 1.5}, {5, 1.5}, {1, 1.5}};
  const SliceSet set = one_slice({{Boundary::dentine, dentine}, {Boundary::pulp, pulp}});
  ASSERT_NO_THROW(validate_slices(set, "sparse.json"));
  const PointCloud cloud = contours_to_points(set, {}, "sparse.json");
  std::size_t outside = 0, total = 0;
  for (const auto& p : cloud.points) {
    if (p.boundary != Boundary::pulp) continue;
    ++total;
    const double x = p.xyz[0], y = p.xyz[1];
    outside += !(x > 0 && x < 10 && y > 0 && y < 2);
  }
  EXPECT_GT(total, 20u);
  EXPECT_EQ(outside, 0u) << outside << " of " << total << " pulp points outside the dentine";
}

// A fit allowed to stray (a tolerance of 10 mm) makes the pulp cross the dentine: that is an error
// naming slice and contour, unless validation is switched off.
TEST(ToothBSpline, ResampledContoursAreValidatedLikeTheInput) {
  const std::vector<Point2> dentine{{0, 0}, {5, 0}, {10, 0}, {10, 2}, {5, 2}, {0, 2}};
  const std::vector<Point2> pulp{{1, 0.5}, {5, 0.5}, {9, 0.5}, {9, 1.5}, {5, 1.5}, {1, 1.5}};
  const SliceSet set = one_slice({{Boundary::dentine, dentine}, {Boundary::pulp, pulp}});
  PointCloudOptions loose;
  loose.fit.tolerance = 10.0;
  loose.fit.corner_angle = 180.0;  // no corners: one smooth spline per contour, as the old fit did
  try {
    contours_to_points(set, loose, "sparse.json");
    ADD_FAILURE() << "a fit that crosses the dentine was accepted";
  } catch (const io::InputError& e) {
    EXPECT_EQ(
        std::string(e.what()),
        "sparse.json: after B-spline resampling, slice 0 (height 0), contour 1 (pulp): crosses or touches "
        "contour 0 (dentine) (a smaller --tolerance or --knot-spacing follows the digitised contours "
        "closer; --no-validate-fit writes the cloud anyway)");
  }
  loose.validate = false;
  EXPECT_NO_THROW(contours_to_points(set, loose, "sparse.json"));
}

// A fit within its tolerance can fold over itself where the contour is thinner than twice the
// tolerance (the blade edges of a propeller surface did, at the default 0.05 mm): that contour keeps
// its digitised edges instead of failing. Here a slot 0.2 wide with a loose fit (tolerance 10, no
// corners) folds; the output lies on the polygon and is valid.
TEST(ToothBSpline, FoldedFitKeepsTheDigitisedEdges) {
  const std::vector<Point2> slot{{0, 0}, {1, 0}, {1, 8}, {1.2, 8}, {1.2, 0}, {2.2, 0}, {2.2, 9}, {0, 9}};
  const SliceSet set = one_slice({{Boundary::enamel, slot}});
  PointCloudOptions loose;
  loose.fit.tolerance = 10.0;
  loose.fit.corner_angle = 180.0;
  const PointCloud cloud = contours_to_points(set, loose, "slot.json");
  EXPECT_EQ(cloud.folded_contours, 1u);
  EXPECT_EQ(cloud.kept_segments, slot.size());
  for (const auto& p : cloud.points) EXPECT_LE(distance_to_polygon({p.xyz[0], p.xyz[1]}, slot), 1e-12);
}

// The reported deviation is measured along the whole curve: it bounds a brute-force distance from
// a dense sampling of the output to the polygon, for smooth, sparse and cornered contours.
TEST(ToothBSpline, ContourFitStaysWithinToleranceEverywhere) {
  const std::vector<std::vector<Point2>> shapes{
      ellipse(5.0, 3.0, 200),          // smooth, dense: one spline
      ellipse(1.0, 1.0, 8),            // an octagon: a spline would bulge 0.076
      ellipse(4.0, 1.0, 40, 0.05, 3),  // noisy
      {{0, 0}, {4, 0}, {4, 1}, {3, 1}, {3, 3}, {1, 3}, {1, 1}, {0, 1}},  // a T: corners only
      teardrop(),                                                        // one corner, two kinks
  };
  for (std::size_t k = 0; k < shapes.size(); ++k) {
    const auto& poly = shapes[k];
    const ContourFit fit = fit_contour(poly);
    EXPECT_LE(fit.deviation, BSplineFitOptions{}.tolerance) << "shape " << k;
    const auto pts = resample_contour(fit, 0.01);
    double worst = 0.0;
    for (const auto& p : pts) worst = std::max(worst, distance_to_polygon(p, poly));
    EXPECT_LE(worst, BSplineFitOptions{}.tolerance + 1e-9) << "shape " << k;
    // The reported deviation is sampled (32 per span): between samples the distance may peak a
    // little higher, by well under the 1 % margin the fit keeps below the tolerance.
    EXPECT_LE(worst, fit.deviation / 0.99 + 1e-9)
        << "shape " << k << ": the reported deviation is off by > 1 %";
  }
  // The smooth ellipse is one periodic spline; the T keeps its 8 corners and its edges.
  EXPECT_EQ(fit_contour(shapes[0]).pieces.size(), 1u);
  EXPECT_EQ(fit_contour(shapes[0]).pieces[0].kind, ContourPiece::Kind::closed_spline);
  EXPECT_EQ(fit_contour(shapes[3]).corners, 8u);
  EXPECT_EQ(fit_contour(shapes[1]).kept_segments, 8u) << "the octagon cannot be smoothed within 0.05";
  // Where one stretch cannot be fitted (the kinks beside the teardrop's tip), the polygon's edges are
  // kept there only: the rest of the contour is still smoothed.
  const ContourFit drop = fit_contour(shapes[4]);
  EXPECT_EQ(drop.corners, 1u);
  EXPECT_GT(drop.spline_pieces, 0u);
  EXPECT_LT(drop.kept_segments, shapes[4].size() / 4);
}

// A contour far out (1e308) gave "fit_closed_bspline: singular fit" naming nothing: the normal
// equations summed products of huge coordinates. The fit works in coordinates local to the
// contour, so a contour at 1e300 fits like any other (one at 1e308 is refused by validation: its
// area overflows).
TEST(ToothBSpline, ContourFarFromTheOriginFits) {
  std::vector<Point2> far = ellipse(5.0, 3.0, 100);
  for (auto& p : far) p = {1e300 + p[0] * 1e290, -1e300 + p[1] * 1e290};
  BSplineFitOptions o;
  o.tolerance = 1e288;  // 0.01 of the ellipse's half-axis, as 0.05 mm is of a 5 mm contour
  o.knot_spacing = 0.25e290;
  const ContourFit fit = fit_contour(far, o);
  ASSERT_EQ(fit.spline_pieces, 1u);
  for (const auto& p : resample_contour(fit, 0.25e290)) {
    EXPECT_TRUE(std::isfinite(p[0]) && std::isfinite(p[1]));
    EXPECT_NEAR(std::hypot((p[0] - 1e300) / 5e290, (p[1] + 1e300) / 3e290), 1.0, 1e-3);
  }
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
