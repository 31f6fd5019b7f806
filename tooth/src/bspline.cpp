// Closed cubic B-spline fitting and arc-length resampling (bspline.hpp).
#include "molar/tooth/bspline.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace molar::tooth {

namespace {

constexpr int degree = 3;

/// Uniform periodic knots for m control points: t_k = (k − p)/m, k = 0 … m + 2p, so the curve's
/// domain [t_p, t_{m+p}] is [0, 1] and the wrapped control points c_0 … c_{m−1}, c_0 … c_{p−1}
/// make it periodic with C² continuity at u = 0 (The NURBS Book §12.3).
ClosedBSpline::Spline::KnotVectorType periodic_knots(std::size_t m) {
  ClosedBSpline::Spline::KnotVectorType knots(static_cast<Eigen::Index>(m + 2 * degree + 1));
  for (Eigen::Index k = 0; k < knots.size(); ++k)
    knots(k) = static_cast<double>(k - degree) / static_cast<double>(m);
  return knots;
}

double wrap01(double u) {
  u -= std::floor(u);
  return u >= 1.0 ? 0.0 : u;
}

double point_segment_distance(const Point2& p, const Point2& a, const Point2& b) {
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  const double len2 = dx * dx + dy * dy;
  double t = len2 > 0 ? ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(p[0] - (a[0] + t * dx), p[1] - (a[1] + t * dy));
}

}  // namespace

Point2 ClosedBSpline::at(double u) const {
  const auto p = spline_(wrap01(u));
  return {p(0), p(1)};
}

std::vector<Point2> ClosedBSpline::polyline(std::size_t per_span, std::vector<double>* params) const {
  const std::size_t n = controls_ * std::max<std::size_t>(per_span, 1);
  std::vector<Point2> out;
  out.reserve(n);
  if (params) params->clear();
  for (std::size_t i = 0; i < n; ++i) {
    const double u = static_cast<double>(i) / static_cast<double>(n);
    out.push_back(at(u));
    if (params) params->push_back(u);
  }
  return out;
}

double ClosedBSpline::length() const { return perimeter(polyline()); }

BSplineFit fit_closed_bspline(const std::vector<Point2>& polygon, const BSplineFitOptions& options) {
  const std::size_t n = polygon.size();
  if (n < 3) throw std::invalid_argument("fit_closed_bspline: a contour needs at least 3 vertices");
  BSplineFit fit;
  // Chord-length parameters on the period [0, 1).
  const double total = perimeter(polygon);
  if (!(total > 0.0)) throw std::invalid_argument("fit_closed_bspline: degenerate contour");
  fit.params.resize(n);
  double run = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    fit.params[i] = run / total;
    const auto& a = polygon[i];
    const auto& b = polygon[(i + 1) % n];
    run += std::hypot(b[0] - a[0], b[1] - a[1]);
  }
  const auto wanted = static_cast<std::size_t>(std::lround(total / std::max(options.knot_spacing, 1e-9)));
  const std::size_t m = std::min(n, std::max(options.min_controls, wanted));
  const auto knots = periodic_knots(m);
  // Normal equations (AᵀA + λ DᵀD) C = Aᵀ P with A the n × m periodic collocation matrix and D the
  // periodic second difference of the control polygon; the small penalty keeps spans without data
  // well-posed (uneven digitisation) without visibly smoothing the curve.
  Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(m));
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(m), 2);
  for (std::size_t i = 0; i < n; ++i) {
    const double u = fit.params[i];
    const Eigen::Index span = ClosedBSpline::Spline::Span(u, degree, knots);
    const auto basis = ClosedBSpline::Spline::BasisFunctions(u, degree, knots);
    for (int a = 0; a <= degree; ++a) {
      const auto ja = static_cast<Eigen::Index>(static_cast<std::size_t>(span - degree + a) % m);
      rhs(ja, 0) += basis(a) * polygon[i][0];
      rhs(ja, 1) += basis(a) * polygon[i][1];
      for (int b = 0; b <= degree; ++b) {
        const auto jb = static_cast<Eigen::Index>(static_cast<std::size_t>(span - degree + b) % m);
        normal(ja, jb) += basis(a) * basis(b);
      }
    }
  }
  const double lambda = options.smoothing * static_cast<double>(n) / static_cast<double>(m);
  for (std::size_t k = 0; k < m; ++k) {
    const Eigen::Index idx[3] = {static_cast<Eigen::Index>((k + m - 1) % m), static_cast<Eigen::Index>(k),
                                 static_cast<Eigen::Index>((k + 1) % m)};
    const double w[3] = {1.0, -2.0, 1.0};
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) normal(idx[a], idx[b]) += lambda * w[a] * w[b];
  }
  const Eigen::MatrixXd controls = normal.ldlt().solve(rhs);
  if (!controls.allFinite()) throw std::runtime_error("fit_closed_bspline: singular fit");
  ClosedBSpline::Spline::ControlPointVectorType wrapped(2, static_cast<Eigen::Index>(m + degree));
  for (std::size_t k = 0; k < m + degree; ++k) {
    wrapped(0, static_cast<Eigen::Index>(k)) = controls(static_cast<Eigen::Index>(k % m), 0);
    wrapped(1, static_cast<Eigen::Index>(k)) = controls(static_cast<Eigen::Index>(k % m), 1);
  }
  fit.curve = ClosedBSpline(ClosedBSpline::Spline(knots, wrapped), m);
  measure_deviation(fit, polygon);
  return fit;
}

void measure_deviation(BSplineFit& fit, const std::vector<Point2>& polygon) {
  constexpr std::size_t per_span = 32;
  std::vector<double> params;
  const auto dense = fit.curve.polyline(per_span, &params);
  const std::size_t nd = dense.size();
  // The closest curve point lies near the vertex's own parameter; search three spans either side.
  const auto window = static_cast<std::ptrdiff_t>(3 * per_span);
  double max_d = 0.0, sum2 = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const auto centre = static_cast<std::ptrdiff_t>(std::lround(fit.params[i] * static_cast<double>(nd)));
    double best = std::numeric_limits<double>::infinity();
    for (std::ptrdiff_t k = centre - window; k <= centre + window; ++k) {
      const auto a =
          static_cast<std::size_t>(((k % static_cast<std::ptrdiff_t>(nd)) + static_cast<std::ptrdiff_t>(nd)) %
                                   static_cast<std::ptrdiff_t>(nd));
      best = std::min(best, point_segment_distance(polygon[i], dense[a], dense[(a + 1) % nd]));
    }
    max_d = std::max(max_d, best);
    sum2 += best * best;
  }
  fit.max_deviation = max_d;
  fit.rms_deviation = std::sqrt(sum2 / static_cast<double>(polygon.size()));
}

std::vector<Point2> resample_by_arc_length(const ClosedBSpline& curve, double spacing) {
  if (!(spacing > 0.0)) throw std::invalid_argument("resample_by_arc_length: spacing must be > 0");
  std::vector<double> params;
  const auto dense = curve.polyline(64, &params);
  const std::size_t nd = dense.size();
  std::vector<double> s(nd + 1, 0.0);
  for (std::size_t i = 0; i < nd; ++i) {
    const auto& a = dense[i];
    const auto& b = dense[(i + 1) % nd];
    s[i + 1] = s[i] + std::hypot(b[0] - a[0], b[1] - a[1]);
  }
  params.push_back(1.0);
  const double total = s.back();
  const auto count = std::max<std::size_t>(3, static_cast<std::size_t>(std::lround(total / spacing)));
  std::vector<Point2> out;
  out.reserve(count);
  std::size_t seg = 0;
  for (std::size_t j = 0; j < count; ++j) {
    const double target = total * static_cast<double>(j) / static_cast<double>(count);
    while (seg + 1 < nd && s[seg + 1] < target) ++seg;
    const double len = s[seg + 1] - s[seg];
    const double t = len > 0 ? (target - s[seg]) / len : 0.0;
    out.push_back(curve.at(params[seg] + t * (params[seg + 1] - params[seg])));
  }
  return out;
}

}  // namespace molar::tooth
