#pragma once
/// \file bspline.hpp
/// Cubic B-splines through digitised contours — the published method smooths its digitised
/// boundaries with B-splines before meshing — and arc-length resampling of the fitted curve.
///
/// The fit is a penalised least-squares approximation with uniform knots over chord-length
/// parameters (Piegl & Tiller, The NURBS Book, 2nd ed., §9.4.1 for the least-squares fit, §12.3
/// for the periodic knot vector, §9.2.2 for the clamped one); Eigen's `unsupported/Eigen/Splines`
/// evaluates the basis and the curve. The normal equations are banded (each data point touches four
/// consecutive control points; the periodic wrap adds the corner blocks), so they are assembled
/// sparse and solved by Eigen's SimplicialLDLT: cost linear in the vertex count, not cubic.
///
/// fit_contour is what the point cloud uses: it keeps the corners the data have (it splits the
/// contour where it turns by more than `corner_angle` and fits each open piece, clamped to the
/// corner vertices), measures the distance between curve and polygon along the whole curve (dense
/// samples of the curve against the polygon's segments, and the polygon's vertices against the
/// curve), refines the knots where that distance exceeds `tolerance`, splits a piece that still
/// misses it in two and fits each half, and keeps the polygon's own segments only for the small
/// pieces where no smooth fit meets it.
#include <Eigen/Core>
#include <cstddef>
#include <unsupported/Eigen/Splines>
#include <vector>

#include "molar/tooth/slices.hpp"

namespace molar::tooth {

/// Options of the fit.
struct BSplineFitOptions {
  double knot_spacing = 0.25;  ///< target arc length between knots (mm); sets the control-point count
  std::size_t min_controls =
      12;                   ///< lower bound on control points of a closed fit (capped by the vertex count)
  double smoothing = 1e-6;  ///< weight of the second-difference penalty, relative to the data term
  /// Largest allowed distance between the fitted curve and the digitised polygon, anywhere along
  /// either (mm). A fit that cannot meet it after refining the knots keeps the polygon's segments.
  double tolerance = 0.05;
  /// A vertex where the contour turns by more than this (degrees) is a corner: kept exactly, with
  /// the curve split there (a digitised rectangle stays a rectangle).
  double corner_angle = 60.0;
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

/// The result of fitting one closed contour with one periodic spline.
struct BSplineFit {
  ClosedBSpline curve;
  std::vector<double> params;  ///< chord-length parameter of every input vertex
  double max_deviation = 0.0;  ///< max over input vertices of the distance to the fitted curve
  double rms_deviation = 0.0;
  /// Max over dense samples of the curve of the distance to the polygon's segments (what the
  /// vertex-only measure misses: a sparse contour's spline balloons between the vertices).
  double curve_deviation = 0.0;
};

/// Fits a closed cubic B-spline to a closed polygon (≥ 3 vertices, implicitly closed). `controls`
/// forces the control-point count (0: from knot_spacing and min_controls). No tolerance logic.
BSplineFit fit_closed_bspline(const std::vector<Point2>& polygon, const BSplineFitOptions& options = {},
                              std::size_t controls = 0);

/// Distance from every vertex to the curve, max and RMS (searching near each vertex's parameter).
void measure_deviation(BSplineFit& fit, const std::vector<Point2>& polygon);

/// Points at equal arc-length steps of about `spacing` along the curve (at least 3), starting at
/// u = 0 and following the curve's direction.
std::vector<Point2> resample_by_arc_length(const ClosedBSpline& curve, double spacing);

/// One piece of a fitted contour. Pieces follow each other: each starts where the previous ends.
struct ContourPiece {
  enum class Kind { closed_spline, open_spline, segment };
  Kind kind = Kind::segment;
  ClosedBSpline closed;        ///< kind closed_spline: the whole contour
  ClosedBSpline::Spline open;  ///< kind open_spline: clamped, from one corner (u = 0) to the next (u = 1)
  std::size_t spans = 0;       ///< knot spans of a spline piece
  Point2 a{}, b{};             ///< kind segment: a polygon edge kept as it is
};

/// A contour fitted within a tolerance (fit_contour).
struct ContourFit {
  std::vector<ContourPiece> pieces;
  std::size_t corners = 0;        ///< vertices kept as corners
  std::size_t kept_segments = 0;  ///< polygon edges kept where no smooth fit met the tolerance
  std::size_t spline_pieces = 0;
  double deviation = 0.0;         ///< largest curve–polygon distance, both ways, along the whole curve
  double vertex_deviation = 0.0;  ///< largest distance of a vertex to the curve

  /// Length along the pieces.
  double length() const;
};

/// Fits a closed polygon within `options.tolerance` everywhere, keeping its corners (see the file
/// comment). Throws std::invalid_argument for fewer than 3 vertices or a degenerate contour, and
/// std::runtime_error when a linear solve fails.
ContourFit fit_contour(const std::vector<Point2>& polygon, const BSplineFitOptions& options = {});

/// Points at equal arc-length steps of about `spacing` along every piece, corners included; the
/// first point is the first piece's start.
std::vector<Point2> resample_contour(const ContourFit& fit, double spacing);

}  // namespace molar::tooth
