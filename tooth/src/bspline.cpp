// Cubic B-spline fitting of contours and arc-length resampling (bspline.hpp).
#include "molar/tooth/bspline.hpp"

#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace molar::tooth {

namespace {

constexpr int degree = 3;
using Spline = ClosedBSpline::Spline;
using Knots = Spline::KnotVectorType;

/// Uniform periodic knots for m control points: t_k = (k − p)/m, k = 0 … m + 2p, so the curve's
/// domain [t_p, t_{m+p}] is [0, 1] and the wrapped control points c_0 … c_{m−1}, c_0 … c_{p−1}
/// make it periodic with C² continuity at u = 0 (The NURBS Book §12.3).
Knots periodic_knots(std::size_t m) {
  Knots knots(static_cast<Eigen::Index>(m + 2 * degree + 1));
  for (Eigen::Index k = 0; k < knots.size(); ++k)
    knots(k) = static_cast<double>(k - degree) / static_cast<double>(m);
  return knots;
}

/// Clamped uniform knots for `spans` spans on [0, 1] (end knots of multiplicity p + 1, so the curve
/// starts at its first control point and ends at its last: The NURBS Book §2.2, §9.2.2).
Knots clamped_knots(std::size_t spans) {
  Knots knots(static_cast<Eigen::Index>(spans + 2 * degree + 1));
  for (Eigen::Index k = 0; k < knots.size(); ++k)
    knots(k) = std::clamp(static_cast<double>(k - degree) / static_cast<double>(spans), 0.0, 1.0);
  return knots;
}

double wrap01(double u) {
  u -= std::floor(u);
  return u >= 1.0 ? 0.0 : u;
}

double distance(const Point2& p, const Point2& q) { return std::hypot(p[0] - q[0], p[1] - q[1]); }

double point_segment_distance(const Point2& p, const Point2& a, const Point2& b) {
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  // The projection is computed on coordinates divided by the edge's extent, so that squares of
  // huge (1e200) coordinates do not overflow.
  const double s = std::max(std::abs(dx), std::abs(dy));
  double t = 0.0;
  if (s > 0) {
    const double ux = dx / s, uy = dy / s;
    t = std::clamp((((p[0] - a[0]) / s) * ux + ((p[1] - a[1]) / s) * uy) / (ux * ux + uy * uy), 0.0, 1.0);
  }
  return std::hypot(p[0] - (a[0] + t * dx), p[1] - (a[1] + t * dy));
}

/// Centre and half-extent of a point set: the fit works in (p − centre)/scale ∈ [−1, 1]², so that
/// contours far from the origin (1e308) or very large or small fit as well as any other (the
/// half-extent is computed without forming a difference that could overflow).
struct LocalFrame {
  Point2 centre{};
  double scale = 1.0;
  Point2 to_local(const Point2& p) const { return {(p[0] - centre[0]) / scale, (p[1] - centre[1]) / scale}; }
};

LocalFrame local_frame(const std::vector<Point2>& pts) {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  for (const auto& p : pts) {
    x0 = std::min(x0, p[0]);
    x1 = std::max(x1, p[0]);
    y0 = std::min(y0, p[1]);
    y1 = std::max(y1, p[1]);
  }
  LocalFrame f;
  f.centre = {0.5 * x0 + 0.5 * x1, 0.5 * y0 + 0.5 * y1};
  f.scale = std::max(0.5 * x1 - 0.5 * x0, 0.5 * y1 - 0.5 * y0);
  if (!(f.scale > 0.0) || !std::isfinite(f.scale) || !std::isfinite(f.centre[0]) ||
      !std::isfinite(f.centre[1]))
    throw std::invalid_argument("fit: degenerate or non-finite contour");
  return f;
}

/// Chord-length parameters in [0, 1) (closed: the closing edge counts) or [0, 1] (open: the last
/// vertex gets 1). Returns the total length in world units.
double chord_params(const std::vector<Point2>& pts, const LocalFrame& f, bool closed,
                    std::vector<double>& u) {
  const std::size_t n = pts.size();
  const std::size_t edges = closed ? n : n - 1;
  std::vector<double> run(edges + 1, 0.0);
  for (std::size_t i = 0; i < edges; ++i)
    run[i + 1] = run[i] + distance(f.to_local(pts[i]), f.to_local(pts[(i + 1) % n]));
  const double total = run.back();
  if (!(total > 0.0) || !std::isfinite(total)) throw std::invalid_argument("fit: degenerate contour");
  u.resize(n);
  for (std::size_t i = 0; i < n; ++i) u[i] = run[i] / total;
  if (!closed) u.back() = 1.0;
  return total * f.scale;
}

/// Least-squares control points (The NURBS Book §9.4.1) with a second-difference penalty:
/// minimise Σ|C(u_i) − q_i|² + λ Σ|c_{k−1} − 2c_k + c_{k+1}|². Periodic: m free control points,
/// indices modulo m. Clamped: c_0 = q_0 and c_{m−1} = q_last are fixed (the curve meets the corners
/// exactly), the m − 2 others free. The normal matrix has bandwidth 3 (plus the periodic corners):
/// assembled sparse, solved by SimplicialLDLT in linear time. Works in local coordinates.
Eigen::MatrixXd least_squares_controls(const std::vector<Point2>& q, const std::vector<double>& u,
                                       const Knots& knots, std::size_t m, bool periodic, double smoothing) {
  const std::size_t n = q.size();
  const std::size_t first_free = periodic ? 0 : 1;
  const std::size_t free = periodic ? m : m - 2;
  Eigen::MatrixXd fixed = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(m), 2);
  if (!periodic) {
    fixed.row(0) << q.front()[0], q.front()[1];
    fixed.row(static_cast<Eigen::Index>(m - 1)) << q.back()[0], q.back()[1];
  }
  auto is_free = [&](std::size_t j) { return periodic || (j >= 1 && j + 1 < m); };
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(16 * n + 9 * m);
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(free), 2);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Index span = Spline::Span(u[i], degree, knots);
    const auto basis = Spline::BasisFunctions(u[i], degree, knots);
    std::size_t j[degree + 1];
    double target[2] = {q[i][0], q[i][1]};
    for (int a = 0; a <= degree; ++a) {
      j[a] = static_cast<std::size_t>(span - degree + a) % m;
      if (!is_free(j[a])) {
        target[0] -= basis(a) * fixed(static_cast<Eigen::Index>(j[a]), 0);
        target[1] -= basis(a) * fixed(static_cast<Eigen::Index>(j[a]), 1);
      }
    }
    for (int a = 0; a <= degree; ++a) {
      if (!is_free(j[a])) continue;
      const auto ra = static_cast<Eigen::Index>(j[a] - first_free);
      rhs(ra, 0) += basis(a) * target[0];
      rhs(ra, 1) += basis(a) * target[1];
      for (int b = 0; b <= degree; ++b)
        if (is_free(j[b]))
          triplets.emplace_back(ra, static_cast<Eigen::Index>(j[b] - first_free), basis(a) * basis(b));
    }
  }
  const double lambda = smoothing * static_cast<double>(n) / static_cast<double>(m);
  const double w[3] = {1.0, -2.0, 1.0};
  for (std::size_t k = periodic ? 0 : 1; k < (periodic ? m : m - 1); ++k) {
    const std::size_t idx[3] = {(k + m - 1) % m, k, (k + 1) % m};
    for (int a = 0; a < 3; ++a) {
      if (!is_free(idx[a])) continue;
      const auto ra = static_cast<Eigen::Index>(idx[a] - first_free);
      for (int b = 0; b < 3; ++b) {
        if (is_free(idx[b])) {
          triplets.emplace_back(ra, static_cast<Eigen::Index>(idx[b] - first_free), lambda * w[a] * w[b]);
        } else {
          rhs(ra, 0) -= lambda * w[a] * w[b] * fixed(static_cast<Eigen::Index>(idx[b]), 0);
          rhs(ra, 1) -= lambda * w[a] * w[b] * fixed(static_cast<Eigen::Index>(idx[b]), 1);
        }
      }
    }
  }
  Eigen::SparseMatrix<double> normal(static_cast<Eigen::Index>(free), static_cast<Eigen::Index>(free));
  normal.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(normal);
  if (solver.info() != Eigen::Success) throw std::runtime_error("fit: singular least-squares system");
  const Eigen::MatrixXd x = solver.solve(rhs);
  if (solver.info() != Eigen::Success || !x.allFinite())
    throw std::runtime_error("fit: singular least-squares system");
  Eigen::MatrixXd controls = fixed;
  controls.middleRows(static_cast<Eigen::Index>(first_free), static_cast<Eigen::Index>(free)) = x;
  return controls;
}

/// Local control points back to world coordinates, as the 2 × count matrix Eigen::Spline takes;
/// `count` > m repeats the first ones (the periodic unwrapping).
Spline::ControlPointVectorType world_controls(const Eigen::MatrixXd& local, const LocalFrame& f,
                                              std::size_t count) {
  const auto m = static_cast<std::size_t>(local.rows());
  Spline::ControlPointVectorType out(2, static_cast<Eigen::Index>(count));
  for (std::size_t k = 0; k < count; ++k) {
    out(0, static_cast<Eigen::Index>(k)) = f.centre[0] + f.scale * local(static_cast<Eigen::Index>(k % m), 0);
    out(1, static_cast<Eigen::Index>(k)) = f.centre[1] + f.scale * local(static_cast<Eigen::Index>(k % m), 1);
  }
  return out;
}

Point2 eval(const Spline& s, double u) {
  const auto p = s(u);
  return {p(0), p(1)};
}

/// Samples of an open (clamped) spline: spans · per_span + 1 points, u from 0 to 1.
std::vector<Point2> sample_open(const Spline& s, std::size_t spans, std::size_t per_span,
                                std::vector<double>* params) {
  const std::size_t n = spans * per_span;
  std::vector<Point2> out;
  out.reserve(n + 1);
  if (params) params->clear();
  for (std::size_t i = 0; i <= n; ++i) {
    const double u = i == n ? 1.0 : static_cast<double>(i) / static_cast<double>(n);
    out.push_back(eval(s, u));
    if (params) params->push_back(u);
  }
  return out;
}

/// Largest distance from the points P (parameters pu) to the polyline Q (parameters qu, closed or
/// open), each point compared with Q's segments whose parameters lie within `window` of its own
/// (at least the two neighbours either side). A segment missed by the window can only make the
/// distance larger than the true one, never smaller: the measure errs on the side of refusing.
double directed_deviation(const std::vector<Point2>& P, const std::vector<double>& pu,
                          const std::vector<Point2>& Q, const std::vector<double>& qu, bool closed,
                          double window) {
  const auto n = static_cast<std::ptrdiff_t>(Q.size());
  const std::ptrdiff_t segments = closed ? n : n - 1;
  auto start = [&](std::ptrdiff_t s) {
    const std::ptrdiff_t r = ((s % n) + n) % n;
    return qu[static_cast<std::size_t>(r)] + static_cast<double>((s - r) / n);
  };
  auto seg_distance = [&](const Point2& p, std::ptrdiff_t s) {
    const std::ptrdiff_t a = ((s % n) + n) % n;
    return point_segment_distance(p, Q[static_cast<std::size_t>(a)],
                                  Q[static_cast<std::size_t>((a + 1) % n)]);
  };
  double worst = 0.0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    const double u = pu[i];
    std::ptrdiff_t s0 = std::upper_bound(qu.begin(), qu.end(), u) - qu.begin() - 1;
    s0 = std::clamp<std::ptrdiff_t>(s0, 0, segments - 1);
    double best = seg_distance(P[i], s0);
    for (std::ptrdiff_t d = 1; d < segments && (closed || s0 + d < segments); ++d) {
      if (d > 2 && start(s0 + d) - u > window) break;
      best = std::min(best, seg_distance(P[i], s0 + d));
    }
    for (std::ptrdiff_t d = 1; d < segments && (closed || s0 - d >= 0); ++d) {
      if (d > 2 && u - start(s0 - d + 1) > window) break;
      best = std::min(best, seg_distance(P[i], s0 - d));
    }
    worst = std::max(worst, best);
  }
  return worst;
}

/// The curve–polygon distance is sampled 32 times per knot span; between samples it can peak a
/// little higher (by about (π/32)²/2 ≈ 0.5 % of a bulge's height), so a fit is accepted only below
/// `acceptance` × tolerance: the sampling cannot hide an excess over the stated tolerance.
constexpr std::size_t deviation_samples_per_span = 32;
constexpr double acceptance = 0.99;

/// Samples per knot span for resampling at `spacing`: a few per output step, 8 … 64.
std::size_t per_span_for(double span_length, double spacing) {
  const double want = std::ceil(8.0 * span_length / spacing);
  return static_cast<std::size_t>(std::clamp(want, 8.0, 64.0));
}

/// Equal arc-length points along a dense polyline `dense` (parameters `params`, closed or open),
/// evaluated exactly on the curve by `at`: `count` points, the first at the start.
template <class At>
std::vector<Point2> equal_arc_length(const std::vector<Point2>& dense, std::vector<double> params,
                                     bool closed, std::size_t count, const At& at) {
  const std::size_t nd = dense.size();
  const std::size_t edges = closed ? nd : nd - 1;
  std::vector<double> s(edges + 1, 0.0);
  for (std::size_t i = 0; i < edges; ++i) s[i + 1] = s[i] + distance(dense[i], dense[(i + 1) % nd]);
  if (closed) params.push_back(1.0);
  const double total = s.back();
  std::vector<Point2> out;
  out.reserve(count);
  std::size_t seg = 0;
  for (std::size_t j = 0; j < count; ++j) {
    const double target = total * static_cast<double>(j) / static_cast<double>(count);
    while (seg + 1 < edges && s[seg + 1] < target) ++seg;
    const double len = s[seg + 1] - s[seg];
    const double t = len > 0 ? (target - s[seg]) / len : 0.0;
    out.push_back(at(params[seg] + t * (params[seg + 1] - params[seg])));
  }
  return out;
}

std::size_t step_count(double length, double spacing, std::size_t at_least) {
  const double c = std::round(length / spacing);
  if (!(c < 1e9)) throw std::invalid_argument("resample: more than 10^9 points along one contour");
  return std::max<std::size_t>(at_least, static_cast<std::size_t>(c));
}

}  // namespace

Point2 ClosedBSpline::at(double u) const { return eval(spline_, wrap01(u)); }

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

namespace {
/// measure_deviation on a given dense sampling of the curve (`per_span` samples per span).
void measure_deviation_on(BSplineFit& fit, const std::vector<Point2>& polygon,
                          const std::vector<Point2>& dense, std::size_t per_span);
}  // namespace

BSplineFit fit_closed_bspline(const std::vector<Point2>& polygon, const BSplineFitOptions& options,
                              std::size_t controls) {
  const std::size_t n = polygon.size();
  if (n < 3) throw std::invalid_argument("fit_closed_bspline: a contour needs at least 3 vertices");
  BSplineFit fit;
  const LocalFrame frame = local_frame(polygon);
  const double total = chord_params(polygon, frame, true, fit.params);
  std::size_t m = controls;
  if (m == 0) {
    const double wanted = std::round(total / std::max(options.knot_spacing, 1e-9));
    m = wanted >= static_cast<double>(n) ? n
                                         : std::max(options.min_controls, static_cast<std::size_t>(wanted));
  }
  m = std::clamp<std::size_t>(m, 3, n);
  std::vector<Point2> local(n);
  for (std::size_t i = 0; i < n; ++i) local[i] = frame.to_local(polygon[i]);
  const Eigen::MatrixXd c =
      least_squares_controls(local, fit.params, periodic_knots(m), m, true, options.smoothing);
  fit.curve = ClosedBSpline(Spline(periodic_knots(m), world_controls(c, frame, m + degree)), m);
  // One dense sampling serves both directions of the measure.
  std::vector<double> dense_u;
  const auto dense = fit.curve.polyline(deviation_samples_per_span, &dense_u);
  measure_deviation_on(fit, polygon, dense, deviation_samples_per_span);
  fit.curve_deviation =
      directed_deviation(dense, dense_u, polygon, fit.params, true, 2.0 / static_cast<double>(m));
  return fit;
}

void measure_deviation(BSplineFit& fit, const std::vector<Point2>& polygon) {
  constexpr std::size_t per_span = 32;
  measure_deviation_on(fit, polygon, fit.curve.polyline(per_span), per_span);
}

namespace {

void measure_deviation_on(BSplineFit& fit, const std::vector<Point2>& polygon,
                          const std::vector<Point2>& dense, std::size_t per_span) {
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

}  // namespace

std::vector<Point2> resample_by_arc_length(const ClosedBSpline& curve, double spacing) {
  if (!(spacing > 0.0)) throw std::invalid_argument("resample_by_arc_length: spacing must be > 0");
  const double rough = perimeter(curve.polyline(8));
  const std::size_t per_span = per_span_for(rough / static_cast<double>(curve.controls()), spacing);
  std::vector<double> params;
  const auto dense = curve.polyline(per_span, &params);
  const std::size_t count = step_count(perimeter(dense), spacing, 3);
  return equal_arc_length(dense, std::move(params), true, count, [&](double u) { return curve.at(u); });
}

namespace {

/// Fits one open piece from corner to corner (its first and last vertices are kept exactly), with
/// doubling knot counts until the curve is within tolerance of the piece's polyline; keeps the
/// polyline's edges when none is. Appends to `fit`.
void fit_open_piece(const std::vector<Point2>& pts, const BSplineFitOptions& options, ContourFit& fit) {
  auto keep_segments = [&] {
    for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
      ContourPiece p;
      p.kind = ContourPiece::Kind::segment;
      p.a = pts[i];
      p.b = pts[i + 1];
      fit.pieces.push_back(p);
    }
    fit.kept_segments += pts.size() - 1;
  };
  // A cubic needs 4 control points; with at most 2 edges between corners the polyline is all the
  // data say (a spline could not be told from its chords).
  if (pts.size() < 4) return keep_segments();
  const LocalFrame frame = local_frame(pts);
  std::vector<double> u;
  const double total = chord_params(pts, frame, false, u);
  std::vector<Point2> local(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) local[i] = frame.to_local(pts[i]);
  const std::size_t max_spans = pts.size() - 3;  // m = spans + 3 control points, at most the vertex count
  const double wanted = std::round(total / std::max(options.knot_spacing, 1e-9));
  std::size_t spans = wanted >= static_cast<double>(max_spans)
                          ? max_spans
                          : std::max<std::size_t>(1, static_cast<std::size_t>(wanted));
  for (;;) {
    const std::size_t m = spans + degree;
    const Knots knots = clamped_knots(spans);
    const Eigen::MatrixXd c = least_squares_controls(local, u, knots, m, false, options.smoothing);
    const Spline s(knots, world_controls(c, frame, m));
    std::vector<double> du;
    const auto dense = sample_open(s, spans, deviation_samples_per_span, &du);
    const double window = 2.0 / static_cast<double>(spans);
    const double to_poly = directed_deviation(dense, du, pts, u, false, window);
    const double to_curve = directed_deviation(pts, u, dense, du, false, window);
    if (std::max(to_poly, to_curve) <= acceptance * options.tolerance) {
      ContourPiece p;
      p.kind = ContourPiece::Kind::open_spline;
      p.open = s;
      p.spans = spans;
      fit.pieces.push_back(std::move(p));
      ++fit.spline_pieces;
      fit.deviation = std::max(fit.deviation, std::max(to_poly, to_curve));
      fit.vertex_deviation = std::max(fit.vertex_deviation, to_curve);
      return;
    }
    if (spans == max_spans) break;
    spans = std::min(max_spans, 2 * spans);
  }
  // No smooth fit of the whole piece: split it at its middle vertex and fit each half, so that the
  // polygon's own edges are kept only where the data need them (a local kink, a sparse stretch),
  // not along the whole contour. Halves under 4 vertices keep their edges.
  if (pts.size() >= 7) {
    const std::size_t mid = pts.size() / 2;
    fit_open_piece(std::vector<Point2>(pts.begin(), pts.begin() + static_cast<std::ptrdiff_t>(mid) + 1),
                   options, fit);
    fit_open_piece(std::vector<Point2>(pts.begin() + static_cast<std::ptrdiff_t>(mid), pts.end()), options,
                   fit);
    return;
  }
  keep_segments();
}

}  // namespace

double ContourFit::length() const {
  double len = 0.0;
  for (const auto& p : pieces) {
    switch (p.kind) {
      case ContourPiece::Kind::closed_spline:
        len += p.closed.length();
        break;
      case ContourPiece::Kind::open_spline: {
        const auto d = sample_open(p.open, p.spans, 32, nullptr);
        for (std::size_t i = 0; i + 1 < d.size(); ++i) len += distance(d[i], d[i + 1]);
        break;
      }
      case ContourPiece::Kind::segment:
        len += distance(p.a, p.b);
        break;
    }
  }
  return len;
}

ContourFit fit_contour(const std::vector<Point2>& polygon, const BSplineFitOptions& options) {
  const std::size_t n = polygon.size();
  if (n < 3) throw std::invalid_argument("fit_contour: a contour needs at least 3 vertices");
  const LocalFrame frame = local_frame(polygon);
  // Corners: the turning angle between consecutive edges (computed in local coordinates, where no
  // product can overflow).
  std::vector<std::size_t> corners;
  const double limit = options.corner_angle * std::numbers::pi / 180.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Point2 a = frame.to_local(polygon[(i + n - 1) % n]), b = frame.to_local(polygon[i]),
                 c = frame.to_local(polygon[(i + 1) % n]);
    const double e0x = b[0] - a[0], e0y = b[1] - a[1], e1x = c[0] - b[0], e1y = c[1] - b[1];
    const double turn = std::atan2(std::abs(e0x * e1y - e0y * e1x), e0x * e1x + e0y * e1y);
    if (turn > limit) corners.push_back(i);
  }
  ContourFit fit;
  fit.corners = corners.size();
  if (corners.empty()) {
    // A smooth closed contour: one periodic spline, knots doubled until it meets the tolerance.
    BSplineFit closed = fit_closed_bspline(polygon, options);
    for (;;) {
      const double dev = std::max(closed.curve_deviation, closed.max_deviation);
      if (dev <= acceptance * options.tolerance) {
        ContourPiece p;
        p.kind = ContourPiece::Kind::closed_spline;
        p.closed = closed.curve;
        p.spans = closed.curve.controls();
        fit.pieces.push_back(std::move(p));
        fit.spline_pieces = 1;
        fit.deviation = dev;
        fit.vertex_deviation = closed.max_deviation;
        return fit;
      }
      const std::size_t m = closed.curve.controls();
      if (m >= n) break;
      closed = fit_closed_bspline(polygon, options, std::min(n, 2 * m));
    }
    // No closed smooth fit within the tolerance: two open pieces (vertex 0 to n/2 and back), each
    // fitted, split further or kept as the polygon's edges where it must (fit_open_piece).
    corners = {0, n / 2};
  }
  for (std::size_t k = 0; k < corners.size(); ++k) {
    const std::size_t from = corners[k];
    const std::size_t to = k + 1 < corners.size() ? corners[k + 1] : corners[0] + n;
    std::vector<Point2> piece;
    piece.reserve(to - from + 1);
    for (std::size_t i = from; i <= to; ++i) piece.push_back(polygon[i % n]);
    fit_open_piece(piece, options, fit);
  }
  return fit;
}

std::vector<Point2> resample_contour(const ContourFit& fit, double spacing) {
  if (!(spacing > 0.0)) throw std::invalid_argument("resample_contour: spacing must be > 0");
  if (fit.pieces.size() == 1 && fit.pieces[0].kind == ContourPiece::Kind::closed_spline)
    return resample_by_arc_length(fit.pieces[0].closed, spacing);
  std::vector<Point2> out;
  for (const auto& p : fit.pieces) {
    if (p.kind == ContourPiece::Kind::segment) {
      const std::size_t count = step_count(distance(p.a, p.b), spacing, 1);
      for (std::size_t j = 0; j < count; ++j) {
        const double t = static_cast<double>(j) / static_cast<double>(count);
        out.push_back({p.a[0] + t * (p.b[0] - p.a[0]), p.a[1] + t * (p.b[1] - p.a[1])});
      }
      continue;
    }
    const auto rough = sample_open(p.open, p.spans, 8, nullptr);
    double len = 0.0;
    for (std::size_t i = 0; i + 1 < rough.size(); ++i) len += distance(rough[i], rough[i + 1]);
    std::vector<double> params;
    const auto dense =
        sample_open(p.open, p.spans, per_span_for(len / static_cast<double>(p.spans), spacing), &params);
    const std::size_t count = step_count(len, spacing, 1);
    const auto pts = equal_arc_length(dense, std::move(params), false, count,
                                      [&](double u) { return eval(p.open, std::clamp(u, 0.0, 1.0)); });
    out.insert(out.end(), pts.begin(), pts.end());
  }
  return out;
}

}  // namespace molar::tooth
