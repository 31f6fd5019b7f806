// The parametric lower first molar (phantom.hpp; construction and sources in tooth/README.md).
#include "molar/tooth/phantom.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <unordered_map>

namespace molar::tooth {

namespace {

/// Roughly signed distance to an axis-aligned ellipse (exact on the axes when rx = ry); a
/// vanishing ellipse degrades to the distance from its centre, so tapering roots close smoothly.
double ellipse_field(double dx, double dy, double rx, double ry) {
  constexpr double tiny = 1e-9;
  if (rx <= tiny || ry <= tiny) return std::hypot(dx, dy) + tiny;
  return (std::hypot(dx / rx, dy / ry) - 1.0) * std::min(rx, ry);
}

/// A stadium-like outline: ellipses centred at x = +cm and x = −cd joined by the band
/// −cd ≤ x ≤ cm, |y| ≤ w (w ≤ 0: no band). With w equal to the ellipses' ry it is a rounded
/// rectangle, the shape of a molar crown seen occlusally; with w shrinking it pinches into two
/// roots at the furcation.
double outline(double x, double y, double cm, double rxm, double rym, double cd, double rxd, double ryd,
               double w) {
  double f = std::min(ellipse_field(x - cm, y, rxm, rym), ellipse_field(x + cd, y, rxd, ryd));
  if (w > 0.0) f = std::min(f, std::max({x - cm, -cd - x, std::abs(y) - w}));
  return f;
}

/// Smooth growth from 0 at t = 0 to 1 at t ≥ 1 with zero slope at 1.
double ease(double t) {
  t = std::clamp(t, 0.0, 1.0);
  return 1.0 - (1.0 - t) * (1.0 - t);
}

/// Root profile: the relative cross-section size at relative depth s (0 at the CEJ, 1 at the apex),
/// linear taper times a factor that closes the apex round.
double root_scale(double s, double taper) {
  if (s >= 1.0) return 0.0;
  s = std::max(s, 0.0);
  return (1.0 - taper * s) * std::sqrt(std::max(0.0, 1.0 - std::pow(s, 8)));
}

}  // namespace

MolarPhantom::MolarPhantom(PhantomParameters p) : p_(std::move(p)) {
  if (p_.crown_height <= 0 || p_.mesial_root <= p_.root_trunk || p_.distal_root <= p_.root_trunk ||
      p_.crown_md <= p_.cervix_md - 1e-12 || p_.crown_bl <= 0 || p_.cap_offset <= 0 ||
      p_.cervix_md / 2 <= p_.cap_offset)
    throw std::invalid_argument("MolarPhantom: inconsistent parameters");
}

double MolarPhantom::occlusal_height(double x, double y) const {
  double h = p_.fossa_height + p_.fossa_curvature * (x * x + y * y);
  for (const Cusp& c : p_.cusps)
    h = std::max(h, c.tip - p_.cusp_curvature * ((x - c.x) * (x - c.x) + (y - c.y) * (y - c.y)));
  return h;
}

double MolarPhantom::dentine_top(double x, double y) const {
  // Each term sits below its enamel counterpart by at least min(enamel_fossa, enamel_cusp), so the
  // dentine's top stays under the occlusal surface everywhere.
  double h = p_.fossa_height - p_.enamel_fossa + p_.fossa_curvature * (x * x + y * y);
  for (const Cusp& c : p_.cusps)
    h = std::max(
        h, c.tip - p_.enamel_cusp - p_.cusp_curvature * ((x - c.x) * (x - c.x) + (y - c.y) * (y - c.y)));
  return h;
}

namespace {

/// Crown half-widths at height z ≥ 0: from the cervix up to the height of contour along a quarter
/// sine, then narrowing quadratically to the occlusal table.
std::array<double, 2> crown_half_widths(const PhantomParameters& p, double z) {
  z = std::clamp(z, 0.0, p.crown_height);
  const double zc = p.contour_height;
  auto profile = [&](double cervix, double max, double occlusal) {
    if (z <= zc) return cervix + (max - cervix) * std::sin(0.5 * std::numbers::pi * z / zc);
    const double q = (z - zc) / (p.crown_height - zc);
    return max - (max - occlusal) * q * q;
  };
  return {0.5 * profile(p.cervix_md, p.crown_md, p.occlusal_md),
          0.5 * profile(p.cervix_bl, p.crown_bl, p.occlusal_bl)};
}

}  // namespace

double MolarPhantom::enamel(double x, double y, double z) const {
  if (z <= 0.0) return std::max(-z, 1e-3);  // no enamel below the CEJ
  const auto [a, b] = crown_half_widths(p_, z);
  const double c = p_.cap_offset;
  return std::max({outline(x, y, c, a - c, b, c, a - c, b, b), z - occlusal_height(x, y)});
}

double MolarPhantom::dentine(double x, double y, double z) const {
  const double c = p_.cap_offset;
  if (z >= 0.0) {
    // Crown dentine: the crown outline shrunk by the lateral enamel, which thins to 0 at the CEJ.
    const auto [a, b] = crown_half_widths(p_, z);
    const double t = p_.enamel_lateral * ease(z / p_.enamel_taper);
    return std::max(outline(x, y, c, a - c - t, b - t, c, a - c - t, b - t, b - t), z - dentine_top(x, y));
  }
  // Roots: two tapering ellipses drifting apart, joined by a band that narrows to nothing at the
  // furcation (the root trunk); at z = 0 this is exactly the cervical crown outline.
  const double sm = -z / p_.mesial_root, sd = -z / p_.distal_root;
  const double rx0 = 0.5 * p_.cervix_md - c, ry0 = 0.5 * p_.cervix_bl;
  const double cm = c + p_.root_splay * sm, cd = c + p_.root_splay * sd;
  const double w = -z < p_.root_trunk ? ry0 * std::sqrt(1.0 + z / p_.root_trunk) : 0.0;
  return outline(x, y, cm, rx0 * root_scale(sm, p_.root_taper_md), ry0 * root_scale(sm, p_.mesial_taper_bl),
                 cd, rx0 * root_scale(sd, p_.root_taper_md), ry0 * root_scale(sd, p_.distal_taper_bl), w);
}

double MolarPhantom::pulp(double x, double y, double z) const {
  // Chamber: a superellipsoid (exponent 2.5 across, 4 along z: flat-ish roof and floor, but no
  // planar face a cut could coincide with).
  const double ax = 0.5 * p_.chamber_md, ay = 0.5 * p_.chamber_bl;
  const double zc = 0.5 * (p_.chamber_roof + p_.chamber_floor),
               hz = 0.5 * (p_.chamber_roof - p_.chamber_floor);
  const double s = std::pow(std::abs(x) / ax, 2.5) + std::pow(std::abs(y) / ay, 2.5) +
                   std::pow(std::abs(z - zc) / hz, 4.0);
  double f = (std::pow(s, 1.0 / 2.5) - 1.0) * std::min({ax, ay, hz});
  // Horns: cones from the chamber's mid-height up to their tips, with rounded tips.
  for (const Cusp& h : p_.horns) {
    const double d = std::hypot(x - h.x, y - h.y);
    double g;
    if (z >= h.tip)
      g = std::hypot(d, z - h.tip);
    else
      g = std::max(d - p_.horn_radius * (h.tip - z) / (h.tip - zc), zc - z);
    f = std::min(f, g);
  }
  // Canals: tapered tubes that follow their root centre, starting inside the chamber.
  const double c = p_.cap_offset;
  auto canal_x = [&](double z_, double length) {
    const double s_ = -z_ / length;
    return c + p_.root_splay * s_ - 0.9 * std::max(0.0, 1.0 - s_ / 0.25);  // converge on the chamber
  };
  auto canal = [&](double length, double side, double y_offset, double rx, double ry) {
    const double z_end = -(length - p_.canal_short);
    auto centre = [&](double z_) {
      const double s_ = -z_ / length;
      return std::array<double, 2>{side * canal_x(z_, length), y_offset * (1.0 - 0.55 * s_)};
    };
    auto radius = [&](double z_) {
      const double taper = 1.0 - 0.6 * (-z_ / length);
      return std::array<double, 2>{rx * taper, ry * taper};
    };
    const double zz = std::clamp(z, z_end, p_.canal_top);
    const auto [cx, cy] = centre(zz);
    const auto [rx_, ry_] = radius(zz);
    const double lateral = ellipse_field(x - cx, y - cy, rx_, ry_);
    const double beyond = std::abs(z - zz);
    // Past an end: distance-like to the end cap, so the end is rounded and the field continuous.
    if (beyond == 0.0) return lateral;
    return std::hypot(std::max(lateral + std::min(rx_, ry_), 0.0), beyond) - std::min(rx_, ry_);
  };
  f = std::min(f, canal(p_.mesial_root, 1.0, p_.mesial_canal_offset, p_.canal_radius, p_.canal_radius));
  f = std::min(f, canal(p_.mesial_root, 1.0, -p_.mesial_canal_offset, p_.canal_radius, p_.canal_radius));
  f = std::min(f, canal(p_.distal_root, -1.0, 0.0, p_.distal_canal[0], p_.distal_canal[1]));
  return f;
}

double MolarPhantom::field(Boundary b, double x, double y, double z) const {
  switch (b) {
    case Boundary::enamel:
      return enamel(x, y, z);
    case Boundary::dentine:
      return dentine(x, y, z);
    case Boundary::pulp:
      return pulp(x, y, z);
  }
  return 1.0;
}

std::vector<double> phantom_heights(int count, double spacing, std::optional<double> start) {
  if (count < 1) throw std::invalid_argument("phantom_heights: at least one slice");
  if (!(spacing > 0.0) || !std::isfinite(spacing))
    throw std::invalid_argument("phantom_heights: spacing must be > 0");
  const double z0 = start.value_or(-4.5);
  std::vector<double> h;
  for (int i = 0; i < count; ++i) h.push_back(z0 + spacing * i);
  return h;
}

std::vector<std::vector<Point2>> trace_zero_set(const std::function<double(double, double)>& field, double x0,
                                                double y0, double x1, double y1,
                                                const TraceOptions& options) {
  const double h = options.grid_step;
  if (!(h > 0.0)) throw std::invalid_argument("trace_zero_set: grid step must be > 0");
  const auto nx = static_cast<std::size_t>(std::ceil((x1 - x0) / h));
  const auto ny = static_cast<std::size_t>(std::ceil((y1 - y0) / h));
  const std::size_t w = nx + 1;
  std::vector<double> v((nx + 1) * (ny + 1));
  // Exact zeros count as outside (a tiny positive value keeps interpolated points off the nodes),
  // and the border is forced outside so that every loop closes inside the box.
  const double tiny = 1e-12 * h;
  for (std::size_t j = 0; j <= ny; ++j)
    for (std::size_t i = 0; i <= nx; ++i) {
      double f = field(x0 + h * static_cast<double>(i), y0 + h * static_cast<double>(j));
      if (!(f < 0.0)) f = std::max(f, tiny);
      if (i == 0 || j == 0 || i == nx || j == ny) f = std::max(f, tiny);
      v[j * w + i] = f;
    }
  auto val = [&](std::size_t i, std::size_t j) { return v[j * w + i]; };
  // Edge ids: horizontal edge from node (i, j) to (i+1, j) is 2*(j*w+i); vertical (i, j)-(i, j+1) is +1.
  auto crossing = [&](std::size_t edge) -> Point2 {
    const std::size_t node = edge / 2;
    const std::size_t i = node % w, j = node / w;
    const std::size_t i2 = (edge % 2 == 0) ? i + 1 : i, j2 = (edge % 2 == 0) ? j : j + 1;
    const double a = val(i, j), b = val(i2, j2);
    const double t = a / (a - b);
    return {x0 + h * (static_cast<double>(i) + t * static_cast<double>(i2 - i)),
            y0 + h * (static_cast<double>(j) + t * static_cast<double>(j2 - j))};
  };
  constexpr std::size_t none = std::numeric_limits<std::size_t>::max();
  std::vector<std::size_t> next(2 * w * (ny + 1), none);
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      // Corners counter-clockwise c0..c3 and edges e_k from c_k to c_{k+1}.
      const bool in[4] = {val(i, j) < 0, val(i + 1, j) < 0, val(i + 1, j + 1) < 0, val(i, j + 1) < 0};
      const std::size_t edge[4] = {2 * (j * w + i), 2 * (j * w + i + 1) + 1, 2 * ((j + 1) * w + i),
                                   2 * (j * w + i) + 1};
      int crossings[4];
      int n = 0;
      for (int k = 0; k < 4; ++k)
        if (in[k] != in[(k + 1) % 4]) crossings[n++] = k;
      if (n == 0) continue;
      // A segment leaves the cell's inside through an in→out edge and joins the next crossing
      // counter-clockwise, keeping the inside on its left; in a saddle cell (four crossings) the
      // centre average decides whether the two inside corners connect (next) or not (previous).
      bool connect_next = true;
      if (n == 4) {
        const double centre = 0.25 * (val(i, j) + val(i + 1, j) + val(i + 1, j + 1) + val(i, j + 1));
        connect_next = centre < 0.0;
      }
      for (int m = 0; m < n; ++m) {
        const int k = crossings[m];
        if (!in[k]) continue;  // only in→out edges start a segment
        const int to = connect_next ? crossings[(m + 1) % n] : crossings[(m + n - 1) % n];
        next[edge[k]] = edge[to];
      }
    }
  std::vector<std::vector<Point2>> loops;
  std::vector<char> used(next.size(), 0);
  for (std::size_t e = 0; e < next.size(); ++e) {
    if (next[e] == none || used[e]) continue;
    std::vector<Point2> loop;
    std::size_t cur = e;
    while (!used[cur]) {
      used[cur] = 1;
      const Point2 p = crossing(cur);
      if (loop.empty() || std::hypot(p[0] - loop.back()[0], p[1] - loop.back()[1]) > 1e-7 * h)
        loop.push_back(p);
      cur = next[cur];
      if (cur == none) throw std::logic_error("trace_zero_set: open loop");
    }
    while (loop.size() > 1 &&
           std::hypot(loop.front()[0] - loop.back()[0], loop.front()[1] - loop.back()[1]) <= 1e-7 * h)
      loop.pop_back();
    if (loop.size() >= 3 && std::abs(signed_area(loop)) >= options.min_area) loops.push_back(std::move(loop));
  }
  return loops;
}

SliceSet phantom_slices(const MolarPhantom& phantom, const std::vector<double>& heights,
                        const TraceOptions& options) {
  SliceSet set;
  set.source = "phantom";
  const auto& p = phantom.parameters();
  const double half = 0.5 * std::max(p.crown_md, p.crown_bl) + 1.0;
  for (double z : heights) {
    Slice slice;
    slice.height = z;
    for (Boundary b : {Boundary::enamel, Boundary::dentine, Boundary::pulp}) {
      // Pulp contours (horns, canals) are a few tenths of a millimetre across: a finer grid keeps
      // their digitisation error (an inscribed polygon's area loss) well under 1 %.
      TraceOptions o = options;
      if (b == Boundary::pulp) o.grid_step = 0.4 * options.grid_step;
      auto loops = trace_zero_set([&](double x, double y) { return phantom.field(b, x, y, z); }, -half, -half,
                                  half, half, o);
      for (auto& loop : loops) slice.contours.push_back({b, std::move(loop)});
    }
    set.slices.push_back(std::move(slice));
  }
  validate_slices(set, "phantom");
  return set;
}

}  // namespace molar::tooth
