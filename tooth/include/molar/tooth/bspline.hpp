#pragma once
/// \file bspline.hpp
/// Closed (periodic) cubic B-splines through digitised contours — the published method smooths its
/// digitised boundaries with B-splines before meshing — and arc-length resampling of the fitted curve.
///
/// The fit is a penalised least-squares approximation with uniform knots over chord-length
/// parameters (Piegl & Tiller, The NURBS Book, 2nd ed., §9.4.1 for the least-squares fit and §12.3
/// for the periodic knot vector); Eigen's `unsupported/Eigen/Splines` evaluates the basis and the
/// curve, Eigen's LDLT solves the normal equations.
#include <Eigen/Core>
#include <cstddef>
#include <unsupported/Eigen/Splines>
#include <vector>

#include "molar/tooth/slices.hpp"

namespace molar::tooth {

/// Options of the fit.
struct BSplineFitOptions {
  double knot_spacing = 0.25;     ///< target arc length between knots (mm); sets the control-point count
  std::size_t min_controls = 12;  ///< lower bound on control points (capped by the vertex count)
  double smoothing = 1e-6;        ///< weight of the second-difference penalty, relative to the data term
};

/// A closed cubic B-spline: m control points, uniform knots on the period [0, 1), stored as an
/// Eigen::Spline with the first three control points repeated (the standard periodic unwrapping).
class ClosedBSpline {
 public:
  using Spline = Eigen::Spline<double, 2, 3>;

  ClosedBSpline() = default;
  ClosedBSpline(Spline spline, std::size_t controls) : spline_(std::move(spline)), controls_(controls) {}

  /// The point at parameter u (taken modulo 1).
  Point2 at(double u) const;
  /// Number of distinct control points m.
  std::size_t controls() const noexcept { return controls_; }
  /// Dense polyline of the curve: `per_span` samples per knot span, parameters in `params` if given.
  std::vector<Point2> polyline(std::size_t per_span = 32, std::vector<double>* params = nullptr) const;
  /// Arc length (of the dense polyline with 32 samples per span).
  double length() const;

  const Spline& spline() const noexcept { return spline_; }

 private:
  Spline spline_;
  std::size_t controls_ = 0;
};

/// The result of fitting one contour.
struct BSplineFit {
  ClosedBSpline curve;
  std::vector<double> params;  ///< chord-length parameter of every input vertex
  double max_deviation = 0.0;  ///< max over input vertices of the distance to the fitted curve
  double rms_deviation = 0.0;
};

/// Fits a closed cubic B-spline to a closed polygon (≥ 3 vertices, implicitly closed).
BSplineFit fit_closed_bspline(const std::vector<Point2>& polygon, const BSplineFitOptions& options = {});

/// Distance from every vertex to the curve, max and RMS (searching near each vertex's parameter).
void measure_deviation(BSplineFit& fit, const std::vector<Point2>& polygon);

/// Points at equal arc-length steps of about `spacing` along the curve (at least 3), starting at
/// u = 0 and following the curve's direction.
std::vector<Point2> resample_by_arc_length(const ClosedBSpline& curve, double spacing);

}  // namespace molar::tooth
